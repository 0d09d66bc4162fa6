#include "jointflow/svc/process.hpp"

#include <pthread.h>
#include <cerrno>
#include <sched.h>

#include <malloc.h>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <unistd.h>

namespace jointflow::svc {
namespace {
std::atomic<int> g_signals{0};
std::atomic<bool> g_done{false};  // the program decided to stop (end of stream)

void say(const char* text) {  // async-signal-safe
  std::size_t n = 0;
  while (text[n]) ++n;
  [[maybe_unused]] const auto w = write(STDERR_FILENO, text, n);
}

// A terminal's Ctrl-C and GNU timeout signal the whole process group, and a launcher or an
// operator may send one more: the second signal must not skip the clean shutdown (which deletes
// the DDS entities and with them the /dev/shm segments). Only a third signal, or a clean shutdown
// that takes longer than kShutdownTimeoutS, leaves at once.
extern "C" void on_signal(int) {
  const int n = g_signals.fetch_add(1) + 1;
  if (n == 1) {
    alarm(kShutdownTimeoutS);
  } else if (n == 2) {
    say("second stop signal: still shutting down cleanly; a third one exits at once\n");
  } else {
    say("third stop signal: exiting without cleanup (run `fastdds shm clean`)\n");
    _exit(130);
  }
}

extern "C" void on_alarm(int) {
  say("clean shutdown took too long: exiting without cleanup (run `fastdds shm clean`)\n");
  _exit(130);
}
}  // namespace

void add_common_options(CLI::App& app, CommonOptions& o, bool config_required) {
  auto* c = app.add_option("-c,--config", o.config, "Config file (Protobuf text, idl/config.proto)");
  if (config_required) c->required();
  c->check(CLI::ExistingFile);
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error|critical|off")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--domain", o.domain, "DDS domain id, overrides dds.domain_id")->check(CLI::Range(0, 232));
}

bool setup_logging(const std::string& program, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(program);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  spdlog::set_default_logger(logger);
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") return false;
  spdlog::set_level(lvl);
  spdlog::flush_on(spdlog::level::info);
  return true;
}

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);   // blocks below 32 MiB (glibc's maximum) come from the heap
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // and are not returned to the kernel on free
}

bool run_thread_in_background() {
  sched_param sp{};
  sp.sched_priority = 0;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp);
  if (rc != 0) errno = rc;  // pthread functions return the error instead of setting errno
  return rc == 0;
}

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  struct sigaction al {};
  al.sa_handler = on_alarm;
  sigemptyset(&al.sa_mask);
  sigaction(SIGALRM, &al, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_signals.load() > 0 || g_done.load(); }
bool signal_received() { return g_signals.load() > 0; }
int signals_received() { return g_signals.load(); }
std::string shutdown_note() {
  const int n = g_signals.load();
  if (n == 0) return "";
  return n == 1 ? " (signal)" : " (" + std::to_string(n) + " signals)";
}
void request_shutdown() { g_done = true; }

}  // namespace jointflow::svc
