#pragma once
// The parsed contents of an interchange CSV before repair and unit conversion: one vector per
// column (column-major keeps the repair and unit passes simple loops), plus where each row came
// from so later passes can still name file lines in their messages.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "interchange_columns.hpp"
#include "jointflow/io/interchange_csv.hpp"

namespace jointflow::io::detail {

// A sensor value that was empty, NaN or Inf, awaiting the recovery policy.
struct MissingValue {
  std::size_t row = 0;
  std::size_t column = 0;  // index into kColumnNames (1..12)
  std::string text;        // as written in the file, for the warning
};

struct RawTable {
  std::size_t rows = 0;
  std::array<std::vector<double>, kRequiredColumns> col;  // col[0] is t
  std::vector<double> ref;                                // NaN where absent
  bool has_ref = false;
  std::vector<std::size_t> line;      // physical line number of each row
  std::vector<MissingValue> missing;  // in file order
  std::array<std::string, kRequiredColumns> name;  // the file's name of each column, for messages
};

// The steps after parsing, common to every input layout: repair of missing values, conversion
// to SI, unit checks, dropping implausible rows, gap warnings, and the samples. `rec` may already
// hold warnings and counts of the parsing step.
Result<InterchangeRecording> finish_table(RawTable& t, const std::string& path,
                                          const CsvReadOptions& opt, InterchangeRecording rec);

// "path:line" / "path:lines a-b", the prefix of every message about rows.
std::string where(const std::string& path, std::size_t line);
std::string where_range(const std::string& path, std::size_t first_line, std::size_t last_line);

// Shortest round-trip text of a double, for messages.
std::string num(double v);

}  // namespace jointflow::io::detail
