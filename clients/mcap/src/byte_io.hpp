#pragma once
// Little-endian primitives for building and parsing MCAP records (private to the library).
#include <cstdint>
#include <cstring>
#include <string>

#include "jointflow/mcap/records.hpp"

namespace jointflow::mcap::detail {

inline void put_u8(Bytes& out, std::uint8_t v) { out.push_back(v); }
inline void put_u16(Bytes& out, std::uint16_t v) {
  out.push_back(std::uint8_t(v));
  out.push_back(std::uint8_t(v >> 8));
}
inline void put_u32(Bytes& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
inline void put_u64(Bytes& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
inline void put_bytes(Bytes& out, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  out.insert(out.end(), b, b + n);
}
inline void put_string(Bytes& out, const std::string& s) {
  put_u32(out, std::uint32_t(s.size()));
  put_bytes(out, s.data(), s.size());
}
inline void patch_u32(Bytes& out, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[at + i] = std::uint8_t(v >> (8 * i));
}
inline void patch_u64(Bytes& out, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[at + i] = std::uint8_t(v >> (8 * i));
}
inline std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Opens a record: writes the opcode and a length placeholder; close_record() fills the length.
inline std::size_t open_record(Bytes& out, Opcode op) {
  out.push_back(std::uint8_t(op));
  const std::size_t at = out.size();
  put_u64(out, 0);
  return at;
}
inline void close_record(Bytes& out, std::size_t length_at) {
  patch_u64(out, length_at, out.size() - length_at - 8);
}

// Bounds-checked reader over one record's content. Every get_*() returns false once the content
// is exhausted; callers turn that into a ParseError naming the record.
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  bool get_u8(std::uint8_t& v) { return take(1, [&](const std::uint8_t* b) { v = b[0]; }); }
  bool get_u16(std::uint16_t& v) {
    return take(2, [&](const std::uint8_t* b) { v = std::uint16_t(b[0] | b[1] << 8); });
  }
  bool get_u32(std::uint32_t& v) {
    return take(4, [&](const std::uint8_t* b) {
      v = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
          std::uint32_t(b[3]) << 24;
    });
  }
  bool get_u64(std::uint64_t& v) {
    return take(8, [&](const std::uint8_t* b) { v = detail::get_u64(b); });
  }
  bool get_string(std::string& s) {
    std::uint32_t len = 0;
    if (!get_u32(len) || len > remaining()) return false;
    s.assign(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return true;
  }
  // A uint32 byte length followed by that many bytes: returned as a sub-cursor.
  bool get_sized(std::uint32_t& len, const std::uint8_t*& start) {
    if (!get_u32(len) || len > remaining()) return false;
    start = p_ + pos_;
    pos_ += len;
    return true;
  }
  bool get_raw(std::size_t len, const std::uint8_t*& start) {
    if (len > remaining()) return false;
    start = p_ + pos_;
    pos_ += len;
    return true;
  }
  std::size_t remaining() const { return n_ - pos_; }
  const std::uint8_t* here() const { return p_ + pos_; }

 private:
  template <typename F>
  bool take(std::size_t k, F&& f) {
    if (remaining() < k) return false;
    f(p_ + pos_);
    pos_ += k;
    return true;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

}  // namespace jointflow::mcap::detail
