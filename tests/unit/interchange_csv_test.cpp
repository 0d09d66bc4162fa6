// Tests of the interchange CSV reader/writer: every rejection names file, line and field; the
// recovery policy (repair, gaps); unit conversion and unit plausibility checks; bit-exact
// write -> read; speed on the bundled recordings.
#include "jointflow/fusion.hpp"
#include "jointflow/io/interchange_csv.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace jointflow;
using namespace jointflow::io;

namespace {

const std::vector<std::string> kHeader = {"t",       "gyr_t_x", "gyr_t_y", "gyr_t_z", "acc_t_x",
                                          "acc_t_y", "acc_t_z", "gyr_s_x", "gyr_s_y", "gyr_s_z",
                                          "acc_s_x", "acc_s_y", "acc_s_z", "ref_deg"};

// A plausible recording in SI units: 100 Hz, gentle rotation, gravity on z.
struct Table {
  std::vector<std::string> header = kHeader;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  // Row r of the data sits on file line r + 2 (line 1 is the header).
  std::string& at(std::size_t r, const std::string& name) { return rows[r][col(name)]; }
};

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

Table make_table(std::size_t n, double gyro_scale = 1.0, double acc_scale = 1.0) {
  Table t;
  for (std::size_t i = 0; i < n; ++i) {
    const double time = 0.01 * static_cast<double>(i);
    const double w = 0.8 * std::sin(2.0 * time);
    std::vector<std::string> r = {fmt(time),
                                  fmt(gyro_scale * 0.1),
                                  fmt(gyro_scale * w),
                                  fmt(gyro_scale * -0.05),
                                  fmt(acc_scale * 0.3),
                                  fmt(acc_scale * 0.2),
                                  fmt(acc_scale * 9.78),
                                  fmt(gyro_scale * -0.02),
                                  fmt(gyro_scale * 1.3 * w),
                                  fmt(gyro_scale * 0.07),
                                  fmt(acc_scale * -0.4),
                                  fmt(acc_scale * 0.1),
                                  fmt(acc_scale * 9.81),
                                  fmt(30.0 * std::sin(time))};
    t.rows.push_back(r);
  }
  return t;
}

class CsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("jf_csv_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_text(const std::string& text, const std::string& name = "in.csv") {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string write_table(const Table& t, const std::string& name = "in.csv") {
    std::string s;
    for (std::size_t i = 0; i < t.header.size(); ++i) s += (i ? "," : "") + t.header[i];
    s += '\n';
    for (const auto& r : t.rows) {
      for (std::size_t i = 0; i < r.size(); ++i) s += (i ? "," : "") + r[i];
      s += '\n';
    }
    return write_text(s, name);
  }
  fs::path dir_;
};

bool contains(const std::string& hay, const std::string& needle) {
  return hay.find(needle) != std::string::npos;
}

#define EXPECT_MSG_HAS(status, text) \
  EXPECT_TRUE(contains((status).message(), text)) << "message: " << (status).message()

// ---------------------------------------------------------------------------------------------
// Reading good files

TEST_F(CsvTest, ReadsAPlainFile) {
  const std::string p = write_table(make_table(300));
  auto r = read_interchange_csv(p);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->samples.size(), 300u);
  EXPECT_TRUE(r->has_ref);
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_DOUBLE_EQ(r->samples[10].t, 0.1);
  EXPECT_DOUBLE_EQ(r->samples[0].acc_t.z(), 9.78);
  EXPECT_DOUBLE_EQ(r->samples[0].gyr_s.z(), 0.07);
  EXPECT_EQ(r->lines[0], 2u);
  EXPECT_EQ(r->lines[299], 301u);
}

