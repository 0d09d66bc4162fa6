#include "lockstep_boundaries.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <spdlog/spdlog.h>

#include "joint_params_take.hpp"
#include "jointflow/svc/convert.hpp"
#include "jointflow/svc/deadline.hpp"

namespace jointflow::svc {

namespace {
// Between looks at the reader while waiting (s, ns).
const ::eprosima::fastrtps::Duration_t kPollWait{0, 20'000'000};
}  // namespace

LockstepBoundaries::LockstepBoundaries(dds::DataReader* reader, const LoadedConfig& cfg,
                                       const std::vector<std::unique_ptr<JointFusionState>>& joints,
                                       PublisherWatch* fitters)
    : reader_(reader), cfg_(cfg), joints_(joints), fitters_(fitters) {}

void LockstepBoundaries::take_received() {
  take_joint_params(reader_, cfg_, fitters_, [&](std::size_t k, const msg::JointParameters& m, const dds::SampleInfo&) {
    LockstepParamsState& ls = joints_[k]->lockstep;
    if (m.end_of_stream()) {
      ls.end_of_stream = true;
    } else {
      ls.fitter_first_seq = m.first_seq();
      ls.boundaries.push(from_msg(m));
    }
  });
}

void LockstepBoundaries::drop_before(std::size_t k, std::uint64_t b) {
  PendingUpdates& q = joints_[k]->lockstep.boundaries;
  while (!q.empty() && q.front().boundary_sample < b) {
    spdlog::warn("joint {}: dropping parameters of boundary sample {} (< {})", cfg_.joints[k].id,
                 q.front().boundary_sample, b);
    q.pop_front();
  }
}

std::optional<ParamsUpdate> LockstepBoundaries::wait_for(std::size_t k, std::uint64_t b) {
  JointFusionState& j = *joints_[k];
  const auto& id = cfg_.joints[k].id;
  PendingUpdates& q = j.lockstep.boundaries;
  // Met when an update (this boundary's, or a wrong one) or the fitter's end of stream is in.
  const auto arrived = [&] {
    take_received();
    drop_before(k, b);
    return !q.empty() || j.lockstep.end_of_stream;
  };
  const WaitResult w =
      wait_until(Deadline::in_ms(cfg_.params_wait_ms()), arrived, [&] { reader_->wait_for_unread_message(kPollWait); });
  if (!q.empty()) {
    if (q.front().boundary_sample != b) {
      spdlog::error("joint {}: expected boundary at sample {}, got {}", id, b, q.front().boundary_sample);
      return std::nullopt;
    }
    if (j.lockstep.fitter_first_seq != j.first_seq)
      spdlog::error("joint {}: fitter started at seq {}, fusion at {}: lockstep needs both from the start", id,
                    j.lockstep.fitter_first_seq, j.first_seq);
    ParamsUpdate u = q.front();
    q.pop_front();
    return u;
  }
  if (w == WaitResult::TimedOut) {
    spdlog::error("joint {}: no parameters for the boundary at sample {} within {} ms; going on without "
                  "them (exit code 4 at the end)", id, b, cfg_.params_wait_ms());
    ++stalled_;
  }
  return std::nullopt;  // also at the fitter's end of stream and at shutdown
}

void LockstepBoundaries::wait_end_of_stream(std::size_t k) {
  const LockstepParamsState& ls = joints_[k]->lockstep;
  const auto eos = [&] { return ls.end_of_stream; };
  const auto take = [&] {
    reader_->wait_for_unread_message(kPollWait);
    take_received();
  };
  if (wait_until(Deadline::in_ms(cfg_.params_wait_ms()), eos, take) != WaitResult::Met)
    spdlog::error("joint {}: no end-of-stream from the fitter", cfg_.joints[k].id);
}

}  // namespace jointflow::svc
