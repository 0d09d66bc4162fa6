// One row of the angle CSV from an AngleOutput (layout: kAngleCsvHeader, interchange_csv.hpp).
// The services' recordings are compared with jointflow-offline's output bit for bit, so every
// writer of the format calls this one function.
#include <string>

#include "jointflow/fusion.hpp"
#include "jointflow/io/interchange_csv.hpp"

namespace jointflow::io {

void append_angle_csv_row(std::string& out, const AngleOutput& a) {
  append_double_17g(out, a.t);
  out += ',';
  append_double_17g(out, rad_to_deg(a.angle));
  out += ',';
  append_double_17g(out, rad_to_deg(a.angle_gyro));
  out += ',';
  append_double_17g(out, rad_to_deg(a.angle_acc));
  out += ',';
  out += std::to_string(a.params_version);
  out += ',';
  out += status_label(a);
  out += ',';
  out += to_string(a.zero_source);
  out += ',';
  append_double_17g(out, rad_to_deg(a.sigma));
}

}  // namespace jointflow::io