TEST_F(CsvTest, ColumnsByNameAnyOrderExtraColumnsWhitespace) {
  Table t = make_table(100);
  // Reverse the column order, pad names and values with spaces, add two unknown columns.
  Table u;
  u.header.clear();
  for (auto it = t.header.rbegin(); it != t.header.rend(); ++it)
    u.header.push_back("  " + *it + " ");
  u.header.insert(u.header.begin() + 3, "temperature");
  u.header.push_back("\"comment\"");
  for (const auto& r : t.rows) {
    std::vector<std::string> v;
    for (auto it = r.rbegin(); it != r.rend(); ++it) v.push_back(" " + *it + "\t");
    v.insert(v.begin() + 3, "21.5");
    v.push_back("x");
    u.rows.push_back(v);
  }
  auto a = read_interchange_csv(write_table(t, "a.csv"));
  auto b = read_interchange_csv(write_table(u, "b.csv"));
  ASSERT_TRUE(a) << a.status().message();
  ASSERT_TRUE(b) << b.status().message();
  ASSERT_EQ(a->samples.size(), b->samples.size());
  for (std::size_t i = 0; i < a->samples.size(); ++i) {
    EXPECT_EQ(a->samples[i].t, b->samples[i].t);
    EXPECT_EQ(a->samples[i].gyr_t, b->samples[i].gyr_t);
    EXPECT_EQ(a->samples[i].acc_s, b->samples[i].acc_s);
    EXPECT_EQ(a->ref_deg[i], b->ref_deg[i]);
  }
}

TEST_F(CsvTest, RefColumnIsOptional) {
  Table t = make_table(50);
  t.header.pop_back();
  for (auto& r : t.rows) r.pop_back();
  auto r = read_interchange_csv(write_table(t));
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_FALSE(r->has_ref);
  ASSERT_EQ(r->ref_deg.size(), 50u);
  EXPECT_TRUE(std::isnan(r->ref_deg[7]));
}

TEST_F(CsvTest, RefEmptyOrNanMeansNoReferenceWithoutWarning) {
  Table t = make_table(50);
  t.at(3, "ref_deg") = "";
  t.at(4, "ref_deg") = "nan";
  t.at(5, "ref_deg") = "NaN";
  auto r = read_interchange_csv(write_table(t));
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_TRUE(r->warnings.empty());
  EXPECT_TRUE(std::isnan(r->ref_deg[3]));
  EXPECT_TRUE(std::isnan(r->ref_deg[4]));
  EXPECT_TRUE(std::isnan(r->ref_deg[5]));
  EXPECT_FALSE(std::isnan(r->ref_deg[6]));
}

TEST_F(CsvTest, CrlfBomAndBlankLines) {
  Table t = make_table(40);
  std::string s = "\xEF\xBB\xBF";
  for (std::size_t i = 0; i < t.header.size(); ++i) s += (i ? "," : "") + t.header[i];
  s += "\r\n";
  for (const auto& r : t.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) s += (i ? "," : "") + r[i];
    s += "\r\n";
  }
  s += "\r\n\n";
  auto r = read_interchange_csv(write_text(s));
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->samples.size(), 40u);
}

TEST_F(CsvTest, ConvertsDegPerSecAndG) {
  const double d2r = M_PI / 180.0;
  auto si = read_interchange_csv(write_table(make_table(200), "si.csv"));
  CsvReadOptions o;
  o.gyro_unit = GyroUnit::DegPerSec;
  o.acc_unit = AccUnit::G;
  auto conv =
      read_interchange_csv(write_table(make_table(200, 1.0 / d2r, 1.0 / 9.80665), "u.csv"), o);
  ASSERT_TRUE(si) << si.status().message();
  ASSERT_TRUE(conv) << conv.status().message();
  for (std::size_t i = 0; i < 200; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(conv->samples[i].gyr_t[k], si->samples[i].gyr_t[k], 1e-12);
      EXPECT_NEAR(conv->samples[i].gyr_s[k], si->samples[i].gyr_s[k], 1e-12);
      EXPECT_NEAR(conv->samples[i].acc_t[k], si->samples[i].acc_t[k], 1e-12);
      EXPECT_NEAR(conv->samples[i].acc_s[k], si->samples[i].acc_s[k], 1e-12);
    }
  }
  // Exact factors: 90 deg/s is pi/2 rad/s, 1 g is 9.80665 m/s^2.
  Table t = make_table(200, 1.0 / d2r, 1.0 / 9.80665);
  t.at(0, "gyr_t_x") = "90";
  t.at(0, "acc_t_z") = "1";
  auto r = read_interchange_csv(write_table(t, "v.csv"), o);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_DOUBLE_EQ(r->samples[0].gyr_t.x(), M_PI / 2);
  EXPECT_DOUBLE_EQ(r->samples[0].acc_t.z(), 9.80665);
}

