// One absurd reading must not poison the state (issue 9, section 1): the core's InputGuard, the
// interchange CSV reader's plausibility checks and the Pipeline that routes samples through the
// guard. Before the fix one gyro value of 1e20 in one row of the RING recording made 1,720 later
// angles exceed 1e6 deg, and 1e308 made 1,722 more angles NaN; both runs exited 0.
#include "jointflow/input_guard.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"

namespace fs = std::filesystem;
using namespace jointflow;

namespace {

const std::string kRing = std::string(JOINTFLOW_DATA_DIR) + "/ring_t2_rigid_34.csv";

ImuPairSample plain(double t) {
  ImuPairSample s;
  s.t = t;
  s.gyr_t = Vec3(0.1, 0.2, 0.3);
  s.acc_t = Vec3(0.0, 0.0, 9.81);
  s.gyr_s = Vec3(-0.1, 0.0, 0.5);
  s.acc_s = Vec3(0.0, 9.81, 0.0);
  return s;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& l : lines) out << l << "\n";
}

// Replaces field `col` of line `line` (0 = header).
std::string with_field(const std::string& line, std::size_t col, const std::string& v) {
  std::stringstream ss(line);
  std::vector<std::string> f;
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  f.at(col) = v;
  std::string out;
  for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
  return out;
}

std::string tmp(const std::string& name) {
  return (fs::temp_directory_path() / ("jf_guard_" + std::to_string(::getpid()) + "_" + name)).string();
}

bool same_bits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_identical(const PipelineRun& a, const PipelineRun& b) {
  ASSERT_EQ(a.angles.size(), b.angles.size());
  for (std::size_t i = 0; i < a.angles.size(); ++i) {
    ASSERT_TRUE(same_bits(a.angles[i].angle, b.angles[i].angle)) << "row " << i;
    ASSERT_TRUE(same_bits(a.angles[i].angle_gyro, b.angles[i].angle_gyro)) << "row " << i;
    ASSERT_TRUE(same_bits(a.angles[i].t, b.angles[i].t)) << "row " << i;
  }
}

std::size_t absurd_or_nan_after_init(const PipelineRun& r) {
  std::size_t n = 0;
  for (const auto& a : r.angles)
    if (a.params_version > 0 && (!std::isfinite(a.angle) || std::fabs(a.angle) > 1e3)) ++n;
  return n;
}

}  // namespace

TEST(InputGuard, DefaultsAreTheCommonSensorRanges) {
  const InputLimits l;
  EXPECT_EQ(l.max_gyro_rad_s, 35.0);
  EXPECT_DOUBLE_EQ(l.max_acc_m_s2, 16.0 * 9.80665);
  EXPECT_TRUE(check_input_limits(l).is_ok());
  EXPECT_EQ(check_input_limits({0.0, 10.0}).message(), "max_gyro_rad_s must be in (0, 1e4] rad/s");
  EXPECT_EQ(check_input_limits({std::nan(""), 10.0}).code(), StatusCode::InvalidArgument);
  EXPECT_EQ(check_input_limits({35.0, -1.0}).message(), "max_acc_m_s2 must be in (0, 1e5] m/s^2");
}

