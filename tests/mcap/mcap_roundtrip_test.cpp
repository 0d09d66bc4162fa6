// Write -> read gives back every message bit for bit, and the summary (statistics, chunk and
// message indexes) describes the file exactly.
#include <gtest/gtest.h>

#include "jointflow/mcap/crc32.hpp"
#include "jointflow/mcap/record_codec.hpp"
#include "mcap_test_util.hpp"

namespace {

using namespace jftest;

TEST(Crc32, KnownVectors) {
  EXPECT_EQ(crc32("", 0), 0u);
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);  // the standard check value of CRC-32/IEEE
  // Incremental updates in odd-sized pieces give the same value (exercises the 8-byte path).
  std::string s(1000, '\0');
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = char(i * 7 + 3);
  Crc32 c;
  for (std::size_t i = 0; i < s.size(); i += 13) c.update(s.data() + i, std::min<std::size_t>(13, s.size() - i));
  EXPECT_EQ(c.value(), crc32(s.data(), s.size()));
}

TEST(RecordCodec, HeaderBytesFollowTheSpecification) {
  Bytes b;
  encode(Header{"p", "lib"}, b);
  const Bytes want = {0x01, 12, 0, 0, 0, 0, 0, 0, 0,  // opcode, content length (u64 LE)
                      1, 0, 0, 0, 'p', 3, 0, 0, 0, 'l', 'i', 'b'};
  EXPECT_EQ(b, want);
}

TEST(RecordCodec, EveryRecordDecodesToWhatWasEncoded) {
  Channel c{7, 3, "a/b", "protobuf", {{"x", "1"}, {"y", ""}}};
  Bytes b;
  encode(c, b);
  auto d = decode_channel(b.data() + 9, b.size() - 9);
  ASSERT_TRUE(d);
  EXPECT_EQ(*d, c);
  ChunkIndex ci{1, 2, 3, 4, {{1, 10}, {2, 20}}, 5, "", 6, 6};
  b.clear();
  encode(ci, b);
  auto di = decode_chunk_index(b.data() + 9, b.size() - 9);
  ASSERT_TRUE(di);
  EXPECT_EQ(di->message_index_offsets, ci.message_index_offsets);
  EXPECT_EQ(di->uncompressed_size, 6u);
  // A content shorter than its fields is a ParseError, not an out-of-bounds read.
  EXPECT_FALSE(decode_channel(b.data() + 9, 5));
}

TEST(RoundTrip, MessagesComeBackBitIdentical) {
  ScratchDir dir;
  const auto msgs = test_messages(5000, {0, 1, 2});
  write_test_file(dir.file("a.mcap"), msgs);
  ReadReport rep;
  const auto got = read_messages(dir.file("a.mcap"), &rep);
  ASSERT_EQ(got.size(), msgs.size());
  for (std::size_t i = 0; i < msgs.size(); ++i) ASSERT_EQ(got[i], msgs[i]) << "message " << i;
  EXPECT_TRUE(rep.complete);
  EXPECT_FALSE(rep.truncated);
  EXPECT_TRUE(rep.data_crc_checked);
  EXPECT_TRUE(rep.summary_crc_checked);
  EXPECT_EQ(rep.chunk_crcs_checked, rep.chunks);
  EXPECT_GT(rep.chunks, 10u);
  EXPECT_TRUE(rep.warnings.empty()) << rep.warnings.front();
  EXPECT_EQ(rep.header.profile, "x-jointflow");
  ASSERT_EQ(rep.metadata.size(), 1u);
  EXPECT_EQ(rep.metadata[0].metadata.at("b"), "two");
  ASSERT_EQ(rep.schemas.size(), 2u);
  EXPECT_EQ(rep.schemas[1], test_schema(2));
  ASSERT_EQ(rep.channels.size(), 3u);
  EXPECT_EQ(rep.channels[2], test_channel(2, 0));
  ASSERT_TRUE(rep.statistics);
  EXPECT_EQ(rep.statistics->message_count, msgs.size());
  EXPECT_EQ(rep.statistics->chunk_count, rep.chunks);
  EXPECT_EQ(rep.statistics->schema_count, 2u);
  EXPECT_EQ(rep.statistics->channel_count, 3u);
  EXPECT_EQ(rep.statistics->metadata_count, 1u);
  EXPECT_EQ(rep.statistics->message_start_time, msgs.front().log_time);
  EXPECT_EQ(rep.statistics->message_end_time, msgs.back().log_time);
  EXPECT_EQ(rep.statistics->channel_message_counts.at(1), (msgs.size() + 1) / 3);  // i % 3 == 1
}

