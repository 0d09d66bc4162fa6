#pragma once
// Checks on the time column after parsing. Strictly increasing time is enforced while parsing
// (it is an error at the offending line); here the gaps are found, which are kept as they are:
// the estimator integrates over the real dt, so dropping or filling them would be wrong.
#include <string>
#include <vector>

#include "raw_table.hpp"

namespace jointflow::io::detail {

// A step is a gap when dt > kGapFactor x the median dt of the file.
inline constexpr double kGapFactor = 2.0;

// Appends one warning per gap.
void report_time_gaps(const RawTable& t, const std::string& path,
                      std::vector<std::string>& warnings);

double median_dt(const std::vector<double>& time);

}  // namespace jointflow::io::detail
