#include "jointflow/pending_updates.hpp"

namespace jointflow {

std::size_t PendingUpdates::deliver_due(std::uint64_t index, const Deliver& deliver) {
  std::size_t n = 0;
  while (!q_.empty() && q_.front().boundary_sample <= index) {
    const ParamsUpdate u = std::move(q_.front());
    q_.pop_front();
    deliver(u);
    ++n;
  }
  return n;
}

std::size_t PendingUpdates::deliver_all(const Deliver& deliver) {
  std::size_t n = 0;
  while (!q_.empty()) {
    const ParamsUpdate u = std::move(q_.front());
    q_.pop_front();
    deliver(u);
    ++n;
  }
  return n;
}

void finish_fusion(AngleFusion& fusion, PendingUpdates& updates,
                   const std::function<void(const AngleOutput&)>& on_output,
                   const PendingUpdates::Deliver& deliver) {
  while (auto out = fusion.finish_next()) {
    on_output(*out);
    updates.deliver_due(out->index, deliver);
  }
  updates.deliver_all(deliver);
  fusion.cancel_pending_commands("the stream ended before the command's sample");
}

}  // namespace jointflow
