// jointflow-gateway: the only producer of jointflow/imu. Sources: interchange CSV, the built-in
// simulator (both replayed as fast as possible, in real time or at x rate) and live UDP/Protobuf
// from IMU boards. In lockstep mode it never runs more than lockstep.max_in_flight samples ahead
// of the slowest consumer (fitter and fusion report on jointflow/progress).
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <thread>

#include "jointflow/exit_codes.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/consumer_gate.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/deadline.hpp"
#include "jointflow/svc/imu_frame_codec.hpp"
#include "jointflow/svc/input_limits_config.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflow/svc/replay_pacer.hpp"
#include "jointflow/svc/sources.hpp"
#include "jointflowPubSubTypes.h"
#include "readiness_gate.hpp"
#include "udp_input.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

// True if every sensor of row r is within its limits; counts the first offending sensor.
bool row_plausible(const SourceTable& tab, std::size_t r, const std::vector<InputLimits>& limits,
                   std::vector<std::uint64_t>& rejected) {
  if (!std::isfinite(tab.t[r])) {
    ++rejected[0];
    return false;
  }
  for (std::size_t s = 0; s < tab.sensors.size(); ++s) {
    const auto& v = tab.data[s][r];
    RejectReason why{};
    if (!check_reading(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), limits[s], why)) {
      ++rejected[s];
      return false;
    }
  }
  return true;
}

// Publishes readings in the configured layout (gateway.imu_layout): frames on jointflow/imu_frame
// (one per tick, or per batch_ticks ticks) or one ImuSample per reading on jointflow/imu.
// A tick is one row of a replay source or one poll of the UDP input: sample() adds readings to
// it, end_tick() closes it (and publishes the frame once batch_ticks ticks are in it).
class Publisher {
 public:
  static constexpr int kEndOfStreamCopies = 5;  // BEST_EFFORT writers only, see end_of_stream
  Publisher(svc::dds::DataWriter* w, const LoadedConfig& cfg)
      : w_(w), frames_(cfg.imu_frames()), table_(sensor_ids(cfg)), builder_(table_.hash(), cfg.batch_ticks()) {}
  void sample(const std::string& sensor, std::uint64_t seq, std::int64_t ts, double t, const double* g,
              const double* a, bool gv, bool av) {
    const auto flags = static_cast<uint16_t>((gv ? msg::IMU_GYRO_VALID : 0) | (av ? msg::IMU_ACCEL_VALID : 0));
    ++published_;
    if (frames_) {
      add_to_frame(sensor, seq, ts, t, g, a, flags);
      return;
    }
    m_.sensor_id(sensor);
    m_.seq(seq);
    m_.timestamp_ns(ts);
    m_.time_s(t);
    m_.gyro({g[0], g[1], g[2]});
    m_.accel({a[0], a[1], a[2]});
    m_.flags(flags);
    m_.publish_ns(monotonic_ns());
    write(&m_);
  }
  // Closes the tick; publishes the frame when it holds batch_ticks ticks.
  void end_tick() {
    if (!frames_) return;
    builder_.end_tick();
    if (builder_.ready()) flush();
  }
  // Publishes a partial frame now (lockstep, before waiting for the consumers; end of stream).
  void flush() {
    if (!frames_ || builder_.empty()) return;
    write(&builder_.seal(monotonic_ns()));
    builder_.clear();
    ++frames_published_;
  }
  void end_of_stream(const std::vector<std::string>& sensors, std::uint64_t seq) {
    // A BEST_EFFORT marker is lost like any sample, and nothing else tells the readers that the
    // stream ended, nor how many samples it had (their loss count): send copies, which readers
    // count once. 5 copies at 10 % loss: all lost once in 100,000 streams.
    const bool best_effort = w_->get_qos().reliability().kind == svc::dds::BEST_EFFORT_RELIABILITY_QOS;
    const int copies = best_effort ? kEndOfStreamCopies : 1;
    if (frames_) {
      flush();
      const double zero[3] = {0, 0, 0};
      for (int i = 0; i < copies; ++i) {
        for (const auto& s : sensors) add_to_frame(s, seq, 0, 0.0, zero, zero, msg::IMU_END_OF_STREAM);
        flush();
      }
      return;
    }
    for (const auto& sensor : sensors) {
      m_ = msg::ImuSample();
      m_.sensor_id(sensor);
      m_.seq(seq);
      m_.flags(msg::IMU_END_OF_STREAM);
      m_.publish_ns(monotonic_ns());
      for (int i = 0; i < copies; ++i) write(&m_);
    }
  }
  std::uint64_t published() const { return published_; }
  // Whether the tick now being filled is published when it ends (per reading: always). A paced
  // source needs to wait for the clock only before such a tick: the readings of a batch are sent
  // together when its last tick is due, so waking for each of its other ticks bought nothing and
  // cost a context switch per tick.
  bool tick_publishes() const { return !frames_ || builder_.next_tick_completes(); }
  std::uint64_t frames_published() const { return frames_published_; }
  std::uint64_t failed() const { return failed_; }
  bool frames() const { return frames_; }

