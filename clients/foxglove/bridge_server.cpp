#include "bridge_server.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "client_queue.hpp"

namespace jointflow::foxglove {

namespace {

// websocketpp's default config, without its own access/error logging (spdlog does ours).
struct QuietConfig : websocketpp::config::asio {
  static const websocketpp::log::level alog_level = websocketpp::log::alevel::none;
  static const websocketpp::log::level elog_level = websocketpp::log::elevel::none;
};
using WsServer = websocketpp::server<QuietConfig>;
using Hdl = websocketpp::connection_hdl;
constexpr auto kDrainPeriod = std::chrono::milliseconds(5);

}  // namespace

struct BridgeServer::Impl {
  ServerOptions opt;
  std::vector<Channel> channels;
  std::string name;
  WsServer ws;
  std::thread thread;
  mutable std::mutex m;  // guards clients (the map; each queue has its own lock)
  std::map<Hdl, std::shared_ptr<ClientQueue>, std::owner_less<Hdl>> clients;
  std::atomic<std::uint64_t> closed_dropped{0}, closed_queued{0};
  std::atomic<bool> stopping{false};

  bool has_channel(std::uint32_t id) const {
    return std::any_of(channels.begin(), channels.end(), [&](const Channel& c) { return c.id == id; });
  }

  void send_text(Hdl h, const std::string& text) {
    websocketpp::lib::error_code ec;
    ws.send(h, text, websocketpp::frame::opcode::text, ec);
  }

  bool validate(Hdl h) {
    WsServer::connection_ptr con = ws.get_con_from_hdl(h);
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    spdlog::warn("refused a connection from {}: it did not ask for the {} subprotocol",
                 con->get_remote_endpoint(), kSubprotocol);
    return false;
  }

  void on_open(Hdl h) {
    auto q = std::make_shared<ClientQueue>(opt.queue_limit);
    std::size_t n;
    {
      std::lock_guard<std::mutex> l(m);
      clients[h] = q;
      n = clients.size();
    }
    const std::string session = std::to_string(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
    send_text(h, server_info_json(name, session));
    send_text(h, advertise_json(channels));
    spdlog::info("client connected from {} ({} connected)", ws.get_con_from_hdl(h)->get_remote_endpoint(), n);
  }

  void on_close(Hdl h) {
    std::shared_ptr<ClientQueue> q;
    std::size_t n;
    {
      std::lock_guard<std::mutex> l(m);
      const auto it = clients.find(h);
      if (it == clients.end()) return;
      q = it->second;
      clients.erase(it);
      n = clients.size();
    }
    closed_dropped += q->dropped();
    closed_queued += q->queued_total();
    spdlog::info("client disconnected ({} connected; it lost {} of {} messages to its queue bound)", n,
                 q->dropped(), q->queued_total());
  }

  void on_message(Hdl h, WsServer::message_ptr msg) {
    std::shared_ptr<ClientQueue> q;
    {
      std::lock_guard<std::mutex> l(m);
      const auto it = clients.find(h);
      if (it == clients.end()) return;
      q = it->second;
    }
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      send_text(h, status_json(1, "binary client messages are not supported by this server"));
      return;
    }
    const ClientRequest r = parse_client_request(msg->get_payload());
    switch (r.op) {
      case ClientRequest::Op::Subscribe:
        for (const auto& [sub, ch] : r.subscriptions) {
          if (!has_channel(ch)) {
            send_text(h, status_json(2, "subscribe: no channel " + std::to_string(ch)));
            continue;
          }
          q->subscribe(sub, ch);
          spdlog::debug("subscription {} -> channel {}", sub, ch);
        }
        break;
      case ClientRequest::Op::Unsubscribe:
        for (std::uint32_t id : r.unsubscribe_ids) q->unsubscribe(id);
        break;
      case ClientRequest::Op::Unsupported:
        send_text(h, status_json(1, "operation '" + r.error + "' is not supported by this server"));
        break;
      case ClientRequest::Op::Invalid:
        send_text(h, status_json(2, "invalid message: " + r.error));
        break;
    }
  }

