#pragma once
// Physical plausibility of the rows, after unit conversion (limits are in SI): a row in which a
// sensor value is beyond its sensor's limit (or not finite after conversion, e.g. 1e308 g) is
// dropped with a warning and counted. Why drop and not repair: see jointflow/input_guard.hpp.
#include <string>
#include <vector>

#include "jointflow/input_guard.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/status.hpp"
#include "raw_table.hpp"

namespace jointflow::io::detail {

// Removes the implausible rows from t (every column, ref and line), one warning per row naming
// file:line and the first offending field. An error if no row is left.
Status drop_implausible_rows(RawTable& t, const std::string& path, const CsvReadOptions& opt,
                             std::vector<std::string>& warnings, RejectCounts& rejected);

}  // namespace jointflow::io::detail
