// Compares the payloads of one topic in two recordings (timestamps differ between a recording and
// the re-recording of its replay; payloads must not). DDS keeps the order of each instance (key)
// but not the interleaving of different keys, so the payloads are compared as sorted multisets:
// every sample bit-identical, none lost, none duplicated. Per-key order and gaps are checked by
// `jointflow-record info` (sequence numbers) in the test script.
// usage: mcap_payload_diff A.mcap B.mcap TOPIC    exit 0 = identical, 1 = different
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "jointflow/mcap/reader.hpp"

using namespace jointflow::mcap;
using jointflow::Result;

static Result<std::vector<Bytes>> payloads(const std::string& path, const std::string& topic) {
  std::vector<Bytes> out;
  std::vector<std::uint16_t> ids;
  ReadVisitor v;
  v.on_channel = [&](const Channel& c) {
    if (c.topic == topic) ids.push_back(c.id);
  };
  v.on_message = [&](const Message& m) {
    for (auto id : ids)
      if (id == m.channel_id) out.push_back(m.data);
  };
  auto r = read_file(path, v);
  if (!r) return r.status();
  return out;
}

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s A.mcap B.mcap TOPIC\n", argv[0]);
    return 2;
  }
  auto a = payloads(argv[1], argv[3]);
  auto b = payloads(argv[2], argv[3]);
  if (!a || !b) {
    std::fprintf(stderr, "%s\n", (!a ? a.status() : b.status()).message().c_str());
    return 2;
  }
  if (a->size() != b->size()) {
    std::printf("DIFFERENT: %zu vs %zu messages on %s\n", a->size(), b->size(), argv[3]);
    return 1;
  }
  std::size_t reordered = 0;
  for (std::size_t i = 0; i < a->size(); ++i)
    if ((*a)[i] != (*b)[i]) ++reordered;
  if (reordered > 0) {
    std::sort(a->begin(), a->end());
    std::sort(b->begin(), b->end());
    for (std::size_t i = 0; i < a->size(); ++i)
      if ((*a)[i] != (*b)[i]) {
        std::printf("DIFFERENT: sorted message %zu of %zu on %s\n", i, a->size(), argv[3]);
        return 1;
      }
  }
  std::printf("IDENTICAL: %zu messages on %s (%zu interleaved differently across keys)\n",
              a->size(), argv[3], reordered);
  return 0;
}
