// Tests of the jointflow-offline command line: runs the real binary (JOINTFLOW_BIN_DIR) in a
// temporary directory and checks exit codes, messages and the output files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(JOINTFLOW_BIN_DIR) + "/jointflow-offline";
const std::string kRing = std::string(JOINTFLOW_DATA_DIR) + "/ring_t2_rigid_34.csv";

struct RunResult {
  int rc = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) v.push_back(l);
  return v;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::string f;
  std::stringstream ss(s);
  while (std::getline(ss, f, ',')) v.push_back(f);
  if (!s.empty() && s.back() == ',') v.push_back("");
  return v;
}

bool has(const std::string& hay, const std::string& needle) {
  return hay.find(needle) != std::string::npos;
}

class OfflineCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kBin)) << kBin << " not built (build target jointflow-offline)";
    dir_ = fs::temp_directory_path() /
           ("jf_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs the binary with `args` (already shell-quoted where needed).
  RunResult run(const std::string& args) {
    const std::string out = path("stdout.txt"), err = path("stderr.txt");
    const std::string cmd = "'" + kBin + "' " + args + " > '" + out + "' 2> '" + err + "'";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  // A small, valid recording (100 Hz, 6 s) with room to break a chosen line.
  std::string write_small(const std::string& name, int bad_line = 0, const std::string& bad = "",
                          double acc_scale = 1.0) {
    std::ofstream f(path(name));
    f << "t,gyr_t_x,gyr_t_y,gyr_t_z,acc_t_x,acc_t_y,acc_t_z,gyr_s_x,gyr_s_y,gyr_s_z,acc_s_x,"
         "acc_s_y,acc_s_z\n";
    for (int i = 0; i < 600; ++i) {
      const int line = i + 2;
      const double t = 0.01 * i;
      const double w = std::sin(3.0 * t);
      char row[512];
      std::snprintf(row, sizeof row,
                    "%.17g,%.17g,%.17g,0.05,%.17g,%.17g,%.17g,%.17g,%.17g,0.1,"
                    "%.17g,%.17g,%.17g",
                    t, 0.3 * w, 1.2 * w, 0.2 * acc_scale, 0.3 * acc_scale, 9.7 * acc_scale, 0.2 * w,
                    1.5 * w, -0.1 * acc_scale, 0.2 * acc_scale, 9.8 * acc_scale);
      std::string s = row;
      if (line == bad_line) {
        // Replace the third field (gyr_t_y).
        auto a = s.find(',', s.find(',') + 1);
        auto b = s.find(',', a + 1);
        s = s.substr(0, a + 1) + bad + s.substr(b);
      }
      f << s << "\n";
    }
    return path(name);
  }

  fs::path dir_;
};

// --- help, version, usage errors --------------------------------------------------------------

TEST_F(OfflineCli, HelpExitsZero) {
  RunResult r = run("--help");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(has(r.out, "Usage")) << r.out;
  for (const char* opt : {"--output", "--gyro-unit", "--acc-unit", "--window", "--order", "--hop",
                          "--zero-at", "--flexion-sign", "--params-out", "--quiet", "--progress"})
    EXPECT_TRUE(has(r.out, opt)) << opt;
  EXPECT_EQ(run("--version").rc, 0);
}

TEST_F(OfflineCli, MissingInputIsAUsageError) {
  RunResult r = run("");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "INPUT")) << r.err;
}

