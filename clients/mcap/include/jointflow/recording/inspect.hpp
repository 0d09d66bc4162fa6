#pragma once
// `jointflow-record info`: what a recording holds. One linear pass over the file (truncated files
// included): per channel the count, rate and time span; per DDS key the sequence range and the
// gaps (samples that never reached the recorder), plus the recorder's own gap/loss events.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "jointflow/mcap/reader.hpp"
#include "jointflow/status.hpp"

namespace jointflow::recording {

struct ChannelInfo {
  mcap::Channel channel;
  std::string schema_name;
  std::uint64_t messages = 0;
  std::uint64_t payload_bytes = 0;
  std::uint64_t first_log_time = 0, last_log_time = 0;  // ns
  double rate_hz() const;
};

// Sequence accounting of one key on one topic (ImuSample.seq, JointAngle.index,
// JointParameters.boundary_index on the boundary topic).
struct KeyInfo {
  std::string topic, key;
  std::uint64_t messages = 0;
  std::uint64_t first_seq = 0, last_seq = 0;
  std::uint64_t missing = 0;     // sequence numbers skipped
  std::uint64_t gaps = 0;        // places where some were skipped
  std::uint64_t backwards = 0;   // a sequence number not above the previous one
};

struct RecordingInfo {
  mcap::ReadReport report;
  std::vector<ChannelInfo> channels;       // by channel id
  std::vector<KeyInfo> keys;               // by topic, then key
  std::map<std::string, std::uint64_t> events;  // recorder events by kind name
  std::uint64_t undecodable = 0;           // messages whose payload did not parse
  std::uint64_t start_time = 0, end_time = 0;   // ns, log time of first and last message
};

Result<RecordingInfo> inspect(const std::string& path);
std::string format_info(const std::string& path, const RecordingInfo& info);

}  // namespace jointflow::recording
