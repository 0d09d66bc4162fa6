#pragma once
// One DDS participant per process with the jointflow topics, created from the config's XML
// profiles (deploy/jointflow-qos.xml) or, without XML, from built-in QoS with the same values.
// The destructor deletes every entity and the participant, so no SHM segments are left behind.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <memory>
#include <vector>
#include <string>

#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

namespace dds = ::eprosima::fastdds::dds;

// The topics of the system (docs/ARCHITECTURE.md).
enum class TopicId { Imu, Params, Boundary, Angle, Progress };
const char* topic_name(TopicId t);          // "jointflow/imu", ...
const char* writer_profile(TopicId t);      // "jointflow_imu_writer", ...
const char* reader_profile(TopicId t);      // "jointflow_imu_reader", ...

class DdsNode {
 public:
  // `name` is the participant name (shows in discovery tools).
  static Result<std::unique_ptr<DdsNode>> create(const LoadedConfig& cfg, int domain_override,
                                                 const std::string& name);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  dds::DataWriter* writer(TopicId t);
  dds::DataReader* reader(TopicId t);
  dds::DomainParticipant* participant() { return participant_; }
  int domain() const { return domain_; }

 private:
  DdsNode() = default;
  dds::Topic* topic(TopicId t);
  bool xml_ = false;
  bool imu_best_effort_ = false;  // config dds.imu_best_effort (live mode)
  int domain_ = 0;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* pub_ = nullptr;
  dds::Subscriber* sub_ = nullptr;
  dds::Topic* topics_[5] = {};
  std::vector<dds::DataWriter*> writers_;  // emptied before deletion, see ~DdsNode
};

// Waits until `w` is matched with at least `n` readers; false on timeout or shutdown.
bool wait_for_readers(dds::DataWriter* w, int n, int timeout_ms);
bool wait_for_writers(dds::DataReader* r, int n, int timeout_ms);
int matched_readers(dds::DataWriter* w);
int matched_writers(dds::DataReader* r);

}  // namespace jointflow::svc
