#pragma once
// The Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1"), the part a
// read-only live source needs: serverInfo and advertise (JSON text), messageData (binary), and
// the client's subscribe / unsubscribe. Pure functions: no sockets here.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace jointflow::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kOpMessageData = 0x01;  // server -> client binary opcode

struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;     // full Protobuf message name
  std::string descriptor_set;  // serialized FileDescriptorSet (sent base64-encoded)
};

std::string base64(const std::string& bytes);
std::string json_string(const std::string& s);  // quoted and escaped

std::string server_info_json(const std::string& name, const std::string& session_id);
std::string advertise_json(const std::vector<Channel>& channels);
std::string status_json(int level, const std::string& message);  // 0 info, 1 warning, 2 error

// opcode 0x01, subscription id u32 LE, timestamp u64 LE (ns), payload.
std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               const std::string& payload);

// A client's text message. Only subscribe and unsubscribe are acted on; any other op is
// reported (the bridge advertises no capabilities, so a well-behaved client sends no other).
struct ClientRequest {
  enum class Op { Subscribe, Unsubscribe, Unsupported, Invalid } op = Op::Invalid;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
  std::vector<std::uint32_t> unsubscribe_ids;
  std::string error;  // Invalid: why; Unsupported: the op
};
ClientRequest parse_client_request(const std::string& text);

}  // namespace jointflow::foxglove