 private:
  static std::vector<std::string> sensor_ids(const LoadedConfig& cfg) {
    std::vector<std::string> ids;
    for (const auto& s : cfg.pb.sensor()) ids.push_back(s.id());
    return ids;
  }
  void add_to_frame(const std::string& sensor, std::uint64_t seq, std::int64_t ts, double t, const double* g,
                    const double* a, std::uint16_t flags) {
    const int idx = table_.index(sensor);
    if (idx < 0) {  // sources only name configured sensors (config check); kept as a guard
      if (unknown_++ == 0) spdlog::error("sensor '{}' is not in the config's sensor list: not published", sensor);
      return;
    }
    if (!builder_.fits(1)) flush();  // a UDP poll with more readings than a frame holds
    FrameReading r;
    r.sensor = static_cast<std::uint16_t>(idx);
    r.flags = flags;
    r.seq = seq;
    r.timestamp_ns = ts;
    r.time_s = t;
    r.gyro = {g[0], g[1], g[2]};
    r.accel = {a[0], a[1], a[2]};
    builder_.add(r);
  }
  void write(void* sample) {
    if (!write_flow_controlled(w_, sample)) ++failed_;
  }
  svc::dds::DataWriter* w_;
  bool frames_;
  SensorTable table_;
  ImuFrameBuilder builder_;
  msg::ImuSample m_;
  std::uint64_t published_ = 0, frames_published_ = 0, failed_ = 0, unknown_ = 0;
};

// After --wait-readers is met in a live replay: time for the readers' side of the match, ms.
constexpr int kReaderMatchGraceMs = 250;

