#pragma once
// An MCAP writer built for recording that may be killed at any moment.
//
// Messages go into uncompressed chunks. A chunk is closed, written with write(2) and followed by
// its Message Index records when it reaches `chunk_size` bytes or when its first message is
// `chunk_max_age` old, whichever comes first; the caller also calls flush_if_due() periodically so
// a quiet stream is not held back. What has been write(2)-ten survives a SIGKILL of the process,
// so a kill loses at most the open chunk, i.e. at most `chunk_max_age` of data. Every chunk carries
// the CRC of its records. close() writes DataEnd (CRC of the whole data section), the summary
// (schemas, channels, statistics, metadata and chunk indexes, summary offsets), the footer with
// the summary CRC, and the trailing magic.
//
// Schemas and channels are registered up front and written into the first chunk that uses them,
// so they are covered by a chunk CRC and every chunk is readable with what precedes it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "jointflow/mcap/records.hpp"
#include "jointflow/status.hpp"

namespace jointflow::mcap {

struct WriterOptions {
  Header header{"x-jointflow", "jointflow-mcap"};
  std::uint64_t chunk_size = 1u << 20;  // bytes of records before a chunk is closed
  // Crash-safety bound: a chunk is closed once its first message is this old. Zero disables it
  // (offline tools such as `recover`, where only the size matters).
  std::chrono::nanoseconds chunk_max_age = std::chrono::milliseconds(500);
  bool sync_chunks = false;  // also fdatasync() each chunk: survives power loss, not only a kill
  // Monotonic clock for chunk ages; replaceable so tests can drive time.
  std::function<std::chrono::steady_clock::time_point()> clock = std::chrono::steady_clock::now;
};

class Writer {
 public:
  // Creates (truncates) `path` and writes the magic and the Header at once.
  static Result<std::unique_ptr<Writer>> create(const std::string& path, const WriterOptions& opt);
  ~Writer();  // closes the file if close() was not called (errors are then lost)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Registration. Ids are the caller's (schema ids must not be 0). Registering an identical record
  // twice is accepted; a different record under a used id is an InvalidArgument.
  Status add_schema(const Schema& s);
  Status add_channel(const Channel& c);
  // Metadata records go straight to the data section (they may not be inside chunks).
  Status add_metadata(const Metadata& m);

  Status write(const Message& m);
  Status write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
               std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);

  Status flush_if_due();  // closes the open chunk if it is older than chunk_max_age
  Status flush();         // closes the open chunk now (no-op when it is empty)
  Status close();         // idempotent

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return offset_ + chunk_.size(); }  // file bytes + open chunk
  std::uint64_t message_count() const { return stats_.message_count; }
  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  bool closed() const { return fd_ < 0; }

 private:
  Writer(std::string path, int fd, WriterOptions opt);
  Status append(const Bytes& b);  // to the file, through the data-section CRC
  Status emit_channel_records(std::uint16_t channel_id);

  std::string path_;
  int fd_ = -1;
  WriterOptions opt_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_state_;
  Status failed_;  // the first I/O error; every later call returns it

  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::set<std::uint16_t> written_schemas_, written_channels_;

  // The open chunk.
  Bytes chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::chrono::steady_clock::time_point chunk_opened_{};

  // The summary, built as the file is written.
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  Bytes scratch_;
};

}  // namespace jointflow::mcap
