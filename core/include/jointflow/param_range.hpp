#pragma once
// The documented range of a numeric estimator parameter. The core's validate() functions enforce
// these tables, and the services' config loader reports a config field outside its range at the
// field's own line (the names are the idl/config.proto field names), so jointflow-offline and the
// services refuse exactly the same values.
#include <string>
#include <vector>

#include "jointflow/status.hpp"

namespace jointflow {

struct ParamRange {
  const char* field;  // parameter / config field name
  double min;         // inclusive
  double max;         // inclusive
  const char* unit;   // for messages ("" = none)
};

// The table entry for `field`, or nullptr.
const ParamRange* find_range(const std::vector<ParamRange>& table, const std::string& field);
// Ok when min <= v <= max (NaN is outside every range), else InvalidArgument "<field> must be in
// [min, max] <unit> (got v)" naming the bare field (callers put the path or file:line in front).
Status check_range(const ParamRange& r, double v);

}  // namespace jointflow
