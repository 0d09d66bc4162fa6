// Fuzz target: the gateway's UDP packet decoder (services/gateway/udp_input.cpp, decode()), one
// datagram per input, with sensors whose clock offsets are at the ends of their range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <google/protobuf/stubs/logging.h>

#include "jointflow/svc/config.hpp"
#include "udp_input.hpp"

namespace {
const jointflow::svc::LoadedConfig& config() {
  static const auto cfg = [] {
    auto r = jointflow::svc::parse_config(
        "sensor { id: \"a\" }\n"
        "sensor { id: \"b\" clock_offset_ns: 4000000000000000000 }\n"
        "sensor { id: \"c\" clock_offset_ns: -4000000000000000000 }\n"
        "joint { id: \"k\" proximal: \"a\" distal: \"b\" }\n",
        "fuzz_udp.pbtxt", "");
    if (!r) std::abort();
    return *r;
  }();
  return cfg;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Protobuf logs every invalid-UTF-8 sensor_id; the fuzzer's output would be nothing else.
  static const bool quiet = (google::protobuf::SetLogHandler(nullptr), true);
  (void)quiet;
  // Live mode (end_of_stream ignored): the decoder state a deployed gateway has.
  static jointflow::gateway::UdpInput in(config(), false);
  std::vector<jointflow::gateway::Reading> out;
  std::vector<std::string> eos;
  const bool ok = in.decode(data, size, out, eos);
  if (!ok && !out.empty()) std::abort();  // a dropped datagram delivers nothing
  for (const auto& r : out) {
    for (double v : r.gyro)
      if (!std::isfinite(v)) std::abort();
    for (double v : r.accel)
      if (!std::isfinite(v)) std::abort();
  }
  return 0;
}
