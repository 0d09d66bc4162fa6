// jointflow-webview: a page on localhost that plots every joint's angle live, with the parameter
// updates marked. It subscribes to jointflow/angle and jointflow/params like jointflow-monitor
// (same config, --domain) and serves, with cpp-httplib:
//   GET /                  the page (clients/webview/index.html; uPlot charts, one per joint)
//   GET /uplot.iife.min.js GET /uPlot.min.css   the chart library, from the npm-installed uPlot
//                          (scripts/install-web-deps.sh; --assets); 404 with a hint when missing,
//                          and the page then says the chart library is missing
//   GET /events            Server-Sent Events: "hello" (joints, window), "history" (recent angles
//                          of each joint, once), "markers" (the parameter updates kept for the
//                          markers, with their unique labels "v3", "v3 #2", once), "angles" (every --batch-ms one message per joint
//                          with arrays t and angle_deg, the params version and the angle status),
//                          "params" (parameter updates worth a marker: new version, new fit status,
//                          scheduled window), "dropped" (this page's queue overflowed), and a
//                          heartbeat comment when idle
//   GET /status            JSON: joints, counts, clients, dropped events
//   POST /zero             the page's "zero now" button: joint, deg (0), from_last (1 s) as form or
//                          query parameters, header X-Jointflow-Command: zero (zero_http.hpp);
//                          sends a re-zero on jointflow/command and answers with the fusion's outcome
//
// Decisions:
// - SSE rather than WebSocket: one direction is all the page needs, EventSource reconnects by
//   itself, and cpp-httplib 0.11 has chunked responses but no WebSocket.
// - The DDS readers are polled on the main thread (as the monitor does) and handed to Feed
//   (live_feed.hpp, DDS- and HTTP-free, unit-tested). Each page has a bounded queue (frames and
//   bytes) that drops its oldest events when the browser does not keep up: the DDS side never
//   waits for a browser, and memory stays bounded; a stalled socket is closed by the write timeout.
// - One HTTP thread per open page (cpp-httplib's thread pool, sized --max-clients + 4 so /status
//   and the assets are still served); pages beyond --max-clients get 503.
// - Binds 127.0.0.1 by default; any other address is logged as a warning (no authentication).
// - --port 0 picks a free port; the chosen one is printed on stdout ("listening on http://...")
//   and written to --port-file (the browser test reads it).
// Exit codes: 0 after SIGINT/SIGTERM, 2 bad arguments/config/page, 3 DDS or the HTTP socket cannot
// start.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "jointflow.h"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/angle_input.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflow/svc/zero_client.hpp"
#include "live_feed.hpp"
#include "zero_http.hpp"
// Last: httplib.h includes <resolv.h>, whose `_res` macro breaks Eigen (pulled in by the headers above).
#include <httplib.h>

