#pragma once
// Parsing one CSV field as a double, telling apart the three cases the reader treats differently:
// a finite number, a missing value (empty / NaN / Inf, which the recovery policy may repair), and
// text that is not a number at all (always an error: it means a broken or wrong file).
#include <string_view>

namespace jointflow::io::detail {

enum class FieldKind { Number, Missing, Garbage };

struct ParsedField {
  FieldKind kind = FieldKind::Garbage;
  double value = 0.0;  // valid when kind == Number
};

// Locale-independent (std::from_chars), accepts a leading '+', "nan", "inf", "infinity" in any
// case.
ParsedField parse_field(std::string_view field);

}  // namespace jointflow::io::detail
