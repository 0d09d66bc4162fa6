#include "jointflow/svc/pairing.hpp"

#include <algorithm>

namespace jointflow::svc {

std::optional<PairedSample> JointPairer::next() {
  while (!prox_.empty() && !dist_.empty()) {
    const auto& p = prox_.front();
    const auto& d = dist_.front();
    const std::int64_t dt = p.timestamp_ns - d.timestamp_ns;
    if (dt > tol_) {  // distal reading older than any proximal still to come
      dist_.pop_front();
      ++dropped_;
      continue;
    }
    if (-dt > tol_) {
      prox_.pop_front();
      ++dropped_;
      continue;
    }
    PairedSample out;
    out.pair.t = p.time_s;
    out.pair.gyr_t = p.gyr;
    out.pair.acc_t = p.acc;
    out.pair.gyr_s = d.gyr;
    out.pair.acc_s = d.acc;
    out.seq = p.seq;
    out.timestamp_ns = p.timestamp_ns;
    out.publish_ns = std::max(p.publish_ns, d.publish_ns);
    prox_.pop_front();
    dist_.pop_front();
    return out;
  }
  // A dead partner must not make the other queue grow without bound (live mode).
  constexpr std::size_t kMaxQueued = 8192;
  while (prox_.size() > kMaxQueued) { prox_.pop_front(); ++dropped_; }
  while (dist_.size() > kMaxQueued) { dist_.pop_front(); ++dropped_; }
  // A stream that has ended cannot pair what the other still holds.
  if (prox_end_ && prox_.empty()) { dropped_ += dist_.size(); dist_.clear(); }
  if (dist_end_ && dist_.empty()) { dropped_ += prox_.size(); prox_.clear(); }
  return std::nullopt;
}

}  // namespace jointflow::svc
