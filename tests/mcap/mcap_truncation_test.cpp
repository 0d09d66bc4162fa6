// A recording cut at any offset (a writer killed mid-write) is read up to its last whole chunk,
// and `recover` turns it into a complete file holding exactly those messages.
#include <gtest/gtest.h>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include "jointflow/mcap/record_codec.hpp"
#include "jointflow/mcap/recover.hpp"
#include "mcap_test_util.hpp"

namespace {

using namespace jftest;

struct ChunkSpan {
  std::uint64_t end;       // offset just past the chunk record
  std::size_t messages;    // messages inside
};

std::vector<ChunkSpan> chunk_spans(const Bytes& f, const ReadReport& rep) {
  std::vector<ChunkSpan> out;
  for (const auto& ci : rep.chunk_indexes) {
    auto c = decode_chunk(f.data() + ci.chunk_start_offset + 9, ci.chunk_length - 9);
    EXPECT_TRUE(c);
    std::size_t n = 0;
    for (std::uint64_t p = 0; p < c->records_size;) {
      std::uint64_t len = 0;
      for (int i = 7; i >= 0; --i) len = (len << 8) | c->records[p + 1 + i];
      if (c->records[p] == std::uint8_t(Opcode::Message)) ++n;
      p += 9 + len;
    }
    out.push_back({ci.chunk_start_offset + ci.chunk_length, n});
  }
  return out;
}

std::size_t expected_messages(const std::vector<ChunkSpan>& spans, std::uint64_t cut) {
  std::size_t n = 0;
  for (const auto& s : spans)
    if (s.end <= cut) n += s.messages;
  return n;
}

void check_cut(const std::string& dir_file, const std::string& out_file, const Bytes& f,
               const std::vector<Message>& msgs, const std::vector<ChunkSpan>& spans, std::uint64_t cut) {
  SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(f.size()));
  spit(dir_file, f, cut);
  const std::size_t want = expected_messages(spans, cut);

  ReadReport rep;
  const auto got = read_messages(dir_file, &rep);  // strict: a cut is not an error
  ASSERT_EQ(got.size(), want);
  for (std::size_t i = 0; i < want; ++i) ASSERT_EQ(got[i], msgs[i]);
  EXPECT_EQ(rep.truncated, cut < f.size());

  auto rec = recover(dir_file, out_file);
  ASSERT_TRUE(rec) << rec.status().message();
  EXPECT_EQ(rec->messages, want);
  ReadReport after;
  const auto fixed = read_messages(out_file, &after);
  EXPECT_TRUE(after.complete);
  EXPECT_TRUE(after.data_crc_checked);
  EXPECT_TRUE(after.summary_crc_checked);
  ASSERT_EQ(fixed.size(), want);
  for (std::size_t i = 0; i < want; ++i) ASSERT_EQ(fixed[i], msgs[i]);
  ASSERT_FALSE(after.metadata.empty());
  EXPECT_EQ(after.metadata.back().name, "jointflow.recovery");
}

TEST(Truncation, RandomCutsRecoverEveryWholeChunk) {
  ScratchDir dir;
  const auto msgs = test_messages(3000, {0, 1, 2}, 7);
  write_test_file(dir.file("full.mcap"), msgs, 2048);
  const Bytes f = slurp(dir.file("full.mcap"));
  ReadReport rep;
  read_messages(dir.file("full.mcap"), &rep);
  const auto spans = chunk_spans(f, rep);
  ASSERT_GT(spans.size(), 20u);

  std::vector<std::uint64_t> cuts = {0, 1, 7, 8, 9, 20, f.size() - 1, f.size()};
  for (const auto& s : spans) {  // around chunk ends, where off-by-one errors live
    cuts.push_back(s.end - 1);
    cuts.push_back(s.end);
    cuts.push_back(s.end + 1);
  }
  std::mt19937_64 rng(42);
  for (int i = 0; i < 150; ++i) cuts.push_back(rng() % f.size());
  for (auto cut : cuts) check_cut(dir.file("cut.mcap"), dir.file("fixed.mcap"), f, msgs, spans, cut);
}

TEST(Truncation, RecoverOfACompleteFileKeepsEverything) {
  ScratchDir dir;
  const auto msgs = test_messages(500, {0, 1});
  write_test_file(dir.file("full.mcap"), msgs);
  auto rec = recover(dir.file("full.mcap"), dir.file("copy.mcap"));
  ASSERT_TRUE(rec);
  EXPECT_TRUE(rec->input_was_complete);
  EXPECT_EQ(read_messages(dir.file("copy.mcap")), msgs);
}

// The crash-safety promise itself: a writer process killed with SIGKILL loses at most the open
// chunk, i.e. at most chunk_max_age of messages.
TEST(Truncation, SigkilledWriterLosesLessThanOneSecond) {
  ScratchDir dir;
  const std::string path = dir.file("killed.mcap");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    WriterOptions opt;
    opt.chunk_max_age = std::chrono::milliseconds(500);
    auto w = Writer::create(path, opt);
    if (!w || !(*w)->add_channel(test_channel(0, 0))) ::_exit(2);
    Bytes payload(100, 0xAB);
    for (std::uint32_t i = 0;; ++i) {  // ~1 kHz until killed
      const auto now = std::uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                         std::chrono::system_clock::now().time_since_epoch()).count());
      if (!(*w)->write(0, i, now, now, payload.data(), payload.size())) ::_exit(3);
      ::usleep(1000);
    }
  }
  ::usleep(2'300'000);
  const auto killed_at = std::uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                           std::chrono::system_clock::now().time_since_epoch()).count());
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "writer exited early with " << WEXITSTATUS(status);

  ReadReport rep;
  const auto got = read_messages(path, &rep);
  EXPECT_TRUE(rep.truncated);
  ASSERT_FALSE(got.empty());
  const double lost_s = double(killed_at - got.back().log_time) * 1e-9;
  EXPECT_LT(lost_s, 1.0) << "the last message on disk is " << lost_s << " s older than the kill";
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].sequence, i);  // no hole before it
  auto rec = recover(path, dir.file("recovered.mcap"));
  ASSERT_TRUE(rec) << rec.status().message();
  EXPECT_EQ(read_messages(dir.file("recovered.mcap")).size(), got.size());
}

}  // namespace
