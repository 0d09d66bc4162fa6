// Splitting by size and by duration: every part is a complete file with the schemas, channels and
// metadata, and the parts together hold every message once, in order.
#include <gtest/gtest.h>

#include "jointflow/mcap/split_writer.hpp"
#include "mcap_test_util.hpp"

namespace {

using namespace jftest;

std::vector<std::string> write_split(const std::string& base, const std::vector<Message>& msgs,
                                     const SplitOptions& sopt) {
  WriterOptions wopt;
  wopt.chunk_size = 4096;
  auto w = SplitWriter::create(base, wopt, sopt);
  EXPECT_TRUE(w);
  std::vector<std::string> closed;
  (*w)->on_part_closed = [&](const std::string& p) { closed.push_back(p); };
  EXPECT_TRUE((*w)->add_schema(test_schema(1)));
  EXPECT_TRUE((*w)->add_channel(test_channel(0, 1)));
  EXPECT_TRUE((*w)->add_channel(test_channel(1, 0)));
  EXPECT_TRUE((*w)->add_metadata({"test.meta", {{"a", "1"}}}));
  for (const auto& m : msgs) EXPECT_TRUE((*w)->write(m));
  EXPECT_TRUE((*w)->close());
  EXPECT_EQ(closed, (*w)->paths());
  return (*w)->paths();
}

void check_parts(const std::vector<std::string>& parts, const std::vector<Message>& msgs) {
  std::vector<Message> all;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    ReadReport rep;
    const auto got = read_messages(parts[i], &rep);
    EXPECT_TRUE(rep.complete) << parts[i];
    EXPECT_TRUE(rep.summary_crc_checked);
    EXPECT_FALSE(got.empty()) << parts[i];
    ASSERT_EQ(rep.metadata.size(), 2u);
    EXPECT_EQ(rep.metadata[0].name, "jointflow.part");
    EXPECT_EQ(rep.metadata[0].metadata.at("index"), std::to_string(i));
    EXPECT_EQ(rep.metadata[1].name, "test.meta");
    all.insert(all.end(), got.begin(), got.end());
  }
  EXPECT_EQ(all, msgs);
}

TEST(Split, BySize) {
  ScratchDir dir;
  const auto msgs = test_messages(4000, {0, 1});
  const std::uint64_t limit = 64 * 1024;
  const auto parts = write_split(dir.file("rec.mcap"), msgs, {limit, 0});
  ASSERT_GT(parts.size(), 3u);
  EXPECT_EQ(parts[0], dir.file("rec_000.mcap"));
  EXPECT_EQ(parts[1], dir.file("rec_001.mcap"));
  for (const auto& p : parts) {
    // The limit applies to the data; the summary written at close adds a little on top.
    EXPECT_LE(fs::file_size(p), limit + limit / 10) << p;
  }
  check_parts(parts, msgs);
}

TEST(Split, ByDuration) {
  ScratchDir dir;
  const auto msgs = test_messages(1000, {0, 1});  // 1 ms apart: 1 s in all
  const auto parts = write_split(dir.file("rec.mcap"), msgs, {0, 100'000'000});
  ASSERT_EQ(parts.size(), 10u);
  for (const auto& p : parts) {
    ReadReport rep;
    read_messages(p, &rep);
    ASSERT_TRUE(rep.statistics);
    EXPECT_LT(rep.statistics->message_end_time - rep.statistics->message_start_time, 100'000'000u);
  }
  check_parts(parts, msgs);
}

TEST(Split, NoLimitWritesExactlyThePathGiven) {
  ScratchDir dir;
  const auto msgs = test_messages(100, {0});
  WriterOptions wopt;
  auto w = SplitWriter::create(dir.file("one.mcap"), wopt, {});
  ASSERT_TRUE(w);
  ASSERT_TRUE((*w)->add_channel(test_channel(0, 0)));
  for (const auto& m : msgs) ASSERT_TRUE((*w)->write(m));
  ASSERT_TRUE((*w)->close());
  EXPECT_EQ((*w)->paths(), std::vector<std::string>{dir.file("one.mcap")});
  EXPECT_EQ(read_messages(dir.file("one.mcap")), msgs);
}

}  // namespace