TEST(UnitNames, Parse) {
  GyroUnit g{};
  AccUnit a{};
  EXPECT_TRUE(parse_gyro_unit("deg/s", g));
  EXPECT_EQ(g, GyroUnit::DegPerSec);
  EXPECT_TRUE(parse_gyro_unit("rad/s", g));
  EXPECT_EQ(g, GyroUnit::RadPerSec);
  EXPECT_FALSE(parse_gyro_unit("rpm", g));
  EXPECT_TRUE(parse_acc_unit("g", a));
  EXPECT_EQ(a, AccUnit::G);
  EXPECT_TRUE(parse_acc_unit("m/s2", a));
  EXPECT_EQ(a, AccUnit::MeterPerSec2);
  EXPECT_FALSE(parse_acc_unit("G's", a));
}

// ---------------------------------------------------------------------------------------------
// Errors: code, file, line and field

TEST_F(CsvTest, MissingFile) {
  const std::string p = (dir_ / "nope.csv").string();
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::NotFound);
  EXPECT_MSG_HAS(r.status(), p);
}

TEST_F(CsvTest, DirectoryIsNotAFile) {
  auto r = read_interchange_csv(dir_.string());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::IoError);
}

TEST_F(CsvTest, EmptyFile) {
  const std::string p = write_text("");
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r.status(), p);
  EXPECT_MSG_HAS(r.status(), "empty");
  auto blank = read_interchange_csv(write_text("\n  \n", "blank.csv"));
  ASSERT_FALSE(blank);
  EXPECT_EQ(blank.status().code(), StatusCode::ParseError);
}

TEST_F(CsvTest, HeaderOnly) {
  Table t = make_table(0);
  auto r = read_interchange_csv(write_table(t));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), "no data rows");
}

TEST_F(CsvTest, MissingColumnsAreAllListed) {
  Table t = make_table(20);
  t.header[t.col("acc_s_y")] = "acc_s_Y";
  t.header[t.col("t")] = "time";
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r.status(), p + ":1:");
  EXPECT_MSG_HAS(r.status(), "missing required column(s): t, acc_s_y");
}

TEST_F(CsvTest, HeaderlessFileGetsAHint) {
  Table t = make_table(20);
  t.header = t.rows[0];
  auto r = read_interchange_csv(write_table(t));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r.status(), ":1:");
  EXPECT_MSG_HAS(r.status(), "is the header missing?");
}

TEST_F(CsvTest, DuplicateColumn) {
  Table t = make_table(20);
  t.header[t.col("ref_deg")] = "gyr_t_x";
  auto r = read_interchange_csv(write_table(t));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r.status(), "'gyr_t_x' appears twice");
}

TEST_F(CsvTest, WrongFieldCount) {
  Table t = make_table(20);
  t.rows[5].pop_back();  // line 7 lacks ref_deg
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r.status(), p + ":7:");
  EXPECT_MSG_HAS(r.status(), "13 fields but the header has 14");
  EXPECT_MSG_HAS(r.status(), "'ref_deg'");

  Table u = make_table(20);
  u.rows[2].push_back("1");  // line 4 has one too many
  auto r2 = read_interchange_csv(write_table(u, "u.csv"));
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r2.status(), ":4:");
  EXPECT_MSG_HAS(r2.status(), "15 fields");
}

TEST_F(CsvTest, CutOffLastLineIsDroppedWithAWarning) {
  Table t = make_table(30);
  std::string text;
  for (std::size_t i = 0; i < t.header.size(); ++i) text += (i ? "," : "") + t.header[i];
  text += '\n';
  for (const auto& r : t.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) text += (i ? "," : "") + r[i];
    text += '\n';
  }
  text += "0.3,0.1,0.2";  // line 32, cut off mid-row
  const std::string p = write_text(text);
  auto r = read_interchange_csv(p);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->samples.size(), 30u);
  EXPECT_EQ(r->dropped_lines, 1u);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_TRUE(contains(r->warnings[0], p + ":32: last line is incomplete")) << r->warnings[0];
  // Not with repair disabled, and not when the short line is properly terminated.
  CsvReadOptions o;
  o.repair = false;
  auto strict = read_interchange_csv(p, o);
  ASSERT_FALSE(strict);
  EXPECT_EQ(strict.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(strict.status(), ":32:");
  auto terminated = read_interchange_csv(write_text(text + "\n", "t.csv"));
  ASSERT_FALSE(terminated);
  EXPECT_MSG_HAS(terminated.status(), ":32:");
}

