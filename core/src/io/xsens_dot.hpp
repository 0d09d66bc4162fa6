#pragma once
// Reading one Movella (Xsens) DOT CSV export into a time series of one sensor, in the file's
// units (the layout is documented in jointflow/io/sensor_files.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "jointflow/status.hpp"

namespace jointflow::io::detail {

struct SensorSeries {
  std::vector<std::uint64_t> t_us;         // SampleTimeFine, unwrapped, us
  std::array<std::vector<double>, 6> v;    // Gyr_X..Z (deg/s), Acc_X..Z (m/s^2); NaN = missing
  std::array<std::string, 6> names;        // the header names, for messages
  std::vector<std::size_t> line;           // physical line of each row
  std::uint64_t lost_packets = 0;          // PacketCounter steps > 1, summed
  std::size_t time_wraps = 0;              // SampleTimeFine wraps at 2^32 unwrapped
  std::size_t dropped_lines = 0;           // a cut-off last line (0 or 1)
};

inline constexpr std::uint64_t kSampleTimeFineWrap = std::uint64_t{1} << 32;  // us
inline constexpr std::uint32_t kPacketCounterWrap = 1u << 16;

// Errors name the file, line and field; a cut-off last line is dropped (repair) and counted.
Result<SensorSeries> read_xsens_dot(const std::string& path, bool repair);

}  // namespace jointflow::io::detail
