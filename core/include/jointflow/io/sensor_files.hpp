#pragma once
// One CSV file per sensor, as IMU vendors export them, joined by time into the paired samples the
// estimator takes. I/O only; no estimation here.
//
// Movella (Xsens) DOT export (vendor "xsens-dot"), as the DOT app and SDK write it:
//   - optional preamble lines (e.g. "DeviceTag:,...", firmware, filter profile), then a header
//     line holding PacketCounter and SampleTimeFine, then one row per packet;
//   - PacketCounter: 16-bit packet number, +1 per packet, wrapping at 65536; a step > 1 means
//     packets were lost (counted, never filled in);
//   - SampleTimeFine: the sample time in microseconds, an unsigned 32-bit counter that wraps at
//     2^32 (every 71.6 minutes); unwrapped here;
//   - Acc_X, Acc_Y, Acc_Z in m/s^2, Gyr_X, Gyr_Y, Gyr_Z in deg/s (other columns, e.g. Euler_*,
//     Quat_*, FreeAcc_*, Mag_*, Status, are ignored). Delimiter and decimal comma as detected by
//     the interchange reader.
// The sensors' clocks must be synchronised (the DOT app's sync before recording), as for any
// join by time.
//
// The join: a thigh sample and a shank sample are a pair when their times differ by at most half
// the thigh's median sample period; the output has one row per pair, at the thigh's time, counted
// from the first pair (t = 0). Samples of either sensor outside the span both recorded (different
// start and stop times) and samples without a partner inside it (lost packets on the other
// sensor) are counted, not invented. Then the interchange reader's checks apply (repair of isolated
// missing values, unit checks, plausibility limits, gap warnings).
#include <cstddef>
#include <cstdint>
#include <string>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/status.hpp"

namespace jointflow::io {

enum class SensorVendor { XsensDot };
bool parse_sensor_vendor(const std::string& text, SensorVendor& out);  // "xsens-dot"

struct JoinStats {
  std::size_t rows_t = 0, rows_s = 0;             // data rows read per file
  std::uint64_t lost_packets_t = 0, lost_packets_s = 0;  // PacketCounter steps > 1, summed
  std::size_t outside_t = 0, outside_s = 0;       // before / after the common span
  std::size_t unmatched_t = 0, unmatched_s = 0;   // inside it, without a partner
  std::size_t pairs = 0;
  double start_offset_s = 0.0;  // shank's first time - thigh's first time, s
  std::size_t time_wraps_t = 0, time_wraps_s = 0;  // SampleTimeFine wraps at 2^32 unwrapped
  std::string describe() const;                   // one line for a summary
};

struct JoinedRecording {
  InterchangeRecording rec;
  JoinStats stats;
};

// Reads both files (layout of `vendor`), joins them by time and applies the interchange reader's
// checks with `opt` (its units, columns and time unit are the vendor's and ignored; its
// repair, check_units, limits and names are used). Errors name file, line and field.
Result<JoinedRecording> read_sensor_pair(const std::string& thigh_path, const std::string& shank_path,
                                         SensorVendor vendor, const CsvReadOptions& opt = {});

}  // namespace jointflow::io
