#include "jointflow/svc/consumer_gate.hpp"

#include <algorithm>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

ConsumerProgress::ConsumerProgress(const std::vector<std::string>& joints) {
  for (const char* c : kConsumers)
    for (const auto& j : joints) state_[{c, j}] = Consumer{};
}

void ConsumerProgress::report(const std::string& consumer, const std::string& joint, std::uint64_t processed_seq,
                              bool finished) {
  auto it = state_.find({consumer, joint});
  if (it == state_.end()) return;
  it->second.seen = true;
  it->second.processed = std::max(it->second.processed, processed_seq);
  it->second.finished = it->second.finished || finished;
}

bool ConsumerProgress::all_seen() const {
  return std::all_of(state_.begin(), state_.end(), [](const auto& kv) { return kv.second.seen; });
}

bool ConsumerProgress::all_finished() const {
  return std::all_of(state_.begin(), state_.end(), [](const auto& kv) { return kv.second.finished; });
}

std::uint64_t ConsumerProgress::min_processed() const {
  if (state_.empty()) return 0;
  std::uint64_t m = UINT64_MAX;
  for (const auto& [k, c] : state_) m = std::min(m, c.processed);
  return m;
}

std::string ConsumerProgress::missing() const {
  std::string out;
  for (const auto& [k, c] : state_)
    if (!c.seen) out += (out.empty() ? "" : ", ") + k.first + "/" + k.second;
  return out;
}

void ConsumerGate::poll() {
  msg::Progress p;
  dds::SampleInfo info;
  while (r_->take_next_sample(&p, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) progress_.report(p.consumer(), p.joint_id(), p.processed_seq(), p.finished());
  }
}

void ConsumerGate::wait(int ms) {
  r_->wait_for_unread_message({0, static_cast<std::uint32_t>(ms) * 1'000'000u});
  poll();
}

}  // namespace jointflow::svc
