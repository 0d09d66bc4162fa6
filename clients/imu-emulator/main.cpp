// jointflow-imu-emulator: plays the part of the IMU boards. Sends a CSV recording or the
// simulator as Protobuf ImuPackets (idl/imu_packet.proto) over UDP to jointflow-gateway, and can
// mix in malformed datagrams to exercise the gateway's validation.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "imu_packet.pb.h"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflow/svc/replay_pacer.hpp"
#include "jointflow/svc/sources.hpp"

using namespace jointflow;
using namespace jointflow::svc;

int main(int argc, char** argv) {
  CLI::App app{"jointflow-imu-emulator: sends IMU packets (UDP/Protobuf) from a CSV or the simulator"};
  CommonOptions co;
  add_common_options(app, co);
  SourceOverrides so;
  std::string address = "127.0.0.1";
  unsigned port = 0, batch = 5, malformed = 0;
  double rate = 1.0;
  bool no_eos = false;
  app.add_option("--csv", so.csv, "Send this interchange CSV (first joint's sensors)")->check(CLI::ExistingFile);
  app.add_flag("--sim", so.sim, "Send the built-in simulator");
  app.add_option("--sim-duration", so.sim_duration_s, "Simulated seconds");
  app.add_option("--sim-rate", so.sim_rate_hz, "Simulated sample rate, Hz");
  app.add_option("--address", address, "Gateway address")->capture_default_str();
  app.add_option("--port", port, "Gateway port (default gateway.udp.port or 8400)");
  app.add_option("--batch", batch, "Readings per datagram")->capture_default_str()->check(CLI::Range(1, 15));
  app.add_option("--rate", rate, "Speed: 1 = real time, x = x rate, 0 = as fast as possible")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--malformed", malformed, "Also send this many malformed datagrams, spread over the run");
  app.add_flag("--no-eos", no_eos, "Do not send end_of_stream packets at the end");
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("emulator", co.log_level)) return 2;
  install_shutdown_handlers();
  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  auto tab_r = load_replay_source(*cfg, so);
  if (!tab_r) {
    spdlog::error("{}", tab_r.status().message());
    return 2;
  }
  const auto& tab = *tab_r;
  if (!port) port = cfg->pb.gateway().udp().port() ? cfg->pb.gateway().udp().port() : 8400;

  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  if (fd < 0 || ::inet_pton(AF_INET, address.c_str(), &sa.sin_addr) != 1) {
    spdlog::error("bad address '{}'", address);
    return 2;
  }
  std::uint64_t datagrams = 0, readings = 0, bad = 0;
  std::string buf;
  auto send = [&](const std::string& b) {
    // Loopback drops when the receiver's buffer is full; retry briefly instead of losing data.
    for (int i = 0; i < 100; ++i) {
      if (::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&sa), sizeof sa) >= 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ++datagrams;
  };
  std::mt19937 rng(7);
  auto send_malformed = [&](unsigned kind) {
    wire::ImuPacket p;
    p.set_protocol_version(1);
    p.set_sensor_id(tab.sensors.front());
    auto* r = p.add_reading();
    r->set_gx(1.0);
    switch (kind % 4) {
      case 0: {  // random bytes
        std::string junk(1 + rng() % 200, '\0');
        for (auto& c : junk) c = static_cast<char>(rng());
        junk[0] = static_cast<char>(0xff);  // an invalid tag: never a valid packet
        send(junk);
        break;
      }
      case 1:  // a sensor the gateway does not know
        p.set_sensor_id("no-such-sensor");
        p.SerializeToString(&buf);
        send(buf);
        break;
      case 2:  // non-finite value
        r->set_ax(std::numeric_limits<double>::quiet_NaN());
        p.SerializeToString(&buf);
        send(buf);
        break;
      default:  // truncated packet
        p.set_sensor_id(std::string(40, 'x'));
        p.SerializeToString(&buf);
        send(buf.substr(0, buf.size() / 2));
        break;
    }
    ++bad;
  };

  const std::size_t n = tab.t.size();
  const std::size_t every = malformed ? std::max<std::size_t>(1, n / (malformed + 1)) : 0;
  unsigned sent_bad = 0;
  ReplayPacer pacer(rate);
  spdlog::info("sending {} rows x {} sensors to udp://{}:{}, {} per datagram", n, tab.sensors.size(), address, port, batch);
  for (std::size_t r0 = 0; r0 < n && !shutdown_requested(); r0 += batch) {
    const std::size_t r1 = std::min(n, r0 + batch);
    if (!pacer.wait_for(tab.t[r1 - 1] - tab.t[0])) break;  // a datagram goes when its last reading is due
    for (std::size_t s = 0; s < tab.sensors.size(); ++s) {
      wire::ImuPacket p;
      p.set_protocol_version(1);
      p.set_sensor_id(tab.sensors[s]);
      for (std::size_t r = r0; r < r1; ++r) {
        auto* x = p.add_reading();
        const auto& v = tab.data[s][r];
        x->set_seq(r);
        x->set_timestamp_ns(static_cast<std::int64_t>(std::llround(tab.t[r] * 1e9)));
        x->set_time_s(tab.t[r]);
        x->set_gx(v[0]); x->set_gy(v[1]); x->set_gz(v[2]);
        x->set_ax(v[3]); x->set_ay(v[4]); x->set_az(v[5]);
        ++readings;
      }
      p.SerializeToString(&buf);
      send(buf);
    }
    while (every && sent_bad < malformed && r1 >= every * (sent_bad + 1)) send_malformed(sent_bad++);
  }
  while (sent_bad < malformed) send_malformed(sent_bad++);
  if (!no_eos) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let the data drain first
    for (const auto& s : tab.sensors) {
      wire::ImuPacket p;
      p.set_protocol_version(1);
      p.set_sensor_id(s);
      p.set_end_of_stream(true);
      p.SerializeToString(&buf);
      send(buf);
    }
  }
  ::close(fd);
  spdlog::info("[emulator-stats] datagrams={} readings={} malformed={}", datagrams, readings, bad);
  return 0;
}
