// ImuFrame encoding and checking (services/common imu_frame_codec): what the gateway packs comes
// out unchanged (seq, validity, values bit for bit, through CDR too), and hostile frames are
// rejected and counted without disturbing the readings around them.
#include <vector>
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "jointflow/input_guard.hpp"
#include "jointflow/svc/imu_frame_codec.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

const SensorTable& table() {
  static const SensorTable t({"thigh", "shank", "foot"});
  return t;
}

FrameReading reading(std::uint16_t sensor, std::uint64_t seq, std::uint16_t flags = msg::IMU_GYRO_VALID | msg::IMU_ACCEL_VALID) {
  FrameReading r;
  r.sensor = sensor;
  r.flags = flags;
  r.seq = seq;
  r.timestamp_ns = static_cast<std::int64_t>(seq) * 10'000'000 + sensor;
  r.time_s = 0.1 * static_cast<double>(seq) + 1e-17;  // not representable exactly: bits must survive
  r.gyro = {0.1 * sensor, -0.2, 1.0 / 3.0};
  r.accel = {9.81, 1e-300, -0.0};
  return r;
}

// A frame through CDR and back, as a DDS reader would see it.
msg::ImuFrame round_trip(const msg::ImuFrame& f) {
  eprosima::fastcdr::FastBuffer buf;
  eprosima::fastcdr::Cdr out(buf);
  f.serialize(out);
  eprosima::fastcdr::FastBuffer in_buf(buf.getBuffer(), out.getSerializedDataLength());
  eprosima::fastcdr::Cdr in(in_buf);
  msg::ImuFrame back;
  back.deserialize(in);
  return back;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(SensorTable, IndicesAndHashNameTheListInOrder) {
  EXPECT_EQ(table().index("shank"), 1);
  EXPECT_EQ(table().index("hip"), -1);
  EXPECT_EQ(table().id(2), "foot");
  EXPECT_EQ(SensorTable({"thigh", "shank", "foot"}).hash(), table().hash());
  EXPECT_NE(SensorTable({"shank", "thigh", "foot"}).hash(), table().hash());  // order matters
  EXPECT_NE(SensorTable({"ab", "c"}).hash(), SensorTable({"a", "bc"}).hash());
  EXPECT_NE(SensorTable({"thigh", "shank"}).hash(), table().hash());
}

TEST(ImuFrameCodec, TicksOfEverySensorComeOutWithSeqValidityAndExactValues) {
  ImuFrameBuilder b(table().hash(), 2);  // two ticks per frame
  for (std::uint64_t seq = 0; seq < 2; ++seq) {
    b.add(reading(0, seq));
    b.add(reading(1, seq, msg::IMU_GYRO_VALID));  // accel invalid: kept as such
    b.add(reading(2, seq));
    EXPECT_FALSE(b.ready());
    b.end_tick();
  }
  ASSERT_TRUE(b.ready());
  const msg::ImuFrame f = round_trip(b.seal(12345));
  EXPECT_EQ(f.frame_seq(), 0u);
  EXPECT_EQ(f.publish_ns(), 12345);
  ImuFrameDecoder d(table());
  std::vector<DecodedReading> out;
  ASSERT_EQ(d.decode(f, out), 6u);
  EXPECT_EQ(d.rejects().total(), 0u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto want = reading(static_cast<std::uint16_t>(i % 3), i / 3, i % 3 == 1 ? msg::IMU_GYRO_VALID
                                                                                   : msg::IMU_GYRO_VALID | msg::IMU_ACCEL_VALID);
    EXPECT_EQ(out[i].sensor, want.sensor);
    EXPECT_EQ(out[i].flags, want.flags);
    EXPECT_EQ(out[i].r.seq, want.seq);
    EXPECT_EQ(out[i].r.timestamp_ns, want.timestamp_ns);
    EXPECT_EQ(out[i].r.publish_ns, 12345);
    EXPECT_TRUE(same_bits(out[i].r.time_s, want.time_s));
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(same_bits(out[i].r.gyr[k], want.gyro[k])) << i << " gyro " << k;
      EXPECT_TRUE(same_bits(out[i].r.acc[k], want.accel[k])) << i << " accel " << k;
    }
  }
  b.clear();
  EXPECT_TRUE(b.empty());
  b.add(reading(0, 2));
  EXPECT_EQ(b.seal(0).frame_seq(), 1u);  // +1 per frame
}

TEST(ImuFrameCodec, BuilderHoldsAtMostTheBound) {
  ImuFrameBuilder b(table().hash(), 128);
  for (std::uint64_t i = 0; i < msg::IMU_FRAME_MAX_READINGS; ++i) {
    ASSERT_TRUE(b.fits(1));
    b.add(reading(0, i));
  }
  EXPECT_FALSE(b.fits(1));
  EXPECT_EQ(b.pending(), msg::IMU_FRAME_MAX_READINGS);
}

// The paced gateway waits for the clock only before a tick that completes a frame.
TEST(ImuFrameCodec, NextTickCompletesOnlyTheLastTickOfABatch) {
  ImuFrameBuilder b(table().hash(), 3);
  std::vector<bool> completes;
  for (int tick = 0; tick < 3; ++tick) {
    completes.push_back(b.next_tick_completes());
    b.add(reading(0, tick));
    b.end_tick();
  }
  EXPECT_EQ(completes, (std::vector<bool>{false, false, true}));
  EXPECT_TRUE(b.ready());
  b.clear();
  EXPECT_FALSE(b.next_tick_completes());  // a new batch
  ImuFrameBuilder one(table().hash(), 1);
  EXPECT_TRUE(one.next_tick_completes());  // one tick per frame: every tick is sent
}

