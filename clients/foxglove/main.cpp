// jointflow-foxglove: a Foxglove WebSocket (protocol v1) server that forwards the live DDS topics
// with the recordings' Protobuf schemas, so Foxglove shows a running pipeline exactly as it shows
// an MCAP recording of it. Read-only: the bridge never publishes on DDS.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "bridge_server.hpp"
#include "dds_feed.hpp"
#include "jointflow/exit_codes.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"

int main(int argc, char** argv) {
  using namespace jointflow;
  CLI::App app{
      "jointflow-foxglove: live jointflow topics (jointflow/imu, jointflow/params, jointflow/boundary,\n"
      "jointflow/angle) for Foxglove over the Foxglove WebSocket protocol v1 (subprotocol\n"
      "foxglove.websocket.v1), with the same Protobuf schemas as jointflow-record's MCAP files.\n"
      "In Foxglove: Open connection -> Foxglove WebSocket -> ws://127.0.0.1:8765.\n"
      "Prints 'listening on ws://HOST:PORT' on stdout once it accepts connections. No\n"
      "authentication: it listens on 127.0.0.1 unless --bind says otherwise.",
      "jointflow-foxglove"};
  svc::CommonOptions co;
  svc::add_common_options(app, co);
  foxglove::ServerOptions so;
  double duration_s = 0;
  app.add_option("--bind", so.bind, "IP address to listen on (0.0.0.0 = every interface)")->capture_default_str();
  app.add_option("--port", so.port, "TCP port (0 = pick a free one and print it)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--queue", so.queue_limit,
                 "messages queued per client; a client that reads slower loses its oldest (counted)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000000}));
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  JF_PARSE_CLI(app, argc, argv);
  if (!svc::setup_logging("foxglove", co.log_level)) return 2;
  svc::install_shutdown_handlers();
  auto cfg = svc::load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  foxglove::BridgeServer server(so, foxglove::bridged_channels(), "jointflow-foxglove");
  if (const Status s = server.start(); !s) {
    spdlog::error("{}", s.message());
    return exit_code::kUsage;  // --bind / --port cannot be had
  }
  auto node = svc::DdsNode::create(*cfg, co.domain, "jointflow-foxglove");
  if (!node) {
    spdlog::error("{}", node.status().message());
    return 3;
  }
  int rc = 0;
  {
    std::vector<std::string> sensor_ids;
    for (const auto& s : cfg->pb.sensor()) sensor_ids.push_back(s.id());
    foxglove::DdsFeed feed(**node, server, sensor_ids);
    if (!feed.ok()) {
      spdlog::error("cannot create the DDS readers");
      rc = 3;
    } else {
      std::printf("jointflow-foxglove: listening on ws://%s:%d (DDS domain %d)\n", so.bind.c_str(), server.port(),
                  (*node)->domain());
      std::fflush(stdout);
      spdlog::info("ready: listening on ws://{}:{}", so.bind, server.port());
      const auto start = std::chrono::steady_clock::now();
      while (!svc::shutdown_requested()) {
        if (duration_s > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration_s))
          break;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      const auto st = server.stats();
      spdlog::info("stopping: {} DDS samples received, {} messages queued to clients, {} dropped (slow clients)",
                   feed.received(), st.frames_queued, st.frames_dropped);
    }
  }  // listeners detached before the participant goes
  server.stop();
  node->reset();
  return rc;
}