TEST_F(OfflineCli, BadOptionValuesAreRejectedWithAMessage) {
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--window 5", "--window must be >= 10"},
      {"--window abc", "--window"},
      {"--order 0", "--order must be >= 1"},
      // Accepted once, then a fit of hours that ignored SIGTERM / an int overflow (issue 9).
      {"--order 1000000", "order must be in [1, 100] iterations (got 1000000)"},
      {"--window 2147483647", "window must be in [10, 100000] samples (got 2147483647)"},
      {"--hop -25", "--hop must be >= 0"},
      {"--zero-at 3:1", "T0 must be less than T1"},
      {"--zero-at 1:1", "T0 must be less than T1"},
      {"--zero-at abc", "missing ':'"},
      {"--zero-at 0:x", "T1 is not a finite number"},
      {"--zero-at 0:1=", "missing DEG"},
      {"--zero-at 0:1=up", "DEG is not a finite number"},
      {"--flexion-sign 2", "--flexion-sign must be auto, +1 or -1"},
      {"--gyro-unit rpm", "--gyro-unit"},
      {"--acc-unit G", "--acc-unit"},
      {"--max-warnings -1", "--max-warnings"},
      {"--no-such-option", "no-such-option"},
  };
  for (const Case& c : cases) {
    RunResult r = run("'" + kRing + "' -o '" + path("o.csv") + "' " + c.args);
    EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(has(r.err, c.message)) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv"))) << c.args;
  }
}

// The fusion's history holds a whole window: one rule with the services' config loader (core
// fit_history_to_window; the loader's side: history_rule_test.cpp). A history given shorter than
// the window is refused, naming the option; one long enough, or not given, runs.
TEST_F(OfflineCli, HistoryShorterThanTheWindowIsRefused) {
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> refused = {
      {"--window 3000 --history 1000",
       "invalid parameters: --history: history must be >= fitter.window: 1000 < 3000 samples"},
      {"--window-s 30 --history-s 10",
       "invalid parameters: --history-s: history_s must be >= fitter.window_s: 10 < 30 s"},
      {"--history 63", "invalid parameters: --history: history must be in [64, 500000] samples (got 63)"},
      {"--history-s 700", "invalid parameters: --history-s: history_s must be in [1, 600] s"},
      {"--warm-up -1", "invalid parameters: --warm-up: warm_up_s must be in [0, 600] s"},
  };
  for (const Case& c : refused) {
    RunResult r = run("'" + kRing + "' -o '" + path("o.csv") + "' " + c.args);
    EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(has(r.err, c.message)) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(path("o.csv"))) << c.args;
  }
  for (const std::string args : {"--window 500 --history 500", "--window-s 30 --history-s 30", "--window-s 30",
                                 "--window 500 --history-s 5"}) {
    RunResult r = run("'" + kRing + "' -q -o '" + path("ok.csv") + "' " + args);
    EXPECT_EQ(r.rc, 0) << args << "\n" << r.err;
  }
}

TEST_F(OfflineCli, OutputMustNotOverwriteTheInput) {
  const std::string in = write_small("in.csv");
  RunResult r = run("'" + in + "' -o '" + in + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "refusing to overwrite")) << r.err;
}

// --- bad input files ----------------------------------------------------------------------------

TEST_F(OfflineCli, MissingFile) {
  RunResult r = run("'" + path("nope.csv") + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, path("nope.csv"))) << r.err;
}

TEST_F(OfflineCli, BadFileGivesLineAndField) {
  const std::string in = write_small("bad.csv", 57, "12abc");
  RunResult r = run("'" + in + "' -o '" + path("o.csv") + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, in + ":57:")) << r.err;
  EXPECT_TRUE(has(r.err, "gyr_t_y")) << r.err;
  EXPECT_FALSE(fs::exists(path("o.csv")));
  EXPECT_FALSE(fs::exists(path("o.csv.partial")));
}