namespace {

using namespace jointflow;
using eprosima::fastrtps::types::ReturnCode_t;

bool read_file(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  out = ss.str();
  return true;
}

bool write_port_file(const std::string& path, int port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) return false;
    f << port << '\n';
    if (!f) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

bool is_loopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

// One open /events response.
struct Connection {
  std::shared_ptr<webview::ClientQueue> queue;
  std::chrono::steady_clock::time_point last_write;
  std::uint64_t reported_drops = 0;
  bool started = false;
  std::uint64_t bytes = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace jointflow::svc;
  CLI::App app{"jointflow-webview: serves a page on localhost that plots every joint's angle live "
               "(uPlot over Server-Sent Events), parameter updates marked"};
  CommonOptions co;
  add_common_options(app, co);
  std::string bind = "127.0.0.1", assets = JOINTFLOW_WEBVIEW_ASSETS, page_path = JOINTFLOW_WEBVIEW_PAGE, port_file;
  int port = 8088, batch_ms = 50, max_clients = 8;
  double window_s = 20, heartbeat_s = 5;
  std::size_t history = 3000, marker_history = 256, queue_frames = 1024, queue_kib = 4096;
  app.add_option("--bind", bind, "address to listen on (loopback unless you mean it: no authentication)")
      ->capture_default_str();
  app.add_option("--port", port, "TCP port (0 = pick a free one; printed on stdout)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--port-file", port_file, "write the port chosen to this file once listening");
  app.add_option("--assets", assets, "directory with uPlot.iife.min.js and uPlot.min.css (uPlot's dist/)")
      ->capture_default_str();
  app.add_option("--page", page_path, "the HTML page to serve")->capture_default_str();
  app.add_option("--batch-ms", batch_ms, "milliseconds between two angle messages of a joint")
      ->capture_default_str()
      ->check(CLI::Range(5, 5000));
  app.add_option("--window", window_s, "seconds of angle shown by the rolling chart")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--history", history, "angles per joint kept for pages that connect later")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--marker-history", marker_history,
                 "parameter markers per joint kept for pages that connect later")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--queue-frames", queue_frames, "per page: queued messages before the oldest are dropped")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--queue-kib", queue_kib, "per page: queued KiB before the oldest messages are dropped")
      ->capture_default_str()
      ->check(CLI::Range(1, 1048576));
  app.add_option("--max-clients", max_clients, "pages served at once (more get 503)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--heartbeat", heartbeat_s, "seconds of silence before a heartbeat comment")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("webview", co.log_level)) return 2;
  install_shutdown_handlers();
  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  std::string page;
  if (!read_file(page_path, page)) {
    spdlog::error("{}: cannot read the page (--page)", page_path);
    return 2;
  }
  const std::string js_path = assets + "/uPlot.iife.min.js", css_path = assets + "/uPlot.min.css";
  {
    std::ifstream js(js_path), css(css_path);
    if (!js || !css)
      spdlog::warn("uPlot not found in {} (run scripts/install-web-deps.sh, or give --assets): the page will "
                   "say that the chart library is missing",
                   assets);
  }
  if (!is_loopback(bind)) spdlog::warn("listening on {}: not loopback, anyone who can reach it sees the data", bind);

  auto node_r = DdsNode::create(*cfg, co.domain, "jointflow-webview");
  if (!node_r) {
    spdlog::error("{}", node_r.status().message());
    return 3;
  }
  auto node = std::move(node_r).value();
  jointflow::svc::AngleInput angles;  // both layouts: AngleFrames and per-sample JointAngles
  const bool angles_ok = angles.open(*node);
  jointflow::svc::dds::DataReader* params_r = node->reader(TopicId::Params);
  if (!angles_ok || !params_r) {
    spdlog::error("cannot create the angle/params readers");
    return 3;
  }

  webview::FeedOptions fo;
  fo.history_points = history;
  fo.marker_history = marker_history;
  fo.queue_max_frames = queue_frames;
  fo.queue_max_bytes = queue_kib * 1024;
  fo.window_s = window_s;
  fo.batch_ms = batch_ms;
  webview::Feed feed(fo);
  for (const auto& j : cfg->joints) feed.add_joint(j.id);
  const auto start = std::chrono::steady_clock::now();
  auto uptime = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  httplib::Server svr;
  const std::size_t threads = static_cast<std::size_t>(max_clients) + 4;
  svr.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  svr.set_keep_alive_max_count(100);
  const httplib::Headers no_cache{{"Cache-Control", "no-store"}};
  svr.set_default_headers(no_cache);
  svr.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    spdlog::debug("{} {} -> {}", req.method, req.path, res.status);
  });

  svr.Get("/", [&page](const httplib::Request&, httplib::Response& res) {
    res.set_content(page, "text/html; charset=utf-8");
  });
  auto serve_asset = [](const std::string& path, const char* type) {
    return [path, type](const httplib::Request&, httplib::Response& res) {
      std::string body;
      if (!read_file(path, body)) {  // read per request: an install after start is picked up
        res.status = 404;
        res.set_content(path + " not found: run scripts/install-web-deps.sh (or start with --assets DIR)\n",
                        "text/plain");
        return;
      }
      res.set_content(body, type);
    };
  };
  svr.Get("/uplot.iife.min.js", serve_asset(js_path, "application/javascript"));
  svr.Get("/uPlot.min.css", serve_asset(css_path, "text/css"));
  // "zero now": one command at a time (ZeroClient serialises), answered with the fusion's outcome.
  svc::ZeroClient zero_client(*node, "jointflow-webview");
  std::vector<std::string> joint_ids;
  for (const auto& j : cfg->joints) joint_ids.push_back(j.id);
  svr.Post("/zero", [&](const httplib::Request& req, httplib::Response& res) {
    webview::ZeroHttpRequest q{req.get_header_value(webview::kZeroHeader), req.get_header_value("Origin"),
                               req.get_header_value("Host"), req.has_param("joint"), req.has_param("deg"),
                               req.has_param("from_last"), req.get_param_value("joint"), req.get_param_value("deg"),
                               req.get_param_value("from_last")};
    webview::ZeroHttpCommand c;
    webview::ZeroHttpReply r;
    if (webview::check_zero_request(q, joint_ids, c, r))
      r = webview::zero_http_reply(c, zero_client.send(c.joint, c.deg, c.from_last, 5000));
    spdlog::info("POST /zero joint={} -> {} {}", q.joint.substr(0, 64), r.status, r.json);
    res.status = r.status;
    res.set_content(r.json, "application/json");
  });
  svr.Get("/status", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(feed.status_json(uptime()), "application/json");
  });
  const auto heartbeat = std::chrono::milliseconds(static_cast<std::int64_t>(heartbeat_s * 1000));
  svr.Get("/events", [&](const httplib::Request&, httplib::Response& res) {
    if (feed.clients() >= static_cast<std::size_t>(max_clients)) {
      res.status = 503;
      res.set_header("Retry-After", "5");
      res.set_content("too many pages open (--max-clients)\n", "text/plain");
      return;
    }
    auto conn = std::make_shared<Connection>();
    conn->queue = feed.connect();
    conn->last_write = std::chrono::steady_clock::now();
    spdlog::info("page connected ({} open)", feed.clients());
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider(
        "text/event-stream",
        [conn, heartbeat](std::size_t, httplib::DataSink& sink) {
          std::string out, got;
          if (!conn->started) {
            out = "retry: 1000\n\n";  // EventSource reconnect delay
            conn->started = true;
          }
          // Short waits so that a server shutdown (queue closed, or httplib's own stop flag checked
          // between two calls) ends the response promptly.
          const auto r = conn->queue->pop_all(got, std::chrono::milliseconds(200));
          if (r == webview::ClientQueue::Pop::Closed) {
            sink.done();
            return true;
          }
          if (r == webview::ClientQueue::Pop::Data) out += got;
          const std::uint64_t drops = conn->queue->dropped();
          if (drops != conn->reported_drops) {
            out += webview::sse_event("dropped", "{\"dropped\":" + std::to_string(drops) + "}");
            conn->reported_drops = drops;
          }
          const auto now = std::chrono::steady_clock::now();
          if (out.empty() && now - conn->last_write >= heartbeat) out = webview::sse_comment("heartbeat");
          if (out.empty()) return true;
          if (!sink.write(out.data(), out.size())) return false;  // the page has gone
          conn->last_write = now;
          conn->bytes += out.size();
          return true;
        },
        [conn, &feed](bool) {
          feed.disconnect(conn->queue);
          spdlog::info("page disconnected after {} bytes, {} events dropped ({} open)", conn->bytes,
                       conn->queue->dropped(), feed.clients());
        });
  });

  int bound = port;
  if (port == 0) {
    bound = svr.bind_to_any_port(bind);
    if (bound <= 0) bound = -1;
  } else if (!svr.bind_to_port(bind, port)) {
    bound = -1;
  }
  if (bound < 0) {
    spdlog::error("cannot listen on {}:{}", bind, port);
    return 3;
  }
  std::thread http([&svr] { svr.listen_after_bind(); });
  std::printf("jointflow-webview: listening on http://%s:%d/\n", bind.c_str(), bound);
  std::fflush(stdout);
  spdlog::info("listening on http://{}:{}/ ({} joint(s), assets {})", bind, bound, cfg->joints.size(), assets);
  if (!port_file.empty() && !write_port_file(port_file, bound)) spdlog::warn("{}: cannot write the port file", port_file);

  msg::JointParameters pm;
  jointflow::svc::dds::SampleInfo info;
  const auto batch = std::chrono::milliseconds(batch_ms);
  auto next_flush = std::chrono::steady_clock::now() + batch;
  while (!shutdown_requested()) {
    bool any = false;
    any = angles.take([&](const msg::JointAngle& am) {
      feed.on_angle(am.joint_id(), am.time_s(), am.angle(), am.params_version(), am.status(), am.zero_source(),
                    am.lost_sensors());
    }) > 0;
    while (params_r->take_next_sample(&pm, &info) == ReturnCode_t::RETCODE_OK) {
      any = true;
      if (!info.valid_data) continue;
      webview::ParamsInfo p;
      p.version = pm.version();
      p.window_index = pm.window_index();
      p.boundary_index = pm.boundary_index();
      p.kind = pm.kind();
      p.status = pm.status();
      p.has_params = pm.has_params();
      p.t_begin = pm.t_begin();
      p.t_end = pm.t_end();
      p.cost_j = pm.cost_j();
      p.note = pm.note();
      feed.on_params(pm.joint_id(), std::move(p));
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_flush) {
      feed.flush();
      next_flush = now + batch;
    }
    // Polling as the monitor does; 2 ms is well below the 10 ms sample period of the sources.
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  spdlog::info("stopping");
  feed.close_all();  // open /events responses end
  svr.stop();
  http.join();
  angles.close();  // before the node deletes its readers
  node.reset();
  return 0;
}
