#pragma once
// The interchange CSV layout (see data/README.md): reading with validation, and writing.
// I/O only; no estimation here. Errors are returned as Status naming file, line and field.
//
// Layout: a header line, then one row per paired sample. Columns are found by header name (any
// order; names trimmed of whitespace and optional double quotes; unknown columns ignored):
//   t,gyr_t_x,gyr_t_y,gyr_t_z,acc_t_x,acc_t_y,acc_t_z,gyr_s_x,gyr_s_y,gyr_s_z,acc_s_x,acc_s_y,acc_s_z
// plus the optional ref_deg (reference joint angle, degrees). Lines are numbered from 1 (the
// header); blank lines are skipped; LF or CRLF; numbers in C-locale notation.
//
// What read_interchange_csv() rejects (Status code in brackets; every message starts with the
// file name, and every message about the contents with "file:line:" (or "file:first-last:" for
// a range of lines) followed by the field, e.g. "rec.csv:57: field 'gyr_t_y': '12abc' is not a
// number"):
//   - missing file [NotFound], unreadable file [IoError]
//   - empty file / no header [ParseError], header but no data rows [DataError]
//   - missing required columns, all listed; a column named twice [ParseError]
//   - a line whose field count differs from the header's [ParseError]
//   - a field that is not a number (e.g. "abc", "1.2.3") [ParseError]
//   - t empty, NaN or Inf [DataError]; t not strictly increasing, including the same t twice
//     [DataError]
//   - units contradicting the declared ones (see check_units below) [DataError]
//
// Recovery policy (CsvReadOptions::repair, default true):
//   - A sensor value that is empty, NaN or Inf ("nan", "inf", "-inf", any case) is missing.
//     Runs of up to 3 consecutive missing values in one column are repaired by linear
//     interpolation in time between the good values just before and after the run (at the
//     first / last row of the file: the single neighbour's value is held). Each repaired value
//     adds the warning "file:line: field 'name': 'nan' repaired by ...". A run of 4 or more, or
//     a column with no good value, is an error [DataError].
//   - ref_deg empty / NaN / Inf simply means "no reference at this row" (NaN), no warning.
//   - Time gaps (a step dt > 2x the file's median dt) are kept as they are, because the
//     estimator integrates over the real dt; each gap adds a warning "file:line: field 't':
//     time gap of ...".
//   - A last line that is incomplete (fewer fields than the header and no line terminator: the
//     recording was cut off while being written) is dropped with a warning "file:line: last
//     line is incomplete ...". Anywhere else a short line is an error.
//   - With repair = false any missing sensor value and a cut-off last line are errors
//     [DataError / ParseError]; gaps still only warn.
//   - Physical plausibility (after unit conversion and the unit checks; CsvReadOptions::limits_t
//     / limits_s, default +-35 rad/s and +-16 g per axis, jointflow/input_guard.hpp): a row with
//     a sensor value beyond its sensor's limit (e.g. gyro 1e308, or 1e20 in one row) is DROPPED,
//     never repaired, with the warning "file:line: field 'gyr_t_x': ... beyond the plausibility
//     limit ...: row dropped (gyro_over_limit)" and counted in InterchangeRecording::rejected
//     (per sensor and reason). Dropping, not interpolating: such a value means the row is
//     corrupt, and the result is then exactly that of the file without the row. If every row is
//     dropped, that is an error [DataError].
//
// Dialects (what spreadsheets and vendor tools write), all detected from the file unless given:
//   - delimiter: ',' ';' or tab, the one the header line holds most of (ties: ','), or
//     CsvReadOptions::delimiter;
//   - decimal comma ("1,25"): with a ';' or tab delimiter, a ',' inside the first data line's
//     fields means decimal commas (CsvReadOptions::decimal_comma forces either);
//   - column names: CsvReadOptions::columns maps our names to the file's ("t" -> "Time"); a name
//     not in the map is looked up as itself. Messages then name the file's column.
//
// Unit checks (CsvReadOptions::check_units, default true), done on the values converted to SI.
// Every problem found is reported in one message (one line each), each with the option that
// fixes it as the program's user spells it (CsvReadOptions::names):
//   - time: the median step must give a rate in [1, 20000] Hz; otherwise the units that would give
//     a typical IMU rate (10..10000 Hz) are suggested ("time in ms? pass --time-unit ms").
//   - accelerometer: median |a| of each sensor over the first second (at least 25 rows) between
//     0.49 and 1.96 m/s^2 with m/s^2 declared -> "looks like g, pass --acc-unit g"; between
//     5 g and 20 g with g declared -> "looks like m/s^2, pass --acc-unit m/s2".
//   - gyroscope, rad/s declared: |g| > 35 rad/s (2000 deg/s) in at least 1% (and 3) of the rows
//     of one sensor -> "looks like deg/s, pass --gyro-unit deg/s".
//   - gyroscope, deg/s declared: the rotation the gyro integrates to is under 0.2x the tilt the
//     accelerometer sees (it is 1.1..1.5x on the bundled recordings; rad/s read as deg/s gives
//     1/57x), over at least 45 deg of tilt -> "looks like rad/s, pass --gyro-unit rad/s".
// The reader is fast: the whole file is read at once and fields parsed with std::from_chars.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "jointflow/input_guard.hpp"
#include "jointflow/status.hpp"
#include "jointflow/types.hpp"

namespace jointflow {
struct AngleOutput;  // fusion.hpp
}  // namespace jointflow

