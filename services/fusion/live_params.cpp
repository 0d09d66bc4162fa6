#include "live_params.hpp"

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <spdlog/spdlog.h>

#include <string>

#include "joint_params_take.hpp"
#include "jointflow/svc/convert.hpp"

namespace jointflow::svc {

LiveParams::LiveParams(dds::DataReader* reader, bool failover, const LoadedConfig& cfg,
                       const std::vector<std::unique_ptr<JointFusionState>>& joints, PublisherWatch* fitters)
    : reader_(reader), failover_(failover), cfg_(cfg), joints_(joints), fitters_(fitters) {}

void LiveParams::report_liveliness_changes() {
  dds::LivelinessChangedStatus st;
  if (reader_->get_liveliness_changed_status(st) != ReturnCode_t::RETCODE_OK) return;
  if (st.not_alive_count_change <= 0 && st.alive_count_change <= 0) return;
  std::string at;
  for (std::size_t k = 0; k < joints_.size(); ++k)
    at += fmt::format("{}{}={}", k ? " " : "", cfg_.joints[k].id, joints_[k]->outputs);
  std::string prefix;
  for (int i = 0; i < 12; ++i) prefix += fmt::format("{}{:02x}", i ? "." : "", st.last_publication_handle.value[i]);
  if (st.not_alive_count_change > 0)
    spdlog::warn("[fitter-lost] a fitter's parameters writer (GUID prefix {}) lost its liveliness ({} alive, {} not "
                 "alive) at sample {}: its joints go to the next strongest fitter", prefix, st.alive_count,
                 st.not_alive_count, at);
  else if (lost_seen_)
    spdlog::info("[fitter-alive] a fitter's parameters writer (GUID prefix {}) asserts its liveliness ({} alive, {} "
                 "not alive) at sample {}", prefix, st.alive_count, st.not_alive_count, at);
  lost_seen_ = lost_seen_ || st.not_alive_count_change > 0;
}

void LiveParams::poll() {
  if (failover_) report_liveliness_changes();
  take_joint_params(reader_, cfg_, fitters_, [&](std::size_t k, const msg::JointParameters& m) {
    LiveParamsState& live = joints_[k]->live;
    if (live.last_received_session != m.session())
      spdlog::info("[received] joint={} session={:016x} version={} boundary={} status={} has_params={}",
                   m.joint_id(), m.session(), m.version(), m.boundary_index(),
                   to_string(static_cast<FitStatus>(m.status())), m.has_params() ? 1 : 0);
    live.last_received_session = m.session();
    live.adoption.receive({m.session(), m.boundary_timestamp_ns(), from_msg(m)});
  });
}

void LiveParams::adopt_at_boundary(std::size_t k, std::uint64_t b) {
  JointFusionState& j = *joints_[k];
  poll();
  const AdoptionDecision d = j.live.adoption.at_boundary(b);
  if (d.adopt) {
    if (d.new_session)
      spdlog::info("joint {}: adopting parameters of a new fitter session (version {}) at sample {}",
                   cfg_.joints[k].id, d.adopt->version, b + 1);
    j.fusion.adopt(*d.adopt);
  }
  log_staleness_change(k, b, d);
  j.live.ever_fresh = j.live.ever_fresh || (d.freshness == ParamsFreshness::Current && j.live.adoption.any_adopted());
  j.live.freshness = d.freshness;
  j.fusion.set_params_freshness(d.freshness);
}

void LiveParams::log_staleness_change(std::size_t k, std::uint64_t b, const AdoptionDecision& d) {
  const LiveParamsState& live = joints_[k]->live;
  if (d.freshness == live.freshness || !live.adoption.any_adopted()) return;
  if (d.freshness == ParamsFreshness::Stale)
    spdlog::warn("joint {}: angles stale from sample {} (no recent parameters from a fitter)", cfg_.joints[k].id, b + 1);
  else
    spdlog::info("joint {}: tracking {}from sample {} (fitter's boundary {} samples back)", cfg_.joints[k].id,
                 live.ever_fresh ? "again " : "", b + 1, d.lag_samples);
}

}  // namespace jointflow::svc
