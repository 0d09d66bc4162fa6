#pragma once
// The interchange CSV layout (see data/README.md): reading with validation, and writing.
// I/O only; no estimation here. Errors are returned as Status naming file, line and field.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "jointflow/status.hpp"
#include "jointflow/types.hpp"

namespace jointflow::io {

enum class GyroUnit { RadPerSec, DegPerSec };
enum class AccUnit { MeterPerSec2, G };

struct CsvReadOptions {
  GyroUnit gyro_unit = GyroUnit::RadPerSec;
  AccUnit acc_unit = AccUnit::MeterPerSec2;
  // Recovery policy for isolated bad samples (NaN/Inf/empty sensor fields) and time gaps;
  // documented in the implementation and in README. When false, any bad sample is an error.
  bool repair = true;
};

struct InterchangeRecording {
  std::vector<ImuPairSample> samples;  // SI units
  std::vector<double> ref_deg;         // same length as samples; NaN where absent
  bool has_ref = false;
  std::vector<std::string> warnings;   // "file:line: ..." for every repaired sample or gap
};

Result<InterchangeRecording> read_interchange_csv(const std::string& path,
                                                  const CsvReadOptions& opt = {});

// Writes samples (SI units) and optional reference (NaN -> empty field) in the interchange layout.
Status write_interchange_csv(const std::string& path, const std::vector<ImuPairSample>& samples,
                             const std::vector<double>& ref_deg = {});

}  // namespace jointflow::io
