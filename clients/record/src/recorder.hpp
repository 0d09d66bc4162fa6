#pragma once
// `jointflow-record record`: subscribes to jointflow topics and writes them to MCAP.
#include <cstdint>
#include <string>
#include <vector>

#include "jointflow/svc/process.hpp"

namespace jointflow::record {

struct RecordOptions {
  svc::CommonOptions common;
  std::string output = "jointflow.mcap";
  std::vector<std::string> topics;  // exact names; empty = every topic recorded by default
  std::string topic_regex;          // further filter (ECMAScript regex, whole name)
  double chunk_max_age_s = 0.5;     // crash-safety bound (a SIGKILL loses at most this much)
  std::uint64_t chunk_size = 1u << 20;
  bool fsync = false;
  std::uint64_t split_bytes = 0;
  double split_seconds = 0.0;
  double duration_s = 0.0;          // 0 = until SIGINT/SIGTERM
  std::size_t queue_limit = 1u << 20;  // samples waiting for the writer before drops (counted)
  std::string command_line;
};

int run_record(const RecordOptions& opt);

}  // namespace jointflow::record
