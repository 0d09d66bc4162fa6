#pragma once
// The fusion's side of run-time re-zero commands (issue 13 item 2): reads jointflow/command,
// checks every field (hostile input), places each command in its joint's sample sequence
// (core place_zero_request: the next output, or the sample a replay tagged it with), queues it in
// that joint's AngleFusion and answers each one on jointflow/command_result: applied at sample N,
// or rejected with the reason. Kept apart from main.cpp so the fusion's loop only calls poll()
// before it processes pairs and answer() after.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "jointflow/fusion.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

// Command fields beyond these are refused (a joint id is a config id; longer is hostile).
inline constexpr std::size_t kMaxCommandJointId = 64;

class CommandHandler {
 public:
  // One entry per served joint, in config order.
  CommandHandler(DdsNode& node, std::vector<std::string> joint_ids);
  bool ok() const { return reader_ && writer_; }

  // Takes every command that arrived. `fusions[k]` / `next_output[k]`: joint k's fusion and the
  // sample index it will output next. Call before pushing any pair of this pass, so that a command
  // that arrived before a pair applies no later than a replay tagged it.
  void poll(const std::vector<AngleFusion*>& fusions, const std::vector<std::uint64_t>& next_output);
  // Answers what joint k's fusion decided since the last call.
  void answer(std::size_t k, AngleFusion& fusion);
  // Logs the totals ([commands] applied=.. rejected=..).
  void log_totals() const;
  std::uint64_t rejected() const { return rejected_; }

 private:
  void reply(const msg::ZeroCommand& c, const std::string& joint, bool applied, std::int64_t index, double t0,
             double t1, const std::string& reason);
  std::vector<std::string> joints_;
  std::deque<std::uint64_t> seen_;  // the last kSeenIds command ids taken (senders resend until answered)
  dds::DataReader* reader_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  std::uint64_t received_ = 0, applied_ = 0, rejected_ = 0;
  msg::CommandResult result_;
};

}  // namespace jointflow::svc
