#pragma once
// OpenSim motion file (.mot, "Storage" format version 1) of the estimated joint angle, for
// OpenSim's GUI and its tools (coordinates to drive a model). The layout OpenSim reads:
//   NAME                  first line: the table's name
//   version=1
//   nRows=N               data rows
//   nColumns=2            columns including time
//   inDegrees=yes         angles in degrees
//   endheader
//   time<TAB>COLUMN       column labels, tab-separated
//   t<TAB>angle           N rows, tab-separated numbers
// Rows whose angle is NaN (the estimator still initialising) are left out: OpenSim cannot pose
// a model on NaN. Numbers as printf("%.17g"), so the values equal the angle CSV's exactly.
#include <string>
#include <vector>

namespace jointflow::offline {

struct MotRow {
  double t = 0.0;          // s
  double angle_deg = 0.0;  // deg
};

// The whole file's text.
std::string mot_text(const std::string& name, const std::string& column, const std::vector<MotRow>& rows);

// An OpenSim coordinate name: letters, digits and '_' only, not empty (it becomes a column label
// in a tab-separated table).
bool valid_mot_column(const std::string& column);

}  // namespace jointflow::offline
