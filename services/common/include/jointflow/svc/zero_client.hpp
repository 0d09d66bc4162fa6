#pragma once
// The sender's side of a run-time re-zero (jointflow-ctl, the web view): publish one command on
// jointflow/command and wait for the fusion's answer on jointflow/command_result; what the answers
// mean is ZeroAnswers (zero_answers.hpp).
#include <mutex>
#include <string>

#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/zero_answers.hpp"

namespace jointflow::svc {

// One command at a time (send() holds a lock while it waits), so that concurrent senders in one
// process (web view requests) never take each other's answers.
class ZeroClient {
 public:
  ZeroClient(DdsNode& node, std::string sender);
  bool ok() const { return writer_ && reader_; }
  // Sends the re-zero (applied at the fusion's next output) and waits up to timeout_ms in all for
  // a fusion and its answer. The fields are not checked here: the fusion checks them.
  ZeroAnswer send(const std::string& joint, double angle_deg, double last_s, int timeout_ms);

 private:
  std::mutex m_;
  std::string sender_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

}  // namespace jointflow::svc
