// Fuzz target: the services' config loader (services/common/src/config.cpp): Protobuf text
// parsing, the range table and the cross-reference checks. No file system access: relative paths
// resolve against a directory that does not exist.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "jointflow/svc/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto r = jointflow::svc::parse_config(text, "fuzz.pbtxt", "/nonexistent-jf-fuzz");
  if (r) {
    // An accepted config must satisfy what the services rely on without further checks.
    if (r->joints.empty()) std::abort();
    for (const auto& j : r->joints)
      if (!jointflow::validate(j.params.fitter) || !jointflow::validate(j.params.fusion)) std::abort();
    if (r->progress_every() > r->max_in_flight()) std::abort();
  } else if (r.status().message().rfind("fuzz.pbtxt", 0) != 0) {
    std::abort();  // every message names the file
  }
  return 0;
}
