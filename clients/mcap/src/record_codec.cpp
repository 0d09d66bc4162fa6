// Record (de)serialisation. One encode and one decode per record type; layouts are the
// specification's tables, field by field.
#include "jointflow/mcap/record_codec.hpp"

#include "byte_io.hpp"

namespace jointflow::mcap {

using namespace detail;

const char* to_string(Opcode op) {
  switch (op) {
    case Opcode::Header: return "Header";
    case Opcode::Footer: return "Footer";
    case Opcode::Schema: return "Schema";
    case Opcode::Channel: return "Channel";
    case Opcode::Message: return "Message";
    case Opcode::Chunk: return "Chunk";
    case Opcode::MessageIndex: return "MessageIndex";
    case Opcode::ChunkIndex: return "ChunkIndex";
    case Opcode::Attachment: return "Attachment";
    case Opcode::AttachmentIndex: return "AttachmentIndex";
    case Opcode::Statistics: return "Statistics";
    case Opcode::Metadata: return "Metadata";
    case Opcode::MetadataIndex: return "MetadataIndex";
    case Opcode::SummaryOffset: return "SummaryOffset";
    case Opcode::DataEnd: return "DataEnd";
  }
  return "Unknown";
}

namespace {

void put_map(Bytes& out, const KeyValues& kv) {
  const std::size_t at = out.size();
  put_u32(out, 0);
  for (const auto& [k, v] : kv) {
    put_string(out, k);
    put_string(out, v);
  }
  patch_u32(out, at, std::uint32_t(out.size() - at - 4));
}

void put_map(Bytes& out, const std::map<std::uint16_t, std::uint64_t>& m) {
  put_u32(out, std::uint32_t(m.size() * 10));
  for (const auto& [k, v] : m) {
    put_u16(out, k);
    put_u64(out, v);
  }
}

bool get_map(Cursor& c, KeyValues& kv) {
  std::uint32_t len = 0;
  const std::uint8_t* p = nullptr;
  if (!c.get_sized(len, p)) return false;
  Cursor m(p, len);
  while (m.remaining() > 0) {
    std::string k, v;
    if (!m.get_string(k) || !m.get_string(v)) return false;
    kv[std::move(k)] = std::move(v);
  }
  return true;
}

bool get_map(Cursor& c, std::map<std::uint16_t, std::uint64_t>& out) {
  std::uint32_t len = 0;
  const std::uint8_t* p = nullptr;
  if (!c.get_sized(len, p) || len % 10 != 0) return false;
  Cursor m(p, len);
  while (m.remaining() > 0) {
    std::uint16_t k = 0;
    std::uint64_t v = 0;
    if (!m.get_u16(k) || !m.get_u64(v)) return false;
    out[k] = v;
  }
  return true;
}

Status bad(const char* what) { return Status::parse(std::string("malformed ") + what + " record"); }

}  // namespace

void encode(const Header& r, Bytes& out) {
  const auto at = open_record(out, Opcode::Header);
  put_string(out, r.profile);
  put_string(out, r.library);
  close_record(out, at);
}

void encode(const Footer& r, Bytes& out) {
  const auto at = open_record(out, Opcode::Footer);
  put_u64(out, r.summary_start);
  put_u64(out, r.summary_offset_start);
  put_u32(out, r.summary_crc);
  close_record(out, at);
}

void encode(const Schema& r, Bytes& out) {
  const auto at = open_record(out, Opcode::Schema);
  put_u16(out, r.id);
  put_string(out, r.name);
  put_string(out, r.encoding);
  put_u32(out, std::uint32_t(r.data.size()));
  put_bytes(out, r.data.data(), r.data.size());
  close_record(out, at);
}

void encode(const Channel& r, Bytes& out) {
  const auto at = open_record(out, Opcode::Channel);
  put_u16(out, r.id);
  put_u16(out, r.schema_id);
  put_string(out, r.topic);
  put_string(out, r.message_encoding);
  put_map(out, r.metadata);
  close_record(out, at);
}

void encode_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                    std::uint64_t publish_time, const std::uint8_t* data, std::size_t size,
                    Bytes& out) {
  put_u8(out, std::uint8_t(Opcode::Message));
  put_u64(out, 2 + 4 + 8 + 8 + size);
  put_u16(out, channel_id);
  put_u32(out, sequence);
  put_u64(out, log_time);
  put_u64(out, publish_time);
  put_bytes(out, data, size);
}

