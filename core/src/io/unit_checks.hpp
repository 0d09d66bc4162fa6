#pragma once
// Unit conversion to SI and plausibility checks that catch the common mistake of declaring the
// wrong unit. A wrong unit does not fail loudly in the estimator: it silently produces wrong
// angles, so the reader refuses a file whose magnitudes contradict the declared units.
#include <string>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/status.hpp"
#include "raw_table.hpp"

namespace jointflow::io::detail {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2 per g
inline constexpr double kPi = 3.14159265358979323846;

// Scales the time column to s, the gyro columns to rad/s and the accelerometer columns to m/s^2.
void convert_to_si(RawTable& t, const CsvReadOptions& opt);

// Accelerometer: the median |a| of each sensor over the first second (at least the first 25
// rows) is gravity plus motion, so it is near 1 g. In SI that is ~9.8; a median between
// g/20 and g/5 (0.49..1.96 m/s^2) means the file is in g, one between 5 g and 20 g
// (49..196 m/s^2) means the file is in m/s^2 but g was declared.
// Gyroscope: 35 rad/s (2000 deg/s) is beyond the range of typical MEMS gyros and far beyond
// human or robot joint motion; if at least 1% of the rows (and at least 3) of one sensor exceed
// it, the file is almost certainly in deg/s. (The reverse, rad/s declared as deg/s, looks like
// slow motion by itself; it is caught by comparing the rotation the gyro integrates to with the
// tilt the accelerometer sees, which on real data are about equal.)
// Time: the median step must give a rate in [1, 20000] Hz (ms read as s at 100 Hz is 0.1 Hz).
// Every problem found is listed in the one message returned, each with the option that fixes it.
Status check_units(const RawTable& t, const std::string& path, const CsvReadOptions& opt);

}  // namespace jointflow::io::detail
