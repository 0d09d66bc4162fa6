#include "jointflow/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "byte_io.hpp"
#include "jointflow/mcap/crc32.hpp"
#include "jointflow/mcap/record_codec.hpp"

namespace jointflow::mcap {

namespace {

// Why the scan stopped early. Damage becomes an error, or (tolerate_damage) a note in the report.
struct Stop {
  bool damaged = false;
  std::string what;
};

class Scanner {
 public:
  Scanner(const std::uint8_t* d, std::size_t n, const ReadVisitor& v, const ReadOptions& o)
      : d_(d), n_(n), v_(v), o_(o) {
    rep_.file_size = n;
  }

  Result<ReadReport> run() {
    Stop stop = scan();
    if (stop.damaged) {
      if (!o_.tolerate_damage) return Status::data(stop.what);
      rep_.damage = stop.what;
    }
    return std::move(rep_);
  }

 private:
  static std::string at(std::uint64_t off) { return "at offset " + std::to_string(off); }
  static Stop damage(std::string what) { return {true, std::move(what)}; }

  bool has_footer() const {
    if (n_ < 2 * kMagic.size() + kFooterRecordSize) return false;
    // The trailing magic is what claims the file is whole; the footer before it is then checked
    // (a damaged footer in a file that ends with the magic is damage, not truncation).
    return std::memcmp(d_ + n_ - kMagic.size(), kMagic.data(), kMagic.size()) == 0;
  }

  Result<Footer> footer() const {
    const std::uint8_t* f = d_ + n_ - kMagic.size() - kFooterRecordSize;
    if (f[0] != std::uint8_t(Opcode::Footer) || detail::get_u64(f + 1) != 20)
      return Status::parse("malformed Footer before the trailing magic");
    return decode_footer(f + kRecordPrefixSize, 20);
  }

  Stop scan() {
    const std::size_t m = kMagic.size();
    if (n_ < m) {
      if (std::memcmp(d_, kMagic.data(), n_) == 0) {  // cut inside the magic: nothing to read
        rep_.truncated = true;
        return {};
      }
      return damage("not an MCAP file (bad magic)");
    }
    if (std::memcmp(d_, kMagic.data(), m) != 0) return damage("not an MCAP file (bad magic)");
    footer_present_ = has_footer();
    crc_ = crc32_update(kCrc32Init, d_, m);
    pos_ = m;
    rep_.valid_data_end = pos_;

    bool first = true;
    for (;;) {
      if (n_ - pos_ < kRecordPrefixSize) return cut();
      const auto op = Opcode(d_[pos_]);
      const std::uint64_t len = detail::get_u64(d_ + pos_ + 1);
      if (len > n_ - pos_ - kRecordPrefixSize) return cut();
      const std::uint8_t* body = d_ + pos_ + kRecordPrefixSize;
      const std::size_t size = std::size_t(len);
      if (first && op != Opcode::Header) return damage("first record is not a Header " + at(pos_));
      first = false;

      if (op == Opcode::DataEnd) return data_end(body, size);
      if (op == Opcode::Footer) return footer_without_summary();
      if (Stop s = record(op, body, size); s.damaged) return s;
      crc_ = crc32_update(crc_, d_ + pos_, kRecordPrefixSize + size);
      pos_ += kRecordPrefixSize + size;
      rep_.valid_data_end = pos_;
    }
  }

  // The file ends inside a record: a writer was killed, unless a footer says the file is whole.
  Stop cut() {
    if (footer_present_) return damage("record " + at(pos_) + " runs past the end of the file");
    rep_.truncated = true;
    if (pos_ < n_) rep_.warnings.push_back("truncated: " + std::to_string(n_ - pos_) +
                                           " bytes of an incomplete record " + at(pos_) + " ignored");
    else rep_.warnings.push_back("truncated: the file ends without DataEnd or footer");
    return {};
  }

  Stop record(Opcode op, const std::uint8_t* body, std::size_t size) {
    switch (op) {
      case Opcode::Header: {
        if (have_header_) return damage("second Header " + at(pos_));
        auto h = decode_header(body, size);
        if (!h) return damage(h.status().message() + " " + at(pos_));
        have_header_ = true;
        rep_.header = *h;
        if (v_.on_header) v_.on_header(*h);
        return {};
      }
      case Opcode::Schema:
      case Opcode::Channel:
      case Opcode::Message:
        return content_record(op, body, size, pos_);
      case Opcode::Chunk:
        return chunk(body, size);
      case Opcode::Metadata: {
        auto md = decode_metadata(body, size);
        if (!md) return damage(md.status().message() + " " + at(pos_));
        rep_.metadata.push_back(*md);
        if (v_.on_metadata) v_.on_metadata(*md);
        return {};
      }
      case Opcode::MessageIndex:
      case Opcode::Attachment:
        return {};  // indexes are rebuilt by readers that need them; attachments are not used
      case Opcode::ChunkIndex:
      case Opcode::AttachmentIndex:
      case Opcode::Statistics:
      case Opcode::MetadataIndex:
      case Opcode::SummaryOffset:
        rep_.warnings.push_back(std::string(to_string(op)) + " record in the data section " +
                                at(pos_) + " ignored");
        return {};
      default:
        if (std::uint8_t(op) == 0) return damage("invalid opcode 0 " + at(pos_));
        return {};  // unknown opcodes are skipped, as the specification asks
    }
  }

