#pragma once
// One WebSocket client's subscriptions and its bounded queue of outgoing frames. DDS threads
// push; the server thread pops. A full queue drops its OLDEST frame (counted): a slow client sees
// a gap, and never holds up the DDS side or the other clients.
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace jointflow::foxglove {

class ClientQueue {
 public:
  explicit ClientQueue(std::size_t limit) : limit_(limit) {}

  void subscribe(std::uint32_t subscription_id, std::uint32_t channel_id);
  void unsubscribe(std::uint32_t subscription_id);
  // Subscription ids of this client on `channel_id` (usually zero or one).
  std::vector<std::uint32_t> subscriptions_of(std::uint32_t channel_id) const;

  void push(std::string frame);
  bool pop(std::string& frame);  // false when empty
  std::uint64_t dropped() const;
  std::uint64_t queued_total() const;

 private:
  mutable std::mutex m_;
  std::map<std::uint32_t, std::uint32_t> subs_;  // subscription id -> channel id
  std::deque<std::string> q_;
  std::size_t limit_;
  std::uint64_t dropped_ = 0, pushed_ = 0;
};

}  // namespace jointflow::foxglove
