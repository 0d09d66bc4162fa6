#pragma once
// What every jointflow program does the same way: logging, command line, signals, clocks.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

namespace jointflow::svc {

// Options every program has (see add_common_options).
struct CommonOptions {
  std::string config;              // --config
  std::string log_level = "info";  // --log-level
  int domain = -1;                 // --domain: overrides dds.domain_id (tests)
};
void add_common_options(CLI::App& app, CommonOptions& o, bool config_required = true);

// Sets up spdlog (stderr, "[time] [program] [level] msg"). Returns false on an unknown level.
bool setup_logging(const std::string& program, const std::string& level);

// SIGINT/SIGTERM set a flag that main loops poll; a second signal exits at once.
void install_shutdown_handlers();
bool shutdown_requested();
bool signal_received();
void request_shutdown();

// CLOCK_MONOTONIC in ns: comparable between processes on one host (latency stamps).
inline std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Runs CLI11 parsing with a clean message and exit code 2 on bad arguments.
#define JF_PARSE_CLI(app, argc, argv)  \
  try {                                \
    (app).parse((argc), (argv));       \
  } catch (const CLI::ParseError& e) { \
    return (app).exit(e);              \
  }

}  // namespace jointflow::svc
