// AngleFrame packing (services/common angle_frame_codec): what the fusion packs comes out of a
// frame, through CDR, as the JointAngle it would have written alone (every field, doubles bit for
// bit), frames are numbered and bounded, and the config keeps ids within the frame's bound.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "jointflow/svc/angle_frame_codec.hpp"
#include "jointflow/svc/config.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

msg::JointAngle angle(std::uint64_t i) {
  msg::JointAngle a;
  a.joint_id(i % 2 ? "knee" : std::string(64, 'k'));  // the longest id the config allows
  a.index(i);
  a.seq(1000 + i);
  a.timestamp_ns(static_cast<std::int64_t>(i) * 1'000'000 - 7);
  a.time_s(0.001 * static_cast<double>(i) + 1e-17);  // not representable exactly: bits must survive
  a.angle(i % 3 ? 1.0 / 3.0 : std::numeric_limits<double>::quiet_NaN());
  a.angle_gyro(-0.0);
  a.angle_acc(1e-300);
  a.angle_sigma(0.25 * static_cast<double>(i));
  a.params_version(3 + i);
  a.status(static_cast<std::uint8_t>(i % 6));
  a.zero_source(static_cast<std::uint8_t>(i % 4));
  a.source_publish_ns(123456789 + static_cast<std::int64_t>(i));
  a.input_publish_ns(223456789 + static_cast<std::int64_t>(i));
  a.publish_ns(-1);  // replaced by the frame's
  a.lost_sensors(i % 5 == 0 ? std::string(64, 't') + "+" + std::string(64, 's') : "");
  return a;
}

msg::AngleFrame round_trip(const msg::AngleFrame& f) {
  eprosima::fastcdr::FastBuffer buf;
  eprosima::fastcdr::Cdr out(buf);
  f.serialize(out);
  eprosima::fastcdr::FastBuffer in_buf(buf.getBuffer(), out.getSerializedDataLength());
  eprosima::fastcdr::Cdr in(in_buf);
  msg::AngleFrame back;
  back.deserialize(in);
  return back;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(AngleFrame, EveryFieldSurvivesPackingAndCdr) {
  AngleFrameBuilder b;
  for (std::uint64_t i = 0; i < 10; ++i) b.add(angle(i));
  const msg::AngleFrame back = round_trip(b.seal(42));
  ASSERT_EQ(back.angles().size(), 10u);
  EXPECT_EQ(back.publish_ns(), 42);
  for (std::uint64_t i = 0; i < 10; ++i) {
    msg::JointAngle got;
    to_joint_angle(back.angles()[i], back.publish_ns(), got);
    const msg::JointAngle want = angle(i);
    EXPECT_EQ(got.joint_id(), want.joint_id());
    EXPECT_EQ(got.index(), want.index());
    EXPECT_EQ(got.seq(), want.seq());
    EXPECT_EQ(got.timestamp_ns(), want.timestamp_ns());
    EXPECT_TRUE(same_bits(got.time_s(), want.time_s()));
    EXPECT_TRUE(same_bits(got.angle(), want.angle()));
    EXPECT_TRUE(same_bits(got.angle_gyro(), want.angle_gyro()));
    EXPECT_TRUE(same_bits(got.angle_acc(), want.angle_acc()));
    EXPECT_TRUE(same_bits(got.angle_sigma(), want.angle_sigma()));
    EXPECT_EQ(got.params_version(), want.params_version());
    EXPECT_EQ(got.status(), want.status());
    EXPECT_EQ(got.zero_source(), want.zero_source());
    EXPECT_EQ(got.source_publish_ns(), want.source_publish_ns());
    EXPECT_EQ(got.input_publish_ns(), want.input_publish_ns());
    EXPECT_EQ(got.publish_ns(), 42);  // the frame's, for every angle
    EXPECT_EQ(got.lost_sensors(), want.lost_sensors());
  }
}

TEST(AngleFrame, FramesAreNumberedAndBounded) {
  AngleFrameBuilder b;
  EXPECT_TRUE(b.empty());
  for (std::uint64_t i = 0; i < msg::ANGLE_FRAME_MAX_ANGLES; ++i) {
    ASSERT_FALSE(b.full());
    b.add(angle(i));
  }
  EXPECT_TRUE(b.full());
  EXPECT_EQ(b.seal(1).frame_seq(), 0u);
  b.clear();
  EXPECT_TRUE(b.empty());
  b.add(angle(0));
  EXPECT_EQ(b.seal(2).frame_seq(), 1u);  // +1 per frame: a reader counts the gaps
  EXPECT_EQ(b.pending(), 1u);
}

// The frame holds ids of at most 64 characters (fixed_string<64> truncates silently), so the
// config refuses longer joint and sensor ids, naming the field.
TEST(AngleFrame, ConfigRefusesIdsLongerThanTheFrameHolds) {
  const auto dir = std::filesystem::temp_directory_path() / ("jf-angle-frame-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& joint, const std::string& sensor) {
    const auto p = (dir / name).string();
    std::ofstream(p) << "sensor { id: \"" << sensor << "\" }\nsensor { id: \"s\" }\njoint { id: \"" << joint
                     << "\" proximal: \"" << sensor << "\" distal: \"s\" }\n";
    return p;
  };
  EXPECT_TRUE(static_cast<bool>(load_config(write("ok.pbtxt", std::string(64, 'j'), std::string(64, 't')))));
  const auto long_joint = load_config(write("j.pbtxt", std::string(65, 'j'), "t"));
  ASSERT_FALSE(static_cast<bool>(long_joint));
  EXPECT_NE(long_joint.status().message().find("joint[0].id: must be at most 64 characters (got 65)"), std::string::npos)
      << long_joint.status().message();
  const auto long_sensor = load_config(write("s.pbtxt", "knee", std::string(65, 't')));
  ASSERT_FALSE(static_cast<bool>(long_sensor));
  EXPECT_NE(long_sensor.status().message().find("sensor[0].id: must be at most 64 characters"), std::string::npos)
      << long_sensor.status().message();
  std::filesystem::remove_all(dir);
}
