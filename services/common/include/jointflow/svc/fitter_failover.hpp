#pragma once
// Fitter fail-over (config live.fitter_failover): the QoS that lets two fitters publish the same
// joints' parameters with exactly one of them, the strongest alive, reaching the readers.
// DDS exclusive ownership (OwnershipQosPolicy EXCLUSIVE + OwnershipStrengthQosPolicy) on the
// keyed jointflow/params topic, and a short participant lease for the fitters so that a dead
// owner is unmatched quickly (the readers then take the next strongest writer's samples).
#include <cstdint>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "jointflow/status.hpp"
#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

enum class TopicId;

struct FitterFailover {
  bool enabled = false;
  std::uint32_t strength = 0;   // this process's writers (the fitter)
  std::uint32_t lease_ms = 100;  // the fitter participant's lease
};

// Reads and checks live.fitter_failover / fitter_strength / fitter_lease_ms (file: field: why).
Result<FitterFailover> fitter_failover(const LoadedConfig& cfg);
constexpr const char* kFitterParticipant = "jointflow-fitter";  // DdsNode::create's name
// The fitter's participant: a lease of lease_ms (announced every lease_ms / 4). Others unchanged.
void apply_fitter_failover(const FitterFailover& f, const std::string& participant_name,
                           eprosima::fastdds::dds::DomainParticipantQos& q);
// Sets ownership (and, for writers, the strength) on jointflow/params; other topics and a
// disabled fail-over are left as they are.
void apply_fitter_failover(const FitterFailover& f, TopicId t, eprosima::fastdds::dds::DataWriterQos& q);
void apply_fitter_failover(const FitterFailover& f, TopicId t, eprosima::fastdds::dds::DataReaderQos& q);

}  // namespace jointflow::svc