TEST_F(OfflineCli, AccelerometerInGIsDetectedAndTheFlagFixesIt) {
  const std::string in = write_small("g.csv", 0, "", 1.0 / 9.80665);
  RunResult r = run("'" + in + "' -o '" + path("o.csv") + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--acc-unit g")) << r.err;
  RunResult ok = run("'" + in + "' -o '" + path("o.csv") + "' --acc-unit g --window 100");
  EXPECT_EQ(ok.rc, 0) << ok.err;
}

TEST_F(OfflineCli, RepairWarningsGoToStderr) {
  const std::string in = write_small("nan.csv", 80, "nan");
  RunResult r = run("'" + in + "' -o '" + path("o.csv") + "' --window 100");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(has(r.err, "warning: " + in + ":80: field 'gyr_t_y': 'nan' repaired")) << r.err;
  EXPECT_EQ(lines_of(slurp(path("o.csv"))).size(), 601u);
  RunResult strict = run("'" + in + "' -o '" + path("o.csv") + "' --window 100 --no-repair");
  EXPECT_EQ(strict.rc, 2);
  EXPECT_TRUE(has(strict.err, in + ":80: field 'gyr_t_y'")) << strict.err;
}

TEST_F(OfflineCli, ZeroRangeOutsideTheRecording) {
  const std::string in = write_small("in.csv");
  RunResult r = run("'" + in + "' -o '" + path("o.csv") + "' --zero-at 100:101");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "outside the recording")) << r.err;
}

TEST_F(OfflineCli, UnwritableOutputFailsWithoutLeavingFiles) {
  const std::string in = write_small("in.csv");
  RunResult r = run("'" + in + "' -o '" + path("no/such/dir/o.csv") + "'");
  EXPECT_EQ(r.rc, 1);
  EXPECT_TRUE(has(r.err, "cannot create")) << r.err;
}

// --- real runs ----------------------------------------------------------------------------------

TEST_F(OfflineCli, RingRecordingOneRowPerInputRowAndWindowRows) {
  const std::vector<std::string> input = lines_of(slurp(kRing));
  const std::size_t rows = input.size() - 1;
  ASSERT_GT(rows, 2000u);
  RunResult r = run("'" + kRing + "' -o '" + path("angles.csv") + "' --params-out '" +
                    path("params.csv") + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(has(r.err, std::to_string(rows) + " rows")) << r.err;
  EXPECT_TRUE(has(r.err, "samples/s")) << r.err;
  EXPECT_TRUE(has(r.err, "vs ref_deg over")) << r.err;  // the recording has a reference

  const std::vector<std::string> out = lines_of(slurp(path("angles.csv")));
  ASSERT_EQ(out.size(), rows + 1);
  EXPECT_EQ(out[0], "t,angle_deg,angle_gyro_deg,angle_acc_deg,params_version,status,zero,sigma_deg");
  std::size_t tracking = 0;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const std::vector<std::string> f = split(out[i]);
    ASSERT_EQ(f.size(), 8u) << "line " << i + 1 << ": " << out[i];
    EXPECT_EQ(f[6], "uncalibrated") << "line " << i + 1;  // no zero option given
    // Same time as the input row, to the bit.
    EXPECT_EQ(std::stod(f[0]), std::stod(split(input[i])[0])) << "line " << i + 1;
    if (f[5] == "initialising") {
      EXPECT_EQ(f[1], "nan");
      EXPECT_EQ(f[4], "0");
      EXPECT_EQ(f[7], "nan");  // no sigma without an angle
    } else {
      ++tracking;
      EXPECT_TRUE(std::isfinite(std::stod(f[1]))) << out[i];
      EXPECT_GT(std::stod(f[7]), 0.0) << out[i];  // every angle has a finite, positive sigma
    }
  }
  EXPECT_GT(tracking, rows / 2);

  const std::vector<std::string> params = lines_of(slurp(path("params.csv")));
  ASSERT_GE(params.size(), 2u);
  const std::vector<std::string> header = split(params[0]);
  for (const char* col : {"index",           "t_begin", "t_end",  "fit_first_sample",
                          "fit_last_sample", "j_t_x",   "j_t_y",  "j_t_z",
                          "j_s_x",           "j_s_y",   "j_s_z",  "o_t_x",
                          "o_t_y",           "o_t_z",   "o_s_x",  "o_s_y",
                          "o_s_z",           "cost_j",  "cost_o", "status",
                          "version",         "note"})
    EXPECT_NE(std::find(header.begin(), header.end(), col), header.end()) << col;
  const std::size_t kind_col = std::find(header.begin(), header.end(), "kind") - header.begin();
  ASSERT_LT(kind_col, header.size());
  std::size_t windows = 0;
  for (std::size_t i = 1; i < params.size(); ++i)
    if (split(params[i])[kind_col] == "window") ++windows;
  EXPECT_EQ(windows, rows / 200);  // the default window: 5 s = 200 samples at the recording's 40 Hz
}