void encode(const Message& r, Bytes& out) {
  encode_message(r.channel_id, r.sequence, r.log_time, r.publish_time, r.data.data(),
                 r.data.size(), out);
}

void encode_chunk(const ChunkHeader& h, const Bytes& records, Bytes& out) {
  const auto at = open_record(out, Opcode::Chunk);
  put_u64(out, h.message_start_time);
  put_u64(out, h.message_end_time);
  put_u64(out, h.uncompressed_size);
  put_u32(out, h.uncompressed_crc);
  put_string(out, h.compression);
  put_u64(out, records.size());
  put_bytes(out, records.data(), records.size());
  close_record(out, at);
}

void encode(const MessageIndex& r, Bytes& out) {
  const auto at = open_record(out, Opcode::MessageIndex);
  put_u16(out, r.channel_id);
  put_u32(out, std::uint32_t(r.records.size() * 16));
  for (const auto& [t, off] : r.records) {
    put_u64(out, t);
    put_u64(out, off);
  }
  close_record(out, at);
}

void encode(const ChunkIndex& r, Bytes& out) {
  const auto at = open_record(out, Opcode::ChunkIndex);
  put_u64(out, r.message_start_time);
  put_u64(out, r.message_end_time);
  put_u64(out, r.chunk_start_offset);
  put_u64(out, r.chunk_length);
  put_map(out, r.message_index_offsets);
  put_u64(out, r.message_index_length);
  put_string(out, r.compression);
  put_u64(out, r.compressed_size);
  put_u64(out, r.uncompressed_size);
  close_record(out, at);
}

void encode(const Statistics& r, Bytes& out) {
  const auto at = open_record(out, Opcode::Statistics);
  put_u64(out, r.message_count);
  put_u16(out, r.schema_count);
  put_u32(out, r.channel_count);
  put_u32(out, r.attachment_count);
  put_u32(out, r.metadata_count);
  put_u32(out, r.chunk_count);
  put_u64(out, r.message_start_time);
  put_u64(out, r.message_end_time);
  put_map(out, r.channel_message_counts);
  close_record(out, at);
}

void encode(const Metadata& r, Bytes& out) {
  const auto at = open_record(out, Opcode::Metadata);
  put_string(out, r.name);
  put_map(out, r.metadata);
  close_record(out, at);
}

void encode(const MetadataIndex& r, Bytes& out) {
  const auto at = open_record(out, Opcode::MetadataIndex);
  put_u64(out, r.offset);
  put_u64(out, r.length);
  put_string(out, r.name);
  close_record(out, at);
}

void encode(const SummaryOffset& r, Bytes& out) {
  const auto at = open_record(out, Opcode::SummaryOffset);
  put_u8(out, r.group_opcode);
  put_u64(out, r.group_start);
  put_u64(out, r.group_length);
  close_record(out, at);
}

void encode(const DataEnd& r, Bytes& out) {
  const auto at = open_record(out, Opcode::DataEnd);
  put_u32(out, r.data_section_crc);
  close_record(out, at);
}

Result<Header> decode_header(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Header r;
  if (!c.get_string(r.profile) || !c.get_string(r.library)) return bad("Header");
  return r;
}

Result<Footer> decode_footer(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Footer r;
  if (!c.get_u64(r.summary_start) || !c.get_u64(r.summary_offset_start) ||
      !c.get_u32(r.summary_crc))
    return bad("Footer");
  return r;
}

