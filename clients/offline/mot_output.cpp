#include "mot_output.hpp"

#include <cctype>

#include "jointflow/io/interchange_csv.hpp"

namespace jointflow::offline {

std::string mot_text(const std::string& name, const std::string& column, const std::vector<MotRow>& rows) {
  std::string out;
  out.reserve(64 + rows.size() * 44);
  out += name + "\n";
  out += "version=1\n";
  out += "nRows=" + std::to_string(rows.size()) + "\n";
  out += "nColumns=2\n";
  out += "inDegrees=yes\n";
  out += "endheader\n";
  out += "time\t" + column + "\n";
  for (const MotRow& r : rows) {
    io::append_double_17g(out, r.t);
    out += '\t';
    io::append_double_17g(out, r.angle_deg);
    out += '\n';
  }
  return out;
}

bool valid_mot_column(const std::string& column) {
  if (column.empty()) return false;
  for (char c : column)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

}  // namespace jointflow::offline
