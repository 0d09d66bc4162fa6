#pragma once
// How jointflow lays out its recordings in MCAP: which DDS topic becomes which channel, with
// which Protobuf message, units and channel metadata; the names of the metadata records.
// docs/RECORDING.md describes the same layout for people.
#include <cstdint>
#include <string>
#include <vector>

#include <google/protobuf/descriptor.h>

#include "jointflow/mcap/records.hpp"

namespace jointflow::recording {

inline constexpr const char* kTopicImu = "jointflow/imu";
inline constexpr const char* kTopicParams = "jointflow/params";
inline constexpr const char* kTopicBoundary = "jointflow/boundary";
inline constexpr const char* kTopicAngle = "jointflow/angle";
inline constexpr const char* kTopicProgress = "jointflow/progress";
inline constexpr const char* kTopicCommand = "jointflow/command";
inline constexpr const char* kTopicCommandResult = "jointflow/command_result";
// The recorder's own channel: sequence gaps, sample-lost events, matches (RecorderEvent).
inline constexpr const char* kTopicEvents = "jointflow-record/events";

inline constexpr const char* kProfile = "x-jointflow";  // MCAP Header.profile

// Metadata record names.
inline constexpr const char* kMetaRecorder = "jointflow.recorder";  // version, host, domain, ...
inline constexpr const char* kMetaConfig = "jointflow.config";      // the services' config file
inline constexpr const char* kMetaUnits = "jointflow.units";        // units of every field
inline constexpr const char* kMetaQos = "jointflow.qos";            // QoS of every topic
inline constexpr const char* kMetaStats = "jointflow.recorder.stats";  // counts at close

// Channel metadata keys (besides the QoS keys, which all start with "qos.").
inline constexpr const char* kChanDdsType = "dds_type";
inline constexpr const char* kChanKey = "dds_key";
inline constexpr const char* kChanUnits = "units";

struct TopicSpec {
  std::string topic;
  std::string dds_type;  // as registered by the services
  const google::protobuf::Descriptor* descriptor;
  std::string key_field;  // DDS key field(s)
  std::string units;      // "field=unit; ..." for the channel metadata
  bool recorded_by_default;
};
const std::vector<TopicSpec>& known_topics();
const TopicSpec* find_topic(const std::string& topic);

// Writer version ("jointflow-record <project version>") for Header.library and metadata.
std::string writer_library();
std::string host_name();

}  // namespace jointflow::recording
