#include "jointflow/input_guard.hpp"

#include <cmath>

namespace jointflow {

namespace {

bool all_finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

Status check_input_limits(const InputLimits& l) {
  // Upper bounds far above any sensor (1e4 rad/s, 1e5 m/s^2 = 10,000 g) only catch typos.
  if (!(l.max_gyro_rad_s > 0.0 && l.max_gyro_rad_s <= 1e4))
    return Status::invalid("max_gyro_rad_s must be in (0, 1e4] rad/s");
  if (!(l.max_acc_m_s2 > 0.0 && l.max_acc_m_s2 <= 1e5))
    return Status::invalid("max_acc_m_s2 must be in (0, 1e5] m/s^2");
  return Status::ok();
}

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::TimeNotFinite: return "time_not_finite";
    case RejectReason::TimeNotIncreasing: return "time_not_increasing";
    case RejectReason::TimeJump: return "time_jump";
    case RejectReason::GyroNotFinite: return "gyro_not_finite";
    case RejectReason::GyroOverLimit: return "gyro_over_limit";
    case RejectReason::AccNotFinite: return "acc_not_finite";
    case RejectReason::AccOverLimit: return "acc_over_limit";
  }
  return "?";
}

bool check_reading(const Vec3& gyr, const Vec3& acc, const InputLimits& l, RejectReason& why) {
  if (!all_finite(gyr)) {
    why = RejectReason::GyroNotFinite;
    return false;
  }
  if (gyr.cwiseAbs().maxCoeff() > l.max_gyro_rad_s) {
    why = RejectReason::GyroOverLimit;
    return false;
  }
  if (!all_finite(acc)) {
    why = RejectReason::AccNotFinite;
    return false;
  }
  if (acc.cwiseAbs().maxCoeff() > l.max_acc_m_s2) {
    why = RejectReason::AccOverLimit;
    return false;
  }
  return true;
}

std::uint64_t RejectCounts::total() const {
  std::uint64_t sum = 0;
  for (const auto& row : n)
    for (std::uint64_t c : row) sum += c;
  return sum;
}

void RejectCounts::merge(const RejectCounts& o) {
  for (std::size_t w = 0; w < n.size(); ++w)
    for (int r = 0; r < kRejectReasonCount; ++r) n[w][r] += o.n[w][r];
}

std::string RejectCounts::describe(const std::string& t_name, const std::string& s_name) const {
  std::string out;
  const std::string who[3] = {t_name, s_name, "time"};
  for (int w = 0; w < 3; ++w)
    for (int r = 0; r < kRejectReasonCount; ++r) {
      if (n[w][r] == 0) continue;
      if (!out.empty()) out += ", ";
      out += who[w] + " " + to_string(static_cast<RejectReason>(r)) + "=" + std::to_string(n[w][r]);
    }
  return out;
}

bool InputGuard::time_ok(double t, RejectReason& why) {
  if (!have_last_) return true;
  const double step = t - last_t_;
  if (step > 0.0 && step <= p_.max_time_step_s) return true;
  why = step > 0.0 ? RejectReason::TimeJump : RejectReason::TimeNotIncreasing;
  // Off the stream's clock. Count consecutive such samples that follow each other on their own
  // clock; enough of them mean the clock itself moved.
  const double own = t - pending_t_;
  pending_ = (pending_ > 0 && own > 0.0 && own <= p_.max_time_step_s) ? pending_ + 1 : 1;
  pending_t_ = t;
  if (pending_ >= p_.resync_samples) {
    ++resyncs_;
    return true;
  }
  return false;
}

bool InputGuard::accept(const ImuPairSample& sample) {
  RejectReason why{};
  if (!std::isfinite(sample.t)) {
    rejected_.add(RejectCounts::Time, RejectReason::TimeNotFinite);
    return false;
  }
  if (!check_reading(sample.gyr_t, sample.acc_t, p_.t, why)) {
    rejected_.add(RejectCounts::T, why);
    return false;
  }
  if (!check_reading(sample.gyr_s, sample.acc_s, p_.s, why)) {
    rejected_.add(RejectCounts::S, why);
    return false;
  }
  if (!time_ok(sample.t, why)) {
    rejected_.add(RejectCounts::Time, why);
    return false;
  }
  pending_ = 0;
  have_last_ = true;
  last_t_ = sample.t;
  ++accepted_;
  return true;
}

}  // namespace jointflow
