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
#include "jointflow/svc/fitter_failover.hpp"

namespace jointflow::svc {

namespace dds = ::eprosima::fastdds::dds;

// The topics of the system (docs/ARCHITECTURE.md). ImuFrame (jointflow/imu_frame) carries the
// gateway's readings in the default layout, Imu (jointflow/imu) one reading per sample.
// AngleFrame (jointflow/angle_frame) carries the fusion's angles in the default layout, Angle
// (jointflow/angle) one angle per sample.
enum class TopicId { Imu, Params, Boundary, Angle, Progress, ImuFrame, Command, CommandResult, AngleFrame };
inline constexpr int kTopicCount = 9;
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

  // What a writer does when some reliable reader has not acknowledged a whole history. The
  // services' deep KEEP_LAST histories drop the oldest: a live producer must not stall on a slow
  // consumer. A writer given a flow-control window > 0 (jointflow-replay; in lockstep mode the
  // gateway's IMU writer and the fusion's angle writer, so that a recorder of a lockstep run gets
  // everything too) becomes KEEP_ALL with at most that many unacknowledged samples per instance:
  // write() then waits for the readers (up to 1 s per call, then fails and the caller retries), so a
  // replay never makes a recorder lose samples. KEEP_LAST 1 topics and BEST_EFFORT writers are
  // unchanged. The window must be small: see flow_window_per_instance().
  // In live mode the IMU writer (without a window) and the IMU readers of the services
  // (`live_bounded`: the fitter and the fusion; recorders and tools keep the profile's depth) keep
  // only dds.live_imu_depth samples per sensor (default kLiveImuDepth): a consumer behind by more
  // loses the oldest, counted as missing, instead of queueing seconds and dragging the writer into
  // repairing them. Why: docs/ARCHITECTURE.md, "Overload".
  dds::DataWriter* writer(TopicId t, int flow_window_per_instance = 0);
  dds::DataReader* reader(TopicId t, bool live_bounded = false);
  dds::DomainParticipant* participant() { return participant_; }
  int domain() const { return domain_; }
  // Samples per instance a live IMU reader keeps (dds.live_imu_depth or kLiveImuDepth); 0 in lockstep.
  int live_imu_depth() const { return live_imu_depth_; }

 private:
  DdsNode() = default;
  dds::Topic* topic(TopicId t);
  bool xml_ = false;
  bool imu_best_effort_ = false;  // config dds.imu_best_effort (live mode)
  bool data_sharing_ = false;    // config dds.data_sharing: false = DataSharingQosPolicy off everywhere
  int live_imu_depth_ = 0;        // live mode: dds.live_imu_depth or kLiveImuDepth; lockstep: 0 (profile's)
  int live_heartbeat_ms_ = 0;     // live mode: dds.live_heartbeat_ms or kLiveHeartbeatMs; lockstep: 0 (profile's)
  FitterFailover failover_;       // config live.fitter_failover (see fitter_failover.hpp)
  int domain_ = 0;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* pub_ = nullptr;
  dds::Subscriber* sub_ = nullptr;
  dds::Topic* topics_[kTopicCount] = {};
  std::vector<dds::DataWriter*> writers_;  // emptied before deletion, see ~DdsNode
};

// Default of dds.live_imu_depth: samples per sensor (256 ms at 1 kHz) a live IMU writer and the
// services' IMU readers keep (config.proto has the measurements behind it).
constexpr int kLiveImuDepth = 256;
// Default of dds.live_heartbeat_ms: the live streams' heartbeat period (config.proto says why).
constexpr int kLiveHeartbeatMs = 100;

// The per-instance window of a flow-controlled writer that publishes `instances` keys in all
// (every flow-controlled writer of the process together).
// Everything in flight to a reader on this host sits in that reader's shared-memory port, 512
// messages by default (Fast DDS 2.9). Past that the port drops messages, and repairing them from a
// deep history is very slow. Measured (120,000 samples, 4 keys, --fast into jointflow-record):
// 5.2 s with 128 per key (512 in flight), 23 s with 256, 527 s with 2000; 8 keys at 128: 20 s,
// at 64: 5.0 s. Acknowledgements come once per heartbeat (20 ms), so throughput is about
// instances x window / 20 ms: 384 in flight gives ~19,000 samples/s.
int flow_window_per_instance(int instances);

// Writes `sample`. A flow-controlled writer (KEEP_ALL, see DdsNode::writer) blocks up to 1 s when
// a reliable reader is a whole window behind, then fails; this retries while a reader is still
// matched (a dead one is unmatched after its lease), with one warning and an info on resuming.
// False when the sample was not written. `waited_s`, if given, is increased by the time spent
// retrying. `max_wait_ms` > 0 bounds the retries (a hung reader stays matched until its lease
// ends: seconds); `timed_out`, if given, says whether that bound ended them.
bool write_flow_controlled(dds::DataWriter* w, void* sample, double* waited_s = nullptr, int max_wait_ms = 0,
                           bool* timed_out = nullptr);

// Waits until `w` is matched with at least `n` readers; false on timeout or shutdown. A
// BEST_EFFORT writer then waits 0.3 s more, for the readers to have matched it too.
bool wait_for_readers(dds::DataWriter* w, int n, int timeout_ms);
bool wait_for_writers(dds::DataReader* r, int n, int timeout_ms);
int matched_readers(dds::DataWriter* w);
int matched_writers(dds::DataReader* r);

}  // namespace jointflow::svc
