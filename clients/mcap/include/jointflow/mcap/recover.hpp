#pragma once
// Recovery of a damaged or truncated recording: every whole record before the first cut or damage
// is copied, in order, into a new file that is complete (DataEnd, summary, footer, CRCs). Chunk
// boundaries may differ from the original; messages, schemas, channels, metadata and the header
// are kept bit for bit. A Metadata record "jointflow.recovery" says what was done.
#include <cstdint>
#include <string>

#include "jointflow/mcap/writer.hpp"
#include "jointflow/status.hpp"

namespace jointflow::mcap {

struct RecoverReport {
  std::uint64_t input_size = 0;
  std::uint64_t kept_bytes = 0;  // input bytes up to the end of the last whole record read
  std::uint64_t messages = 0;
  bool input_was_complete = false;
  std::string reason;  // why input bytes were dropped ("" when nothing was)
};

Result<RecoverReport> recover(const std::string& in_path, const std::string& out_path,
                              std::uint64_t chunk_size = 1u << 20);

}  // namespace jointflow::mcap
