#include "interchange_columns.hpp"

#include "csv_tokenizer.hpp"
#include "number_parse.hpp"

namespace jointflow::io::detail {

// Header names may come quoted from spreadsheet exports ("t","gyr_t_x",...).
static std::string_view unquote(std::string_view s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return trim(s.substr(1, s.size() - 2));
  return s;
}

Status map_header(const std::vector<std::string_view>& fields, const std::string& where,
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
      if (name == kColumnNames[c]) slot = &out.field[c];
    if (name == kRefColumn) slot = &out.ref;
    if (slot == nullptr) continue;  // extra column: ignored by design
    if (*slot != kNoColumn)
      return Status::parse(where + ": column '" + std::string(name) +
                           "' appears twice in the header (fields " + std::to_string(*slot + 1) +
                           " and " + std::to_string(i + 1) + ")");
    *slot = i;
  }
  std::string missing;
  for (std::size_t c = 0; c < kRequiredColumns; ++c) {
    if (out.field[c] != kNoColumn) continue;
    if (!missing.empty()) missing += ", ";
    missing += kColumnNames[c];
  }
  if (!missing.empty()) {
    // A file written without a header has numbers on line 1: say so rather than only listing
    // thirteen missing names.
    std::size_t numeric = 0;
    for (std::string_view f : fields)
      if (parse_field(f).kind == FieldKind::Number) ++numeric;
    const std::string hint = numeric * 2 > fields.size()
                                 ? " (the first line looks like data: is the header missing?)"
                                 : "";
    return Status::parse(where + ": missing required column(s): " + missing + hint +
                         " (expected header t,gyr_t_x,gyr_t_y,gyr_t_z,acc_t_x,acc_t_y,acc_t_z,"
                         "gyr_s_x,gyr_s_y,gyr_s_z,acc_s_x,acc_s_y,acc_s_z[,ref_deg])");
  }
  return Status::ok();
}

}  // namespace jointflow::io::detail
