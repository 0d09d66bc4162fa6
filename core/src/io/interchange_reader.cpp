// read_interchange_csv: file -> RawTable (parse, per-line validation) -> repair -> SI -> unit
// checks -> samples. The policy itself is documented in jointflow/io/interchange_csv.hpp.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <limits>

#include "csv_tokenizer.hpp"
#include "interchange_columns.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "number_parse.hpp"
#include "plausibility_checks.hpp"
#include "raw_table.hpp"
#include "sample_repair.hpp"
#include "time_checks.hpp"
#include "unit_checks.hpp"

namespace jointflow::io {

namespace {

using namespace detail;

// One read of the whole file: far faster than line-by-line streams, and the tokenizer works on
// views into this buffer.
std::string read_stream(std::FILE* f) {
  std::string text;
  char buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  return text;
}

Result<std::string> load_file(const std::string& path) {
  if (path == "-") {
    // Standard input, so that a simulator or converter can pipe straight into the tools.
    std::string text = read_stream(stdin);
    if (std::ferror(stdin) != 0) return Status::io("(stdin): read error");
    return text;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return Status(errno == ENOENT ? StatusCode::NotFound : StatusCode::IoError,
                  path + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return Status::io(path + ": is a directory, not a CSV file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr)
    return Status(errno == ENOENT ? StatusCode::NotFound : StatusCode::IoError,
                  path + ": cannot open: " + std::strerror(errno));
  std::string text = read_stream(f);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return Status::io(path + ": read error");
  return text;
}

std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;  // keep messages readable for binary garbage
  std::string q = "'" + std::string(s.substr(0, kMax)) + (s.size() > kMax ? "...'" : "'");
  return q;
}

class Parser {
 public:
  Parser(const std::string& path, const CsvReadOptions& opt, std::vector<std::string>& warnings)
      : path_(path), opt_(opt), warnings_(warnings), wanted_(wanted_names(opt.columns)) {}

  Status parse(std::string_view text, RawTable& t) {
    LineCursor cur(text);
    std::string_view line;
    bool have_header = false;
    while (cur.next(line)) {
      if (is_blank(line)) continue;
      if (!have_header) {
        delimiter_ = opt_.delimiter != 0 ? opt_.delimiter : detect_delimiter(line);
        split_fields(line, fields_, delimiter_);
        if (Status s = map_header(fields_, where(path_, cur.line_number()), wanted_, opt_.names,
                                  delimiter_, map_);
            !s)
          return s;
        have_header = true;
        t.has_ref = map_.ref != kNoColumn;
        t.name = map_.name;
        continue;
      }
      split_fields(line, fields_, delimiter_);
      if (decimal_comma_ < 0) {
        if (Status s = decide_decimal(cur.line_number()); !s) return s;
      }
      if (opt_.repair && cur.unterminated() && fields_.size() < map_.field_count) {
        warnings_.push_back(where(path_, cur.line_number()) + ": last line is incomplete (" +
                            std::to_string(fields_.size()) + " of " +
                            std::to_string(map_.field_count) +
                            " fields, no line end): dropped, the recording was probably cut off");
        ++dropped_;
        continue;
      }
      if (Status s = parse_row(cur.line_number(), t); !s) return s;
    }
    if (!have_header) return Status::parse(path_ + ": empty file (no header line)");
    if (t.rows == 0) return Status::data(path_ + ": no data rows after the header");
    return Status::ok();
  }
  std::size_t dropped() const { return dropped_; }

 private:
  // Decimal commas are only possible when the delimiter is not ',': then a ',' in a number of
  // the first data line means "1,5" = 1.5 (spreadsheets in many locales write that).
  Status decide_decimal(std::size_t line_no) {
    if (opt_.decimal_comma >= 0) {
      decimal_comma_ = opt_.decimal_comma;
    } else {
      decimal_comma_ = 0;
      if (delimiter_ != ',')
        for (std::string_view f : fields_)
          if (f.find(',') != std::string_view::npos) decimal_comma_ = 1;
    }
    if (decimal_comma_ == 1 && delimiter_ == ',')
      return Status::parse(where(path_, line_no) +
                           ": decimal commas need another field separator (';' or tab), but the "
                           "fields are separated by ','");
    return Status::ok();
  }

  // A field as a number, with a decimal comma turned into a point first.
  ParsedField parse(std::string_view f) {
    if (decimal_comma_ != 1 || f.find(',') == std::string_view::npos) return parse_field(f);
    buf_.assign(f);
    for (char& c : buf_)
      if (c == ',') c = '.';
    return parse_field(buf_);
  }

  // "'1,5' is not a number", with what to do when it looks like a decimal comma.
  std::string not_a_number(std::string_view f) const {
    std::string m = quoted(f) + " is not a number";
    if (decimal_comma_ != 1 && f.find(',') != std::string_view::npos)
      m += " (decimal comma? pass " + fill(opt_.names.decimal, ",") + ")";
    else if (decimal_comma_ == 1 && f.find('.') != std::string_view::npos)
      m += " (the file was read with decimal commas; pass " + fill(opt_.names.decimal, ".") +
           " if '.' is its decimal point)";
    return m;
  }

  std::string at(std::size_t line, std::size_t column_field) const {
    return where(path_, line) + ": field '" + map_.header[column_field] + "': ";
  }

  Status parse_row(std::size_t line_no, RawTable& t) {
    if (fields_.size() != map_.field_count) {
      std::string which;
      if (fields_.size() < map_.field_count)
        which = "; first missing field is '" + map_.header[fields_.size()] + "'";
      else
        which = "; extra field(s) after '" + map_.header.back() + "'";
      return Status::parse(where(path_, line_no) + ": " + std::to_string(fields_.size()) +
                           " fields but the header has " + std::to_string(map_.field_count) +
                           which);
    }
    const std::size_t row = t.rows;
    // Time: must be a finite number, strictly increasing. It cannot be repaired: every later
    // step (dt, gap detection, interpolation weights) depends on it.
    {
      const std::size_t f = map_.field[0];
      const ParsedField p = parse(fields_[f]);
      if (p.kind == FieldKind::Garbage)
        return Status::parse(at(line_no, f) + not_a_number(fields_[f]));
      if (p.kind == FieldKind::Missing)
        return Status::data(at(line_no, f) + "time is " +
                            (fields_[f].empty() ? std::string("empty") : quoted(fields_[f])) +
                            "; the time column must be a finite number on every row");
      if (row > 0) {
        const double prev = t.col[0][row - 1];
        if (p.value == prev)
          return Status::data(at(line_no, f) + "time " + std::string(fields_[f]) +
                              " is the same as on line " + std::to_string(t.line[row - 1]) +
                              " (duplicate t); times must strictly increase");
        if (p.value < prev)
          return Status::data(at(line_no, f) + "time " + num(p.value) + " is earlier than " +
                              num(prev) + " on line " + std::to_string(t.line[row - 1]) +
                              "; times must strictly increase");
      }
      t.col[0].push_back(p.value);
    }
    for (std::size_t c = 1; c < kRequiredColumns; ++c) {
      const std::size_t f = map_.field[c];
      const ParsedField p = parse(fields_[f]);
      if (p.kind == FieldKind::Garbage)
        return Status::parse(at(line_no, f) + not_a_number(fields_[f]));
      if (p.kind == FieldKind::Missing) {
        if (!opt_.repair)
          return Status::data(at(line_no, f) + "missing value " +
                              (fields_[f].empty() ? std::string("(empty)") : quoted(fields_[f])) +
                              " and repair is disabled");
        t.missing.push_back({row, c, std::string(fields_[f])});
        t.col[c].push_back(std::numeric_limits<double>::quiet_NaN());
      } else {
        t.col[c].push_back(p.value);
      }
    }
    if (t.has_ref) {
      const std::size_t f = map_.ref;
      const ParsedField p = parse(fields_[f]);
      if (p.kind == FieldKind::Garbage)
        return Status::parse(at(line_no, f) + not_a_number(fields_[f]));
      t.ref.push_back(p.kind == FieldKind::Number ? p.value
                                                  : std::numeric_limits<double>::quiet_NaN());
    }
    t.line.push_back(line_no);
    ++t.rows;
    return Status::ok();
  }

  const std::string& path_;
  const CsvReadOptions& opt_;
  ColumnMap map_;
  std::vector<std::string_view> fields_;
  std::vector<std::string>& warnings_;
  std::size_t dropped_ = 0;
  WantedNames wanted_;
  char delimiter_ = ',';
  int decimal_comma_ = -1;  // decided on the first data line
  std::string buf_;         // a field with its decimal comma replaced
};

}  // namespace

namespace detail {

Result<InterchangeRecording> finish_table(RawTable& t, const std::string& path,
                                          const CsvReadOptions& opt, InterchangeRecording rec) {
  if (Status s = repair_missing(t, path, rec.warnings); !s) return s;
  rec.repaired_values = t.missing.size();
  convert_to_si(t, opt);
  if (opt.check_units)
    if (Status s = check_units(t, path, opt); !s) return s;
  // After the unit checks, which must still see a file in deg/s declared as rad/s.
  if (Status s = drop_implausible_rows(t, path, opt, rec.warnings, rec.rejected); !s) return s;
  const std::size_t before_gaps = rec.warnings.size();
  report_time_gaps(t, path, rec.warnings);
  rec.time_gaps = rec.warnings.size() - before_gaps;

  rec.samples.resize(t.rows);
  for (std::size_t r = 0; r < t.rows; ++r) {
    ImuPairSample& s = rec.samples[r];
    s.t = t.col[0][r];
    s.gyr_t = Vec3(t.col[1][r], t.col[2][r], t.col[3][r]);
    s.acc_t = Vec3(t.col[4][r], t.col[5][r], t.col[6][r]);
    s.gyr_s = Vec3(t.col[7][r], t.col[8][r], t.col[9][r]);
    s.acc_s = Vec3(t.col[10][r], t.col[11][r], t.col[12][r]);
  }
  rec.has_ref = t.has_ref;
  rec.ref_deg = t.has_ref ? std::move(t.ref)
                          : std::vector<double>(t.rows, std::numeric_limits<double>::quiet_NaN());
  rec.lines = std::move(t.line);
  return rec;
}


}  // namespace detail

Result<InterchangeRecording> read_interchange_csv(const std::string& file,
                                                  const CsvReadOptions& opt) {
  Result<std::string> text = load_file(file);
  const std::string path = file == "-" ? std::string("(stdin)") : file;  // name in messages
  if (!text) return text.status();
  if (text->empty()) return Status::parse(path + ": empty file (no header line)");

  if (Status s = check_column_map(opt.columns); !s) return Status::invalid(path + ": " + s.message());
  RawTable t;
  // ~100 bytes per row in practice: reserve once instead of growing 13 vectors repeatedly.
  const std::size_t guess = text->size() / 100 + 16;
  for (auto& c : t.col) c.reserve(guess);
  t.line.reserve(guess);

  InterchangeRecording rec;
  Parser parser(path, opt, rec.warnings);
  if (Status s = parser.parse(*text, t); !s) return s;
  rec.dropped_lines = parser.dropped();
  return finish_table(t, path, opt, std::move(rec));
}

const std::vector<std::string>& interchange_column_names() {
  static const std::vector<std::string> names(detail::kColumnNames.begin(),
                                              detail::kColumnNames.end());
  return names;
}

bool parse_gyro_unit(const std::string& text, GyroUnit& out) {
  if (text == "rad/s")
    out = GyroUnit::RadPerSec;
  else if (text == "deg/s")
    out = GyroUnit::DegPerSec;
  else
    return false;
  return true;
}

bool parse_time_unit(const std::string& text, TimeUnit& out) {
  if (text == "s")
    out = TimeUnit::Second;
  else if (text == "ms")
    out = TimeUnit::Millisecond;
  else if (text == "us" || text == "\xC2\xB5s")
    out = TimeUnit::Microsecond;
  else if (text == "ns")
    out = TimeUnit::Nanosecond;
  else
    return false;
  return true;
}

bool parse_delimiter(const std::string& text, char& out) {
  if (text == "auto")
    out = 0;
  else if (text == "," || text == ";" || text == "\t")
    out = text[0];
  else if (text == "tab")
    out = '\t';
  else
    return false;
  return true;
}

bool parse_decimal(const std::string& text, int& out) {
  if (text == "auto")
    out = -1;
  else if (text == ".")
    out = 0;
  else if (text == ",")
    out = 1;
  else
    return false;
  return true;
}

Result<std::vector<std::pair<std::string, std::string>>> parse_column_map(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string entry(trim(std::string_view(text).substr(start, end - start)));
    start = end + 1;
    if (entry.empty()) {
      if (end == text.size()) break;
      continue;
    }
    const std::size_t eq = entry.find('=');
    if (eq == std::string::npos)
      return Status::invalid("column map: '" + entry + "' is not OURS=THEIRS (e.g. t=Time)");
    out.emplace_back(std::string(trim(std::string_view(entry).substr(0, eq))),
                     std::string(trim(std::string_view(entry).substr(eq + 1))));
  }
  if (out.empty()) return Status::invalid("column map: empty (expected e.g. t=Time,gyr_t_x=GyrX)");
  if (Status s = check_column_map(out); !s) return s;
  return out;
}

bool parse_acc_unit(const std::string& text, AccUnit& out) {
  if (text == "m/s2" || text == "m/s^2")
    out = AccUnit::MeterPerSec2;
  else if (text == "g")
    out = AccUnit::G;
  else
    return false;
  return true;
}

}  // namespace jointflow::io
