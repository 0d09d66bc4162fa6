#pragma once
// Splitting a whole CSV file held in memory into lines and comma-separated fields, without
// copying: every piece is a std::string_view into the caller's buffer. The interchange layout
// has no quoting (all fields are numbers), so a plain split on the delimiter is exact.
#include <cstddef>
#include <string_view>
#include <vector>

namespace jointflow::io::detail {

// Walks the lines of a buffer, counting physical line numbers (1-based) so that every error can
// name the line a user sees in an editor. Accepts LF and CRLF endings and a leading UTF-8 BOM.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text);
  // Next line without its terminator; false at the end of the buffer.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_no_; }  // of the line last returned
  // The line last returned was the end of the buffer without a line terminator: the typical
  // trace of a recording cut off while it was being written.
  bool unterminated() const { return unterminated_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_no_ = 0;
  bool unterminated_ = false;
};

// Removes spaces, tabs and CR/LF at both ends.
std::string_view trim(std::string_view s);

// True when the line holds nothing but whitespace (such lines are skipped, not errors).
bool is_blank(std::string_view s);

// Splits on `delimiter` into trimmed fields; `out` is cleared first and reused to avoid
// allocations.
void split_fields(std::string_view line, std::vector<std::string_view>& out, char delimiter = ',');

// The delimiter of a header line: whichever of ',', ';' and tab it holds most of (ties and none:
// ','). A header of names holds no other punctuation of these kinds, so this is reliable.
char detect_delimiter(std::string_view header_line);

}  // namespace jointflow::io::detail
