#pragma once
// A Writer that starts a new file when the current one reaches a size or a duration.
//
// Each part is a complete MCAP file on its own: it gets the same header, every registered schema
// and channel (same ids), every metadata record, plus a "jointflow.part" metadata record with its
// index. With no limit set, there is one file at exactly `path`; with a limit, parts are named
// <stem>_000<ext>, <stem>_001<ext>, ... next to `path`.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "jointflow/mcap/writer.hpp"

namespace jointflow::mcap {

struct SplitOptions {
  std::uint64_t max_bytes = 0;        // 0 = no size limit
  std::uint64_t max_duration_ns = 0;  // 0 = no duration limit (message log_time span per part)
};

class SplitWriter {
 public:
  static Result<std::unique_ptr<SplitWriter>> create(const std::string& path, const WriterOptions& wopt,
                                                     const SplitOptions& sopt);
  ~SplitWriter();

  Status add_schema(const Schema& s);
  Status add_channel(const Channel& c);
  Status add_metadata(const Metadata& m);  // written now and repeated in every later part
  // Written in the current part only (e.g. end-of-session counts before close()).
  Status add_part_metadata(const Metadata& m) { return current_->add_metadata(m); }
  Status write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
               std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);
  Status write(const Message& m) {
    return write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
  }
  Status flush_if_due() { return current_->flush_if_due(); }
  Status flush() { return current_->flush(); }
  Status close();

  const std::vector<std::string>& paths() const { return paths_; }  // parts so far, in order
  std::uint64_t message_count() const { return total_messages_; }
  const Writer& current() const { return *current_; }
  // Called with the path of each part once it is closed and complete.
  std::function<void(const std::string&)> on_part_closed;

 private:
  SplitWriter(std::string path, WriterOptions w, SplitOptions s)
      : base_(std::move(path)), wopt_(std::move(w)), sopt_(s) {}
  std::string part_path(std::size_t index) const;
  Status open_part();
  Status rotate();

  std::string base_;
  WriterOptions wopt_;
  SplitOptions sopt_;
  std::unique_ptr<Writer> current_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<Metadata> metadata_;
  std::vector<std::string> paths_;
  std::uint64_t part_first_time_ = 0;
  std::uint64_t total_messages_ = 0;
  bool closed_ = false;
};

}  // namespace jointflow::mcap
