#include "jointflow/svc/fitter_failover.hpp"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "jointflow/svc/dds.hpp"

namespace jointflow::svc {
namespace dds = eprosima::fastdds::dds;

Result<FitterFailover> fitter_failover(const LoadedConfig& cfg) {
  FitterFailover f;
  const auto& live = cfg.pb.live();
  f.enabled = live.fitter_failover();
  f.strength = live.fitter_strength();
  f.lease_ms = live.fitter_lease_ms() != 0 ? live.fitter_lease_ms() : kDefaultFitterLeaseMs;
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

std::uint32_t announcement_ms(const FitterFailover& f) { return std::max<std::uint32_t>(f.lease_ms / 4, 5); }

void apply_fitter_failover(const FitterFailover& f, const std::string& participant_name,
                           dds::DomainParticipantQos& q) {
  if (!f.enabled || participant_name != kFitterParticipant) return;
  // Not on the fail-over path any more (the writer liveliness below is): the participant lease
  // only bounds how long the endpoints of a dead fitter (its IMU readers at the gateway, its
  // writers everywhere) linger, 20 s by default. Kept well above the liveliness lease: a
  // participant lease that runs out on a loaded host unmatches every endpoint of a live fitter
  // (it then loses IMU samples until rediscovered), a writer liveliness that runs out only hands
  // the parameters to the standby until the next assertion.
  auto& disc = q.wire_protocol().builtin.discovery_config;
  disc.leaseDuration = from_ms(kFitterParticipantLeaseMs);
  disc.leaseDuration_announcementperiod = from_ms(kFitterParticipantLeaseMs / 4);
}

void apply_fitter_failover(const FitterFailover& f, TopicId t, dds::DataWriterQos& q) {
  if (!f.enabled || t != TopicId::Params) return;
  q.ownership().kind = dds::EXCLUSIVE_OWNERSHIP_QOS;
  q.ownership_strength().value = f.strength;
  // Fast DDS 2.9 releases an instance's owner at a reader when that writer loses liveliness
  // (DataReaderImpl::update_liveliness_status -> DataReaderHistory::writer_not_alive, which makes
  // the strongest other writer that has sent the instance its owner), not only when it is
  // unmatched. MANUAL_BY_TOPIC, asserted by ParamsLiveliness: with AUTOMATIC (or
  // MANUAL_BY_PARTICIPANT) a 2.9 reader takes any participant's liveliness message as an
  // assertion of every writer of that kind (WLPListener::onNewCacheChangeAdded calls
  // assert_liveliness(kind) without the sender's GUID prefix), so the standby's messages kept a
  // dead primary alive: integration.kill_primary saw no loss, only the 2 s participant lease.
  // MANUAL_BY_TOPIC is asserted per writer (heartbeats with the liveliness flag, and data).
  q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = from_ms(f.lease_ms);
  q.liveliness().announcement_period = from_ms(announcement_ms(f));  // unused by MANUAL kinds
}

void apply_fitter_failover(const FitterFailover& f, TopicId t, dds::DataReaderQos& q) {
  if (!f.enabled || t != TopicId::Params) return;
  q.ownership().kind = dds::EXCLUSIVE_OWNERSHIP_QOS;
  // A reader watches each writer with its own requested kind and lease (2.9: the reader's, which
  // must be <= the writer's offered kind and >= its lease for the two to match): the same values.
  // MANUAL_BY_TOPIC here too, or the reader tracks the writers as AUTOMATIC (see above).
  q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = from_ms(f.lease_ms);
}

ParamsLiveliness::ParamsLiveliness(const FitterFailover& f, dds::DataWriter* params) {
  if (!f.enabled || params == nullptr) return;
  const auto period = std::chrono::milliseconds(announcement_ms(f));
  // Created with the stop signals blocked, as the DDS threads are (dds.cpp): SIGINT and SIGTERM
  // go to the main thread only.
  sigset_t stop, old;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, &old);
  thread_ = std::thread([this, params, period] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      params->assert_liveliness();
      wake_.wait_for(lock, period, [this] { return stop_; });
    }
  });
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

ParamsLiveliness::~ParamsLiveliness() { stop(); }

void ParamsLiveliness::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

}  // namespace jointflow::svc
