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

// Keeps freed memory in the process for reuse (glibc mallopt: no mmap for large blocks, no trim).
// Why: every fit allocates its window-sized work arrays anew; above glibc's 128 KiB threshold each
// was a fresh mmap, and every first touch of its pages a page fault, which on this VM's
// paravirtualised kernel cost 4-9 % of the fitter's and the fusion's main thread (perf). The
// services' heaps are bounded by their histories, so holding on to freed blocks costs no growth.
void keep_freed_memory();

// Moves the calling thread (only it: threads already running keep their policy; threads it
// creates later inherit it) to SCHED_IDLE: the scheduler runs it only while no normal thread
// wants the CPU, and preempts it at once when one wakes. For work that is not latency-bound
// beside work that is (the live fitter's fits beside the fusion's passes on the same cores;
// docs/SERVICES-BENCH.md, "The fitter in the background"). nice 19 or SCHED_BATCH did not do it:
// a waking thread still waited for the running one's slice. The thread still gets a small share
// when the CPU is saturated, so it falls behind instead of stopping. False (errno logged by the
// caller) if the kernel refused.
bool run_thread_in_background();

// SIGINT/SIGTERM set a flag that main loops poll, and the program shuts down cleanly (DDS
// entities deleted, no /dev/shm segment left). A second signal changes nothing (a terminal or
// `timeout` signals the whole process group, and a launcher may forward one more); a third one,
// or a clean shutdown still running kShutdownTimeoutS after the first signal, exits at once
// (code 130, without cleanup). The timeout uses SIGALRM: programs calling this must not use alarm().
constexpr unsigned kShutdownTimeoutS = 30;
void install_shutdown_handlers();
bool shutdown_requested();
bool signal_received();
int signals_received();
// "" without a signal, " (signal)" after one, " (N signals)" after more: for the exit log line.
std::string shutdown_note();
void request_shutdown();

// CLOCK_MONOTONIC in ns: comparable between processes on one host (latency stamps).
inline std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Runs CLI11 parsing with a clean message; --help/--version exit 0, every usage error exits 2
// (CLI11's own codes, e.g. 105 for a missing -c file, are not part of jointflow's interface).
#define JF_PARSE_CLI(app, argc, argv)             \
  try {                                           \
    (app).parse((argc), (argv));                  \
  } catch (const CLI::ParseError& e) {            \
    return (app).exit(e) == 0 ? 0 : 2;            \
  }

}  // namespace jointflow::svc
