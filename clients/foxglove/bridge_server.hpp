#pragma once
// The WebSocket side: a websocketpp server (standalone asio) on one thread. Connections must ask
// for the foxglove.websocket.v1 subprotocol; each gets serverInfo and the advertised channels,
// and a ClientQueue. publish() may be called from any thread (DDS listeners): it only touches the
// queues; frames are handed to websocketpp on the server thread, and only while the socket's own
// send buffer is small, so the bound on memory per client is the queue's.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "jointflow/status.hpp"
#include "ws_messages.hpp"

namespace jointflow::foxglove {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8765;                    // 0 = any free port (see port())
  std::size_t queue_limit = 10000;    // frames per client before the oldest is dropped
  std::size_t socket_buffer = 1 << 20;  // bytes in websocketpp's send buffer before we wait
};

class BridgeServer {
 public:
  BridgeServer(ServerOptions opt, std::vector<Channel> channels, std::string name);
  ~BridgeServer();
  // Binds and starts the server thread; an I/O Status when the address or port cannot be had.
  Status start();
  void stop();
  int port() const { return port_; }

  void publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::string& payload);

  struct Stats {
    std::size_t clients = 0;
    std::uint64_t frames_queued = 0, frames_dropped = 0;
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

}  // namespace jointflow::foxglove