namespace jointflow::io {

enum class GyroUnit { RadPerSec, DegPerSec };
enum class AccUnit { MeterPerSec2, G };
enum class TimeUnit { Second, Millisecond, Microsecond, Nanosecond };

// How the program reading the file spells its options, so that messages say what the user types
// ("pass --acc-unit g" on a command line, "acc_unit: \"g\"" in a config). "%s" is the value.
struct OptionNames {
  std::string gyro_unit = "--gyro-unit %s";
  std::string acc_unit = "--acc-unit %s";
  std::string time_unit = "--time-unit %s";
  std::string columns = "--columns %s";
  std::string delimiter = "--delimiter %s";
  std::string decimal = "--decimal %s";
  std::string no_unit_check = "--no-unit-check";  // "" = the program cannot skip the checks
};

struct CsvReadOptions {
  GyroUnit gyro_unit = GyroUnit::RadPerSec;
  AccUnit acc_unit = AccUnit::MeterPerSec2;
  TimeUnit time_unit = TimeUnit::Second;  // of the t column; converted to s on reading
  // Our column name -> the file's header name (e.g. {"t", "Time"}); names not listed are looked
  // up as themselves. Checked by parse_column_map / check_column_map.
  std::vector<std::pair<std::string, std::string>> columns;
  char delimiter = 0;      // ',', ';' or '\t'; 0 = detect from the header line
  int decimal_comma = -1;  // 1 = "1,5", 0 = "1.5", -1 = detect
  OptionNames names;       // for messages
  // Recovery policy for isolated bad samples (NaN/Inf/empty sensor fields) and time gaps;
  // documented above. When false, any bad sample is an error.
  bool repair = true;
  // Refuse files whose magnitudes contradict the declared units (see above).
  bool check_units = true;
  // Plausibility limits of the T and S sensors (SI, per axis); rows beyond them are dropped.
  InputLimits limits_t;
  InputLimits limits_s;
};

struct InterchangeRecording {
  std::vector<ImuPairSample> samples;  // SI units
  std::vector<double> ref_deg;         // same length as samples; NaN where absent
  bool has_ref = false;
  std::vector<std::string> warnings;  // "file:line: ..." for every repaired sample or gap
  std::vector<std::size_t> lines;     // physical line number of each sample in the file
  std::size_t repaired_values = 0;    // how many sensor values the recovery policy filled in
  std::size_t time_gaps = 0;          // how many gap warnings were issued
  std::size_t dropped_lines = 0;      // a cut-off last line (0 or 1)
  RejectCounts rejected;              // rows dropped as implausible, by sensor and reason
};

// path "-" reads standard input (messages then say "(stdin):line").
Result<InterchangeRecording> read_interchange_csv(const std::string& path,
                                                  const CsvReadOptions& opt = {});

// Writes samples (SI units) and optional reference (NaN -> empty field) in the interchange layout.
// Numbers are written as the shortest text that reads back to the identical double, so
// write -> read is bit-exact. ref_deg must be empty (no column) or as long as samples.
Status write_interchange_csv(const std::string& path, const std::vector<ImuPairSample>& samples,
                             const std::vector<double>& ref_deg = {});

// The 13 required column names in writer order (t first).
const std::vector<std::string>& interchange_column_names();

// Unit names as the command line spells them: "rad/s", "deg/s", "m/s2", "g".
bool parse_gyro_unit(const std::string& text, GyroUnit& out);
bool parse_acc_unit(const std::string& text, AccUnit& out);
// "s", "ms", "us" (or "µs") and "ns".
bool parse_time_unit(const std::string& text, TimeUnit& out);
// "," ";" "tab" (or a tab character) and "auto" (-> 0).
bool parse_delimiter(const std::string& text, char& out);
// "." -> 0, "," -> 1, "auto" -> -1.
bool parse_decimal(const std::string& text, int& out);

// "t=Time,gyr_t_x=GyrX_thigh,..." -> pairs; an error names the entry: not NAME=HEADER, a name that
// is not one of ours (interchange_column_names() or ref_deg), a name given twice.
Result<std::vector<std::pair<std::string, std::string>>> parse_column_map(const std::string& text);

// ---- Angle output CSV ------------------------------------------------------------------------
// The output of jointflow-offline; the services' recordings are compared to it bit for bit, so
// everyone formats it with these functions. One row per input sample:
//   t,angle_deg,angle_gyro_deg,angle_acc_deg,params_version,status,zero,sigma_deg
// zero: what made the angle's zero (ZeroSource names): uncalibrated (right up to a constant),
// standing, zero_at or command. sigma_deg: the angle's 1-sigma (AngleOutput::sigma; added last,
// so readers of the former columns still work).
// numbers as printf("%.17g") in the C locale, "nan" for any NaN (never "-nan"), degrees computed
// as rad_to_deg(rad) = rad * (180.0 / pi).
inline constexpr const char* kAngleCsvHeader =
    "t,angle_deg,angle_gyro_deg,angle_acc_deg,params_version,status,zero,sigma_deg";

double rad_to_deg(double rad);
// Appends v exactly as printf("%.17g") in the C locale would, but "nan" for every NaN.
void append_double_17g(std::string& out, double v);
// Appends the shortest text that reads back to exactly v ("nan" for every NaN).
void append_double_shortest(std::string& out, double v);
// Appends the angle row of `a` (without the newline): t, its angles converted with rad_to_deg,
// params_version, status_label(a) (so a sensor_lost row names its sensors), to_string(zero_source)
// and the sigma in degrees. The one formatting of an angle row: jointflow-offline, the fusion
// service's --angles-out and `jointflow-record export --angles-out` all call it.
void append_angle_csv_row(std::string& out, const AngleOutput& a);

}  // namespace jointflow::io