TEST(ImuFrameCodec, FrameOfAnotherSensorListIsRejectedWhole) {
  ImuFrameBuilder b(SensorTable({"shank", "thigh", "foot"}).hash(), 1);
  b.add(reading(0, 0));
  b.end_tick();
  ImuFrameDecoder d(table());
  std::vector<DecodedReading> out;
  EXPECT_EQ(d.decode(round_trip(b.seal(0)), out), 0u);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(d.rejects().frames_foreign_table, 1u);
}

TEST(ImuFrameCodec, HostileReadingsAreDroppedAloneAndCounted) {
  msg::ImuFrame f;
  f.sensor_table(table().hash());
  const auto put = [&](std::uint16_t sensor, std::uint16_t flags, std::uint64_t seq) {
    msg::ImuReading m;
    m.sensor(sensor);
    m.flags(flags);
    m.seq(seq);
    f.readings().push_back(m);
  };
  const std::uint16_t ok = msg::IMU_GYRO_VALID | msg::IMU_ACCEL_VALID;
  put(0, ok, 7);
  put(3, ok, 8);        // index == number of sensors: out of range
  put(65535, ok, 9);    // far out of range
  put(1, ok | 0x80, 10);  // unknown flag bit
  put(2, msg::IMU_END_OF_STREAM, 11);  // a marker is legitimate
  ImuFrameDecoder d(table());
  std::vector<DecodedReading> out;
  ASSERT_EQ(d.decode(round_trip(f), out), 2u);
  EXPECT_EQ(out[0].r.seq, 7u);
  EXPECT_EQ(out[1].r.seq, 11u);
  EXPECT_EQ(out[1].flags, msg::IMU_END_OF_STREAM);
  EXPECT_EQ(d.rejects().readings_bad_sensor, 2u);
  EXPECT_EQ(d.rejects().readings_bad_flags, 1u);
  EXPECT_EQ(d.rejects().total(), 3u);
  EXPECT_EQ(d.rejects().describe(), "foreign_table=0 oversize=0 bad_sensor=2 bad_flags=1");
}

TEST(ImuFrameCodec, CountOverTheBoundIsRejectedWhole) {
  // The generated CDR code writes and reads a bounded sequence of any length: a foreign writer can
  // send more than the bound, and the decoder must not trust the count.
  msg::ImuFrame f;
  f.sensor_table(table().hash());
  f.readings().resize(msg::IMU_FRAME_MAX_READINGS + 1);
  ImuFrameDecoder d(table());
  std::vector<DecodedReading> out;
  EXPECT_EQ(d.decode(f, out), 0u);
  EXPECT_EQ(d.rejects().frames_oversize, 1u);
  f.readings().resize(msg::IMU_FRAME_MAX_READINGS);  // exactly the bound is fine
  EXPECT_EQ(d.decode(f, out), msg::IMU_FRAME_MAX_READINGS);
}

TEST(ImuFrameCodec, NaNPassesTheCodecAndTheInputGuardRejectsIt) {
  // Values are the InputGuard's business, counted per sensor and reason as for ImuSamples.
  ImuFrameBuilder b(table().hash(), 1);
  auto bad = reading(0, 0);
  bad.gyro[1] = std::numeric_limits<double>::quiet_NaN();
  b.add(bad);
  b.add(reading(1, 0));
  b.end_tick();
  ImuFrameDecoder d(table());
  std::vector<DecodedReading> out;
  ASSERT_EQ(d.decode(round_trip(b.seal(0)), out), 2u);
  EXPECT_TRUE(std::isnan(out[0].r.gyr[1]));
  InputGuard g;
  ImuPairSample s;
  s.t = out[0].r.time_s;
  s.gyr_t = out[0].r.gyr;
  s.acc_t = out[0].r.acc;
  s.gyr_s = out[1].r.gyr;
  s.acc_s = out[1].r.acc;
  EXPECT_FALSE(g.accept(s));
  EXPECT_EQ(g.rejected().total(), 1u);
}

TEST(ImuFrameCodec, ToSampleKeepsTheReadingForTheRecordingFormat) {
  ImuFrameBuilder b(table().hash(), 1);
  b.add(reading(2, 5, msg::IMU_ACCEL_VALID));
  b.end_tick();
  ImuFrameDecoder d(table());
  std::vector<DecodedReading> out;
  d.decode(round_trip(b.seal(99)), out);
  ASSERT_EQ(out.size(), 1u);
  msg::ImuSample m;
  to_sample(out[0], table().id(out[0].sensor), 99, m);
  EXPECT_EQ(m.sensor_id(), "foot");
  EXPECT_EQ(m.seq(), 5u);
  EXPECT_EQ(m.flags(), msg::IMU_ACCEL_VALID);
  EXPECT_EQ(m.publish_ns(), 99);
  EXPECT_TRUE(same_bits(m.gyro()[2], 1.0 / 3.0));
}
