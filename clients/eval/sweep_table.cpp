// CSV form of the sweep cells (see sweep_table.hpp).
#include "sweep_table.hpp"

#include <cmath>
#include <cstdio>

#include "csv_table.hpp"

namespace jointflow::evaltool {
namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return o + "\"";
}
}  // namespace

std::string sweep_csv(const std::vector<SweepCell>& cells) {
  std::string o = "window,order,cost_j_rad_s,cost_o_m_s2,pearson_r,rmse_deg,offset_deg,sign,windows,fitted,runtime_s,error\n";
  for (const auto& c : cells) {
    o += std::to_string(c.window) + "," + std::to_string(c.order) + "," + num(c.cost_j_rad_s) + "," +
         num(c.cost_o_m_s2) + "," + num(c.pearson_r) + "," + num(c.rmse_deg) + "," + num(c.offset_deg) + "," +
         std::to_string(c.sign) + "," + std::to_string(c.windows) + "," + std::to_string(c.fitted) + "," +
         num(c.runtime_s) + "," + quoted(c.error) + "\n";
  }
  return o;
}

Result<std::vector<SweepCell>> load_sweep_csv(const std::string& path) {
  auto t = read_csv_table(path);
  if (!t) return t.status();
  for (const char* need : {"window", "order"})
    if (!t->has(need)) return Status::data(path + ": no column '" + need + "' (not a sweep CSV?)");
  auto col = [&](const char* name) {
    auto v = t->numbers(name);
    if (v.empty()) v.assign(t->rows.size(), std::nan(""));
    return v;
  };
  const auto w = col("window"), o = col("order"), cj = col("cost_j_rad_s"), co = col("cost_o_m_s2");
  const auto r = col("pearson_r"), e = col("rmse_deg"), off = col("offset_deg"), sg = col("sign");
  const auto nw = col("windows"), nf = col("fitted"), rt = col("runtime_s");
  const auto err = t->strings("error");
  std::vector<SweepCell> cells;
  for (std::size_t k = 0; k < t->rows.size(); ++k) {
    if (!std::isfinite(w[k]) || !std::isfinite(o[k])) return Status::data(path + ": line " + std::to_string(k + 2) + ": window/order missing");
    SweepCell c;
    c.window = static_cast<int>(w[k]);
    c.order = static_cast<int>(o[k]);
    c.cost_j_rad_s = cj[k];
    c.cost_o_m_s2 = co[k];
    c.pearson_r = r[k];
    c.rmse_deg = e[k];
    c.offset_deg = off[k];
    c.sign = std::isfinite(sg[k]) && sg[k] < 0 ? -1 : 1;
    c.windows = std::isfinite(nw[k]) ? static_cast<std::size_t>(nw[k]) : 0;
    c.fitted = std::isfinite(nf[k]) ? static_cast<std::size_t>(nf[k]) : 0;
    c.runtime_s = rt[k];
    c.error = k < err.size() ? err[k] : "";
    cells.push_back(c);
  }
  return cells;
}

}  // namespace jointflow::evaltool
