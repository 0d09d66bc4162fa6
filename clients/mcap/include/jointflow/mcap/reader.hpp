#pragma once
// A linear MCAP reader that checks everything it can and tolerates a truncated tail.
//
// It walks the data section record by record. A record that runs past the end of the file is the
// cut left by a killed writer: reading stops there without error and the report says `truncated`;
// everything before it has been delivered (a chunk's messages are delivered only once the whole
// chunk is present and its CRC matches). In a complete file it also checks the DataEnd CRC of the
// data section, the Footer and trailing magic, and the summary CRC, and loads the summary.
//
// Damage (a CRC mismatch, a malformed record, a cut in a file that has a valid footer) is an error
// (DataError/ParseError) unless `tolerate_damage` is set; then reading stops at the first damaged
// record, and `damage` says what and where (this is what `recover` uses).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "jointflow/mcap/records.hpp"
#include "jointflow/status.hpp"

namespace jointflow::mcap {

struct ReadOptions {
  bool verify_crcs = true;
  bool tolerate_damage = false;
};

// Callbacks; any may be empty. Schema and Channel are delivered once per id (the first time seen).
struct ReadVisitor {
  std::function<void(const Header&)> on_header;
  std::function<void(const Schema&)> on_schema;
  std::function<void(const Channel&)> on_channel;
  std::function<void(const Message&)> on_message;
  std::function<void(const Metadata&)> on_metadata;
};

struct ReadReport {
  Header header;
  std::uint64_t file_size = 0;
  bool complete = false;   // DataEnd, footer and trailing magic present and consistent
  bool truncated = false;  // the file ends inside the data section (or inside the summary)
  // Offset just past the last whole data-section record that was read (chunk, index, metadata...).
  std::uint64_t valid_data_end = 0;
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t chunk_crcs_checked = 0;
  bool data_crc_checked = false;     // DataEnd had a CRC and it matched
  bool summary_crc_checked = false;  // the footer had a CRC and it matched
  std::optional<Statistics> statistics;  // from the summary
  std::vector<ChunkIndex> chunk_indexes;  // from the summary
  std::vector<Schema> schemas;       // every distinct schema seen, in order
  std::vector<Channel> channels;     // every distinct channel seen, in order
  std::vector<Metadata> metadata;    // every metadata record, in order
  std::string damage;                // with tolerate_damage: what stopped the read ("" = nothing)
  std::vector<std::string> warnings;
};

// Reads a file in memory (tests, and files already mapped).
Result<ReadReport> read_buffer(const std::uint8_t* data, std::size_t size,
                               const ReadVisitor& visitor = {}, const ReadOptions& opt = {});
// Maps and reads a file. Errors name the file.
Result<ReadReport> read_file(const std::string& path, const ReadVisitor& visitor = {},
                             const ReadOptions& opt = {});

}  // namespace jointflow::mcap
