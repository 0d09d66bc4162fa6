#pragma once
// The DDS side: one DataReader listener per topic, as jointflow-record has; each sample is turned
// into its recording Protobuf message (the same conversion, jointflow::record::to_proto) and
// handed to the WebSocket server on the topic's channel. Nothing here blocks on a client.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bridge_server.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/imu_frame_codec.hpp"

namespace jointflow::foxglove {

// The channels the bridge advertises: one per topic, as the recordings have (recording
// conventions: topic name, message type, FileDescriptorSet). Ids are 1.. in this order.
std::vector<svc::TopicId> bridged_topics();
std::vector<Channel> bridged_channels();

class DdsFeed {
 public:
  // Attaches a listener to each topic's reader of `node`; the listeners publish to `server`.
  // ImuFrames (jointflow/imu_frame) go out on the jointflow/imu channel, one ImuSample per
  // reading, their sensor indices resolved through `sensor_ids` (the config's sensor list).
  DdsFeed(svc::DdsNode& node, BridgeServer& server, const std::vector<std::string>& sensor_ids);
  ~DdsFeed();  // detaches the listeners
  bool ok() const { return ok_; }
  std::uint64_t received() const;

 private:
  class Listener;
  std::vector<std::pair<eprosima::fastdds::dds::DataReader*, std::unique_ptr<Listener>>> readers_;
  std::unique_ptr<svc::SensorTable> table_;
  bool ok_ = true;
};

}  // namespace jointflow::foxglove
