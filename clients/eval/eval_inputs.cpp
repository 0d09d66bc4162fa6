// Input loading for jointflow-eval (see eval_inputs.hpp).
#include "eval_inputs.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "csv_table.hpp"

namespace jointflow::evaltool {
namespace {

Status missing_column(const CsvTable& t, const std::string& name) {
  std::string have;
  for (const auto& h : t.header) have += (have.empty() ? "" : ",") + h;
  return Status::data(t.path + ": no column '" + name + "' (columns: " + have + ")");
}

}  // namespace

Result<eval::Series> load_series(const std::string& path, const std::string& time_col,
                                 const std::string& value_col) {
  auto t = read_csv_table(path);
  if (!t) return t.status();
  if (!t->has(time_col)) return missing_column(*t, time_col);
  if (!t->has(value_col)) return missing_column(*t, value_col);
  eval::Series s{t->numbers(time_col), t->numbers(value_col)};
  for (std::size_t k = 1; k < s.t.size(); ++k) {
    if (s.t[k] < s.t[k - 1]) {
      return Status::data(path + ": line " + std::to_string(k + 2) + ": time '" + time_col +
                          "' goes backwards");
    }
  }
  return s;
}

Result<AngleInput> load_angles(const std::string& path, const ColumnNames& cols) {
  auto t = read_csv_table(path);
  if (!t) return t.status();
  if (!t->has(cols.time)) return missing_column(*t, cols.time);
  if (!t->has(cols.angle)) return missing_column(*t, cols.angle);
  AngleInput a;
  a.angle_deg = {t->numbers(cols.time), t->numbers(cols.angle)};
  for (std::size_t k = 1; k < a.angle_deg.t.size(); ++k)
    if (a.angle_deg.t[k] < a.angle_deg.t[k - 1])
      return Status::data(path + ": line " + std::to_string(k + 2) + ": time goes backwards");
  if (t->has(cols.version)) {
    const auto v = t->numbers(cols.version);
    for (std::size_t k = 1; k < v.size(); ++k)
      if (std::isfinite(v[k]) && std::isfinite(v[k - 1]) && v[k] != v[k - 1])
        a.version_change_t_s.push_back(a.angle_deg.t[k]);
  }
  return a;
}

Result<std::vector<ParamsRow>> load_params(const std::string& path) {
  auto t = read_csv_table(path);
  if (!t) return t.status();
  for (const char* need : {"t_end", "j_t_x", "j_t_y", "j_t_z", "j_s_x", "j_s_y", "j_s_z"})
    if (!t->has(need)) return missing_column(*t, need);
  auto col = [&](const char* name) {
    auto v = t->numbers(name);
    if (v.empty()) v.assign(t->rows.size(), std::nan(""));
    return v;
  };
  const auto idx = col("index"), tb = col("t_begin"), te = col("t_end");
  const auto jtx = col("j_t_x"), jty = col("j_t_y"), jtz = col("j_t_z");
  const auto jsx = col("j_s_x"), jsy = col("j_s_y"), jsz = col("j_s_z");
  const auto otx = col("o_t_x"), oty = col("o_t_y"), otz = col("o_t_z");
  const auto osx = col("o_s_x"), osy = col("o_s_y"), osz = col("o_s_z");
  const auto cj = col("cost_j"), co = col("cost_o"), ver = col("version");
  auto status = t->strings("status");
  auto kind = t->strings("kind");
  auto note = t->strings("note");
  std::vector<ParamsRow> rows;
  for (std::size_t k = 0; k < t->rows.size(); ++k) {
    ParamsRow r;
    r.index = idx[k];
    r.t_begin_s = tb[k];
    r.t_end_s = te[k];
    r.params.j_t = Vec3(jtx[k], jty[k], jtz[k]);
    r.params.j_s = Vec3(jsx[k], jsy[k], jsz[k]);
    // o is optional for the change metrics: absent o columns read as zero change.
    r.params.o_t = Vec3(otx[k], oty[k], otz[k]);
    r.params.o_s = Vec3(osx[k], osy[k], osz[k]);
    if (!r.params.o_t.allFinite()) r.params.o_t.setZero();
    if (!r.params.o_s.allFinite()) r.params.o_s.setZero();
    r.params_finite = r.params.j_t.allFinite() && r.params.j_s.allFinite() && r.params.j_t.norm() > 0 &&
                      r.params.j_s.norm() > 0;
    r.cost_j = cj[k];
    r.cost_o = co[k];
    r.status = k < status.size() ? status[k] : "";
    r.kind = k < kind.size() ? kind[k] : "";
    r.version = ver[k];
    r.note = k < note.size() ? note[k] : "";
    rows.push_back(r);
  }
  return rows;
}

std::vector<eval::TimedParams> distinct_param_sets(const std::vector<ParamsRow>& rows) {
  std::vector<eval::TimedParams> out;
  double last_version = std::nan("");
  for (const auto& r : rows) {
    if (!r.params_finite) continue;
    if (std::isfinite(r.version) && r.version == last_version) continue;
    last_version = r.version;
    out.push_back({r.t_end_s, r.params});
  }
  return out;
}

bool parse_number_list(const std::string& s, std::vector<double>& out) {
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0') return false;
    out.push_back(v);
  }
  return true;
}

}  // namespace jointflow::evaltool