// The indexes are what random-access readers (the TypeScript reference reader among them) use;
// check them against the bytes directly rather than through our own reader.
TEST(RoundTrip, ChunkAndMessageIndexesPointAtTheRightRecords) {
  ScratchDir dir;
  const auto msgs = test_messages(2000, {0, 1});
  write_test_file(dir.file("a.mcap"), msgs);
  const Bytes f = slurp(dir.file("a.mcap"));
  ReadReport rep;
  read_messages(dir.file("a.mcap"), &rep);
  ASSERT_EQ(rep.chunk_indexes.size(), rep.chunks);
  std::size_t indexed = 0;
  for (const auto& ci : rep.chunk_indexes) {
    ASSERT_EQ(f[ci.chunk_start_offset], std::uint8_t(Opcode::Chunk));
    auto chunk = decode_chunk(f.data() + ci.chunk_start_offset + 9, ci.chunk_length - 9);
    ASSERT_TRUE(chunk);
    EXPECT_EQ(chunk->header.message_start_time, ci.message_start_time);
    EXPECT_EQ(chunk->records_size, ci.uncompressed_size);
    std::uint64_t mi_bytes = 0;
    for (const auto& [channel, off] : ci.message_index_offsets) {
      ASSERT_EQ(f[off], std::uint8_t(Opcode::MessageIndex));
      std::uint64_t len = 0;
      for (int i = 7; i >= 0; --i) len = (len << 8) | f[off + 1 + i];
      mi_bytes += 9 + len;
      auto mi = decode_message_index(f.data() + off + 9, len);
      ASSERT_TRUE(mi);
      EXPECT_EQ(mi->channel_id, channel);
      for (const auto& [t, at] : mi->records) {
        ASSERT_EQ(chunk->records[at], std::uint8_t(Opcode::Message));
        auto m = decode_message(chunk->records + at + 9, 22);  // fixed fields only
        ASSERT_TRUE(m);
        EXPECT_EQ(m->channel_id, channel);
        EXPECT_EQ(m->log_time, t);
        ++indexed;
      }
    }
    EXPECT_EQ(mi_bytes, ci.message_index_length);
  }
  EXPECT_EQ(indexed, msgs.size());
}

TEST(RoundTrip, EmptyFileIsComplete) {
  ScratchDir dir;
  write_test_file(dir.file("e.mcap"), {});
  ReadReport rep;
  EXPECT_TRUE(read_messages(dir.file("e.mcap"), &rep).empty());
  EXPECT_TRUE(rep.complete);
  EXPECT_TRUE(rep.summary_crc_checked);
  EXPECT_EQ(rep.chunks, 0u);
  EXPECT_TRUE(rep.channels.empty());  // channels are written with their first message only
}

TEST(RoundTrip, ChunkIsClosedWhenItsFirstMessageGetsOld) {
  ScratchDir dir;
  auto now = std::chrono::steady_clock::time_point{};
  WriterOptions opt;
  opt.chunk_max_age = std::chrono::milliseconds(500);
  opt.clock = [&] { return now; };
  auto w = Writer::create(dir.file("age.mcap"), opt);
  ASSERT_TRUE(w);
  ASSERT_TRUE((*w)->add_channel(test_channel(0, 0)));
  const auto msgs = test_messages(10, {0});
  for (int i = 0; i < 4; ++i) ASSERT_TRUE((*w)->write(msgs[i]));
  EXPECT_EQ((*w)->chunk_indexes().size(), 0u);
  now += std::chrono::milliseconds(499);
  ASSERT_TRUE((*w)->flush_if_due());
  EXPECT_EQ((*w)->chunk_indexes().size(), 0u);
  now += std::chrono::milliseconds(1);
  ASSERT_TRUE((*w)->flush_if_due());  // the periodic call, with no new message
  EXPECT_EQ((*w)->chunk_indexes().size(), 1u);
  // The chunk is on disk now: a reader of the unfinished file sees those 4 messages.
  ReadReport rep;
  EXPECT_EQ(read_messages(dir.file("age.mcap"), &rep).size(), 4u);
  EXPECT_TRUE(rep.truncated);
  ASSERT_TRUE((*w)->write(msgs[4]));
  now += std::chrono::milliseconds(600);
  ASSERT_TRUE((*w)->write(msgs[5]));  // a write also closes an old chunk
  EXPECT_EQ((*w)->chunk_indexes().size(), 2u);
  ASSERT_TRUE((*w)->close());
  EXPECT_EQ(read_messages(dir.file("age.mcap")).size(), 6u);
}

TEST(Writer, RejectsConflictingRegistrations) {
  ScratchDir dir;
  auto w = Writer::create(dir.file("c.mcap"), {});
  ASSERT_TRUE(w);
  EXPECT_FALSE((*w)->add_schema(test_schema(0)));  // id 0 is reserved
  ASSERT_TRUE((*w)->add_schema(test_schema(1)));
  EXPECT_TRUE((*w)->add_schema(test_schema(1)));  // identical: fine
  Schema other = test_schema(1);
  other.name = "other";
  EXPECT_FALSE((*w)->add_schema(other));
  EXPECT_FALSE((*w)->add_channel(test_channel(0, 9)));  // unknown schema
  EXPECT_FALSE((*w)->write(test_messages(1, {5})[0]));   // unknown channel
}

}  // namespace
