// A flipped byte anywhere in a complete file is detected (chunk CRC, data-section CRC, summary
// CRC, magic and structure checks), and `recover` keeps only what precedes the damage.
// "Detected" means an error, or for a flip in the trailing magic, which makes the file look cut
// after its data section, a report that the file is not complete.
#include <gtest/gtest.h>

#include "jointflow/mcap/recover.hpp"
#include "mcap_test_util.hpp"

namespace {

using namespace jftest;

TEST(Corruption, EveryFlippedByteIsDetected) {
  ScratchDir dir;
  const auto msgs = test_messages(60, {0, 1, 2}, 3);
  write_test_file(dir.file("a.mcap"), msgs, 1024);
  const Bytes f = slurp(dir.file("a.mcap"));
  ASSERT_TRUE(read_buffer(f.data(), f.size()));
  std::size_t undetected = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (std::uint8_t mask : {std::uint8_t(0x01), std::uint8_t(0x80)}) {
      Bytes g = f;
      g[i] ^= mask;
      auto r = read_buffer(g.data(), g.size());
      if (r && r->complete) {
        ++undetected;
        ADD_FAILURE() << "flip of bit mask " << int(mask) << " at offset " << i << " of " << f.size()
                      << " was not detected";
      }
    }
    if (undetected > 5) break;
  }
}

TEST(Corruption, DamagedChunkIsReportedAndRecoverStopsBeforeIt) {
  ScratchDir dir;
  const auto msgs = test_messages(2000, {0, 1});
  write_test_file(dir.file("a.mcap"), msgs, 4096);
  Bytes f = slurp(dir.file("a.mcap"));
  ReadReport rep;
  read_messages(dir.file("a.mcap"), &rep);
  ASSERT_GT(rep.chunk_indexes.size(), 4u);
  const auto& third = rep.chunk_indexes[2];
  f[third.chunk_start_offset + third.chunk_length - 10] ^= 0x40;  // inside its records
  spit(dir.file("bad.mcap"), f, f.size());

  auto strict = read_file(dir.file("bad.mcap"));
  ASSERT_FALSE(strict);
  EXPECT_NE(strict.status().message().find("CRC mismatch"), std::string::npos) << strict.status().message();

  auto rec = recover(dir.file("bad.mcap"), dir.file("fixed.mcap"));
  ASSERT_TRUE(rec) << rec.status().message();
  EXPECT_NE(rec->reason.find("CRC"), std::string::npos);
  EXPECT_EQ(rec->kept_bytes, third.chunk_start_offset);
  const auto got = read_messages(dir.file("fixed.mcap"));
  ASSERT_FALSE(got.empty());
  ASSERT_LT(got.size(), msgs.size());
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], msgs[i]);
}

TEST(Corruption, NotAnMcapFileIsRefused) {
  ScratchDir dir;
  spit(dir.file("x.mcap"), Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'}, 11);
  auto r = read_file(dir.file("x.mcap"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("bad magic"), std::string::npos);
  EXPECT_FALSE(read_file(dir.file("missing.mcap")));
}

}  // namespace
