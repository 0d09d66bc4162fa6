#include "jointflow/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "jointflow/mcap/crc32.hpp"
#include "jointflow/mcap/record_codec.hpp"

namespace jointflow::mcap {

namespace {

Status write_all(int fd, const std::uint8_t* p, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return Status::io(path + ": write failed: " + std::strerror(errno));
    }
    p += k;
    n -= std::size_t(k);
  }
  return Status::ok();
}

}  // namespace

Result<std::unique_ptr<Writer>> Writer::create(const std::string& path, const WriterOptions& opt) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::io(path + ": cannot create: " + std::strerror(errno));
  std::unique_ptr<Writer> w(new Writer(path, fd, opt));
  Bytes start(kMagic.begin(), kMagic.end());
  encode(opt.header, start);
  if (Status s = w->append(start); !s) return s;
  return w;
}

Writer::Writer(std::string path, int fd, WriterOptions opt)
    : path_(std::move(path)), fd_(fd), opt_(std::move(opt)), data_crc_state_(kCrc32Init) {
  if (!opt_.clock) opt_.clock = std::chrono::steady_clock::now;
  chunk_.reserve(std::size_t(opt_.chunk_size) + 4096);
}

Writer::~Writer() { (void)close(); }

Status Writer::append(const Bytes& b) {
  if (!failed_) return failed_;
  if (Status s = write_all(fd_, b.data(), b.size(), path_); !s) {
    failed_ = s;
    return s;
  }
  data_crc_state_ = crc32_update(data_crc_state_, b.data(), b.size());
  offset_ += b.size();
  return Status::ok();
}

Status Writer::add_schema(const Schema& s) {
  if (s.id == 0) return Status::invalid("schema id 0 is reserved");
  auto [it, inserted] = schemas_.emplace(s.id, s);
  if (!inserted && !(it->second == s))
    return Status::invalid("schema id " + std::to_string(s.id) + " registered twice, differently");
  return Status::ok();
}

Status Writer::add_channel(const Channel& c) {
  if (c.schema_id != 0 && schemas_.count(c.schema_id) == 0)
    return Status::invalid("channel " + c.topic + ": unknown schema id " + std::to_string(c.schema_id));
  auto [it, inserted] = channels_.emplace(c.id, c);
  if (!inserted && !(it->second == c))
    return Status::invalid("channel id " + std::to_string(c.id) + " registered twice, differently");
  return Status::ok();
}

Status Writer::add_metadata(const Metadata& m) {
  if (closed()) return Status::invalid(path_ + ": writer is closed");
  scratch_.clear();
  encode(m, scratch_);
  const std::uint64_t at = offset_;
  if (Status s = append(scratch_); !s) return s;
  metadata_indexes_.push_back({at, scratch_.size(), m.name});
  ++stats_.metadata_count;
  return Status::ok();
}

Status Writer::emit_channel_records(std::uint16_t channel_id) {
  auto it = channels_.find(channel_id);
  if (it == channels_.end())
    return Status::invalid("message on unregistered channel " + std::to_string(channel_id));
  const Channel& c = it->second;
  if (c.schema_id != 0 && written_schemas_.insert(c.schema_id).second) {
    encode(schemas_.at(c.schema_id), chunk_);
    ++stats_.schema_count;
  }
  encode(c, chunk_);
  written_channels_.insert(channel_id);
  ++stats_.channel_count;
  return Status::ok();
}

Status Writer::write(const Message& m) {
  return write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
}

Status Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (!failed_) return failed_;
  if (closed()) return Status::invalid(path_ + ": writer is closed");
  if (written_channels_.count(channel_id) == 0) {
    if (Status s = emit_channel_records(channel_id); !s) return s;
  }
  if (!chunk_has_messages_) {
    chunk_has_messages_ = true;
    chunk_start_time_ = chunk_end_time_ = log_time;
    chunk_opened_ = opt_.clock();
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time);
  chunk_end_time_ = std::max(chunk_end_time_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  encode_message(channel_id, sequence, log_time, publish_time, data, size, chunk_);

  if (stats_.message_count == 0) {
    stats_.message_start_time = stats_.message_end_time = log_time;
  }
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_.size() >= opt_.chunk_size) return flush();
  return flush_if_due();
}