  // Schema, Channel and Message: allowed both in the data section and inside chunks.
  Stop content_record(Opcode op, const std::uint8_t* body, std::size_t size, std::uint64_t where) {
    if (op == Opcode::Schema) {
      auto s = decode_schema(body, size);
      if (!s) return damage(s.status().message() + " " + at(where));
      return add_schema(*s, where);
    }
    if (op == Opcode::Channel) {
      auto c = decode_channel(body, size);
      if (!c) return damage(c.status().message() + " " + at(where));
      return add_channel(*c, where);
    }
    auto m = decode_message(body, size);
    if (!m) return damage(m.status().message() + " " + at(where));
    if (channels_.count(m->channel_id) == 0)
      return damage("message on unknown channel " + std::to_string(m->channel_id) + " " + at(where));
    ++rep_.messages;
    if (v_.on_message) v_.on_message(*m);
    return {};
  }

  Stop add_schema(const Schema& s, std::uint64_t where) {
    if (s.id == 0) return {};  // invalid id: ignored, as the specification asks
    auto [it, inserted] = schemas_.emplace(s.id, s);
    if (!inserted) {
      if (!(it->second == s)) return damage("conflicting Schema " + std::to_string(s.id) + " " + at(where));
      return {};
    }
    rep_.schemas.push_back(s);
    if (v_.on_schema) v_.on_schema(s);
    return {};
  }

  Stop add_channel(const Channel& c, std::uint64_t where) {
    auto [it, inserted] = channels_.emplace(c.id, c);
    if (!inserted) {
      if (!(it->second == c)) return damage("conflicting Channel " + std::to_string(c.id) + " " + at(where));
      return {};
    }
    rep_.channels.push_back(c);
    if (v_.on_channel) v_.on_channel(c);
    return {};
  }

  Stop chunk(const std::uint8_t* body, std::size_t size) {
    auto cv = decode_chunk(body, size);
    if (!cv) return damage(cv.status().message() + " " + at(pos_));
    const ChunkView& c = *cv;
    if (!c.header.compression.empty())
      return damage("chunk " + at(pos_) + " uses unsupported compression '" + c.header.compression + "'");
    if (c.records_size != c.header.uncompressed_size)
      return damage("chunk " + at(pos_) + ": records size differs from uncompressed_size");
    if (o_.verify_crcs && c.header.uncompressed_crc != 0) {
      const std::uint32_t crc = crc32(c.records, std::size_t(c.records_size));
      if (crc != c.header.uncompressed_crc)
        return damage("chunk " + at(pos_) + ": CRC mismatch (stored " +
                      std::to_string(c.header.uncompressed_crc) + ", computed " + std::to_string(crc) + ")");
      ++rep_.chunk_crcs_checked;
    }
    std::size_t p = 0;
    const std::size_t total = std::size_t(c.records_size);
    while (p < total) {
      const std::uint64_t where = pos_ + std::uint64_t(c.records - (d_ + pos_)) + p;
      if (total - p < kRecordPrefixSize) return damage("partial record inside chunk " + at(where));
      const auto op = Opcode(c.records[p]);
      const std::uint64_t len = detail::get_u64(c.records + p + 1);
      if (len > total - p - kRecordPrefixSize) return damage("record overruns its chunk " + at(where));
      if (op != Opcode::Schema && op != Opcode::Channel && op != Opcode::Message)
        return damage(std::string(to_string(op)) + " record not allowed inside a chunk " + at(where));
      if (Stop s = content_record(op, c.records + p + kRecordPrefixSize, std::size_t(len), where); s.damaged)
        return s;
      p += kRecordPrefixSize + std::size_t(len);
    }
    ++rep_.chunks;
    return {};
  }

  Stop data_end(const std::uint8_t* body, std::size_t size) {
    auto de = decode_data_end(body, size);
    if (!de) return damage(de.status().message() + " " + at(pos_));
    const std::uint32_t computed = crc32_final(crc_);
    if (o_.verify_crcs && de->data_section_crc != 0) {
      if (de->data_section_crc != computed)
        return damage("data section CRC mismatch (stored " + std::to_string(de->data_section_crc) +
                      ", computed " + std::to_string(computed) + ")");
      rep_.data_crc_checked = true;
    }
    pos_ += kRecordPrefixSize + size;
    rep_.valid_data_end = pos_;
    if (!footer_present_) {
      rep_.truncated = true;
      rep_.warnings.push_back("truncated after DataEnd: summary and footer missing");
      return {};
    }
    return summary();
  }

  // [Header]...[Footer]: legal, with no summary.
  Stop footer_without_summary() {
    if (!footer_present_ || pos_ != n_ - kMagic.size() - kFooterRecordSize)
      return damage("misplaced Footer " + at(pos_));
    auto f = footer();
    if (!f) return damage(f.status().message());
    if (f->summary_start != 0) return damage("Footer points to a summary but there is no DataEnd");
    rep_.complete = true;
    rep_.warnings.push_back("no DataEnd record: data section CRC not available");
    return {};
  }