TEST_F(CsvTest, NonNumericField) {
  for (const std::string bad : {"abc", "1.2.3", "0x12", "1,5e", "--1", "12abc"}) {
    Table t = make_table(20);
    t.at(9, "gyr_t_y") = bad;  // line 11 (note "1,5e" also changes the field count)
    auto r = read_interchange_csv(write_table(t));
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::ParseError) << bad;
    EXPECT_MSG_HAS(r.status(), ":11:");
    if (bad != "1,5e") EXPECT_MSG_HAS(r.status(), "field 'gyr_t_y'");
  }
  Table t = make_table(20);
  t.at(3, "ref_deg") = "n/a";
  auto r = read_interchange_csv(write_table(t));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r.status(), ":5: field 'ref_deg'");
  Table u = make_table(20);
  u.at(3, "t") = "12:00:01";
  auto r2 = read_interchange_csv(write_table(u));
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.status().code(), StatusCode::ParseError);
  EXPECT_MSG_HAS(r2.status(), ":5: field 't'");
}

TEST_F(CsvTest, NanInfOrEmptyTime) {
  for (const std::string bad : {"nan", "inf", "-Infinity", ""}) {
    Table t = make_table(20);
    t.at(4, "t") = bad;  // line 6
    const std::string p = write_table(t);
    auto r = read_interchange_csv(p);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.status().code(), StatusCode::DataError) << bad;
    EXPECT_MSG_HAS(r.status(), p + ":6: field 't'");
  }
}

TEST_F(CsvTest, TimeMustIncrease) {
  Table t = make_table(20);
  t.at(8, "t") = t.at(7, "t");  // line 10 repeats line 9
  auto r = read_interchange_csv(write_table(t));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), ":10: field 't'");
  EXPECT_MSG_HAS(r.status(), "duplicate");
  EXPECT_MSG_HAS(r.status(), "line 9");

  Table u = make_table(20);
  u.at(12, "t") = "0.05";  // line 14 goes back in time
  auto r2 = read_interchange_csv(write_table(u));
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r2.status(), ":14: field 't'");
  EXPECT_MSG_HAS(r2.status(), "earlier");
}

TEST_F(CsvTest, AccelerometerInGDeclaredAsSI) {
  const std::string p = write_table(make_table(300, 1.0, 1.0 / 9.80665));
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), p + ":2-");
  EXPECT_MSG_HAS(r.status(), "'acc_t_x'");
  EXPECT_MSG_HAS(r.status(), "--acc-unit g");
  CsvReadOptions o;
  o.acc_unit = AccUnit::G;
  EXPECT_TRUE(read_interchange_csv(p, o));
  o = {};
  o.check_units = false;
  EXPECT_TRUE(read_interchange_csv(p, o));
}

TEST_F(CsvTest, AccelerometerInSIDeclaredAsG) {
  const std::string p = write_table(make_table(300));
  CsvReadOptions o;
  o.acc_unit = AccUnit::G;
  auto r = read_interchange_csv(p, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), p + ":2-");
  EXPECT_MSG_HAS(r.status(), "'acc_t_x'");
  EXPECT_MSG_HAS(r.status(), "--acc-unit m/s2");
}

TEST_F(CsvTest, OnlyOneSensorInG) {
  Table t = make_table(300);
  for (auto& row : t.rows)
    for (const char* c : {"acc_s_x", "acc_s_y", "acc_s_z"})
      row[t.col(c)] = fmt(std::stod(row[t.col(c)]) / 9.80665);
  auto r = read_interchange_csv(write_table(t));
  ASSERT_FALSE(r);
  EXPECT_MSG_HAS(r.status(), "'acc_s_x'");
  EXPECT_MSG_HAS(r.status(), "--acc-unit g");
}

