// Fuzz target: the MCAP reader (clients/mcap/src/reader.cpp) on a buffer, with and without CRC
// checks (without, the fuzzer gets past the CRCs into the record decoders) and with
// tolerate_damage (the path `recover` uses). The first byte picks the options.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "jointflow/mcap/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  jointflow::mcap::ReadOptions opt;
  opt.verify_crcs = !(data[0] & 1);
  opt.tolerate_damage = data[0] & 2;
  std::uint64_t messages = 0, bytes = 0;
  jointflow::mcap::ReadVisitor v;
  v.on_message = [&](const jointflow::mcap::Message& m) {
    ++messages;
    bytes += m.data.size();
  };
  auto r = jointflow::mcap::read_buffer(data + 1, size - 1, v, opt);
  if (r && r->messages != messages) std::abort();  // the report counts what was delivered
  if (bytes > size) std::abort();                  // nothing is invented
  return 0;
}
