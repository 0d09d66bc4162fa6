#pragma once
// The recovery policy for missing sensor values (see interchange_csv.hpp for the user-facing
// statement): runs of up to kMaxRepairRun consecutive missing values in one column are filled
// by linear interpolation in time between the good neighbours; longer runs are an error.
#include <string>
#include <vector>

#include "jointflow/status.hpp"
#include "raw_table.hpp"

namespace jointflow::io::detail {

inline constexpr std::size_t kMaxRepairRun = 3;

// Fills every entry of t.missing in place and appends one warning per repaired value.
Status repair_missing(RawTable& t, const std::string& path, std::vector<std::string>& warnings);

}  // namespace jointflow::io::detail
