#pragma once
// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320): the checksum the MCAP specification uses
// for chunk records, the data section and the summary section.
#include <cstddef>
#include <cstdint>

namespace jointflow::mcap {

// Incremental CRC-32. crc32_update(kCrc32Init, ...) then crc32_final(); crc32() does both.
inline constexpr std::uint32_t kCrc32Init = 0xFFFFFFFFu;
std::uint32_t crc32_update(std::uint32_t state, const void* data, std::size_t size);
inline std::uint32_t crc32_final(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }
inline std::uint32_t crc32(const void* data, std::size_t size) {
  return crc32_final(crc32_update(kCrc32Init, data, size));
}

// Running CRC over a byte stream written or read in pieces.
class Crc32 {
 public:
  void update(const void* data, std::size_t size) { state_ = crc32_update(state_, data, size); }
  std::uint32_t value() const { return crc32_final(state_); }
  void reset() { state_ = kCrc32Init; }

 private:
  std::uint32_t state_ = kCrc32Init;
};

}  // namespace jointflow::mcap
