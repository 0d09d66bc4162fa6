#pragma once
// Run-time re-zero commands as the services see them (README decision 13, issue 13 item 2): where
// a request from outside lands in the fusion's sample sequence, and what became of it. Math-free
// bookkeeping, no I/O; AngleFusion::request_zero does the re-zero itself (zero_calibration.hpp).
//
// Determinism: a live fusion places an untagged request at its next output (the sample index it
// has not output yet) and echoes that index; a lockstep replay hands the recorded echo back as a
// tagged request, which applies at exactly that index again, so the replay reproduces the output.
#include <cstdint>
#include <string>

#include "jointflow/status.hpp"
#include "jointflow/zero_calibration.hpp"

namespace jointflow {

// A re-zero request as it arrives (the fields of msg::ZeroCommand that matter to the core).
struct ZeroRequest {
  std::uint64_t id = 0;           // the sender's tag, echoed in the outcome
  std::int64_t apply_index = -1;  // sample index to apply at; -1 = the next output
  double angle_deg = 0.0;         // deg, the angle the recent pose is given
  double last_s = 1.0;            // s, (0, 60]: span of past outputs averaged
};

// The sample index a request applies at: its tag, or `next_output` when untagged (-1). Refused
// (InvalidArgument, with the reason) when the tag is negative other than -1, when that sample has
// already been output (< next_output), or when the fields are out of range (validate(ZeroCommand)).
Result<ZeroCommand> place_zero_request(const ZeroRequest& r, std::uint64_t next_output);

// What became of one request: applied at a sample, or rejected with the reason. Produced by
// AngleFusion (at the output of the sample, or at once when it is refused on arrival).
struct ZeroCommandOutcome {
  std::uint64_t id = 0;           // ZeroRequest::id
  bool applied = false;
  std::uint64_t apply_index = 0;  // sample index it applied at (or was to)
  double t0 = 0.0, t1 = 0.0;      // s, sample time span averaged (applied only)
  double angle_deg = 0.0;         // deg, the angle given
  double last_s = 0.0;            // s, the span asked for
  std::string reason;             // why rejected; empty when applied
};

}  // namespace jointflow