int run_replay(const LoadedConfig& cfg, const SourceTable& tab, double rate, DdsNode& node,
               svc::dds::DataWriter* w, int wait_readers) {
  Publisher pub(w, cfg);
  // Live replays do not wait for anyone, unless asked: samples before matching are lost (VOLATILE).
  if (wait_readers > 0 && !cfg.lockstep()) {
    if (!wait_for_readers(w, wait_readers, static_cast<int>(cfg.consumers_wait_ms()))) {
      spdlog::error("only {} of {} readers matched within {} ms", matched_readers(w), wait_readers, cfg.consumers_wait_ms());
      return exit_code::kStalled;
    }
    // Discovery is not symmetric: a reader this writer has matched can take a few ms more to match
    // the writer in turn, and a VOLATILE reader starts from the first sample after its own match
    // (the first frame was lost that way under load: "1 IMU sample(s) before the first ... never
    // arrived"). The writer cannot see the reader's side, so give it a moment.
    std::this_thread::sleep_for(std::chrono::milliseconds(kReaderMatchGraceMs));
  }
  std::unique_ptr<ConsumerGate> gate;
  const bool lockstep = cfg.lockstep();
  if (lockstep) {
    auto* r = node.reader(TopicId::Progress);
    if (!r) return exit_code::kDds;
    gate = std::make_unique<ConsumerGate>(r, cfg);
    // Every consumer must be subscribed before the first sample: nothing may be lost.
    spdlog::info("lockstep: waiting for fitter and fusion (up to {} ms)", cfg.consumers_wait_ms());
    // The fitter and the fusion, and whoever else was asked for (--wait-readers: a recorder).
    const auto appeared = [&] { return gate->all_seen() && matched_readers(w) >= std::max(2, wait_readers); };
    if (wait_until(Deadline::in_ms(cfg.consumers_wait_ms()), appeared, [&] { gate->wait(50); }) ==
        WaitResult::TimedOut) {
      const std::string missing = gate->missing();
      spdlog::error("lockstep: consumers did not appear within {} ms (missing: {}; imu readers matched: {} of {})",
                    cfg.consumers_wait_ms(), missing.empty() ? "none" : missing, matched_readers(w),
                    std::max(2, wait_readers));
      return exit_code::kStalled;
    }
    // The consumers showed (by their progress) that they run; a further reader (a recorder) is
    // seen only from the writer's side, and its own side of the match can lag (see above).
    if (wait_readers > 2) std::this_thread::sleep_for(std::chrono::milliseconds(kReaderMatchGraceMs));
  }
  std::vector<InputLimits> limits;
  for (const auto& id : tab.sensors) limits.push_back(sensor_input_limits(cfg.pb, id));
  std::vector<std::uint64_t> rejected(tab.sensors.size(), 0);
  const std::size_t n = tab.t.size();
  spdlog::info("replaying {} rows x {} sensors ({}), rate {}", n, tab.sensors.size(),
               lockstep ? "lockstep" : "live", rate > 0 ? std::to_string(rate) + "x" : std::string("max"));
  const auto start = std::chrono::steady_clock::now();
  ReplayPacer pacer(rate);
  const std::uint64_t window = cfg.max_in_flight();
  for (std::size_t r = 0; r < n && !shutdown_requested(); ++r) {
    if (pub.tick_publishes() && !pacer.wait_for(tab.t[r] - tab.t[0])) break;
    if (gate) {
      gate->poll();
      // A partial frame must go out before waiting: the consumers' progress may need it.
      if (r >= gate->min_processed() + window) pub.flush();
      // Stalled = no progress for progress_stall_ms (each progress starts a new wait).
      while (r >= gate->min_processed() + window) {
        const std::uint64_t seen = gate->min_processed();
        const WaitResult progress = wait_until(Deadline::in_ms(cfg.progress_stall_ms()),
                                               [&] { return gate->min_processed() != seen; }, [&] { gate->wait(20); });
        if (progress == WaitResult::Stopped) break;
        if (progress == WaitResult::TimedOut) {
          spdlog::error("lockstep: consumers made no progress for {} ms at row {}", cfg.progress_stall_ms(), r);
          return exit_code::kStalled;
        }
      }
    }
    const auto ts = static_cast<std::int64_t>(std::llround(tab.t[r] * 1e9));
    // Plausibility (the CSV reader already dropped its implausible rows; this covers the simulator
    // and any other table): a row with an implausible sensor is not published at all, so the
    // sensors of a joint stay paired row by row.
    if (!row_plausible(tab, r, limits, rejected)) continue;
    for (std::size_t s = 0; s < tab.sensors.size(); ++s) {
      const auto& v = tab.data[s][r];
      pub.sample(tab.sensors[s], r, ts, tab.t[r], v.data(), v.data() + 3, true, true);
    }
    pub.end_tick();
  }
  pub.end_of_stream(tab.sensors, n);
  std::string per;
  std::uint64_t total = tab.rejected_rows;
  for (std::size_t s = 0; s < tab.sensors.size(); ++s) {
    per += fmt::format(" {}={}", tab.sensors[s], rejected[s]);
    total += rejected[s];
  }
  spdlog::log(total ? spdlog::level::warn : spdlog::level::info,
              "[input-rejected] csv_rows={}{}{} source_rows_by_sensor:{}", tab.rejected_rows,
              tab.rejected_detail.empty() ? "" : " (", tab.rejected_detail.empty() ? "" : tab.rejected_detail + ")", per);
  spdlog::info("published {} samples ({} write failures) in {:.2f} s{}", pub.published(), pub.failed(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
               pub.frames() ? fmt::format(", {} frames", pub.frames_published()) : std::string());
  // The same counts as key=value, for scripts and tests (docs/ARCHITECTURE.md, "Summary lines").
  spdlog::info("[replay-stats] samples={} write_failures={} layout={} frames={} batch_ticks={}", pub.published(),
               pub.failed(), pub.frames() ? "frames" : "per_reading", pub.frames_published(),
               pub.frames() ? cfg.batch_ticks() : 0);
  if (gate) {
    if (wait_until(Deadline::in_ms(cfg.consumers_wait_ms()), [&] { return gate->all_finished(); },
                   [&] { gate->wait(50); }) != WaitResult::Met)
      spdlog::warn("lockstep: not every consumer reported the end of stream");
  }
  w->wait_for_acknowledgments({5, 0});
  return 0;
}

// The socket is bound before the DDS participant is created (main), so readings sent while DDS
// starts wait in the socket and are counted by the readiness rule below, not dropped by the kernel.
int run_udp(const LoadedConfig& cfg, gateway::UdpInput& in, bool exit_at_end, int wait_readers,
            svc::dds::DataWriter* w) {
  Publisher pub(w, cfg);
  // Readings that arrive before `wait_readers` (at least 1) IMU readers have matched
  // would be published to nobody (VOLATILE): they are counted per sensor as lost, not published.
  gateway::ReadinessGate ready(std::max(1, wait_readers));
  std::vector<gateway::Reading> rd;
  std::vector<std::string> eos;
  std::map<std::string, bool> ended;
  for (const auto& s : cfg.pb.sensor()) ended[s.id()] = false;
  auto last_log = std::chrono::steady_clock::now();
  std::uint64_t last_dropped = 0;
  // Everything dropped so far: whole datagrams plus single readings.
  auto dropped = [&] {
    std::uint64_t n = in.stats().malformed + in.stats().oversize + in.stats().eos_ignored;
    for (const auto& [id, st] : in.streams()) n += st.counts().rejected();
    return n;
  };
  std::uint64_t eos_ignored = 0;
  while (!shutdown_requested()) {
    rd.clear();
    eos.clear();
    in.poll(100, rd, eos);
    for (const auto& id : in.take_new_unknown_ids())
      spdlog::warn("udp: datagrams from unknown sensor id '{}' dropped (not in the config's sensor list; "
                   "named once, counted at exit)", id);
    if (!rd.empty()) {
      const auto change = ready.update(matched_readers(w));
      if (change == gateway::ReadinessGate::Change::BecameReady)
        spdlog::info("udp: pipeline ready ({} jointflow/imu reader(s) matched); readings lost before:{}",
                     ready.matched(), ready.describe_lost());
      else if (change == gateway::ReadinessGate::Change::BecameUnready)
        spdlog::warn("udp: only {} of {} jointflow/imu readers matched: readings are counted as lost until "
                     "they are", ready.matched(), ready.required());
    }
    for (const auto& x : rd) {
      if (!ready.ready()) {
        ready.lose(x.sensor_id);
        continue;
      }
      pub.sample(x.sensor_id, x.seq, x.timestamp_ns, x.time_s, x.gyro, x.accel, x.gyro_valid, x.accel_valid);
    }
    if (!rd.empty()) pub.end_tick();  // a tick = what one poll returned
    if (in.stats().eos_ignored > eos_ignored) {
      if (eos_ignored == 0)
        spdlog::warn("udp: end_of_stream datagram ignored: live input ends only on a signal (end of stream is a "
                     "replay notion; run the gateway with --exit-at-end to honour it); further ones are counted");
      eos_ignored = in.stats().eos_ignored;
    }
    if (!eos.empty()) pub.end_of_stream(eos, 0);
    for (const auto& s : eos) ended[s] = true;
    const auto now = std::chrono::steady_clock::now();
    if (dropped() != last_dropped && now - last_log > std::chrono::seconds(2)) {
      std::string per;
      for (const auto& [id, st] : in.streams())
        if (st.counts().rejected() + st.counts().resyncs)
          per += fmt::format(" {}: {}", id, st.counts().rejected());
      spdlog::warn("udp: dropped so far: {} malformed, {} oversize datagrams, {} end_of_stream ignored;"
                   " readings rejected by sensor:{}", in.stats().malformed, in.stats().oversize,
                   in.stats().eos_ignored, per.empty() ? " none" : per);
      last_dropped = dropped();
      last_log = now;
    }
    if (exit_at_end && !eos.empty()) {
      bool all = true;
      for (const auto& [s, e] : ended) all = all && e;
      if (all) break;
    }
  }
  pub.flush();
  w->wait_for_acknowledgments({2, 0});
  spdlog::info("[udp-stats] datagrams={} readings={} malformed={} published={} oversize={} eos_ignored={}",
               in.stats().datagrams, in.stats().readings, in.stats().malformed, pub.published(),
               in.stats().oversize, in.stats().eos_ignored);
  std::string unknown;
  for (const auto& [id, n] : in.unknown_ids()) unknown += fmt::format(" '{}'={}", id, n);
  if (in.unknown_others()) unknown += fmt::format(" (others)={}", in.unknown_others());
  spdlog::log(in.stats().unknown_sensor ? spdlog::level::warn : spdlog::level::info,
              "[udp-unknown-sensors] datagrams={}{}", in.stats().unknown_sensor, unknown);
  spdlog::log(ready.lost_total() ? spdlog::level::warn : spdlog::level::info,
              "[udp-lost-before-ready] readings={}{}", ready.lost_total(), ready.describe_lost());
  for (const auto& [id, st] : in.streams()) {
    const auto& c = st.counts();
    spdlog::log(c.rejected() + c.resyncs ? spdlog::level::warn : spdlog::level::info,
                "[udp-rejected] sensor={} accepted={} empty={} implausible={} bad_time={} clock_far={} "
                "duplicate={} resyncs={}", id, c.accepted, c.empty, c.implausible, c.bad_time, c.clock_far,
                c.duplicate, c.resyncs);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointflow-gateway: publishes IMU readings (ImuFrames, or ImuSamples per reading) from a CSV, the simulator or live UDP boards"};
  CommonOptions co;
  add_common_options(app, co);
  SourceOverrides so;
  double rate = -1;
  bool udp = false, exit_at_end = false;
  int wait_readers = 0;
  unsigned udp_port = 0;
  std::string udp_address;
  app.add_option("--csv", so.csv, "Replay this interchange CSV (first joint's sensors)")->check(CLI::ExistingFile);
  app.add_option("--gyro-unit", so.gyro_unit, "--csv: gyroscope unit, rad/s (default) or deg/s");
  app.add_option("--acc-unit", so.acc_unit, "--csv: accelerometer unit, m/s2 (default) or g");
  app.add_option("--time-unit", so.time_unit, "--csv: unit of the time column, s (default), ms, us or ns");
  app.add_option("--columns", so.columns, "--csv: OURS=THEIRS,... names the file's columns (t=Time,...)");
  app.add_option("--delimiter", so.delimiter, "--csv: field separator, auto (default), ',', ';' or tab");
  app.add_option("--decimal", so.decimal, "--csv: decimal mark, auto (default), '.' or ','");
  app.add_flag("--sim", so.sim, "Replay the built-in simulator");
  app.add_option("--sim-duration", so.sim_duration_s, "Simulated seconds");
  app.add_option("--sim-rate", so.sim_rate_hz, "Simulated sample rate, Hz");
  app.add_option("--sim-seed", so.sim_seed, "Simulator seed");
  app.add_option("--sim-standing", so.sim_standing_s,
                 "Simulated seconds standing still before walking (a pose to calibrate the zero on)");
  // The same ranges as the config's gateway.rate and gateway.udp.port (idl/config.proto).
  app.add_option("--rate", rate, "Replay speed: 0 = as fast as possible, 1 = real time, x = x rate (0.01..1000)")
      ->check([](const std::string& s) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        return end != s.c_str() && *end == '\0' && (v == 0.0 || (v >= 0.01 && v <= 1000.0))
                   ? std::string()
                   : std::string("--rate must be 0 or in [0.01, 1000] (got " + s + ")");
      });
  app.add_flag("--udp", udp, "Live UDP/Protobuf input (idl/imu_packet.proto)");
  app.add_option("--udp-port", udp_port, "UDP port (default gateway.udp.port or 8400)")->check(CLI::Range(1u, 65535u));
  app.add_option("--udp-address", udp_address, "UDP bind address (default 127.0.0.1)");
  app.add_option("--wait-readers", wait_readers,
                 "Replay: first wait for this many IMU readers (lockstep: at least the fitter and the fusion; "
                 "3 with a recorder that must get every sample). UDP: readings that arrive before this many "
                 "(at least 1) are matched are counted as lost per sensor")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--exit-at-end", exit_at_end, "UDP: exit once every sensor sent end_of_stream");
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("gateway", co.log_level)) return exit_code::kUsage;
  install_shutdown_handlers();
  keep_freed_memory();

  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return exit_code::kUsage;
  }
  const auto& g = cfg->pb.gateway();
  udp = udp || (!so.sim && so.csv.empty() && g.source() == config::GatewayConfig::SOURCE_UDP);
  if (udp && cfg->lockstep()) {
    spdlog::error("{}: mode LOCKSTEP needs a replay source (csv or sim), not UDP", cfg->path);
    return exit_code::kUsage;
  }
  SourceTable tab;
  if (!udp) {
    auto t = load_replay_source(*cfg, so);
    if (!t) {
      spdlog::error("{}", t.status().message());
      return exit_code::kUsage;
    }
    tab = std::move(t).value();
    for (const auto& wmsg : tab.warnings) spdlog::warn("{}", wmsg);
    if (tab.t.empty()) {
      spdlog::error("the source has no samples");
      return exit_code::kUsage;
    }
  }
  std::unique_ptr<gateway::UdpInput> udp_in;
  if (udp) {  // bound first: what boards send while DDS starts is received and counted
    const std::string addr = !udp_address.empty() ? udp_address
                             : !g.udp().bind_address().empty() ? g.udp().bind_address() : "127.0.0.1";
    const unsigned port = udp_port ? udp_port : g.udp().port() ? g.udp().port() : 8400;
    udp_in = std::make_unique<gateway::UdpInput>(*cfg, exit_at_end);
    if (const Status bound = udp_in->open(addr, port); !bound) {
      spdlog::error("{}", bound.message());
      return exit_code::kUsage;
    }
    spdlog::info("listening for IMU packets on udp://{}:{}", addr, udp_in->port());
  }
  auto node_r = DdsNode::create(*cfg, co.domain, "jointflow-gateway");
  if (!node_r) {
    spdlog::error("{}", node_r.status().message());
    return exit_code::kDds;
  }
  auto node = std::move(node_r).value();
  // Lockstep: flow-controlled, so that no reliable reader (a recorder too) ever loses a sample.
  // Frames: one instance (no key), so the whole in-flight window is this writer's.
  const int instances = cfg->imu_frames() ? 1 : cfg->pb.sensor_size();
  auto* w = node->writer(cfg->imu_frames() ? TopicId::ImuFrame : TopicId::Imu,
                         cfg->lockstep() ? flow_window_per_instance(instances) : 0);
  if (!w) return exit_code::kDds;
  if (cfg->imu_frames())
    spdlog::info("publishing ImuFrames on {} ({} tick(s) per frame)", topic_name(TopicId::ImuFrame), cfg->batch_ticks());
  else
    spdlog::info("publishing one ImuSample per reading on {} (gateway.imu_layout PER_READING)", topic_name(TopicId::Imu));
  int rc;
  if (udp) {
    rc = run_udp(*cfg, *udp_in, exit_at_end, wait_readers, w);
  } else {
    rc = run_replay(*cfg, tab, rate >= 0 ? rate : g.rate(), *node, w, wait_readers);
  }
  spdlog::info("shutting down{}", shutdown_note());
  node.reset();
  return rc;
}
