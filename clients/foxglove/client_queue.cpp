#include "client_queue.hpp"

namespace jointflow::foxglove {

void ClientQueue::subscribe(std::uint32_t subscription_id, std::uint32_t channel_id) {
  std::lock_guard<std::mutex> l(m_);
  subs_[subscription_id] = channel_id;
}

void ClientQueue::unsubscribe(std::uint32_t subscription_id) {
  std::lock_guard<std::mutex> l(m_);
  subs_.erase(subscription_id);
}

std::vector<std::uint32_t> ClientQueue::subscriptions_of(std::uint32_t channel_id) const {
  std::lock_guard<std::mutex> l(m_);
  std::vector<std::uint32_t> out;
  for (const auto& [sub, ch] : subs_)
    if (ch == channel_id) out.push_back(sub);
  return out;
}

void ClientQueue::push(std::string frame) {
  std::lock_guard<std::mutex> l(m_);
  ++pushed_;
  if (q_.size() >= limit_) {
    q_.pop_front();
    ++dropped_;
  }
  q_.push_back(std::move(frame));
}

bool ClientQueue::pop(std::string& frame) {
  std::lock_guard<std::mutex> l(m_);
  if (q_.empty()) return false;
  frame = std::move(q_.front());
  q_.pop_front();
  return true;
}

std::uint64_t ClientQueue::dropped() const {
  std::lock_guard<std::mutex> l(m_);
  return dropped_;
}

std::uint64_t ClientQueue::queued_total() const {
  std::lock_guard<std::mutex> l(m_);
  return pushed_;
}

}  // namespace jointflow::foxglove