  // On the server thread: hand queued frames to websocketpp while each socket's buffer is small.
  void drain() {
    std::vector<std::pair<Hdl, std::shared_ptr<ClientQueue>>> snapshot;
    {
      std::lock_guard<std::mutex> l(m);
      snapshot.assign(clients.begin(), clients.end());
    }
    std::string frame;
    for (auto& [h, q] : snapshot) {
      websocketpp::lib::error_code ec;
      WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
      if (ec || con->get_state() != websocketpp::session::state::open) continue;
      while (con->get_buffered_amount() < opt.socket_buffer && q->pop(frame)) {
        con->send(frame, websocketpp::frame::opcode::binary);
      }
    }
    if (!stopping) ws.set_timer(kDrainPeriod.count(), [this](const websocketpp::lib::error_code&) { drain(); });
  }
};

BridgeServer::BridgeServer(ServerOptions opt, std::vector<Channel> channels, std::string name)
    : impl_(std::make_unique<Impl>()) {
  impl_->opt = std::move(opt);
  impl_->channels = std::move(channels);
  impl_->name = std::move(name);
}

BridgeServer::~BridgeServer() { stop(); }

Status BridgeServer::start() {
  Impl& s = *impl_;
  try {
    s.ws.init_asio();
    s.ws.set_reuse_addr(true);
    s.ws.set_validate_handler([&s](Hdl h) { return s.validate(h); });
    s.ws.set_open_handler([&s](Hdl h) { s.on_open(h); });
    s.ws.set_close_handler([&s](Hdl h) { s.on_close(h); });
    s.ws.set_fail_handler([&s](Hdl h) { s.on_close(h); });
    s.ws.set_message_handler([&s](Hdl h, WsServer::message_ptr m) { s.on_message(h, m); });
    websocketpp::lib::error_code ec;
    const auto addr = asio::ip::make_address(s.opt.bind, ec);
    if (ec) {
      return Status::io("--bind '" + s.opt.bind + "': not an IP address (" + ec.message() + ")");
    }
    s.ws.listen(asio::ip::tcp::endpoint(addr, static_cast<unsigned short>(s.opt.port)), ec);
    if (ec) {
      return Status::io("cannot listen on " + s.opt.bind + ":" + std::to_string(s.opt.port) + ": " + ec.message());
    }
    const auto local = s.ws.get_local_endpoint(ec);
    if (ec) {
      return Status::io("cannot read the listening port: " + ec.message());
    }
    port_ = local.port();
    s.ws.start_accept(ec);
    if (ec) {
      return Status::io("cannot accept connections: " + ec.message());
    }
    s.ws.set_timer(kDrainPeriod.count(), [&s](const websocketpp::lib::error_code&) { s.drain(); });
  } catch (const std::exception& e) {
    return Status::io(std::string("WebSocket server: ") + e.what());
  }
  s.thread = std::thread([&s] {
    try {
      s.ws.run();
    } catch (const std::exception& e) {
      spdlog::error("WebSocket server stopped: {}", e.what());
    }
  });
  return Status::ok();
}

void BridgeServer::stop() {
  Impl& s = *impl_;
  if (!s.thread.joinable()) return;
  s.stopping = true;
  // websocketpp objects are only touched on the server thread: the closing is posted to it.
  asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    std::vector<Hdl> open;
    {
      std::lock_guard<std::mutex> l(s.m);
      for (auto& [h, q] : s.clients) open.push_back(h);
    }
    for (Hdl h : open) s.ws.close(h, websocketpp::close::status::going_away, "server shutting down", ec);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the close frames go out
  s.ws.stop();
  s.thread.join();
}

void BridgeServer::publish(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::string& payload) {
  std::vector<std::shared_ptr<ClientQueue>> qs;
  {
    std::lock_guard<std::mutex> l(impl_->m);
    for (auto& [h, q] : impl_->clients) qs.push_back(q);
  }
  for (auto& q : qs)
    for (std::uint32_t sub : q->subscriptions_of(channel_id)) q->push(message_data_frame(sub, timestamp_ns, payload));
}

BridgeServer::Stats BridgeServer::stats() const {
  Stats st;
  std::lock_guard<std::mutex> l(impl_->m);
  st.clients = impl_->clients.size();
  st.frames_dropped = impl_->closed_dropped;
  st.frames_queued = impl_->closed_queued;
  for (auto& [h, q] : impl_->clients) {
    st.frames_dropped += q->dropped();
    st.frames_queued += q->queued_total();
  }
  return st;
}

}  // namespace jointflow::foxglove
