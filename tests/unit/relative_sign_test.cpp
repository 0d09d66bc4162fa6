// The relative sign of the two axes (sign_resolution.hpp) on exoskeleton gait with soft-tissue
// wobble, where the former evidence (the accelerometer-angle spread on single samples plus the
// axial joint-centre acceleration) took the wrong sign on 7 of 30 seeds (1-30) and 4 of 30
// (31-60): the angle was then a sum of segment rotations (slope -0.9 against the truth, 20 deg RMS
// off on seed 3). These are the seven seeds of 1-30 that failed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "jointflow/pipeline.hpp"
#include "jointflow/sim/motion_preset.hpp"
#include "sim_run.hpp"

namespace jf = jointflow;

TEST(RelativeSign, ExoskeletonGaitWithWobbleGetsTheJointAngle) {
  for (std::uint64_t seed : {3u, 4u, 10u, 13u, 15u, 26u, 27u}) {
    jf::sim::SimParams sp = jf::sim::with_motion(jf::sim::SimParams{}, jf::sim::Motion::Exo);
    sp.seed = seed;
    sp.rate_hz = 200.0;
    sp.duration_s = 30.0;
    sp.wobble_deg = 1.0;
    sp.gyr_noise = 0.01;
    sp.acc_noise = 0.05;
    const jf::sim::SimResult s = jf::test::run_sim(sp);
    const jf::PipelineRun run = jf::run_pipeline(jf::PipelineParams{}, s.samples);
    const std::string what = "seed " + std::to_string(seed);
    // Every fit: j_S on the same side of the truth as j_T (the global sign is a convention).
    int fits = 0, wrong = 0;
    for (const jf::ParamsUpdate& u : run.updates) {
      if (!u.has_params) continue;
      const jf::JointParams& truth = s.truth[u.boundary_sample];
      wrong += u.params.j_t.dot(truth.j_t) * u.params.j_s.dot(truth.j_s) <= 0.0;
      ++fits;
    }
    EXPECT_GT(fits, 0) << what;
    EXPECT_EQ(wrong, 0) << what << ": " << wrong << " of " << fits << " fits with the wrong relative sign";
    // The angle against the truth from 8 s on: slope and the residual about the line.
    double n = 0, se = 0, sg = 0, see = 0, sgg = 0, seg = 0;
    for (std::size_t i = 0; i < run.angles.size(); ++i) {
      if (s.samples[i].t < 8.0 || !std::isfinite(run.angles[i].angle)) continue;
      const double e = run.angles[i].angle * 180.0 / M_PI, g = s.angle_deg[i];
      n += 1; se += e; sg += g; see += e * e; sgg += g * g; seg += e * g;
    }
    ASSERT_GT(n, 0) << what;
    const double cov = seg / n - se / n * sg / n, var_g = sgg / n - sg / n * sg / n, var_e = see / n - se / n * se / n;
    const double slope = cov / var_g;
    const double resid = std::sqrt(std::max(0.0, var_e - cov * cov / var_g));
    RecordProperty("slope_" + std::to_string(seed), std::to_string(slope));
    RecordProperty("resid_deg_" + std::to_string(seed), std::to_string(resid));
    // Measured: slope 0.928-0.997, residual 1.49-2.29 deg (the 1-deg wobble floor). Bounds:
    // slope > 0.90, residual < 2.5 deg.
    EXPECT_GT(slope, 0.90) << what;
    EXPECT_LT(resid, 2.5) << what;
  }
}
