#include "jointflow/svc/fitter_failover.hpp"

#include <algorithm>
#include <string>

#include "jointflow/svc/dds.hpp"

namespace jointflow::svc {
namespace dds = eprosima::fastdds::dds;

Result<FitterFailover> fitter_failover(const LoadedConfig& cfg) {
  FitterFailover f;
  const auto& live = cfg.pb.live();
  f.enabled = live.fitter_failover();
  f.strength = live.fitter_strength();
  // Default 200 ms: measured on a 2-core machine loaded by parallel builds (load ~18), a 100 ms
  // lease expired now and then for a live fitter (ownership went to the other one and back).
  f.lease_ms = live.fitter_lease_ms() != 0 ? live.fitter_lease_ms() : 200;
  if (f.strength > 0x7fffffffu)
    return Status::invalid(cfg.path + ": live.fitter_strength: must be in 0..2147483647 (got " +
                           std::to_string(f.strength) + ")");
  if (f.lease_ms < 20 || f.lease_ms > 10000)
    return Status::invalid(cfg.path + ": live.fitter_lease_ms: must be in 20..10000 ms (got " +
                           std::to_string(f.lease_ms) + ")");
  if (f.enabled && cfg.lockstep())
    return Status::invalid(cfg.path + ": live.fitter_failover: live mode only (lockstep needs exactly one fitter)");
  return f;
}

namespace {
eprosima::fastrtps::Duration_t from_ms(std::uint32_t ms) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000), (ms % 1000) * 1'000'000u);
}
}  // namespace

void apply_fitter_failover(const FitterFailover& f, const std::string& participant_name,
                           dds::DomainParticipantQos& q) {
  if (!f.enabled || participant_name != kFitterParticipant) return;
  // Fast DDS 2.9 hands an instance to the next writer only when the owner is unmatched (its
  // DataReaderImpl releases ownership on a subscription-matched decrease), which after a kill -9
  // happens when the owner's participant lease runs out: 20 s by default. The fitter's
  // participant announces a short lease, so its readers drop it that soon after it dies.
  auto& disc = q.wire_protocol().builtin.discovery_config;
  disc.leaseDuration = from_ms(f.lease_ms);
  disc.leaseDuration_announcementperiod = from_ms(std::max<std::uint32_t>(f.lease_ms / 4, 5));
}

void apply_fitter_failover(const FitterFailover& f, TopicId t, dds::DataWriterQos& q) {
  if (!f.enabled || t != TopicId::Params) return;
  q.ownership().kind = dds::EXCLUSIVE_OWNERSHIP_QOS;
  q.ownership_strength().value = f.strength;
}

void apply_fitter_failover(const FitterFailover& f, TopicId t, dds::DataReaderQos& q) {
  if (!f.enabled || t != TopicId::Params) return;
  q.ownership().kind = dds::EXCLUSIVE_OWNERSHIP_QOS;
}

}  // namespace jointflow::svc
