// jointflow-eval as a program: columns found by header name, reference from a second file or the
// same file, sign flip, exclusion, events, params-out, JSON output and exit codes. Skips when the
// binary has not been built (it belongs to clients/eval, built in the same tree).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;

const std::string kEval = std::string(JOINTFLOW_BIN_DIR) + "/jointflow-eval";

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  FILE* p = popen((kEval + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Number following "key": in a flat JSON text (enough for these checks).
double json_number(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\":");
  if (k == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + k + key.size() + 3, nullptr);
}

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kEval)) GTEST_SKIP() << kEval << " not built";
    dir_ = fs::temp_directory_path() / ("jf_eval_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // Angle file with columns in a different order than jointflow-offline's, a NaN start and an
    // estimate that is -ref + 7 deg, plus an error bump of 10 deg during 20..22 s.
    std::ofstream a(dir_ / "angles.csv"), r(dir_ / "ref.csv"), p(dir_ / "params.csv");
    a.precision(17);
    r.precision(17);
    a << "status,angle_deg,t,params_version\n";
    r << "time_s,enc\n";
    for (int k = 0; k < 4000; ++k) {  // 40 s at 100 Hz
      const double t = k / 100.0, ref = 30.0 * std::sin(2 * kPi * 0.5 * t);
      const double bump = (t > 20.0 && t < 22.0) ? 10.0 : 0.0;
      if (bump > 0) ++n_bump_;
      if (t < 1.0)
        a << "initialising,," << t << ",0\n";
      else
        a << "tracking," << (-ref + 7.0 + bump) << "," << t << "," << (1 + k / 500) << "\n";
      r << t << "," << ref << "\n";
    }
    p << "version,status,t_end,j_t_x,j_t_y,j_t_z,j_s_x,j_s_y,j_s_z,o_t_x,o_t_y,o_t_z,o_s_x,o_s_y,o_s_z\n";
    p << "1,fitted,5,1,0,0,0,0,1,0,0,0,0,0,0\n";
    p << "1,held,10,1,0,0,0,0,1,0,0,0,0,0,0\n";  // same version: same set, not a step
    p << "2,fitted,15,0,1,0,0,0,1,0,0,0,0.1,0,0\n";
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::string f(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
  int n_bump_ = 0;  // samples carrying the 10 deg bump (199 or 200, by rounding of k / 100)
};
}  // namespace

TEST_F(EvalCli, SignFlipExclusionEventsAndParamsInJson) {
  const CliRun r = run(f("angles.csv") + " --ref " + f("ref.csv") + " --time-col t --ref-time-col time_s --ref-col enc" +
                    " --allow-sign-flip --exclude-first 9 --events 20 --recovery-threshold 3 --params " +
                    f("params.csv") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "sign"), -1);
  // 3100 samples from t = 9 s (the angle file starts at 0 s); n_bump_ of them carry the bump.
  EXPECT_EQ(json_number(r.out, "n_used"), 3100);
  const double frac = n_bump_ / 3100.0;
  EXPECT_NEAR(json_number(r.out, "offset_deg"), 7.0 + 10.0 * frac, 1e-6);
  EXPECT_NEAR(json_number(r.out, "rmse_deg"), 10.0 * std::sqrt(frac * (1 - frac)), 1e-6);
  EXPECT_NEAR(json_number(r.out, "max_abs_error_deg"), 10.0 * (1 - frac), 1e-6);
  EXPECT_TRUE(r.out.find("\"recovered\":true") != std::string::npos) << r.out;
  // The bump ends at 22 s; the 1 s trailing RMS falls below 3 deg (9.9 % of the window bad) at
  // about 22.9 s.
  const double rec = json_number(r.out, "recovery_s");
  EXPECT_GT(rec, 2.5);
  EXPECT_LT(rec, 3.1);
  EXPECT_EQ(json_number(r.out, "steps"), 1);
  EXPECT_NEAR(json_number(r.out, "max_dj_t_deg"), 90.0, 1e-6);
  EXPECT_NEAR(json_number(r.out, "max_do_s_m"), 0.1, 1e-9);
}

TEST_F(EvalCli, WithoutSignFlipTheFitIsPoorAndHumanOutputHasUnits) {
  const CliRun r = run(f("angles.csv") + " --ref " + f("ref.csv") + " --ref-time-col time_s --ref-col enc");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("RMSE (offset removed)"), std::string::npos);
  EXPECT_NE(r.out.find(" deg"), std::string::npos);
  EXPECT_NE(r.out.find("reference sign         : +1"), std::string::npos) << r.out;
}

TEST_F(EvalCli, MissingColumnIsADataErrorNamingTheColumn) {
  const CliRun r = run(f("angles.csv") + " --ref " + f("ref.csv"));  // ref.csv has no t / ref_deg
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no column"), std::string::npos) << r.out;
}

// jointflow-offline's output holds no reference: the message says to pass --ref (issue 11, 5).
TEST_F(EvalCli, AnglesWithoutReferenceSuggestRef) {
  const CliRun r = run(f("angles.csv"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no column 'ref_deg'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("jointflow-eval " + f("angles.csv") + " --ref RECORDING.csv"), std::string::npos) << r.out;
  // With --ref given, the missing column is the reference file's: no suggestion of --ref.
  const CliRun g = run(f("angles.csv") + " --ref " + f("ref.csv"));
  EXPECT_EQ(g.out.find("--ref RECORDING.csv"), std::string::npos) << g.out;
}

TEST_F(EvalCli, UsageErrorsExitWithCliCodes) {
  EXPECT_NE(run("").code, 0);
  EXPECT_NE(run(f("angles.csv") + " --events 1,x").code, 0);
}

TEST_F(EvalCli, PlotsAreWritten) {
  const std::string base = f("angles.csv") + " --ref " + f("ref.csv") + " --ref-time-col time_s --ref-col enc --allow-sign-flip";
  ASSERT_EQ(run("plot timeline " + base + " --params " + f("params.csv") + " -o " + f("t.svg")).code, 0);
  ASSERT_EQ(run("plot slip " + base + " --event 20 -o " + f("s.html")).code, 0);
  std::ifstream t(f("t.svg")), s(f("s.html"));
  const std::string ts((std::istreambuf_iterator<char>(t)), {}), ss((std::istreambuf_iterator<char>(s)), {});
  EXPECT_EQ(ts.rfind("<svg", 0), 0u);
  EXPECT_NE(ts.find("joint angle (deg)"), std::string::npos);
  EXPECT_NE(ss.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_NE(ss.find("Slip at t = 20.00 s"), std::string::npos);
}

// The sweep heatmap's title names the recording by its file name, not the author's absolute path,
// and --title replaces it (issue 11, 5).
TEST_F(EvalCli, SweepTitleIsTheFileNameOrTheGivenTitle) {
  const std::string rec = std::string(JOINTFLOW_DATA_DIR) + "/ring_t2_rigid_34.csv";
  auto svg_of = [&](const std::string& extra) {
    const CliRun r = run("sweep " + rec + " --windows 200 --orders 1 --plot " + f("s.svg") + extra);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(f("s.svg"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string plain = svg_of("");
  EXPECT_NE(plain.find("Sweep of s_w x order: ring_t2_rigid_34.csv"), std::string::npos);
  EXPECT_EQ(plain.find(JOINTFLOW_DATA_DIR), std::string::npos) << "absolute path in the figure";
  const std::string titled = svg_of(" --title 'Knee, subject 3'");
  EXPECT_NE(titled.find("Knee, subject 3"), std::string::npos);
  EXPECT_EQ(titled.find("Sweep of s_w x order"), std::string::npos);
}
