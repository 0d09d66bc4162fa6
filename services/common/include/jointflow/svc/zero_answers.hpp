#pragma once
// What the answers to one re-zero command mean (the sender's side, svc::ZeroClient). DDS-free and
// header-only, so it is unit-tested (tests/unit/zero_command_test.cpp).
//
// Every fusion that reads a command answers it; in a fleet, fusions that do not serve the joint
// answer "unknown joint". A command is settled by the first answer from a fusion that serves the
// joint (applied, or rejected for another reason), or, once every matched fusion has answered
// "unknown joint", as rejected.
#include <cstdint>
#include <optional>
#include <string>

namespace jointflow::svc {

struct ZeroAnswer {
  enum class Kind { Applied, Rejected, NoFusion, Timeout };
  Kind kind = Kind::Timeout;
  std::int64_t apply_index = -1;  // sample index it applied at
  double time_s = 0.0, t0 = 0.0;  // s, the span averaged (applied)
  std::string reason;             // why rejected
};

// The fusion's reason for a joint it does not serve starts with this (fusion/command_handler.cpp).
inline constexpr const char* kUnknownJointReason = "unknown joint";

class ZeroAnswers {
 public:
  // One answer to our command; returns the final one when it settles the command.
  std::optional<ZeroAnswer> add(const ZeroAnswer& a, int matched_fusions) {
    if (a.kind == ZeroAnswer::Kind::Applied || a.reason.rfind(kUnknownJointReason, 0) != 0) return a;
    ++unknown_;
    if (unknown_ >= matched_fusions) return a;
    return std::nullopt;
  }

 private:
  int unknown_ = 0;
};

}  // namespace jointflow::svc