Status Writer::flush_if_due() {
  if (!chunk_has_messages_ || opt_.chunk_max_age.count() <= 0) return Status::ok();
  if (opt_.clock() - chunk_opened_ < opt_.chunk_max_age) return Status::ok();
  return flush();
}

Status Writer::flush() {
  if (!failed_) return failed_;
  if (chunk_.empty()) return Status::ok();
  ChunkHeader h;
  h.message_start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  h.message_end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  h.uncompressed_size = chunk_.size();
  h.uncompressed_crc = crc32(chunk_.data(), chunk_.size());

  scratch_.clear();
  std::size_t entries = 0;
  for (const auto& kv : chunk_index_) entries += kv.second.size();
  scratch_.reserve(chunk_.size() + 64 + 32 * chunk_index_.size() + 16 * entries);
  encode_chunk(h, chunk_, scratch_);
  ChunkIndex ci;
  ci.message_start_time = h.message_start_time;
  ci.message_end_time = h.message_end_time;
  ci.chunk_start_offset = offset_;
  ci.chunk_length = scratch_.size();
  ci.compressed_size = chunk_.size();
  ci.uncompressed_size = chunk_.size();
  // One Message Index per channel, right after the chunk, written in the same write(2).
  for (const auto& [channel, records] : chunk_index_) {
    ci.message_index_offsets[channel] = offset_ + scratch_.size();
    const std::size_t before = scratch_.size();
    MessageIndex mi{channel, records};
    encode(mi, scratch_);
    ci.message_index_length += scratch_.size() - before;
  }
  if (Status s = append(scratch_); !s) return s;
  if (opt_.sync_chunks && ::fdatasync(fd_) != 0) {
    failed_ = Status::io(path_ + ": fdatasync failed: " + std::strerror(errno));
    return failed_;
  }
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  return Status::ok();
}

Status Writer::close() {
  if (closed()) return failed_;
  Status result = flush();
  if (result) {
    Bytes out;
    encode(DataEnd{crc32_final(data_crc_state_)}, out);
    const std::uint64_t summary_start = offset_ + out.size();
    Bytes summary;
    std::vector<SummaryOffset> groups;
    // Each group is one opcode; its offset is recorded for the Summary Offset section.
    auto group = [&](Opcode op, auto&& emit) {
      const std::size_t before = summary.size();
      emit();
      if (summary.size() > before)
        groups.push_back({std::uint8_t(op), summary_start + before, summary.size() - before});
    };
    group(Opcode::Schema, [&] {
      for (auto id : written_schemas_) encode(schemas_.at(id), summary);
    });
    group(Opcode::Channel, [&] {
      for (auto id : written_channels_) encode(channels_.at(id), summary);
    });
    group(Opcode::Statistics, [&] { encode(stats_, summary); });
    group(Opcode::MetadataIndex, [&] {
      for (const auto& mi : metadata_indexes_) encode(mi, summary);
    });
    group(Opcode::ChunkIndex, [&] {
      for (const auto& ci : chunk_indexes_) encode(ci, summary);
    });
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& g : groups) encode(g, summary);

    Footer f{summary_start, summary_offset_start, 0};
    Bytes footer;
    encode(f, footer);
    std::uint32_t crc = crc32_update(kCrc32Init, summary.data(), summary.size());
    crc = crc32_update(crc, footer.data(), kFooterCrcPrefixSize);
    f.summary_crc = crc32_final(crc);
    footer.clear();
    encode(f, footer);

    out.insert(out.end(), summary.begin(), summary.end());
    out.insert(out.end(), footer.begin(), footer.end());
    out.insert(out.end(), kMagic.begin(), kMagic.end());
    result = append(out);
    if (result && opt_.sync_chunks && ::fdatasync(fd_) != 0)
      result = Status::io(path_ + ": fdatasync failed: " + std::strerror(errno));
  }
  if (::close(fd_) != 0 && result) result = Status::io(path_ + ": close failed: " + std::strerror(errno));
  fd_ = -1;
  if (!result && failed_) failed_ = result;
  return result;
}

}  // namespace jointflow::mcap