TEST_F(OfflineCli, StdoutByDefaultAndDeterministic) {
  const std::string in = write_small("in.csv");
  RunResult a = run("'" + in + "' --window 100 --quiet");
  ASSERT_EQ(a.rc, 0) << a.err;
  EXPECT_TRUE(a.err.empty()) << a.err;  // --quiet
  RunResult b = run("'" + in + "' --window 100 -o '" + path("o.csv") + "'");
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_EQ(a.out, slurp(path("o.csv")));  // bit for bit
  EXPECT_EQ(lines_of(a.out).size(), 601u);
  EXPECT_FALSE(fs::exists(path("o.csv.partial")));
}

TEST_F(OfflineCli, ReadsStdin) {
  const std::string in = write_small("in.csv");
  RunResult a = run("'" + in + "' --window 100 -q");
  RunResult b = run("- --window 100 -q < '" + in + "'");
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  const std::string bad = write_small("bad.csv", 33, "x");
  RunResult c = run("- < '" + bad + "'");
  EXPECT_EQ(c.rc, 2);
  EXPECT_TRUE(has(c.err, "(stdin):33: field 'gyr_t_y'")) << c.err;
}

TEST_F(OfflineCli, OptionsReachTheEstimator) {
  const std::string in = write_small("in.csv");
  RunResult r = run("'" + in + "' --window 100 --hop 50 --order 3 --params-out '" + path("p.csv") +
                    "' -o '" + path("o.csv") +
                    "' --zero-at 0:0.5=10 "
                    "--flexion-sign -1 --gyro-unit rad/s --acc-unit m/s2");
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::vector<std::string> params = lines_of(slurp(path("p.csv")));
  std::size_t windows = 0;
  for (std::size_t i = 1; i < params.size(); ++i)
    if (has(params[i], ",window,")) ++windows;
  EXPECT_EQ(windows, 600u / 50u);  // a window every hop = 50 samples
}

