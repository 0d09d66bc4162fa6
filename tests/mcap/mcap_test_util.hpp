#pragma once
// Shared by the MCAP tests: a scratch directory, deterministic message streams, whole-file I/O.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "jointflow/mcap/reader.hpp"
#include "jointflow/mcap/writer.hpp"

namespace jftest {

namespace fs = std::filesystem;
using namespace jointflow::mcap;

// A fresh directory per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("jf_mcap_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

inline Bytes slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
inline void spit(const std::string& path, const Bytes& b, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(n));
}

inline Schema test_schema(std::uint16_t id) {
  return Schema{id, "test.Blob" + std::to_string(id), "x-test", Bytes{1, 2, 3, std::uint8_t(id)}};
}
inline Channel test_channel(std::uint16_t id, std::uint16_t schema) {
  return Channel{id, schema, "topic/" + std::to_string(id), "x-test", {{"k", "v" + std::to_string(id)}}};
}

// n messages over the given channels, payloads of random length and bytes, times 1 ms apart.
inline std::vector<Message> test_messages(std::size_t n, std::vector<std::uint16_t> channels,
                                          std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::vector<Message> out;
  for (std::size_t i = 0; i < n; ++i) {
    Message m;
    m.channel_id = channels[i % channels.size()];
    m.sequence = std::uint32_t(i);
    m.log_time = 1'000'000'000ull + i * 1'000'000ull;
    m.publish_time = m.log_time - 1234;
    m.data.resize(rng() % 200);
    for (auto& b : m.data) b = std::uint8_t(rng());
    out.push_back(std::move(m));
  }
  return out;
}

// Writes a file with two schemas, three channels and the messages; chunks of `chunk_size`.
inline void write_test_file(const std::string& path, const std::vector<Message>& msgs,
                            std::uint64_t chunk_size = 4096) {
  WriterOptions opt;
  opt.chunk_size = chunk_size;
  opt.chunk_max_age = std::chrono::nanoseconds(0);
  auto w = Writer::create(path, opt);
  ASSERT_TRUE(w) << w.status().message();
  ASSERT_TRUE((*w)->add_schema(test_schema(1)));
  ASSERT_TRUE((*w)->add_schema(test_schema(2)));
  ASSERT_TRUE((*w)->add_channel(test_channel(0, 1)));
  ASSERT_TRUE((*w)->add_channel(test_channel(1, 2)));
  ASSERT_TRUE((*w)->add_channel(test_channel(2, 0)));
  ASSERT_TRUE((*w)->add_metadata({"test.meta", {{"a", "1"}, {"b", "two"}}}));
  for (const auto& m : msgs) ASSERT_TRUE((*w)->write(m));
  ASSERT_TRUE((*w)->close());
}

inline std::vector<Message> read_messages(const std::string& path, ReadReport* report = nullptr,
                                          bool tolerate = false) {
  std::vector<Message> got;
  ReadVisitor v;
  v.on_message = [&](const Message& m) { got.push_back(m); };
  ReadOptions o;
  o.tolerate_damage = tolerate;
  auto r = read_file(path, v, o);
  EXPECT_TRUE(r) << r.status().message();
  if (r && report) *report = *r;
  return got;
}

}  // namespace jftest
