#pragma once
// Warm start: joint parameters of an earlier run seed the fitter, so angles exist from the first
// boundary (check_every samples) instead of after the first window. The seeded parameters count
// as a fit whose RMS axis residual was cost_j, so the slip check guards them from the first block:
// parameters of another mounting make e_j far above 4x cost_j and are replaced by a slip refit.
//
// File format "jointflow-params v1" (text, one field per line, '#' comments, SI units):
//   jointflow-params 1
//   joint knee            (optional; the services check it against the joint's id)
//   j_t x y z             (unit axis, T frame; normalised on reading, |j| must be in [0.5, 2])
//   j_s x y z
//   o_t x y z             (m, each |component| <= 1)
//   o_s x y z
//   cost_j v              (rad/s, RMS e_j of the fit the parameters came from, [0, 10])
// Every field exactly once; anything else is an error naming file:line:field.
#include <string>

#include "jointflow/status.hpp"
#include "jointflow/types.hpp"

namespace jointflow {

struct WarmStart {
  bool enabled = false;
  JointParams params;   // j unit, o in m
  double cost_j = 0.0;  // rad/s, the slip check's reference RMS e_j
  std::string joint;    // joint id written in the file ("" = not given)
};

// Parses the text of a params file; `where` names it in messages (file:line:field).
Result<WarmStart> parse_params_text(const std::string& text, const std::string& where);
// Reads a params file (at most 64 KiB).
Result<WarmStart> read_params_file(const std::string& path);
// The file's text for `w` (numbers as the shortest text that reads back exactly).
std::string format_params(const WarmStart& w);
// Writes it atomically (a temporary file renamed over `path`).
Status write_params_file(const std::string& path, const WarmStart& w);

}  // namespace jointflow
