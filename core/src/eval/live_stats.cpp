// Live per-joint statistics for the monitor (see live_stats.hpp).
#include "jointflow/eval/live_stats.hpp"

#include <algorithm>
#include <cmath>

namespace jointflow::eval {
namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// Nanosecond differences to seconds / milliseconds (differences are small enough to be exact).
double ns_to_s(std::int64_t d) { return static_cast<double>(d) * 1e-9; }
double ns_to_ms(std::int64_t d) { return static_cast<double>(d) * 1e-6; }
}  // namespace

LiveJointStats::LiveJointStats(double window_s, double rate_span_s) : window_s_(window_s), rate_span_s_(rate_span_s) {}

void LiveJointStats::expire(std::int64_t now_ns) const {
  const auto span = static_cast<std::int64_t>(window_s_ * 1e9);
  while (!recent_.empty() && recent_.front().recv_ns <= now_ns - span) recent_.pop_front();
}

void LiveJointStats::on_angle(std::int64_t recv_ns, double source_time_s, double angle_rad,
                              std::uint64_t params_version, int angle_status, std::int64_t source_publish_ns,
                              std::int64_t publish_ns) {
  Entry e{recv_ns, source_time_s, angle_rad * kRadToDeg,
          publish_ns > 0 ? ns_to_ms(recv_ns - publish_ns) : kNan,
          source_publish_ns > 0 ? ns_to_ms(recv_ns - source_publish_ns) : kNan};
  recent_.push_back(e);
  expire(recv_ns);
  last_.has_angle = true;
  last_.angle_deg = e.angle_deg;
  last_.source_time_s = source_time_s;
  last_.angle_params_version = params_version;
  last_.angle_status = angle_status;
  ++last_.angles_total;
  last_angle_recv_ns_ = recv_ns;
}

void LiveJointStats::on_params(std::int64_t recv_ns, std::uint64_t version, int fit_status) {
  last_.has_params = true;
  last_.params_version = version;
  last_.fit_status = fit_status;
  ++last_.params_total;
  last_params_recv_ns_ = recv_ns;
}

LiveSnapshot LiveJointStats::snapshot(std::int64_t now_ns) const {
  expire(now_ns);
  LiveSnapshot s = last_;
  if (s.has_angle) s.age_s = ns_to_s(now_ns - last_angle_recv_ns_);
  if (s.has_params) s.params_age_s = ns_to_s(now_ns - last_params_recv_ns_);
  s.msg_rate_hz = static_cast<double>(recent_.size()) / window_s_;
  double lat = 0, e2e = 0, e2e_max = kNan;
  std::size_t nl = 0, ne = 0;
  for (const auto& e : recent_) {
    if (std::isfinite(e.latency_ms)) {
      lat += e.latency_ms;
      ++nl;
    }
    if (std::isfinite(e.e2e_latency_ms)) {
      e2e += e.e2e_latency_ms;
      ++ne;
      e2e_max = std::isfinite(e2e_max) ? std::max(e2e_max, e.e2e_latency_ms) : e.e2e_latency_ms;
    }
  }
  s.latency_ms = nl ? lat / static_cast<double>(nl) : kNan;
  s.e2e_latency_ms = ne ? e2e / static_cast<double>(ne) : kNan;
  s.max_e2e_latency_ms = e2e_max;
  // Angle rate: newest finite angle against the oldest finite one within rate_span_s of source time.
  s.rate_deg_s = kNan;
  for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) {
    if (!std::isfinite(it->angle_deg)) continue;
    const Entry& newest = *it;
    const Entry* oldest = nullptr;
    for (auto jt = it; jt != recent_.rend(); ++jt) {
      if (newest.source_time_s - jt->source_time_s > rate_span_s_ + 1e-12) break;
      if (std::isfinite(jt->angle_deg)) oldest = &*jt;
    }
    if (oldest && newest.source_time_s > oldest->source_time_s)
      s.rate_deg_s = (newest.angle_deg - oldest->angle_deg) / (newest.source_time_s - oldest->source_time_s);
    break;
  }
  return s;
}

std::string stale_latency_hint(double max_latency_ms) {
  if (!(max_latency_ms > kStaleLatencyMs)) return "";
  return "lat_ms/e2e_ms of seconds: these angles carry old publish times (a replay of a recording "
         "publishes the recorded ones); replay with jointflow-replay --restamp to measure latency, "
         "otherwise ignore lat_ms/e2e_ms";
}

}  // namespace jointflow::eval