TEST_F(OfflineCli, ProgressEveryTenPercent) {
  const std::string in = write_small("in.csv");
  RunResult r = run("'" + in + "' --window 100 --progress -o '" + path("o.csv") + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(has(r.err, " 10%")) << r.err;
  EXPECT_TRUE(has(r.err, " 50%")) << r.err;
  EXPECT_TRUE(has(r.err, "100%")) << r.err;
}

// --zero-standing and the warm start files: the zero column and stderr say what made the zero;
// --params-save then --params-in gives angles from the first boundary; a bad file is refused
// with file:line: field.
TEST_F(OfflineCli, ZeroStandingAndWarmStartFiles) {
  RunResult r = run("'" + kRing + "' -o '" + path("a.csv") + "' --zero-standing --params-save '" + path("p.txt") + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(has(r.err, "zero: standing (the mean angle over t = ")) << r.err;
  std::vector<std::string> out = lines_of(slurp(path("a.csv")));
  std::size_t standing = 0;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const std::vector<std::string> f = split(out[i]);
    EXPECT_EQ(f[6], f[1] == "nan" ? "uncalibrated" : "standing") << out[i];
    standing += f[6] == "standing";
  }
  EXPECT_GT(standing, out.size() / 2);
  ASSERT_EQ(slurp(path("p.txt")).rfind("jointflow-params 1\n", 0), 0u);

  r = run("'" + kRing + "' -o '" + path("b.csv") + "' --params-in '" + path("p.txt") + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(has(r.err, "zero: uncalibrated")) << r.err;
  out = lines_of(slurp(path("b.csv")));
  std::size_t first = 0;
  while (first + 1 < out.size() && split(out[first + 1])[1] == "nan") ++first;
  EXPECT_EQ(first, 10u);  // the first boundary (check_s = 0.25 s: 10 samples at the recording's 40 Hz)

  {
    std::ofstream f(path("bad.txt"));
    f << "jointflow-params 1\nj_t 1 0 0\nj_s 0 1 0\no_t 0 0 0\no_s 0 0 0\ncost_j 0.01\nextra 1\n";
  }
  r = run("'" + kRing + "' -o '" + path("c.csv") + "' --params-in '" + path("bad.txt") + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--params-in: " + path("bad.txt") + ":7: extra: unknown field")) << r.err;
  r = run("'" + kRing + "' -o '" + path("c.csv") + "' --zero-standing=x");
  EXPECT_EQ(r.rc, 2);
  EXPECT_TRUE(has(r.err, "--zero-standing 'x': DEG is not a finite number")) << r.err;
}

// The tool is a thin wrapper: its output must be byte-identical to formatting what
// run_pipeline() produces with the default parameters.
TEST_F(OfflineCli, OutputIsExactlyThePipelinesOutput) {
  auto rec = jointflow::io::read_interchange_csv(kRing);
  ASSERT_TRUE(rec) << rec.status().message();
  const jointflow::PipelineRun run_ref = jointflow::run_pipeline({}, rec->samples);
  std::string expected = std::string(jointflow::io::kAngleCsvHeader) + "\n";
  for (const jointflow::AngleOutput& a : run_ref.angles) {
    jointflow::io::append_angle_csv_row(expected, a);
    expected += '\n';
  }
  RunResult r = run("'" + kRing + "' -q");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(r.out == expected) << "the CLI output differs from run_pipeline()";
}

// A 50 deg rotation of the thigh sensor half-way through: the params file must list every slip
// refit the summary counts, each with a new parameter version.
TEST_F(OfflineCli, SlipRefitsAreListed) {
  auto rec = jointflow::io::read_interchange_csv(kRing);
  ASSERT_TRUE(rec) << rec.status().message();
  std::vector<jointflow::ImuPairSample> s = rec->samples;
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(50.0 * M_PI / 180.0, Eigen::Vector3d(0.3, 0.2, 1.0).normalized())
          .toRotationMatrix();
  for (auto& x : s)
    if (x.t > 30.0) {
      x.gyr_t = rot * x.gyr_t;
      x.acc_t = rot * x.acc_t;
    }
  const std::string in = path("slip.csv");
  ASSERT_TRUE(jointflow::io::write_interchange_csv(in, s, rec->ref_deg));
  RunResult r = run("'" + in + "' -o '" + path("o.csv") + "' --params-out '" + path("p.csv") + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::size_t at = r.err.find(" slip refits");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::size_t num_start = r.err.rfind(' ', at - 1) + 1;
  const std::size_t reported = std::stoul(r.err.substr(num_start, at - num_start));
  const std::vector<std::string> params = lines_of(slurp(path("p.csv")));
  const std::vector<std::string> header = split(params[0]);
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::size_t refits = 0, windows = 0;
  unsigned long prev_version = 0;
  for (std::size_t i = 1; i < params.size(); ++i) {
    const std::vector<std::string> f = split(params[i]);
    const unsigned long version = std::stoul(f[col("version")]);
    if (f[col("kind")] == "slip_refit") {
      ++refits;
      EXPECT_EQ(f[col("status")], "slip_refit");
      EXPECT_GT(version, prev_version) << params[i];
    } else {
      ++windows;
    }
    prev_version = version;
  }
  EXPECT_EQ(refits, reported);
  EXPECT_EQ(windows, s.size() / 200);  // 5 s windows at 40 Hz
  EXPECT_EQ(lines_of(slurp(path("o.csv"))).size(), s.size() + 1);
}

}  // namespace