TEST_F(CsvTest, GyroInDegPerSecDeclaredAsRad) {
  // Large-amplitude motion: in deg/s the peaks are ~60 "rad/s", far beyond any real joint.
  Table t = make_table(400, 180.0 / M_PI * 1.3);
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), p + ":");
  EXPECT_MSG_HAS(r.status(), "'gyr_t_x'");
  EXPECT_MSG_HAS(r.status(), "--gyro-unit deg/s");
  CsvReadOptions o;
  o.gyro_unit = GyroUnit::DegPerSec;
  EXPECT_TRUE(read_interchange_csv(p, o)) << read_interchange_csv(p, o).status().message();
}

TEST_F(CsvTest, AFewGyroSpikesAreNotAUnitError) {
  Table t = make_table(400);
  t.at(100, "gyr_s_y") = "50";  // two isolated spikes (< 1% of rows, < 3 rows)
  t.at(300, "gyr_s_y") = "-60";
  EXPECT_TRUE(read_interchange_csv(write_table(t)));
}

TEST_F(CsvTest, BundledRecordingsPassTheUnitChecks) {
  for (const char* f :
       {"/ring_t2_rigid_34.csv", "/openaxes_circle-100.csv", "/openaxes_circle-150.csv"}) {
    auto r = read_interchange_csv(std::string(JOINTFLOW_DATA_DIR) + f);
    EXPECT_TRUE(r) << f << ": " << r.status().message();
  }
}

// The unit checks on real motion: every bundled recording, rewritten in deg/s or in g, is
// rejected when declared in SI and accepted with the right declaration.
TEST_F(CsvTest, UnitMistakesDetectedOnBundledRecordings) {
  for (const char* f :
       {"/ring_t2_rigid_34.csv", "/openaxes_circle-100.csv", "/openaxes_circle-150.csv"}) {
    auto si = read_interchange_csv(std::string(JOINTFLOW_DATA_DIR) + f);
    ASSERT_TRUE(si) << si.status().message();
    std::vector<ImuPairSample> deg = si->samples, g = si->samples;
    for (auto& s : deg) {
      s.gyr_t *= 180.0 / M_PI;
      s.gyr_s *= 180.0 / M_PI;
    }
    for (auto& s : g) {
      s.acc_t /= 9.80665;
      s.acc_s /= 9.80665;
    }
    const std::string pd = (dir_ / "deg.csv").string(), pg = (dir_ / "g.csv").string();
    ASSERT_TRUE(write_interchange_csv(pd, deg, si->ref_deg));
    ASSERT_TRUE(write_interchange_csv(pg, g, si->ref_deg));
    auto rd = read_interchange_csv(pd);
    ASSERT_FALSE(rd) << f;
    EXPECT_MSG_HAS(rd.status(), "--gyro-unit deg/s");
    auto rg = read_interchange_csv(pg);
    ASSERT_FALSE(rg) << f;
    EXPECT_MSG_HAS(rg.status(), "--acc-unit g");
    CsvReadOptions od;
    od.gyro_unit = GyroUnit::DegPerSec;
    EXPECT_TRUE(read_interchange_csv(pd, od)) << f;
    CsvReadOptions og;
    og.acc_unit = AccUnit::G;
    EXPECT_TRUE(read_interchange_csv(pg, og)) << f;
  }
}

// ---------------------------------------------------------------------------------------------
// Recovery policy

TEST_F(CsvTest, IsolatedBadValuesAreInterpolated) {
  Table t = make_table(100);
  t.at(10, "gyr_s_z") = "nan";   // line 12
  t.at(20, "acc_t_x") = "";      // line 22
  t.at(30, "acc_s_z") = "-inf";  // line 32
  // Make the neighbours of line 12 distinct so the interpolation is visible.
  t.at(9, "gyr_s_z") = "1";
  t.at(11, "gyr_s_z") = "3";
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->repaired_values, 3u);
  ASSERT_EQ(r->warnings.size(), 3u);
  EXPECT_TRUE(contains(r->warnings[0], p + ":12: field 'gyr_s_z': 'nan' repaired"))
      << r->warnings[0];
  EXPECT_TRUE(contains(r->warnings[1], p + ":22: field 'acc_t_x'")) << r->warnings[1];
  EXPECT_TRUE(contains(r->warnings[1], "repaired")) << r->warnings[1];
  EXPECT_TRUE(contains(r->warnings[2], p + ":32: field 'acc_s_z': '-inf' repaired"))
      << r->warnings[2];
  EXPECT_NEAR(r->samples[10].gyr_s.z(), 2.0, 1e-12);
  EXPECT_NEAR(r->samples[20].acc_t.x(), 0.3, 1e-12);
  EXPECT_NEAR(r->samples[30].acc_s.z(), 9.81, 1e-12);
}

