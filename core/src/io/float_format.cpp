// Number formatting shared by the interchange writer, the angle CSV (angle_csv_row.cpp) and the
// reader's messages.
// std::to_chars is locale-independent (printf would write "1,5" under a German locale) and, with
// precision 17, prints exactly what %.17g prints, which the bit-for-bit comparisons rely on.
#include <charconv>
#include <cmath>
#include <cstdio>

#include "jointflow/io/interchange_csv.hpp"
#include "raw_table.hpp"

namespace jointflow::io {

namespace {

template <typename Fmt>
void append_with(std::string& out, double v, Fmt fmt) {
  if (std::isnan(v)) {
    out += "nan";  // to_chars would write "-nan" for a NaN with the sign bit set
    return;
  }
  char buf[64];
  const auto res = fmt(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

}  // namespace

double rad_to_deg(double rad) { return rad * (180.0 / 3.14159265358979323846); }

void append_double_17g(std::string& out, double v) {
  append_with(out, v, [](char* b, char* e, double x) {
    return std::to_chars(b, e, x, std::chars_format::general, 17);
  });
}

void append_double_shortest(std::string& out, double v) {
  append_with(out, v, [](char* b, char* e, double x) { return std::to_chars(b, e, x); });
}

namespace detail {

std::string where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line);
}

std::string where_range(const std::string& path, std::size_t first_line, std::size_t last_line) {
  if (first_line == last_line) return where(path, first_line);
  return path + ":" + std::to_string(first_line) + "-" + std::to_string(last_line);
}

std::string num(double v) {
  // Messages are read by people: six significant digits are plenty.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace detail

}  // namespace jointflow::io
