#include "csv_tokenizer.hpp"

namespace jointflow::io::detail {

LineCursor::LineCursor(std::string_view text) : text_(text) {
  // A BOM written by some spreadsheet exports would otherwise glue itself to the first column name.
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text_.substr(0, kBom.size()) == kBom) pos_ = kBom.size();
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', pos_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(pos_, stop - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  unterminated_ = end == std::string_view::npos;
  pos_ = unterminated_ ? text_.size() : end + 1;
  ++line_no_;
  return true;
}

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim(std::string_view s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

void split_fields(std::string_view line, std::vector<std::string_view>& out, char delimiter) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(delimiter, start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

char detect_delimiter(std::string_view header_line) {
  std::size_t n_comma = 0, n_semi = 0, n_tab = 0;
  for (char c : header_line) {
    n_comma += c == ',';
    n_semi += c == ';';
    n_tab += c == '\t';
  }
  if (n_semi > n_comma && n_semi >= n_tab) return ';';
  if (n_tab > n_comma && n_tab > n_semi) return '\t';
  return ',';
}

}  // namespace jointflow::io::detail