  Stop summary() {
    const std::size_t footer_at = n_ - kMagic.size() - kFooterRecordSize;
    auto f = footer();
    if (!f) return damage(f.status().message());
    if (pos_ > footer_at) return damage("DataEnd overlaps the footer");
    if (f->summary_start != 0 && f->summary_start != pos_)
      return damage("footer summary_start " + std::to_string(f->summary_start) +
                    " does not follow DataEnd (" + std::to_string(pos_) + ")");
    if (f->summary_start == 0 && pos_ != footer_at)
      return damage("bytes between DataEnd and a footer that declares no summary");
    if (f->summary_offset_start != 0 &&
        (f->summary_offset_start < pos_ || f->summary_offset_start > footer_at))
      return damage("footer summary_offset_start out of range");
    if (f->summary_start != 0 && f->summary_crc != 0 && o_.verify_crcs) {
      std::uint32_t crc = crc32_update(kCrc32Init, d_ + pos_, footer_at - pos_);
      crc = crc32_final(crc32_update(crc, d_ + footer_at, kFooterCrcPrefixSize));
      if (crc != f->summary_crc)
        return damage("summary CRC mismatch (stored " + std::to_string(f->summary_crc) +
                      ", computed " + std::to_string(crc) + ")");
      rep_.summary_crc_checked = true;
    }
    std::size_t p = pos_;
    while (p < footer_at) {
      if (footer_at - p < kRecordPrefixSize) return damage("partial summary record " + at(p));
      const auto op = Opcode(d_[p]);
      const std::uint64_t len = detail::get_u64(d_ + p + 1);
      if (len > footer_at - p - kRecordPrefixSize) return damage("summary record overruns " + at(p));
      const std::uint8_t* body = d_ + p + kRecordPrefixSize;
      const std::size_t size = std::size_t(len);
      switch (op) {
        case Opcode::Schema: {
          auto s = decode_schema(body, size);
          if (!s) return damage(s.status().message() + " " + at(p));
          if (Stop st = add_schema(*s, p); st.damaged) return st;
          break;
        }
        case Opcode::Channel: {
          auto c = decode_channel(body, size);
          if (!c) return damage(c.status().message() + " " + at(p));
          if (Stop st = add_channel(*c, p); st.damaged) return st;
          break;
        }
        case Opcode::ChunkIndex: {
          auto ci = decode_chunk_index(body, size);
          if (!ci) return damage(ci.status().message() + " " + at(p));
          rep_.chunk_indexes.push_back(*ci);
          break;
        }
        case Opcode::Statistics: {
          auto st = decode_statistics(body, size);
          if (!st) return damage(st.status().message() + " " + at(p));
          if (rep_.statistics) return damage("second Statistics record " + at(p));
          rep_.statistics = *st;
          break;
        }
        case Opcode::MetadataIndex:
        case Opcode::SummaryOffset:
        case Opcode::AttachmentIndex:
          break;
        default:
          if (std::uint8_t(op) < 0x80)
            return damage(std::string(to_string(op)) + " record not allowed in the summary " + at(p));
          break;
      }
      p += kRecordPrefixSize + size;
    }
    rep_.complete = true;
    if (rep_.statistics && rep_.statistics->message_count != rep_.messages)
      rep_.warnings.push_back("Statistics count " + std::to_string(rep_.statistics->message_count) +
                              " messages, the data section holds " + std::to_string(rep_.messages));
    return {};
  }

  const std::uint8_t* d_;
  std::size_t n_;
  const ReadVisitor& v_;
  const ReadOptions& o_;
  ReadReport rep_;
  std::size_t pos_ = 0;
  std::uint32_t crc_ = kCrc32Init;  // running CRC of the data section read so far
  bool footer_present_ = false;
  bool have_header_ = false;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
};

}  // namespace

Result<ReadReport> read_buffer(const std::uint8_t* data, std::size_t size, const ReadVisitor& visitor,
                               const ReadOptions& opt) {
  return Scanner(data, size, visitor, opt).run();
}

Result<ReadReport> read_file(const std::string& path, const ReadVisitor& visitor, const ReadOptions& opt) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status(StatusCode::NotFound, path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return Status::io(path + ": cannot stat: " + std::strerror(errno));
  }
  const auto size = std::size_t(st.st_size);
  const std::uint8_t* data = nullptr;
  void* map = nullptr;
  static const std::uint8_t empty = 0;
  if (size == 0) {
    data = &empty;
  } else {
    map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map == MAP_FAILED) {
      ::close(fd);
      return Status::io(path + ": cannot map: " + std::strerror(errno));
    }
    ::madvise(map, size, MADV_SEQUENTIAL);
    data = static_cast<const std::uint8_t*>(map);
  }
  ::close(fd);
  Result<ReadReport> r = read_buffer(data, size, visitor, opt);
  if (map) ::munmap(map, size);
  if (!r) return Status(r.status().code(), path + ": " + r.status().message());
  return r;
}

}  // namespace jointflow::mcap
