#pragma once
// Serialisation of MCAP records: little-endian integers, uint32-length-prefixed strings, maps and
// arrays, as the specification's "Serialization" section defines them.
//
// encode_*() append a whole record (opcode, length, content) to `out`. decode_*() parse a record's
// content (without the 9-byte prefix); they check every length against the content size, so a
// damaged record is reported as a ParseError, never read out of bounds. Bytes past the known fields
// are ignored, as the specification asks (records may grow new trailing fields).
#include <cstddef>
#include <cstdint>

#include "jointflow/mcap/records.hpp"
#include "jointflow/status.hpp"

namespace jointflow::mcap {

void encode(const Header& r, Bytes& out);
void encode(const Footer& r, Bytes& out);
void encode(const Schema& r, Bytes& out);
void encode(const Channel& r, Bytes& out);
void encode(const Message& r, Bytes& out);
// A message record from its parts, so the recorder need not copy the payload into a Message first.
void encode_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                    std::uint64_t publish_time, const std::uint8_t* data, std::size_t size,
                    Bytes& out);
void encode_chunk(const ChunkHeader& h, const Bytes& records, Bytes& out);
void encode(const MessageIndex& r, Bytes& out);
void encode(const ChunkIndex& r, Bytes& out);
void encode(const Statistics& r, Bytes& out);
void encode(const Metadata& r, Bytes& out);
void encode(const MetadataIndex& r, Bytes& out);
void encode(const SummaryOffset& r, Bytes& out);
void encode(const DataEnd& r, Bytes& out);

// The bytes of the Footer up to and including summary_offset_start: the summary CRC covers them.
inline constexpr std::size_t kFooterCrcPrefixSize = kRecordPrefixSize + 8 + 8;
inline constexpr std::size_t kFooterRecordSize = kRecordPrefixSize + 8 + 8 + 4;
inline constexpr std::size_t kDataEndRecordSize = kRecordPrefixSize + 4;

Result<Header> decode_header(const std::uint8_t* p, std::size_t n);
Result<Footer> decode_footer(const std::uint8_t* p, std::size_t n);
Result<Schema> decode_schema(const std::uint8_t* p, std::size_t n);
Result<Channel> decode_channel(const std::uint8_t* p, std::size_t n);
Result<Message> decode_message(const std::uint8_t* p, std::size_t n);
// The chunk's fixed fields; `records`/`records_size` point into the caller's buffer.
struct ChunkView {
  ChunkHeader header;
  const std::uint8_t* records = nullptr;
  std::uint64_t records_size = 0;
};
Result<ChunkView> decode_chunk(const std::uint8_t* p, std::size_t n);
Result<MessageIndex> decode_message_index(const std::uint8_t* p, std::size_t n);
Result<ChunkIndex> decode_chunk_index(const std::uint8_t* p, std::size_t n);
Result<Statistics> decode_statistics(const std::uint8_t* p, std::size_t n);
Result<Metadata> decode_metadata(const std::uint8_t* p, std::size_t n);
Result<MetadataIndex> decode_metadata_index(const std::uint8_t* p, std::size_t n);
Result<SummaryOffset> decode_summary_offset(const std::uint8_t* p, std::size_t n);
Result<DataEnd> decode_data_end(const std::uint8_t* p, std::size_t n);

}  // namespace jointflow::mcap
