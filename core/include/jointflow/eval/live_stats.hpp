#pragma once
// Live statistics of one joint's angle stream, as jointflow-monitor shows them: the latest angle
// and its rate, the parameter version and status, the age of the data, the message rate and the
// latency. DDS-free (the monitor feeds it from DDS samples; tests feed it directly), STL only.
// All clocks are CLOCK_MONOTONIC nanoseconds of one host, as the services stamp their messages.
#include <cstdint>
#include <deque>
#include <limits>
#include <string>

namespace jointflow::eval {

struct LiveSnapshot {
  bool has_angle = false;
  double angle_deg = std::numeric_limits<double>::quiet_NaN();    // deg, latest angle
  double rate_deg_s = std::numeric_limits<double>::quiet_NaN();   // deg/s, over the last rate_span_s of source time
  double source_time_s = std::numeric_limits<double>::quiet_NaN();  // s, source time of the latest angle
  std::uint64_t angle_params_version = 0;  // version the latest angle was computed with
  int angle_status = -1;                   // AngleStatus value of the latest angle, -1 = none
  bool has_params = false;
  std::uint64_t params_version = 0;        // latest parameter message
  int fit_status = -1;                     // FitStatus value of the latest parameter message
  double age_s = std::numeric_limits<double>::quiet_NaN();        // s, now - receive time of the latest angle
  double params_age_s = std::numeric_limits<double>::quiet_NaN(); // s, now - receive time of the latest params
  double msg_rate_hz = 0.0;                // angle messages received per second, last window_s
  double latency_ms = std::numeric_limits<double>::quiet_NaN();   // ms, mean receive - fusion publish, last window_s
  double e2e_latency_ms = std::numeric_limits<double>::quiet_NaN();  // ms, mean receive - gateway publish, last window_s
  double max_e2e_latency_ms = std::numeric_limits<double>::quiet_NaN();  // ms, max of the same
  std::uint64_t angles_total = 0;          // angle messages since start
  std::uint64_t params_total = 0;          // parameter messages since start
};

class LiveJointStats {
 public:
  // window_s: span (s of receive time) for rate and latency; rate_span_s: source-time span for
  // the angle rate (short, so the rate follows the motion).
  explicit LiveJointStats(double window_s = 1.0, double rate_span_s = 0.05);

  // One angle message. Stamps <= 0 mean "not stamped" and are left out of the latency.
  void on_angle(std::int64_t recv_ns, double source_time_s, double angle_rad, std::uint64_t params_version,
                int angle_status, std::int64_t source_publish_ns, std::int64_t publish_ns);
  void on_params(std::int64_t recv_ns, std::uint64_t version, int fit_status);
  LiveSnapshot snapshot(std::int64_t now_ns) const;

 private:
  struct Entry {
    std::int64_t recv_ns;
    double source_time_s;
    double angle_deg;
    double latency_ms;      // NaN when not stamped
    double e2e_latency_ms;  // NaN when not stamped
  };
  void expire(std::int64_t now_ns) const;
  double window_s_, rate_span_s_;
  mutable std::deque<Entry> recent_;  // receive time within window_s of the newest/now
  LiveSnapshot last_;
  std::int64_t last_angle_recv_ns_ = 0, last_params_recv_ns_ = 0;
};

// A latency of seconds is not a slow pipeline but an old stamp: a replay publishes the
// recorded publish times unless told to restamp them. Returns the line the monitor shows under
// its table when any joint's latency exceeds kStaleLatencyMs; "" otherwise.
inline constexpr double kStaleLatencyMs = 5000.0;  // ms; live latencies are well under 100 ms
std::string stale_latency_hint(double max_latency_ms);

}  // namespace jointflow::eval
