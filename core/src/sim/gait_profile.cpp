// Stride profiles of the simulated leg (see sim/gait_profile.hpp). The numbers approximate
// normative sagittal-plane gait curves: knee ~0-5 deg in stance with a small loading-response
// flexion, ~60 deg peak at ~72 % of the stride; hip flexion between ~+30 and ~-10 deg.
#include "jointflow/sim/gait_profile.hpp"

#include <cmath>

namespace jointflow::sim {

namespace {
constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kLoadingCentre = 0.15;  // cycles after heel strike
constexpr double kLoadingWidth = 0.055;  // cycles
constexpr double kSwingCentre = 0.72;    // cycles
constexpr double kSwingWidth = 0.085;    // cycles
constexpr double kHipPeak = 0.97;        // cycles, hip flexion maximum (late swing)
}  // namespace

Jet periodic_bump(const Jet& s, double centre, double width_cycles) {
  const double w = kTwoPi * width_cycles;
  const double kappa = 1.0 / (w * w);
  return exp(kappa * (cos(kTwoPi * (s + (-centre))) + (-1.0)));
}

Jet knee_profile_deg(const Jet& s, double min_deg, double loading_deg, double peak_deg,
                     const Jet& scale) {
  const Jet bumps = loading_deg * periodic_bump(s, kLoadingCentre, kLoadingWidth) +
                    (peak_deg - min_deg) * periodic_bump(s, kSwingCentre, kSwingWidth);
  return scale * bumps + min_deg;
}

Jet hip_flexion_deg(const Jet& s, double mean_deg, double amp_deg) {
  return amp_deg * cos(kTwoPi * (s + (-kHipPeak))) + mean_deg;
}

Jet hip_abduction_deg(const Jet& s, double amp_deg) {
  // Adducted in single-leg stance, abducted in swing.
  return -amp_deg * sin(kTwoPi * s);
}

Jet hip_rotation_deg(const Jet& s, double amp_deg) {
  return amp_deg * sin(kTwoPi * s + 0.8);
}

}  // namespace jointflow::sim