TEST_F(CsvTest, InterpolationIsLinearInTime) {
  Table t = make_table(100);
  // Uneven spacing around a run of 3: values 0 at t=0.10 and 6 at t=0.16, bad at .11 .12 .14.
  t.at(10, "gyr_t_x") = "0";
  t.at(11, "gyr_t_x") = "nan";
  t.at(12, "gyr_t_x") = "NAN";
  t.at(13, "t") = "0.14";
  t.at(13, "gyr_t_x") = "Inf";
  t.at(14, "t") = "0.16";
  t.at(14, "gyr_t_x") = "6";
  t.rows.erase(t.rows.begin() + 15, t.rows.begin() + 17);  // t = 0.15, 0.16 of the original
  auto r = read_interchange_csv(write_table(t));
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_NEAR(r->samples[11].gyr_t.x(), 1.0, 1e-9);
  EXPECT_NEAR(r->samples[12].gyr_t.x(), 2.0, 1e-9);
  EXPECT_NEAR(r->samples[13].gyr_t.x(), 4.0, 1e-9);
  EXPECT_EQ(r->repaired_values, 3u);
}

TEST_F(CsvTest, RunsOfFourAreAnError) {
  Table t = make_table(100);
  for (std::size_t i = 40; i < 44; ++i) t.at(i, "acc_s_y") = "nan";  // lines 42..45
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), p + ":42-45: field 'acc_s_y'");
  EXPECT_MSG_HAS(r.status(), "4 consecutive");
}

TEST_F(CsvTest, BadValuesInDifferentColumnsAreSeparateRuns) {
  Table t = make_table(100);
  const char* cols[] = {"gyr_t_x", "gyr_t_y", "gyr_t_z", "acc_t_x", "acc_t_y", "acc_t_z"};
  for (std::size_t i = 0; i < 6; ++i) t.at(50 + i, cols[i]) = "nan";
  auto r = read_interchange_csv(write_table(t));
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->repaired_values, 6u);
}

TEST_F(CsvTest, BadValuesAtTheEdgesHoldTheNeighbour) {
  Table t = make_table(100);
  t.at(0, "gyr_t_x") = "nan";
  t.at(1, "gyr_t_x") = "nan";
  t.at(99, "acc_s_x") = "";
  auto r = read_interchange_csv(write_table(t));
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_DOUBLE_EQ(r->samples[0].gyr_t.x(), 0.1);
  EXPECT_DOUBLE_EQ(r->samples[1].gyr_t.x(), 0.1);
  EXPECT_DOUBLE_EQ(r->samples[99].acc_s.x(), -0.4);
  ASSERT_EQ(r->warnings.size(), 3u);
  EXPECT_TRUE(contains(r->warnings[0], ":2: field 'gyr_t_x'")) << r->warnings[0];
  EXPECT_TRUE(contains(r->warnings[0], "start of file")) << r->warnings[0];
  EXPECT_TRUE(contains(r->warnings[2], ":101: field 'acc_s_x'")) << r->warnings[2];
}

TEST_F(CsvTest, RepairDisabledMakesAnyBadValueAnError) {
  Table t = make_table(100);
  t.at(10, "gyr_s_z") = "nan";  // line 12
  CsvReadOptions o;
  o.repair = false;
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::DataError);
  EXPECT_MSG_HAS(r.status(), p + ":12: field 'gyr_s_z'");
  // ref_deg is not a sensor value: a missing reference stays fine.
  Table u = make_table(100);
  u.at(10, "ref_deg") = "";
  EXPECT_TRUE(read_interchange_csv(write_table(u, "u.csv"), o));
}

