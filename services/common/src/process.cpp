#include "jointflow/svc/process.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <unistd.h>

namespace jointflow::svc {
namespace {
std::atomic<int> g_signals{0};
std::atomic<bool> g_done{false};  // the program decided to stop (end of stream)

extern "C" void on_signal(int) {
  // Second signal: the user insists; leave without cleanup (async-signal-safe _exit).
  if (g_signals.fetch_add(1) >= 1) _exit(130);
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

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_signals.load() > 0 || g_done.load(); }
bool signal_received() { return g_signals.load() > 0; }
void request_shutdown() { g_done = true; }

}  // namespace jointflow::svc
