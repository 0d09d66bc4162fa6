#pragma once
// Fitter fail-over (config live.fitter_failover): the QoS that lets two fitters publish the same
// joints' parameters with exactly one of them, the strongest alive, reaching the readers.
// DDS exclusive ownership (OwnershipQosPolicy EXCLUSIVE + OwnershipStrengthQosPolicy) on the
// keyed jointflow/params topic, with a MANUAL_BY_TOPIC writer liveliness of a short lease on it
// (asserted by ParamsLiveliness): a reader that misses a writer's assertions for the lease drops
// it as owner, and the next strongest writer's samples are taken. The standby republishes its latest parameters at that
// moment (takeover_republish.hpp), so the readers need not wait for its next boundary.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "jointflow/status.hpp"
#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

enum class TopicId;

// live.fitter_lease_ms when 0: the liveliness lease of the parameters writers, ms. Why 50: see
// deploy/README.md, "Fitter fail-over" (detection within the lease after a kill -9; an assertion
// every 12.5 ms is one heartbeat to each matched reader, 80 per second).
constexpr std::uint32_t kDefaultFitterLeaseMs = 50;
// The fitter participant's lease with fail-over, ms (cleanup of a dead fitter's endpoints only).
constexpr std::uint32_t kFitterParticipantLeaseMs = 2000;

struct FitterFailover {
  bool enabled = false;
  std::uint32_t strength = 0;                     // this process's writers (the fitter)
  std::uint32_t lease_ms = kDefaultFitterLeaseMs;  // liveliness lease of jointflow/params, ms
};
// The writers' liveliness assertion period, ms: lease / 4 (at least 5).
std::uint32_t announcement_ms(const FitterFailover& f);

// Reads and checks live.fitter_failover / fitter_strength / fitter_lease_ms (file: field: why).
Result<FitterFailover> fitter_failover(const LoadedConfig& cfg);
constexpr const char* kFitterParticipant = "jointflow-fitter";  // DdsNode::create's name
// The fitter's participant: a lease of kFitterParticipantLeaseMs. Other participants unchanged.
void apply_fitter_failover(const FitterFailover& f, const std::string& participant_name,
                           eprosima::fastdds::dds::DomainParticipantQos& q);
// Sets ownership (and, for writers, the strength) and the liveliness lease on jointflow/params;
// other topics and a disabled fail-over are left as they are.
void apply_fitter_failover(const FitterFailover& f, TopicId t, eprosima::fastdds::dds::DataWriterQos& q);
void apply_fitter_failover(const FitterFailover& f, TopicId t, eprosima::fastdds::dds::DataReaderQos& q);

// The fitter's jointflow/params writer asserts its liveliness every announcement_ms(f) from a
// thread of its own while this object lives (nothing when fail-over is off). A thread, not the
// main loop: a window fit or a burst of samples must not look like a death (what an AUTOMATIC
// liveliness would give, were it per writer in Fast DDS 2.9). Destroy (or stop()) it before the
// writer is deleted.
class ParamsLiveliness {
 public:
  ParamsLiveliness(const FitterFailover& f, eprosima::fastdds::dds::DataWriter* params);
  ~ParamsLiveliness();
  ParamsLiveliness(const ParamsLiveliness&) = delete;
  ParamsLiveliness& operator=(const ParamsLiveliness&) = delete;
  void stop();

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace jointflow::svc
