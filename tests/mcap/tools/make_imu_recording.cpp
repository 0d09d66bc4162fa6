// Writes a synthetic IMU recording: N sensors x R Hz for S seconds on jointflow/imu, stamped as
// if received in real time. Input for the replay round trip and the 8 x 1 kHz measurement.
// usage: make_imu_recording OUT.mcap SENSORS RATE_HZ SECONDS
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "jointflow/recording/conventions.hpp"
#include "jointflow/recording/recording_writer.hpp"
#include "recording.pb.h"

int main(int argc, char** argv) {
  using namespace jointflow;
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s OUT.mcap SENSORS RATE_HZ SECONDS\n", argv[0]);
    return 2;
  }
  const int sensors = std::atoi(argv[2]);
  const double rate = std::atof(argv[3]), seconds = std::atof(argv[4]);
  recording::RecordingOptions opt;
  opt.path = argv[1];
  opt.writer.chunk_max_age = std::chrono::nanoseconds(0);
  auto w = recording::RecordingWriter::create(opt);
  if (!w) return 1;
  auto ch = (*w)->channel(recording::kTopicImu);
  if (!ch) return 1;
  const auto n = std::uint64_t(rate * seconds);
  const std::uint64_t t0 = 1'765'000'000'000'000'000ull;
  recording::ImuSample s;
  std::uint32_t seq = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t ts = std::uint64_t(double(i) * 1e9 / rate);
    for (int k = 0; k < sensors; ++k) {
      s.Clear();
      s.set_sensor_id("imu" + std::to_string(k));
      s.set_seq(i);
      s.set_timestamp_ns(std::int64_t(ts));
      s.set_time_s(double(i) / rate);
      for (int a = 0; a < 3; ++a) s.add_gyro(std::sin(0.001 * double(i) * (a + 1) + k));
      for (int a = 0; a < 3; ++a) s.add_accel(9.81 * std::cos(0.002 * double(i) + a - k));
      s.set_flags(3);
      s.set_publish_ns(std::int64_t(ts));
      if (!(*w)->write(*ch, seq++, t0 + ts, t0 + ts, s)) return 1;
    }
  }
  return (*w)->close() ? 0 : 1;
}