TEST_F(CsvTest, TimeGapsAreKeptWithAWarningEach) {
  Table t = make_table(200);
  // Drop lines for t = 0.50..0.54 and 1.20..1.29: two gaps.
  t.rows.erase(t.rows.begin() + 120, t.rows.begin() + 130);
  t.rows.erase(t.rows.begin() + 50, t.rows.begin() + 55);
  const std::string p = write_table(t);
  auto r = read_interchange_csv(p);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->samples.size(), 185u);
  EXPECT_EQ(r->time_gaps, 2u);
  ASSERT_EQ(r->warnings.size(), 2u);
  // Row 50 now holds t = 0.55 and sits on line 52.
  EXPECT_TRUE(contains(r->warnings[0], p + ":52: field 't': time gap of 0.06 s")) << r->warnings[0];
  EXPECT_TRUE(contains(r->warnings[1], "time gap of 0.11 s")) << r->warnings[1];
  EXPECT_DOUBLE_EQ(r->samples[50].t, 0.55);  // kept, not resampled
  // A 1.5x step is jitter, not a gap.
  Table u = make_table(200);
  u.at(100, "t") = "1.005";
  auto r2 = read_interchange_csv(write_table(u, "u.csv"));
  ASSERT_TRUE(r2);
  EXPECT_TRUE(r2->warnings.empty());
}

// ---------------------------------------------------------------------------------------------
// Writer

TEST_F(CsvTest, WriteThenReadIsBitExact) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ImuPairSample> s(500);
  std::vector<double> ref(500);
  double t = 12345.000001;
  for (std::size_t i = 0; i < s.size(); ++i) {
    t += 0.004 + 1e-9 * u(rng);
    s[i].t = t;
    s[i].gyr_t = Vec3(u(rng), u(rng) * 1e-300, u(rng) * 3.0);
    s[i].acc_t = Vec3(u(rng), u(rng), 9.81 + u(rng));
    s[i].gyr_s = Vec3(u(rng) * 1e-12, -0.0, 5e-324);
    s[i].acc_s = Vec3(u(rng), 1.0 / 3.0, 9.81 + u(rng));
    ref[i] = (i % 7 == 3) ? std::numeric_limits<double>::quiet_NaN() : u(rng) * 90.0;
  }
  const std::string p = (dir_ / "rt.csv").string();
  ASSERT_TRUE(write_interchange_csv(p, s, ref));
  CsvReadOptions o;
  o.repair = false;
  auto r = read_interchange_csv(p, o);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->samples.size(), s.size());
  EXPECT_TRUE(r->warnings.empty());
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(same(r->samples[i].t, s[i].t)) << i;
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(same(r->samples[i].gyr_t[k], s[i].gyr_t[k])) << i;
      EXPECT_TRUE(same(r->samples[i].acc_t[k], s[i].acc_t[k])) << i;
      EXPECT_TRUE(same(r->samples[i].gyr_s[k], s[i].gyr_s[k])) << i;
      EXPECT_TRUE(same(r->samples[i].acc_s[k], s[i].acc_s[k])) << i;
    }
    if (std::isnan(ref[i]))
      EXPECT_TRUE(std::isnan(r->ref_deg[i]));
    else
      EXPECT_TRUE(same(r->ref_deg[i], ref[i])) << i;
  }
}

TEST_F(CsvTest, WriterLayout) {
  std::vector<ImuPairSample> s(2);
  s[1].t = 0.5;
  const std::string p = (dir_ / "w.csv").string();
  ASSERT_TRUE(write_interchange_csv(p, s, {1.5, std::numeric_limits<double>::quiet_NaN()}));
  std::ifstream in(p);
  std::string l1, l2, l3;
  std::getline(in, l1);
  std::getline(in, l2);
  std::getline(in, l3);
  EXPECT_EQ(l1,
            "t,gyr_t_x,gyr_t_y,gyr_t_z,acc_t_x,acc_t_y,acc_t_z,gyr_s_x,gyr_s_y,gyr_s_z,"
            "acc_s_x,acc_s_y,acc_s_z,ref_deg");
  EXPECT_EQ(l2, "0,0,0,0,0,0,0,0,0,0,0,0,0,1.5");
  EXPECT_EQ(l3, "0.5,0,0,0,0,0,0,0,0,0,0,0,0,");
  // Without reference: no ref_deg column.
  ASSERT_TRUE(write_interchange_csv(p, s));
  std::ifstream in2(p);
  std::getline(in2, l1);
  EXPECT_EQ(l1.find("ref_deg"), std::string::npos);
  // Mismatched reference length and unwritable paths are errors, not crashes.
  EXPECT_EQ(write_interchange_csv(p, s, {1.0}).code(), StatusCode::InvalidArgument);
  EXPECT_EQ(write_interchange_csv((dir_ / "no/such/dir.csv").string(), s).code(),
            StatusCode::IoError);
}