TEST(InputGuard, RejectsEachKindOfBadValueAndCountsItBySensorAndReason) {
  InputGuard g;
  double t = 0.0;
  EXPECT_TRUE(g.accept(plain(t += 0.01)));
  auto s = plain(t += 0.01);
  s.gyr_t.y() = 1e308;
  EXPECT_FALSE(g.accept(s));
  s = plain(t += 0.01);
  s.gyr_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(g.accept(s));
  s = plain(t += 0.01);
  s.acc_s.z() = -16.1 * 9.80665;
  EXPECT_FALSE(g.accept(s));
  s = plain(t += 0.01);
  s.acc_t.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(g.accept(s));
  s = plain(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(g.accept(s));
  // Just inside the limits is a measurement.
  s = plain(t += 0.01);
  s.gyr_t.z() = -35.0;
  s.acc_s.y() = 16.0 * 9.80665;
  EXPECT_TRUE(g.accept(s));
  const RejectCounts& r = g.rejected();
  EXPECT_EQ(r.total(), 5u);
  EXPECT_EQ(r.n[RejectCounts::T][static_cast<int>(RejectReason::GyroOverLimit)], 1u);
  EXPECT_EQ(r.n[RejectCounts::S][static_cast<int>(RejectReason::GyroNotFinite)], 1u);
  EXPECT_EQ(r.n[RejectCounts::S][static_cast<int>(RejectReason::AccOverLimit)], 1u);
  EXPECT_EQ(r.n[RejectCounts::T][static_cast<int>(RejectReason::AccNotFinite)], 1u);
  EXPECT_EQ(r.n[RejectCounts::Time][static_cast<int>(RejectReason::TimeNotFinite)], 1u);
  EXPECT_EQ(r.describe("thigh", "shank"),
            "thigh gyro_over_limit=1, thigh acc_not_finite=1, shank gyro_not_finite=1, "
            "shank acc_over_limit=1, time time_not_finite=1");
  EXPECT_EQ(g.accepted(), 2u);
}

TEST(InputGuard, OneStrayTimeIsDroppedButAMovedClockIsAdoptedAfterResyncSamples) {
  InputGuardParams p;
  p.resync_samples = 5;
  InputGuard g(p);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(g.accept(plain(0.01 * k)));
  EXPECT_FALSE(g.accept(plain(1e300)));  // one absurd time: dropped
  EXPECT_FALSE(g.accept(plain(0.09)));   // the same t as the last accepted: a duplicate
  EXPECT_TRUE(g.accept(plain(0.10)));    // the stream goes on on its clock
  EXPECT_EQ(g.rejected().n[RejectCounts::Time][static_cast<int>(RejectReason::TimeJump)], 1u);
  EXPECT_EQ(g.rejected().n[RejectCounts::Time][static_cast<int>(RejectReason::TimeNotIncreasing)], 1u);
  // A replay restarted at t = 0: 4 samples dropped, the 5th consistent one adopted.
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(g.accept(plain(0.01 * k)));
  EXPECT_TRUE(g.accept(plain(0.04)));
  EXPECT_EQ(g.clock_resyncs(), 1u);
  EXPECT_TRUE(g.accept(plain(0.05)));
}

// The reader: one absurd gyro value in one row of a real recording. The row is dropped, counted
// once, and the angles are exactly those of the file without that row.
TEST(InputGuard, CsvRowWithAbsurdGyroIsDroppedAndAnglesEqualTheFileWithoutIt) {
  const auto lines = lines_of(kRing);
  ASSERT_GT(lines.size(), 2000u);
  const std::size_t bad_line = 1000;  // a row after the first window (500 rows): params exist
  auto without = lines;
  without.erase(without.begin() + static_cast<long>(bad_line));
  const std::string f_without = tmp("without.csv");
  write_lines(f_without, without);
  auto ref = io::read_interchange_csv(f_without);
  ASSERT_TRUE(ref) << ref.status().message();
  EXPECT_EQ(ref->rejected.total(), 0u);
  const PipelineRun expected = run_pipeline({}, ref->samples);
  ASSERT_EQ(absurd_or_nan_after_init(expected), 0u);

  for (const std::string v : {"1e308", "1e20", "-1e20"}) {
    auto bad = lines;
    bad[bad_line] = with_field(bad[bad_line], 2, v);  // gyr_t_y
    const std::string f_bad = tmp("bad.csv");
    write_lines(f_bad, bad);
    auto rec = io::read_interchange_csv(f_bad);
    ASSERT_TRUE(rec) << rec.status().message();
    EXPECT_EQ(rec->rejected.total(), 1u) << v;
    EXPECT_EQ(rec->rejected.n[RejectCounts::T][static_cast<int>(RejectReason::GyroOverLimit)], 1u);
    EXPECT_EQ(rec->samples.size(), lines.size() - 2);  // header and the dropped row
    bool warned = false;
    for (const auto& w : rec->warnings)
      warned = warned || w.find(f_bad + ":1001: field 'gyr_t_y'") != std::string::npos;
    EXPECT_TRUE(warned) << "no file:line:field warning for the dropped row";
    const PipelineRun got = run_pipeline({}, rec->samples);
    EXPECT_EQ(absurd_or_nan_after_init(got), 0u) << v;
    expect_identical(got, expected);
    fs::remove(f_bad);
  }
  fs::remove(f_without);
}

TEST(InputGuard, CsvLimitsAreConfigurableAndAnAllBadFileIsAnError) {
  const std::string f = tmp("acc.csv");
  auto lines = lines_of(kRing);
  lines.resize(200);
  lines[50] = with_field(lines[50], 10, "30");  // acc_s_x = 30 m/s^2: plausible by default
  write_lines(f, lines);
  io::CsvReadOptions opt;
  auto rec = io::read_interchange_csv(f, opt);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->rejected.total(), 0u);
  opt.limits_s.max_acc_m_s2 = 20.0;  // a +-2 g sensor
  rec = io::read_interchange_csv(f, opt);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->rejected.n[RejectCounts::S][static_cast<int>(RejectReason::AccOverLimit)], 1u);
  opt.limits_t.max_acc_m_s2 = 1e-3;  // nothing passes
  rec = io::read_interchange_csv(f, opt);
  ASSERT_FALSE(rec);
  EXPECT_NE(rec.status().message().find("plausibility"), std::string::npos);
  fs::remove(f);
}

// The core's own guard, for entry points that do not go through the reader (the services):
// samples pushed straight into a Pipeline.
TEST(InputGuard, PipelineDropsAnAbsurdSampleAndEqualsTheStreamWithoutIt) {
  auto rec = io::read_interchange_csv(kRing);
  ASSERT_TRUE(rec);
  std::vector<ImuPairSample> without = rec->samples;
  without.erase(without.begin() + 1000);
  const PipelineRun expected = run_pipeline({}, without);
  for (double v : {1e20, 1e308, std::numeric_limits<double>::quiet_NaN()}) {
    std::vector<ImuPairSample> bad = rec->samples;
    bad[1000].gyr_s.z() = v;
    const PipelineRun got = run_pipeline({}, bad);
    EXPECT_EQ(got.rejected.total(), 1u);
    EXPECT_EQ(absurd_or_nan_after_init(got), 0u);
    expect_identical(got, expected);
  }
  // And one sample with an absurd time.
  std::vector<ImuPairSample> bad = rec->samples;
  bad[1000].t = 1e300;
  const PipelineRun got = run_pipeline({}, bad);
  EXPECT_EQ(got.rejected.n[RejectCounts::Time][static_cast<int>(RejectReason::TimeJump)], 1u);
  expect_identical(got, expected);
}

TEST(InputGuard, CleanDataIsUntouched) {
  auto rec = io::read_interchange_csv(kRing);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->rejected.total(), 0u);
  const PipelineRun run = run_pipeline({}, rec->samples);
  EXPECT_EQ(run.rejected.total(), 0u);
  EXPECT_EQ(run.angles.size(), rec->samples.size());
}
