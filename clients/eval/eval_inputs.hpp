#pragma once
// Loading the eval tool's inputs into eval:: types: an angle series (jointflow-offline angle CSV
// or any CSV), a reference series (interchange CSV `ref_deg` or any chosen column) and the
// params-out CSV of jointflow-offline. All columns are found by header name.
#include <string>
#include <vector>

#include "jointflow/eval/param_change.hpp"
#include "jointflow/eval/series.hpp"
#include "jointflow/status.hpp"

namespace jointflow::evaltool {

struct ColumnNames {
  std::string time = "t";              // s
  std::string angle = "angle_deg";     // deg
  std::string ref = "ref_deg";         // deg
  std::string ref_time;                // s; empty = same as `time`
  std::string version = "params_version";
  const std::string& ref_time_or_time() const { return ref_time.empty() ? time : ref_time; }
};

// One numeric series (t in s, values as stored) from two named columns of a CSV.
Result<eval::Series> load_series(const std::string& path, const std::string& time_col,
                                 const std::string& value_col);

struct AngleInput {
  eval::Series angle_deg;
  // Times (s) at which params_version changed in the angle file: where new parameters were
  // adopted. Used to mark window boundaries when no params file is given.
  std::vector<double> version_change_t_s;
};
Result<AngleInput> load_angles(const std::string& path, const ColumnNames& cols);

// One row of jointflow-offline's params-out CSV.
struct ParamsRow {
  double index = 0;
  double t_begin_s = 0, t_end_s = 0;  // s, span of the fitted samples
  JointParams params;                 // j unit, o in m
  bool params_finite = false;         // all twelve numbers present
  double cost_j = 0;                  // rad/s, RMS of e_j
  double cost_o = 0;                  // m/s^2, RMS of e_o
  std::string status;                 // "fitted", "held", "slip_refit", "initialising", ...
  std::string kind;                   // "window" / "check" when the file has a kind column, else ""
  double version = 0;
  std::string note;
};
Result<std::vector<ParamsRow>> load_params(const std::string& path);

// The distinct parameter sets in file order (a row whose version equals the previous row's is
// the same set, e.g. a held window), skipping rows without finite parameters; t_s = t_end.
std::vector<eval::TimedParams> distinct_param_sets(const std::vector<ParamsRow>& rows);

// Parses "1,2,6" into numbers; false on a malformed element.
bool parse_number_list(const std::string& s, std::vector<double>& out);

}  // namespace jointflow::evaltool
