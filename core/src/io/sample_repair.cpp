#include "sample_repair.hpp"

#include <algorithm>
#include <utility>

namespace jointflow::io::detail {

namespace {

// One run of consecutive missing rows in one column: entries [begin, end) of the sorted list.
struct Run {
  std::size_t begin = 0;
  std::size_t end = 0;
};

}  // namespace

Status repair_missing(RawTable& t, const std::string& path, std::vector<std::string>& warnings) {
  if (t.missing.empty()) return Status::ok();
  // Group by column, rows ascending, so that consecutive rows of one column form a run.
  std::vector<MissingValue> m = t.missing;
  std::stable_sort(m.begin(), m.end(), [](const MissingValue& a, const MissingValue& b) {
    return a.column != b.column ? a.column < b.column : a.row < b.row;
  });
  const std::vector<double>& time = t.col[0];
  // Messages are collected per row and emitted in file order, as a user reads the file.
  std::vector<std::pair<std::size_t, std::string>> msgs;
  std::size_t i = 0;
  while (i < m.size()) {
    Run run{i, i + 1};
    while (run.end < m.size() && m[run.end].column == m[i].column &&
           m[run.end].row == m[run.end - 1].row + 1)
      ++run.end;
    const std::size_t c = m[i].column;
    const std::string field = "field '" + t.name[c] + "'";
    const std::size_t first = m[run.begin].row;
    const std::size_t last = m[run.end - 1].row;
    const std::size_t len = run.end - run.begin;
    if (len > kMaxRepairRun)
      return Status::data(where_range(path, t.line[first], t.line[last]) + ": " + field + ": " +
                          std::to_string(len) +
                          " consecutive missing values (empty/NaN/Inf); at most " +
                          std::to_string(kMaxRepairRun) + " in a row can be repaired");
    std::vector<double>& v = t.col[c];
    const bool has_left = first > 0;
    const bool has_right = last + 1 < t.rows;
    if (!has_left && !has_right)
      return Status::data(where(path, t.line[first]) + ": " + field +
                          ": no valid value in the whole column, nothing to repair from");
    for (std::size_t k = run.begin; k < run.end; ++k) {
      const std::size_t r = m[k].row;
      std::string how;
      if (has_left && has_right) {
        const std::size_t a = first - 1;
        const std::size_t b = last + 1;
        // Interpolate in time rather than by index, so a repair next to a time gap stays on the
        // straight line between the real neighbouring readings.
        const double w = (time[r] - time[a]) / (time[b] - time[a]);
        v[r] = v[a] + w * (v[b] - v[a]);
        how = "linear interpolation between lines " + std::to_string(t.line[a]) + " and " +
              std::to_string(t.line[b]);
      } else {
        // At the first or last row there is only one neighbour: hold its value.
        const std::size_t n = has_left ? first - 1 : last + 1;
        v[r] = v[n];
        how = "holding the value of line " + std::to_string(t.line[n]) +
              (has_left ? " (end of file)" : " (start of file)");
      }
      const std::string what = m[k].text.empty() ? "empty value" : "'" + m[k].text + "'";
      msgs.emplace_back(r, where(path, t.line[r]) + ": " + field + ": " + what + " repaired by " +
                               how + " -> " + num(v[r]));
    }
    i = run.end;
  }
  std::stable_sort(msgs.begin(), msgs.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& msg : msgs) warnings.push_back(std::move(msg.second));
  return Status::ok();
}

}  // namespace jointflow::io::detail
