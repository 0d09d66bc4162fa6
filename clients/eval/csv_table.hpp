#pragma once
// A numeric CSV table read by header name: the eval tool reads angle files, reference files and
// params-out files whose column order belongs to other tools, so columns are looked up by name.
// Empty fields and unparsable numbers become NaN; text columns are kept as strings too.
#include <map>
#include <string>
#include <vector>

#include "jointflow/status.hpp"

namespace jointflow::evaltool {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // raw fields, trimmed

  // Index of a column by exact (trimmed) name, or -1.
  int column(const std::string& name) const;
  // The column as numbers (NaN where empty or not a number). Empty vector if absent.
  std::vector<double> numbers(const std::string& name) const;
  std::vector<std::string> strings(const std::string& name) const;
  bool has(const std::string& name) const { return column(name) >= 0; }
};

// Reads a comma-separated file with one header line. Lines starting with '#' and blank lines are
// skipped. Quoted fields ("a,b") are supported for text columns such as params-out `note`.
Result<CsvTable> read_csv_table(const std::string& path);

}  // namespace jointflow::evaltool
