#pragma once
// Replay sources of the gateway and the IMU emulator: interchange CSV files or the simulator,
// turned into one table of rows (common time) x sensors. No DDS here.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "jointflow/status.hpp"
#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

struct SourceTable {
  std::vector<double> t;                 // s, per row, exactly as read / simulated
  std::vector<std::string> sensors;      // sensor ids, one column group each
  // data[sensor][row] = gx gy gz (rad/s) ax ay az (m/s^2)
  std::vector<std::vector<std::array<double, 6>>> data;
  std::vector<std::string> warnings;
  std::uint64_t rejected_rows = 0;  // CSV rows dropped as implausible (plausibility limits)
  std::string rejected_detail;      // by file, sensor and reason; "" if none
};

struct SourceOverrides {
  std::string csv;        // --csv: one file for the first joint's proximal/distal
  // How to read --csv (as jointflow-offline's options of the same names; "" = default / detect).
  std::string gyro_unit, acc_unit, time_unit, columns, delimiter, decimal;
  bool sim = false;       // --sim
  double sim_duration_s = 0.0;
  double sim_rate_hz = 0.0;
  long long sim_seed = -1;
  double sim_standing_s = -1.0;  // s, < 0 = the config's (gateway.sim.standing_s)
};

// gateway.csv entries (several files aligned by row) or gateway.sim, after overrides.
Result<SourceTable> load_replay_source(const LoadedConfig& cfg, const SourceOverrides& o);

}  // namespace jointflow::svc