Result<Schema> decode_schema(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Schema r;
  std::uint32_t len = 0;
  const std::uint8_t* d = nullptr;
  if (!c.get_u16(r.id) || !c.get_string(r.name) || !c.get_string(r.encoding) ||
      !c.get_sized(len, d))
    return bad("Schema");
  r.data.assign(d, d + len);
  return r;
}

Result<Channel> decode_channel(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Channel r;
  if (!c.get_u16(r.id) || !c.get_u16(r.schema_id) || !c.get_string(r.topic) ||
      !c.get_string(r.message_encoding) || !get_map(c, r.metadata))
    return bad("Channel");
  return r;
}

Result<Message> decode_message(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Message r;
  if (!c.get_u16(r.channel_id) || !c.get_u32(r.sequence) || !c.get_u64(r.log_time) ||
      !c.get_u64(r.publish_time))
    return bad("Message");
  r.data.assign(c.here(), c.here() + c.remaining());
  return r;
}

Result<ChunkView> decode_chunk(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  ChunkView v;
  if (!c.get_u64(v.header.message_start_time) || !c.get_u64(v.header.message_end_time) ||
      !c.get_u64(v.header.uncompressed_size) || !c.get_u32(v.header.uncompressed_crc) ||
      !c.get_string(v.header.compression) || !c.get_u64(v.records_size) ||
      !c.get_raw(v.records_size, v.records))
    return bad("Chunk");
  return v;
}

Result<MessageIndex> decode_message_index(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  MessageIndex r;
  std::uint32_t len = 0;
  const std::uint8_t* d = nullptr;
  if (!c.get_u16(r.channel_id) || !c.get_sized(len, d) || len % 16 != 0) return bad("MessageIndex");
  r.records.reserve(len / 16);
  for (std::uint32_t i = 0; i < len; i += 16) r.records.emplace_back(get_u64(d + i), get_u64(d + i + 8));
  return r;
}

Result<ChunkIndex> decode_chunk_index(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  ChunkIndex r;
  if (!c.get_u64(r.message_start_time) || !c.get_u64(r.message_end_time) ||
      !c.get_u64(r.chunk_start_offset) || !c.get_u64(r.chunk_length) ||
      !get_map(c, r.message_index_offsets) || !c.get_u64(r.message_index_length) ||
      !c.get_string(r.compression) || !c.get_u64(r.compressed_size) ||
      !c.get_u64(r.uncompressed_size))
    return bad("ChunkIndex");
  return r;
}

Result<Statistics> decode_statistics(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Statistics r;
  if (!c.get_u64(r.message_count) || !c.get_u16(r.schema_count) || !c.get_u32(r.channel_count) ||
      !c.get_u32(r.attachment_count) || !c.get_u32(r.metadata_count) ||
      !c.get_u32(r.chunk_count) || !c.get_u64(r.message_start_time) ||
      !c.get_u64(r.message_end_time) || !get_map(c, r.channel_message_counts))
    return bad("Statistics");
  return r;
}

Result<Metadata> decode_metadata(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  Metadata r;
  if (!c.get_string(r.name) || !get_map(c, r.metadata)) return bad("Metadata");
  return r;
}

Result<MetadataIndex> decode_metadata_index(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  MetadataIndex r;
  if (!c.get_u64(r.offset) || !c.get_u64(r.length) || !c.get_string(r.name))
    return bad("MetadataIndex");
  return r;
}

Result<SummaryOffset> decode_summary_offset(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  SummaryOffset r;
  if (!c.get_u8(r.group_opcode) || !c.get_u64(r.group_start) || !c.get_u64(r.group_length))
    return bad("SummaryOffset");
  return r;
}

Result<DataEnd> decode_data_end(const std::uint8_t* p, std::size_t n) {
  Cursor c(p, n);
  DataEnd r;
  if (!c.get_u32(r.data_section_crc)) return bad("DataEnd");
  return r;
}

}  // namespace jointflow::mcap
