// read_sensor_pair: one file per sensor -> pairs by time -> the interchange reader's checks.
// The join policy is documented in jointflow/io/sensor_files.hpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "jointflow/io/sensor_files.hpp"
#include "raw_table.hpp"
#include "xsens_dot.hpp"

namespace jointflow::io {

namespace {

using namespace detail;

std::string base_name(const std::string& p) {
  const std::size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

std::uint64_t median_step_us(const std::vector<std::uint64_t>& t) {
  if (t.size() < 2) return 0;
  std::vector<std::uint64_t> d(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

}  // namespace

bool parse_sensor_vendor(const std::string& text, SensorVendor& out) {
  if (text != "xsens-dot") return false;
  out = SensorVendor::XsensDot;
  return true;
}

std::string JoinStats::describe() const {
  return "joined " + std::to_string(pairs) + " pairs from " + std::to_string(rows_t) + " thigh and " +
         std::to_string(rows_s) + " shank rows; lost packets (PacketCounter gaps) thigh " +
         std::to_string(lost_packets_t) + ", shank " + std::to_string(lost_packets_s) +
         "; outside the common span thigh " + std::to_string(outside_t) + ", shank " +
         std::to_string(outside_s) + "; without a partner thigh " + std::to_string(unmatched_t) +
         ", shank " + std::to_string(unmatched_s) + "; shank starts " +
         std::to_string(start_offset_s) + " s after the thigh";
}

Result<JoinedRecording> read_sensor_pair(const std::string& thigh_path, const std::string& shank_path,
                                         SensorVendor /*vendor: only xsens-dot so far*/,
                                         const CsvReadOptions& opt) {
  auto th = read_xsens_dot(thigh_path, opt.repair);
  if (!th) return th.status();
  auto sh = read_xsens_dot(shank_path, opt.repair);
  if (!sh) return sh.status();
  JoinedRecording out;
  JoinStats& st = out.stats;
  st.rows_t = th->t_us.size();
  st.rows_s = sh->t_us.size();
  st.lost_packets_t = th->lost_packets;
  st.lost_packets_s = sh->lost_packets;
  st.time_wraps_t = th->time_wraps;
  st.time_wraps_s = sh->time_wraps;
  st.start_offset_s = (static_cast<double>(sh->t_us.front()) - static_cast<double>(th->t_us.front())) / 1e6;

  const std::uint64_t period = median_step_us(th->t_us);
  if (period == 0) return Status::data(thigh_path + ": fewer than two rows, nothing to join");
  const std::uint64_t tol = period / 2;  // us: a partner is at most half a period away
  const std::uint64_t lo = std::max(th->t_us.front(), sh->t_us.front());
  const std::uint64_t hi = std::min(th->t_us.back(), sh->t_us.back());
  if (lo > hi + tol)
    return Status::data(thigh_path + " and " + shank_path +
                        ": the recordings do not overlap in time (SampleTimeFine); were the sensors "
                        "synchronised before recording?");
  auto inside = [&](std::uint64_t t) { return t + tol >= lo && t <= hi + tol; };

  RawTable tab;
  const std::string tb = base_name(thigh_path), sb = base_name(shank_path);
  tab.name[0] = tb + ":SampleTimeFine";
  for (std::size_t c = 0; c < 6; ++c) {
    // Interchange column order: gyr_t, acc_t, gyr_s, acc_s; the series hold Gyr then Acc.
    tab.name[1 + c] = tb + ":" + th->names[c];
    tab.name[7 + c] = sb + ":" + sh->names[c];
  }
  std::vector<bool> s_used(sh->t_us.size(), false);
  std::size_t j = 0;
  std::uint64_t t0 = 0;
  for (std::size_t i = 0; i < th->t_us.size(); ++i) {
    const std::uint64_t t = th->t_us[i];
    if (!inside(t)) {
      ++st.outside_t;
      continue;
    }
    while (j < sh->t_us.size() && sh->t_us[j] + tol < t) ++j;
    if (j >= sh->t_us.size() || sh->t_us[j] > t + tol) {
      ++st.unmatched_t;
      continue;
    }
    if (tab.rows == 0) t0 = t;
    s_used[j] = true;
    // Exact: an integer count of microseconds divided by a power of ten.
    tab.col[0].push_back(static_cast<double>(t - t0) / 1e6);
    for (std::size_t c = 0; c < 6; ++c) {
      tab.col[1 + c].push_back(th->v[c][i]);
      tab.col[7 + c].push_back(sh->v[c][j]);
    }
    tab.line.push_back(th->line[i]);
    ++tab.rows;
    ++j;
  }
  for (std::size_t k = 0; k < sh->t_us.size(); ++k) {
    if (s_used[k]) continue;
    if (inside(sh->t_us[k]))
      ++st.unmatched_s;
    else
      ++st.outside_s;
  }
  st.pairs = tab.rows;
  if (tab.rows == 0)
    return Status::data(thigh_path + " and " + shank_path + ": no sample of one has a partner within " +
                        std::to_string(tol) + " us in the other");
  for (std::size_t r = 0; r < tab.rows; ++r)
    for (std::size_t c = 1; c < kRequiredColumns; ++c)
      if (std::isnan(tab.col[c][r])) tab.missing.push_back({r, c, "nan"});
  tab.ref.clear();
  tab.has_ref = false;

  CsvReadOptions o = opt;
  o.gyro_unit = GyroUnit::DegPerSec;  // the DOT's units
  o.acc_unit = AccUnit::MeterPerSec2;
  o.time_unit = TimeUnit::Second;
  o.columns.clear();
  InterchangeRecording rec;
  rec.dropped_lines = th->dropped_lines + sh->dropped_lines;
  auto done = finish_table(tab, tb + "+" + sb + " (lines of " + tb + ")", o, std::move(rec));
  if (!done) return done.status();
  out.rec = std::move(*done);
  return out;
}

}  // namespace jointflow::io
