#pragma once
// The column layout of the interchange CSV and the mapping from a file's header to it.
// Columns are found by name so files with reordered or extra columns (e.g. exported with
// timestamps or temperatures) read without editing.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/status.hpp"

namespace jointflow::io::detail {

// Required columns in canonical (writer) order. Index 0 is time; 1..12 are sensor channels.
inline constexpr std::size_t kRequiredColumns = 13;
inline constexpr std::array<std::string_view, kRequiredColumns> kColumnNames = {
    "t",       "gyr_t_x", "gyr_t_y", "gyr_t_z", "acc_t_x", "acc_t_y", "acc_t_z",
    "gyr_s_x", "gyr_s_y", "gyr_s_z", "acc_s_x", "acc_s_y", "acc_s_z"};
inline constexpr std::string_view kRefColumn = "ref_deg";
inline constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);

struct ColumnMap {
  std::array<std::size_t, kRequiredColumns> field{};  // field position of each required column
  std::size_t ref = kNoColumn;                        // field position of ref_deg, if present
  std::size_t field_count = 0;                        // fields per data line (= header fields)
  std::vector<std::string> header;                    // trimmed header names, for messages
  std::array<std::string, kRequiredColumns> name;     // the file's name of each required column
};

// The header name to look for, for each of our columns (kColumnNames then ref_deg), after a
// column map (CsvReadOptions::columns, already checked by check_column_map).
struct WantedNames {
  std::array<std::string, kRequiredColumns> required;
  std::string ref;
  std::array<bool, kRequiredColumns + 1> mapped{};  // named by the map (for messages)
};
WantedNames wanted_names(const std::vector<std::pair<std::string, std::string>>& columns);

// Refuses a map entry naming a column that is not ours, or one of ours twice.
Status check_column_map(const std::vector<std::pair<std::string, std::string>>& columns);

// Maps header fields (already split and trimmed) to the layout. Errors list every missing
// required column (with the names the file does have and how to map them, in the program's
// spelling of the options) and name duplicates, prefixed with `where` ("file:line").
Status map_header(const std::vector<std::string_view>& fields, const std::string& where,
                  const WantedNames& wanted, const OptionNames& names, char delimiter,
                  ColumnMap& out);

// pattern with its "%s" replaced by value ("--acc-unit %s", "g" -> "--acc-unit g").
std::string fill(const std::string& pattern, const std::string& value);

}  // namespace jointflow::io::detail
