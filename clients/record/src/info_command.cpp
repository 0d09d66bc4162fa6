#include <cstdio>

#include "file_commands.hpp"
#include "jointflow/mcap/recover.hpp"
#include "jointflow/recording/inspect.hpp"

namespace jointflow::record {

int run_info(const std::string& path) {
  auto info = recording::inspect(path);
  if (!info) {
    std::fprintf(stderr, "jointflow-record info: %s\n", info.status().message().c_str());
    return 1;
  }
  std::fputs(recording::format_info(path, *info).c_str(), stdout);
  return 0;
}

int run_recover(const std::string& in, const std::string& out) {
  auto r = mcap::recover(in, out);
  if (!r) {
    std::fprintf(stderr, "jointflow-record recover: %s\n", r.status().message().c_str());
    return 1;
  }
  std::printf("%s -> %s: %llu messages kept, %llu of %llu bytes readable%s%s\n", in.c_str(), out.c_str(),
              static_cast<unsigned long long>(r->messages), static_cast<unsigned long long>(r->kept_bytes),
              static_cast<unsigned long long>(r->input_size), r->reason.empty() ? "" : "; dropped: ",
              r->reason.c_str());
  return 0;
}

}  // namespace jointflow::record