TEST_F(CsvTest, BundledRecordingRoundTrips) {
  const std::string src = std::string(JOINTFLOW_DATA_DIR) + "/ring_t2_rigid_34.csv";
  auto a = read_interchange_csv(src);
  ASSERT_TRUE(a) << a.status().message();
  const std::string p = (dir_ / "ring.csv").string();
  ASSERT_TRUE(write_interchange_csv(p, a->samples, a->ref_deg));
  auto b = read_interchange_csv(p);
  ASSERT_TRUE(b) << b.status().message();
  ASSERT_EQ(a->samples.size(), b->samples.size());
  for (std::size_t i = 0; i < a->samples.size(); ++i) {
    EXPECT_EQ(a->samples[i].t, b->samples[i].t);
    EXPECT_EQ(a->samples[i].gyr_t, b->samples[i].gyr_t);
    EXPECT_EQ(a->samples[i].acc_t, b->samples[i].acc_t);
    EXPECT_EQ(a->samples[i].gyr_s, b->samples[i].gyr_s);
    EXPECT_EQ(a->samples[i].acc_s, b->samples[i].acc_s);
  }
}

// ---------------------------------------------------------------------------------------------
// Angle CSV formatting (shared with the services for bit-for-bit comparison)

TEST(AngleCsv, MatchesPrintf17g) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int i = 0; i < 2000; ++i) {
    const double v = u(rng) * std::pow(10.0, (i % 40) - 20);
    std::string a;
    append_double_17g(a, v);
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    EXPECT_EQ(a, b);
  }
  std::string n;
  append_double_17g(n, -std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(n, "nan");
}

TEST(AngleCsv, Row) {
  std::string row;
  jointflow::AngleOutput a;  // initialising: angles and sigma NaN
  a.t = 0.025;
  append_angle_csv_row(row, a);
  EXPECT_EQ(row, "0.025000000000000001,nan,nan,nan,0,initialising,uncalibrated,nan");
  row.clear();
  a.t = 1.0;
  a.angle = M_PI / 2;
  a.angle_gyro = M_PI;
  a.angle_acc = -M_PI / 4;
  a.params_version = 3;
  a.status = jointflow::AngleStatus::Tracking;
  a.zero_source = jointflow::ZeroSource::Standing;
  a.sigma = M_PI / 180;
  append_angle_csv_row(row, a);
  EXPECT_EQ(row, "1,90,180,-45,3,tracking,standing,1");
  EXPECT_EQ(rad_to_deg(M_PI), 180.0);
  // A status sample names the sensors not heard (status_label), with the CSV's separators replaced.
  row.clear();
  jointflow::AngleOutput lost;
  lost.t = 2.5;
  lost.status = jointflow::AngleStatus::SensorLost;
  lost.lost_sensors = "thigh,1+shank";
  lost.zero_source = jointflow::ZeroSource::Command;
  append_angle_csv_row(row, lost);
  EXPECT_EQ(row, "2.5,nan,nan,nan,0,sensor_lost:thigh_1+shank,command,nan");
}

// ---------------------------------------------------------------------------------------------
// Speed

TEST(CsvSpeed, BundledRecordingsReadFast) {
  const std::string p = std::string(JOINTFLOW_DATA_DIR) + "/openaxes_circle-100.csv";  // ~1 MB
  (void)read_interchange_csv(p);  // warm the page cache
  const auto t0 = std::chrono::steady_clock::now();
  auto r = read_interchange_csv(p);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_EQ(r->samples.size(), 5858u);
  EXPECT_LT(ms, 100.0);
  std::printf("read %zu rows in %.2f ms\n", r->samples.size(), ms);
}

}  // namespace
