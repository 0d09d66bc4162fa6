#include "sensor_stream.hpp"

#include <cmath>

namespace jointflow::gateway {

bool SensorStream::near(std::int64_t a_ns, double a_s, std::int64_t b_ns, double b_s) const {
  // In double: the difference of two hostile int64 values may overflow int64.
  const double d_ns = std::fabs(static_cast<double>(a_ns) - static_cast<double>(b_ns)) * 1e-9;
  return d_ns <= p_.max_clock_step_s && std::fabs(a_s - b_s) <= p_.max_clock_step_s;
}

StreamVerdict SensorStream::check(std::uint64_t seq, std::int64_t ts, double time_s, const double* g,
                                  bool gv, const double* a, bool av, std::uint64_t datagram) {
  if (!std::isfinite(time_s)) {
    ++counts_.bad_time;
    return StreamVerdict::BadTime;
  }
  // A reading flagged missing is not used downstream; only what is used must be plausible.
  const Vec3 gyr = gv ? Vec3(g[0], g[1], g[2]) : Vec3::Zero();
  const Vec3 acc = av ? Vec3(a[0], a[1], a[2]) : Vec3::Zero();
  RejectReason why{};
  if (!check_reading(gyr, acc, p_.limits, why)) {
    ++counts_.implausible;
    return StreamVerdict::Implausible;
  }
  if (have_ && !near(ts, time_s, last_ns_, last_s_)) {
    // Off the clock. Does it continue a candidate new clock?
    const bool continues = cand_ && ts > cand_last_ns_ && near(ts, time_s, cand_last_ns_, cand_last_s_);
    if (!continues) {
      cand_ = true;
      cand_first_ns_ = ts;
      cand_datagrams_ = 0;
      cand_datagram_ = datagram - 1;  // counted just below
    }
    if (datagram != cand_datagram_) {
      ++cand_datagrams_;
      cand_datagram_ = datagram;
    }
    cand_last_ns_ = ts;
    cand_last_s_ = time_s;
    const double span_s = (static_cast<double>(cand_last_ns_) - static_cast<double>(cand_first_ns_)) * 1e-9;
    if (span_s < p_.resync_s || cand_datagrams_ < kResyncDatagrams) {
      // Which clock is off: timestamp_ns or the replay's time_s.
      const bool ns_far = std::fabs(static_cast<double>(ts) - static_cast<double>(last_ns_)) * 1e-9 > p_.max_clock_step_s;
      ++(ns_far ? counts_.clock_far : counts_.bad_time);
      return ns_far ? StreamVerdict::ClockFar : StreamVerdict::BadTime;
    }
    ++counts_.resyncs;  // the board's clock has moved: adopt it from this reading on
  } else if (have_ && (ts <= last_ns_ || seq == last_seq_)) {
    ++counts_.duplicate;
    return StreamVerdict::Duplicate;
  }
  cand_ = false;
  have_ = true;
  last_seq_ = seq;
  last_ns_ = ts;
  last_s_ = time_s;
  ++counts_.accepted;
  return StreamVerdict::Accept;
}

}  // namespace jointflow::gateway
