#include "number_parse.hpp"

#include <charconv>
#include <cmath>

namespace jointflow::io::detail {

ParsedField parse_field(std::string_view f) {
  ParsedField r;
  if (f.empty()) {
    r.kind = FieldKind::Missing;
    return r;
  }
  // from_chars rejects a leading '+', which other tools happily write.
  std::string_view body = f;
  if (body.size() > 1 && body.front() == '+' && body[1] != '-') body.remove_prefix(1);
  double v = 0.0;
  const char* first = body.data();
  const char* last = body.data() + body.size();
  const auto res = std::from_chars(first, last, v, std::chars_format::general);
  if (res.ec == std::errc::result_out_of_range && res.ptr == last) {
    // A well-formed number beyond double's range: 1e-999 underflows to 0 (a valid reading),
    // 1e999 overflows to infinity (a missing value, like "inf").
    const bool underflow =
        body.find("e-") != std::string_view::npos || body.find("E-") != std::string_view::npos;
    if (underflow) {
      r.kind = FieldKind::Number;
      r.value = 0.0;
    } else {
      r.kind = FieldKind::Missing;
    }
    return r;
  }
  if (res.ec != std::errc() || res.ptr != last) {
    r.kind = FieldKind::Garbage;
    return r;
  }
  if (!std::isfinite(v)) {
    r.kind = FieldKind::Missing;
    return r;
  }
  r.kind = FieldKind::Number;
  r.value = v;
  return r;
}

}  // namespace jointflow::io::detail
