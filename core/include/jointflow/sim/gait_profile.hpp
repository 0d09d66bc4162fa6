#pragma once
// Joint-angle profiles of one stride as smooth periodic functions of the stride phase.
//
// The stride phase s is in cycles (s = stride frequency * t; s = 0 at right heel strike).
// Every profile is a sum of sinusoids or periodic (von Mises) bumps, so it is C-infinity and its
// time derivatives follow exactly from the phase jet.
#include "jointflow/sim/jet.hpp"

namespace jointflow::sim {

// exp(kappa (cos(2 pi (s - centre)) - 1)): a periodic bump of height 1 at s = centre whose
// width is about width_cycles (standard deviation, in cycles) when it is small.
Jet periodic_bump(const Jet& s, double centre, double width_cycles);

// Knee flexion over the stride (deg in, deg out as a jet): min_deg in mid stance, a loading-
// response bump of +loading_deg at ~15 % of the stride and the swing peak of peak_deg (absolute)
// at ~72 %. Only the part above min_deg is scaled by `scale` (gait variability).
Jet knee_profile_deg(const Jet& s, double min_deg, double loading_deg, double peak_deg,
                     const Jet& scale);

// Hip flexion (mean + amp cos, peak just before heel strike), abduction and rotation (deg).
Jet hip_flexion_deg(const Jet& s, double mean_deg, double amp_deg);
Jet hip_abduction_deg(const Jet& s, double amp_deg);
Jet hip_rotation_deg(const Jet& s, double amp_deg);

}  // namespace jointflow::sim
