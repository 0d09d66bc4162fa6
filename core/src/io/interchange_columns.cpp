#include "interchange_columns.hpp"

#include "csv_tokenizer.hpp"
#include "number_parse.hpp"

namespace jointflow::io::detail {

// Header names may come quoted from spreadsheet exports ("t","gyr_t_x",...).
static std::string_view unquote(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return trim(s.substr(1, s.size() - 2));
  return s;
}

std::string fill(const std::string& pattern, const std::string& value) {
  const std::size_t at = pattern.find("%s");
  if (at == std::string::npos) return pattern;
  return pattern.substr(0, at) + value + pattern.substr(at + 2);
}

// Index into kColumnNames, kRequiredColumns for ref_deg, kNoColumn for anything else.
static std::size_t our_column(std::string_view name) {
  for (std::size_t c = 0; c < kRequiredColumns; ++c)
    if (name == kColumnNames[c]) return c;
  if (name == kRefColumn) return kRequiredColumns;
  return kNoColumn;
}

Status check_column_map(const std::vector<std::pair<std::string, std::string>>& columns) {
  std::array<bool, kRequiredColumns + 1> seen{};
  for (const auto& [ours, theirs] : columns) {
    const std::size_t c = our_column(ours);
    if (c == kNoColumn)
      return Status::invalid("column map: '" + ours +
                             "' is not one of our columns (t, gyr_t_x..z, acc_t_x..z, gyr_s_x..z, "
                             "acc_s_x..z, ref_deg)");
    if (theirs.empty()) return Status::invalid("column map: '" + ours + "=' names no column of the file");
    if (seen[c]) return Status::invalid("column map: '" + ours + "' is mapped twice");
    seen[c] = true;
  }
  return Status::ok();
}

WantedNames wanted_names(const std::vector<std::pair<std::string, std::string>>& columns) {
  WantedNames w;
  for (std::size_t c = 0; c < kRequiredColumns; ++c) w.required[c] = std::string(kColumnNames[c]);
  w.ref = std::string(kRefColumn);
  for (const auto& [ours, theirs] : columns) {
    const std::size_t c = our_column(ours);
    if (c == kNoColumn) continue;  // refused by check_column_map before
    if (c == kRequiredColumns)
      w.ref = theirs;
    else
      w.required[c] = theirs;
    w.mapped[c] = true;
  }
  return w;
}

Status map_header(const std::vector<std::string_view>& fields, const std::string& where,
                  const WantedNames& wanted, const OptionNames& names, char delimiter,
                  ColumnMap& out) {
  out = ColumnMap{};
  out.field.fill(kNoColumn);
  out.field_count = fields.size();
  out.header.reserve(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string_view name = unquote(fields[i]);
    out.header.emplace_back(name);
    std::size_t* slot = nullptr;
    for (std::size_t c = 0; c < kRequiredColumns; ++c)
      if (name == wanted.required[c]) slot = &out.field[c];
    if (name == wanted.ref) slot = &out.ref;
    if (slot == nullptr) continue;  // extra column: ignored by design
    if (*slot != kNoColumn)
      return Status::parse(where + ": column '" + std::string(name) +
                           "' appears twice in the header (fields " + std::to_string(*slot + 1) +
                           " and " + std::to_string(i + 1) + ")");
    *slot = i;
  }
  std::string missing;
  bool any_mapped_missing = false;
  for (std::size_t c = 0; c < kRequiredColumns; ++c) {
    if (out.field[c] != kNoColumn) {
      out.name[c] = out.header[out.field[c]];
      continue;
    }
    if (!missing.empty()) missing += ", ";
    missing += kColumnNames[c];
    if (wanted.mapped[c]) {
      missing += " (mapped to '" + wanted.required[c] + "', not in the header)";
      any_mapped_missing = true;
    }
  }
  if (!missing.empty()) {
    // A file written without a header has numbers on line 1: say so rather than only listing
    // thirteen missing names.
    std::size_t numeric = 0;
    for (std::string_view f : fields)
      if (parse_field(f).kind == FieldKind::Number) ++numeric;
    std::string hint;
    if (numeric * 2 > fields.size()) {
      hint = " (the first line looks like data: is the header missing?)";
    } else {
      std::string found;
      constexpr std::size_t kShown = 24;
      for (std::size_t i = 0; i < out.header.size() && i < kShown; ++i)
        found += (i ? ", " : "") + ("'" + out.header[i] + "'");
      if (out.header.size() > kShown) found += ", ...";
      const char* sep = delimiter == '\t' ? "tab" : delimiter == ';' ? "';'" : "','";
      hint = ". The header has " + std::to_string(fields.size()) + " column(s) separated by " + sep +
             ": " + found + ".";
      if (fields.size() == 1)
        hint += " Only one column: if the file uses another separator, pass " +
                fill(names.delimiter, ";") +
                " (or tab).";
      if (!any_mapped_missing)
        hint += " If the columns have other names, name them: " +
                fill(names.columns, "t=Time,gyr_t_x=GyrX_thigh,...") +
                " (our names: t, gyr_t_x..z, acc_t_x..z, gyr_s_x..z, acc_s_x..z, optional ref_deg)";
    }
    return Status::parse(where + ": missing required column(s): " + missing + hint +
                         (numeric * 2 > fields.size()
                              ? " (expected header t,gyr_t_x,gyr_t_y,gyr_t_z,acc_t_x,acc_t_y,acc_t_z,"
                                "gyr_s_x,gyr_s_y,gyr_s_z,acc_s_x,acc_s_y,acc_s_z[,ref_deg])"
                              : ""));
  }
  return Status::ok();
}

}  // namespace jointflow::io::detail
