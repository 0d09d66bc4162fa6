#pragma once
// Parameter updates waiting for the output of their boundary, and the end of a fusion's stream.
//
// The fusion adopts a boundary's update right after it has output the boundary's last sample
// (ParamsUpdate::boundary_sample), so that the update applies from the next sample on. While the
// stream runs the fitter hands each update over at that very output (both delay by two
// samples); at the end of the stream the fitter's last updates (ParameterFitter::finish) and the
// fusion's held-back outputs (AngleFusion::finish_next) come separately and are interleaved here.
// core::Pipeline and the fusion service (lockstep) both end a stream with finish_fusion, so the
// service's output equals jointflow-offline's to the last sample.
#include <cstdint>
#include <deque>
#include <functional>

#include "jointflow/fusion.hpp"
#include "jointflow/params_update.hpp"

namespace jointflow {

// Updates in the order their boundaries end (the fitter's order), not yet adopted.
class PendingUpdates {
 public:
  using Deliver = std::function<void(const ParamsUpdate&)>;

  void push(ParamsUpdate u) { q_.push_back(std::move(u)); }
  bool empty() const { return q_.empty(); }
  std::size_t size() const { return q_.size(); }
  const ParamsUpdate& front() const { return q_.front(); }
  void pop_front() { q_.pop_front(); }

  // Hands over, oldest first, every update whose boundary ends at or before sample `index` (its
  // output has been made). Returns how many.
  std::size_t deliver_due(std::uint64_t index, const Deliver& deliver);
  // Hands over every update left (their boundaries' outputs never came). Returns how many.
  std::size_t deliver_all(const Deliver& deliver);

 private:
  std::deque<ParamsUpdate> q_;
};

// The end of a fusion's stream: each output held back by its look-ahead goes to `on_output`,
// followed by the pending updates of the boundaries that end at it; then the updates left; then
// the re-zero commands never reached are rejected (AngleFusion::cancel_pending_commands).
// `deliver` adopts an update (and may record it); `on_output` may adopt at boundaries of its
// own (the live fusion service, with `updates` empty).
void finish_fusion(AngleFusion& fusion, PendingUpdates& updates,
                   const std::function<void(const AngleOutput&)>& on_output,
                   const PendingUpdates::Deliver& deliver);

}  // namespace jointflow
