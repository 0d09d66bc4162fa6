#include "jointflow/svc/zero_client.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <chrono>
#include <optional>
#include <random>

#include "jointflowPubSubTypes.h"
#include "jointflow/svc/deadline.hpp"

namespace jointflow::svc {

ZeroClient::ZeroClient(DdsNode& node, std::string sender) : sender_(std::move(sender)) {
  // The answers are TRANSIENT_LOCAL: a fusion that matches this reader only after it has answered
  // still delivers the answer (we pick ours by command id).
  reader_ = node.reader(TopicId::CommandResult);
  writer_ = node.writer(TopicId::Command);
}

ZeroAnswer ZeroClient::send(const std::string& joint, double angle_deg, double last_s, int timeout_ms) {
  std::lock_guard<std::mutex> lock(m_);
  const Deadline deadline = Deadline::in_ms(timeout_ms);
  ZeroAnswer none;
  // A fusion must read the command: it is VOLATILE, only matched readers get it.
  if (!wait_for_readers(writer_, 1, deadline.left_ms())) {
    none.kind = ZeroAnswer::Kind::NoFusion;
    return none;
  }
  std::random_device rd;
  msg::ZeroCommand c;
  c.joint_id(joint);
  c.command_id((std::uint64_t(rd()) << 32) ^ rd());
  c.apply_index(-1);
  c.angle_deg(angle_deg);
  c.last_s(last_s);
  c.sender(sender_);
  // The command is VOLATILE: a fusion whose reader has not matched this writer yet (the first
  // match may be a recorder's) misses it. So it is sent again, with the same id, every
  // kResendMs until answered; the fusion takes each id once (CommandHandler) and its answers are
  // TRANSIENT_LOCAL, so a late match of our reader still delivers ours.
  constexpr int kResendMs = 500;
  auto next_send = std::chrono::steady_clock::now();
  ZeroAnswers answers;
  std::optional<ZeroAnswer> done;
  const auto answered = [&] {
    msg::CommandResult r;
    dds::SampleInfo info;
    while (!done && reader_->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || r.command_id() != c.command_id()) continue;
      ZeroAnswer a;
      a.kind = r.applied() ? ZeroAnswer::Kind::Applied : ZeroAnswer::Kind::Rejected;
      a.apply_index = r.apply_index();
      a.time_s = r.time_s();
      a.t0 = r.t0();
      a.reason = r.reason();
      // The fusions are the writers of answers (a recorder also reads commands but never answers).
      done = answers.add(a, std::max(1, matched_writers(reader_)));
    }
    return done.has_value();
  };
  const auto send_and_wait = [&] {
    if (std::chrono::steady_clock::now() >= next_send) {
      if (!writer_->write(&c)) none.reason = "the command could not be written";
      next_send = std::chrono::steady_clock::now() + std::chrono::milliseconds(kResendMs);
    }
    reader_->wait_for_unread_message({0, 50'000'000});
  };
  if (wait_until(deadline, answered, send_and_wait) == WaitResult::Met) return *done;
  return none;
}

}  // namespace jointflow::svc
