#include "xsens_dot.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "csv_tokenizer.hpp"
#include "number_parse.hpp"
#include "raw_table.hpp"

namespace jointflow::io::detail {

namespace {

constexpr std::array<const char*, 6> kValueColumns = {"Gyr_X", "Gyr_Y", "Gyr_Z",
                                                      "Acc_X", "Acc_Y", "Acc_Z"};
constexpr std::size_t kNone = static_cast<std::size_t>(-1);

std::string unquote(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
  return std::string(s);
}

// A number with an optional decimal comma (only when the delimiter is not ',').
ParsedField parse_number(std::string_view f, char delimiter, std::string& buf) {
  if (delimiter == ',' || f.find(',') == std::string_view::npos) return parse_field(f);
  buf.assign(f);
  for (char& c : buf)
    if (c == ',') c = '.';
  return parse_field(buf);
}

// A non-negative integer below `limit`, e.g. a counter.
bool parse_counter(std::string_view f, std::uint64_t limit, std::uint64_t& out) {
  const ParsedField p = parse_field(f);
  if (p.kind != FieldKind::Number || p.value < 0 || p.value >= static_cast<double>(limit) ||
      p.value != std::floor(p.value))
    return false;
  out = static_cast<std::uint64_t>(p.value);
  return true;
}

}  // namespace

Result<SensorSeries> read_xsens_dot(const std::string& path, bool repair) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(StatusCode::NotFound, path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  LineCursor cur(text);
  std::string_view line;
  std::vector<std::string_view> fields;
  char delim = ',';
  std::size_t col_counter = kNone, col_time = kNone, field_count = 0;
  std::array<std::size_t, 6> col{};
  col.fill(kNone);
  std::vector<std::string> header;
  SensorSeries s;
  std::string buf;
  bool have_header = false;
  std::uint64_t prev_raw = 0, wrap_base = 0;
  std::uint64_t prev_counter = 0;
  while (cur.next(line)) {
    if (is_blank(line)) continue;
    const std::string at_line = where(path, cur.line_number());
    if (!have_header) {
      // The preamble ends at the line naming both counters.
      if (line.find("PacketCounter") == std::string_view::npos ||
          line.find("SampleTimeFine") == std::string_view::npos)
        continue;
      delim = detect_delimiter(line);
      split_fields(line, fields, delim);
      field_count = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i) {
        header.push_back(unquote(fields[i]));
        const std::string& n = header.back();
        if (n == "PacketCounter") col_counter = i;
        if (n == "SampleTimeFine") col_time = i;
        for (std::size_t c = 0; c < 6; ++c)
          if (n == kValueColumns[c]) col[c] = i;
      }
      std::string missing;
      for (std::size_t c = 0; c < 6; ++c)
        if (col[c] == kNone) missing += std::string(missing.empty() ? "" : ", ") + kValueColumns[c];
      if (!missing.empty())
        return Status::parse(at_line + ": missing column(s) " + missing +
                             " in the Xsens DOT header (export Acc and Gyr, the calibrated "
                             "accelerometer in m/s^2 and gyroscope in deg/s)");
      for (std::size_t c = 0; c < 6; ++c) s.names[c] = header[col[c]];
      have_header = true;
      continue;
    }
    split_fields(line, fields, delim);
    if (fields.size() != field_count) {
      if (repair && cur.unterminated() && fields.size() < field_count) {
        ++s.dropped_lines;
        continue;
      }
      return Status::parse(at_line + ": " + std::to_string(fields.size()) +
                           " fields but the header has " + std::to_string(field_count));
    }
    std::uint64_t raw = 0;
    if (!parse_counter(fields[col_time], kSampleTimeFineWrap, raw))
      return Status::parse(at_line + ": field 'SampleTimeFine': '" + std::string(fields[col_time]) +
                           "' is not a time in us (an integer 0..4294967295)");
    std::uint64_t t = wrap_base + raw;
    if (!s.t_us.empty()) {
      if (raw < prev_raw && prev_raw - raw > kSampleTimeFineWrap / 2) {
        // The 32-bit counter wrapped (every 71.6 min); a small step back is an error below.
        wrap_base += kSampleTimeFineWrap;
        t = wrap_base + raw;
        ++s.time_wraps;
      }
      if (t <= s.t_us.back())
        return Status::data(at_line + ": field 'SampleTimeFine': " + std::to_string(raw) +
                            " us is not after line " + std::to_string(s.line.back()) +
                            "'s; times must strictly increase");
    }
    prev_raw = raw;
    if (col_counter != kNone) {
      std::uint64_t pc = 0;
      if (!parse_counter(fields[col_counter], kPacketCounterWrap, pc))
        return Status::parse(at_line + ": field 'PacketCounter': '" + std::string(fields[col_counter]) +
                             "' is not a packet number (an integer 0..65535)");
      if (!s.t_us.empty()) {
        const std::uint64_t step = (pc + kPacketCounterWrap - prev_counter) % kPacketCounterWrap;
        if (step > 1) s.lost_packets += step - 1;
      }
      prev_counter = pc;
    }
    for (std::size_t c = 0; c < 6; ++c) {
      const std::string_view f = fields[col[c]];
      const ParsedField p = parse_number(f, delim, buf);
      if (p.kind == FieldKind::Garbage)
        return Status::parse(at_line + ": field '" + s.names[c] + "': '" + std::string(f) +
                             "' is not a number");
      if (p.kind == FieldKind::Missing && !repair)
        return Status::data(at_line + ": field '" + s.names[c] + "': missing value and repair is disabled");
      s.v[c].push_back(p.kind == FieldKind::Number ? p.value : std::numeric_limits<double>::quiet_NaN());
    }
    s.t_us.push_back(t);
    s.line.push_back(cur.line_number());
  }
  if (!have_header)
    return Status::parse(path + ": no Xsens DOT header (a line with PacketCounter and SampleTimeFine)");
  if (s.t_us.empty()) return Status::data(path + ": no data rows after the header");
  return s;
}

}  // namespace jointflow::io::detail
