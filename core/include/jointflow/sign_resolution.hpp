#pragma once
// Sign conventions of the joint axes (docs/METHOD.md trap 2).
// e_j is blind to j_T -> -j_T and j_S -> -j_S separately. The *relative* sign decides whether the
// gyro angle is the joint angle or a sum of segment rotations, so it is resolved from the data.
// The *global* sign (flipping both) only mirrors the angle; it is a convention: flexion positive.
#include "jointflow/types.hpp"
#include "jointflow/window_fit.hpp"

namespace jointflow {

struct RelativeSignEvidence {
  double consistency_plus = 0.0;   // circular variance of the smoothed (acc - gyro) angle, j_S as given
  double consistency_minus = 0.0;  // ... with j_S negated
  int sign = +1;                   // +1 keep j_S, -1 negate it
};

// With the right sign the accelerometer angle moves with the integrated gyro rate; with the wrong
// one they differ by twice the direction of the joint-centre acceleration in the plane. The sign
// with the smaller spread of acc - gyro (smoothed over 0.3 s against soft-tissue wobble) wins.
//
// A second piece of evidence was used until 2026-12-16 and is left out: the axial joint-centre
// acceleration, a~_T.j_T = a~_S.j_S (Olsson et al. 2020), summed with this one as a log-ratio. On
// exoskeleton gait (no turns, little lateral acceleration) with 1 deg wobble it is noise and o-fit
// error: with it 7 of 30 runs (seeds 1-30, 200 Hz) and 4 of 30 (seeds 31-60) took the wrong
// relative sign, the angle then a sum of segment rotations (20 deg RMS off); with the smoothed
// spread alone 0 and 0. Rigid and wobbly walk (seeds 1-30) and the bundled recordings were right
// with either.
RelativeSignEvidence resolve_relative_sign(const SampleSpan& w, const JointParams& p);

// Flexion-positive heuristic for the global sign, from the accelerometer angle over the window:
// with a neutral-pose angle known (zero reference), flexion is the direction the joint moves away
// from it; otherwise a knee's angle distribution has its long tail on the flexion side (positive
// skewness). Returns +1 to keep the axes, -1 to flip both.
// `zero_mean` is the mean accelerometer angle over the zero-reference interval, or NaN.
int flexion_sign_heuristic(const SampleSpan& w, const JointParams& p, double zero_mean);

// Deterministic geometric convention used when the sign is forced (+1/-1): j_T's component of
// largest magnitude is positive. Returns +1 or -1, the factor to apply to both axes.
int canonical_axis_sign(const Vec3& j_t);

}  // namespace jointflow
