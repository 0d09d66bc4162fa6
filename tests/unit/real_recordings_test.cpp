// Accuracy on the bundled real recordings (issue target: RMSE <= 1.5 deg, r >= 0.998 after
// removing one constant offset, either sign, excluding the first 8 s). Each recording is bound
// 0.05 deg above its measured RMSE (docs/ACCURACY.md: 0.50 / 0.42 / 0.41 deg since the refits'
// smoothed reading, FitterParams::refit_smoothing_s; 0.48 / 0.47 / 0.41 before it) and r 0.0001
// below the measured 0.99993-0.99995.
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "jointflow/eval/report.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"

namespace jf = jointflow;

struct Recording {
  const char* file;
  double max_rmse_deg;
};
class RealRecording : public ::testing::TestWithParam<Recording> {};

TEST_P(RealRecording, MeetsAccuracyTarget) {
  const std::string path = std::string(JOINTFLOW_DATA_DIR) + "/" + GetParam().file;
  auto rec = jf::io::read_interchange_csv(path);
  ASSERT_TRUE(rec.is_ok()) << rec.status().message();
  const auto run = jf::run_pipeline(jf::PipelineParams{}, rec->samples);
  jf::eval::Series est, ref;
  for (std::size_t i = 0; i < run.angles.size(); ++i) {
    est.t.push_back(rec->samples[i].t);
    est.v.push_back(run.angles[i].angle * 180.0 / M_PI);
    ref.t.push_back(rec->samples[i].t);
    ref.v.push_back(rec->ref_deg[i]);
  }
  jf::eval::EvalOptions opt;
  opt.exclude_first_s = 8.0;
  opt.allow_sign_flip = true;
  auto rep = jf::eval::evaluate(est, ref, opt);
  ASSERT_TRUE(rep.is_ok()) << rep.status().message();
  EXPECT_LE(rep->fit.rmse_deg, GetParam().max_rmse_deg) << GetParam().file;
  EXPECT_GE(rep->pearson_r, 0.9998) << GetParam().file;
  RecordProperty("rmse_deg", std::to_string(rep->fit.rmse_deg));
  RecordProperty("pearson_r", std::to_string(rep->pearson_r));
}

INSTANTIATE_TEST_SUITE_P(Bundled, RealRecording,
                         ::testing::Values(Recording{"openaxes_circle-100.csv", 0.55},
                                           Recording{"openaxes_circle-150.csv", 0.47},
                                           Recording{"ring_t2_rigid_34.csv", 0.46}),
                         [](const ::testing::TestParamInfo<Recording>& info) {
                           std::string n = info.param.file;
                           n = n.substr(0, n.find('.'));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });
