// jointflow-fitter: pairs each joint's proximal/distal ImuSamples, runs the core's windowed fit
// and publishes one JointParameters per boundary: on jointflow/params (newest per joint,
// TRANSIENT_LOCAL, for live fusion and late joiners) and, in lockstep, on jointflow/boundary
// (KEEP_ALL, every boundary, then an end_of_stream marker).
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <optional>
#include <random>
#include <thread>

#include "jointflow/exit_codes.hpp"
#include "jointflow/svc/coalescing_period.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/convert.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/imu_input.hpp"
#include "jointflow/svc/process.hpp"
#include "takeover_republish.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

// One joint's fitting state in the fitter: its ParameterFitter and the bookkeeping of its stream.
struct JointFitState {
  JointFitState(const FitterParams& p, const JointZero& zero) : fitter(p, zero) {}
  ParameterFitter fitter;
  std::uint64_t first_seq = 0;
  bool started = false;
  bool finished = false;
  std::uint64_t last_seq = 0;
  std::uint64_t updates = 0;
  std::uint64_t last_version = 0;
  // Gateway timestamps of the last pushed pairs (index recent_base + k): an update names its
  // boundary sample by this identity, which the fusion finds among its own samples.
  std::deque<std::int64_t> recent_ts;
  std::uint64_t recent_base = 0;
  void remember(std::int64_t ts) {
    recent_ts.push_back(ts);
    if (recent_ts.size() > 256) {  // the boundary sample is at most a few samples old (derivative delay)
      recent_ts.pop_front();
      ++recent_base;
    }
  }
  std::int64_t timestamp_of(std::uint64_t index) const {
    return index >= recent_base && index - recent_base < recent_ts.size() ? recent_ts[index - recent_base] : 0;
  }
};

// Warm start (config joint { save_params_file }): the parameters in use at a clean shutdown,
// with the RMS e_j of the fit that made them (the slip check's reference when they seed a run).
void save_last_params(const JointConfig& spec, const ParameterFitter& fitter) {
  if (spec.save_params_file.empty()) return;
  const FitterState& st = fitter.state();
  if (!st.has_params) {
    spdlog::warn("joint {}: no parameters were fitted; {} not written", spec.id, spec.save_params_file);
    return;
  }
  WarmStart w;
  w.enabled = true;
  w.joint = spec.id;
  w.params = st.current;
  w.cost_j = st.baseline_cost_j;
  if (Status s = write_params_file(spec.save_params_file, w); !s)
    spdlog::error("joint {}: {}", spec.id, s.message());
  else
    spdlog::info("joint {}: parameters version {} saved to {}", spec.id, st.version, spec.save_params_file);
}

using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

// Live mode: the longest wait between two passes over the input (coalescing_period.hpp).
constexpr int kLivePassMs = 50;

// The fitter's DDS endpoints: jointflow/params always; jointflow/boundary and progress in
// lockstep; with fail-over, its own reader of jointflow/params (who owns each joint).
struct Endpoints {
  svc::dds::DataWriter* params = nullptr;
  svc::dds::DataWriter* boundary = nullptr;
  svc::dds::DataWriter* progress = nullptr;
  svc::dds::DataReader* params_r = nullptr;
};

// Null when an endpoint the mode needs could not be created.
std::optional<Endpoints> open_endpoints(DdsNode& node, bool lockstep, bool failover) {
  Endpoints e;
  e.params = node.writer(TopicId::Params);
  e.boundary = lockstep ? node.writer(TopicId::Boundary) : nullptr;
  e.progress = lockstep ? node.writer(TopicId::Progress) : nullptr;
  e.params_r = failover ? node.reader(TopicId::Params) : nullptr;
  if (!e.params || (lockstep && (!e.boundary || !e.progress)) || (failover && !e.params_r)) return std::nullopt;
  return e;
}

// Turns the core's updates into JointParameters on the wire: every boundary on jointflow/params
// (and jointflow/boundary in lockstep), the end-of-stream marker, and, in a takeover, the latest
// parameters again. Logs what an operator follows (new versions, window outcomes, advice).
class ParamsPublisher {
 public:
  ParamsPublisher(const LoadedConfig& cfg, const Endpoints& out, std::uint64_t session, std::vector<JointFitState>& fits)
      : cfg_(cfg), out_(out), session_(session), fits_(fits), latest_(fits.size()), takeover_(fits.size()) {}

  void publish(std::size_t k, const ParamsUpdate& u) {
    JointFitState& f = fits_[k];
    to_msg(u, m_);
    m_.joint_id(cfg_.joints[k].id);
    m_.session(session_);
    m_.first_seq(f.first_seq);
    m_.end_of_stream(false);
    m_.boundary_timestamp_ns(f.timestamp_of(u.boundary_sample));
    out_.params->write(&m_);
    if (out_.boundary) out_.boundary->write(&m_);
    latest_[k] = m_;
    takeover_.published(k);
    ++f.updates;
    const bool new_version = u.version != f.last_version;
    f.last_version = u.version;
    log_update(k, u, new_version);
  }

  // Lockstep: tells the fusion nothing else is coming for joint k.
  void end_of_stream(std::size_t k) {
    if (!out_.boundary) return;
    m_ = msg::JointParameters();
    m_.joint_id(cfg_.joints[k].id);
    m_.session(session_);
    m_.end_of_stream(true);
    out_.boundary->write(&m_);
  }

  // Fail-over: the liveliness of the parameters writers (from this fitter's own params reader);
  // writes the latest parameters again when another fitter's writer was lost.
  void watch_liveliness(const GuidPrefix& self) {
    drain_params();
    svc::dds::LivelinessChangedStatus st;
    out_.params_r->get_liveliness_changed_status(st);
    log_liveliness(st, self);
    if (st.not_alive_count_change > 0 && !own_writer(st, self))
      takeover_.writers_lost(st.not_alive_count_change, monotonic_ns());
    for (const std::size_t k : takeover_.due(monotonic_ns())) {
      out_.params->write(&latest_[k]);
      spdlog::info("[takeover] joint={} version={} boundary={} written again", cfg_.joints[k].id,
                   latest_[k].version(), latest_[k].boundary_index());
    }
  }

 private:
  void log_update(std::size_t k, const ParamsUpdate& u, bool new_version) const {
    const std::string& id = cfg_.joints[k].id;
    spdlog::debug("[params] joint={} version={} boundary={} sample={} kind={} status={}", id, u.version,
                  u.boundary_index, u.boundary_sample, u.kind == BoundaryKind::Window ? "window" : "check",
                  to_string(u.status));
    // The first window tells the data's rate: warn when the window lasts far from the paper's 5 s.
    if (u.kind == BoundaryKind::Window && u.window_index == 0 && u.fit_last_sample > u.fit_first_sample &&
        u.t_end > u.t_begin) {
      const double rate = static_cast<double>(u.fit_last_sample - u.fit_first_sample) / (u.t_end - u.t_begin);
      const std::string advice = window_duration_advice(fits_[k].fitter.params().window, rate);
      if (!advice.empty()) spdlog::warn("joint {}: fitter.{}", id, advice);
    }
    // Every window outcome, and every new parameter set between windows (the fast start's first
    // fit and its refits, slip refits).
    if (u.has_params && ((u.kind == BoundaryKind::Window && u.status != FitStatus::Held) || new_version))
      spdlog::info("[params] joint={} version={} window={} status={} cost_j={:.4f}", id, u.version,
                   u.window_index, to_string(u.status), u.cost_j);
  }

  // The reader is there for its liveliness status; its samples are taken only so that its
  // history does not hold them (who owns a joint at this reader is not what the fusion sees:
  // takeover_republish.hpp).
  void drain_params() {
    msg::JointParameters r;
    svc::dds::SampleInfo info;
    while (out_.params_r->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
    }
  }

  // The writer whose liveliness changed last is this fitter's own (GUID prefix = participant's).
  static bool own_writer(const svc::dds::LivelinessChangedStatus& st, const GuidPrefix& self) {
    const auto& h = st.last_publication_handle.value;  // the writer's GUID: prefix, then entity id
    bool own = true;
    for (std::size_t i = 0; i < self.size; ++i) own = own && h[i] == self.value[i];
    return own;
  }

  void log_liveliness(const svc::dds::LivelinessChangedStatus& st, const GuidPrefix& self) const {
    if (st.not_alive_count_change > 0 && own_writer(st, self))
      spdlog::warn("[takeover] this fitter's own parameters writer missed its liveliness lease ({} ms): "
                   "an overloaded host; the standby takes the joints until the next assertion",
                   cfg_.pb.live().fitter_lease_ms() ? cfg_.pb.live().fitter_lease_ms() : kDefaultFitterLeaseMs);
    else if (st.not_alive_count_change > 0)
      spdlog::warn("[takeover] another fitter's parameters writer lost its liveliness ({} alive, {} not alive): "
                   "writing this fitter's latest parameters again", st.alive_count, st.not_alive_count);
    else if (st.alive_count_change > 0 && st.not_alive_count == 0 && takeover_.takeovers() > 0)
      spdlog::info("[takeover] every fitter's parameters writer is alive ({} alive)", st.alive_count);
  }

  const LoadedConfig& cfg_;
  Endpoints out_;
  std::uint64_t session_;
  std::vector<JointFitState>& fits_;
  msg::JointParameters m_;
  std::vector<msg::JointParameters> latest_;  // what a takeover writes again
  TakeoverRepublish takeover_;
};

// Feeds joint k's queued pairs to its fitter; at the end of its stream, its last boundaries and
// the end-of-stream marker. Shutdown is checked per sample: a burst of queued samples, each a fit
// when hop is small, must not keep SIGTERM waiting for longer than one fit.
void feed_joint(std::size_t k, ImuInput& input, JointFitState& f, InputGuard& guard, ParamsPublisher& pub,
                ProgressReporter& progress) {
  auto& in = input.joints()[k];
  while (!shutdown_requested()) {
    auto p = in.pairer.next();
    if (!p) break;
    if (!f.started) {
      f.started = true;
      f.first_seq = p->seq;
    }
    f.last_seq = p->seq;
    f.remember(p->timestamp_ns);
    if (guard.accept(p->pair))
      if (auto u = f.fitter.push(p->pair)) pub.publish(k, *u);
    progress.processed(in.config.id, p->seq);
  }
  if (f.finished || !in.pairer.finished()) return;
  f.finished = true;
  for (const auto& u : f.fitter.finish()) pub.publish(k, u);
  pub.end_of_stream(k);
  progress.publish(in.config.id, f.started ? f.last_seq + 1 : 0, true);
  spdlog::info("joint {}: end of stream after {} samples, {} boundaries published ({} unpaired, {} missing), "
               "last version {}", in.config.id, f.fitter.samples_pushed(), f.updates, in.pairer.dropped(),
               input.missing(in), f.last_version);
  // The same counts as key=value, for scripts and tests (docs/ARCHITECTURE.md, "Summary lines").
  spdlog::info("[end-of-stream] joint={} samples={} boundaries={} unpaired={} missing={} last_version={}",
               in.config.id, f.fitter.samples_pushed(), f.updates, in.pairer.dropped(), input.missing(in),
               f.last_version);
}

void log_start(const LoadedConfig& cfg, const DdsNode& node, std::uint64_t session, const FitterFailover& failover,
               std::int64_t strength) {
  for (const auto& j : cfg.joints)
    if (j.params.fitter.warm_start.enabled)
      spdlog::info("joint {}: warm start from its initial_params_file (cost_j {:.4f} rad/s)", j.id,
                   j.params.fitter.warm_start.cost_j);
  spdlog::info("ready: {} joint(s), domain {}, {} mode, session {:016x}", cfg.joints.size(), node.domain(),
               cfg.lockstep() ? "lockstep" : "live", session);
  if (cfg.pb.live().fitter_failover())
    spdlog::info("fail-over: parameters published with exclusive ownership, strength {}, liveliness lease {} ms",
                 cfg.pb.live().fitter_strength(), failover.lease_ms);
  else if (strength >= 0)
    spdlog::warn("--strength has no effect without live {{ fitter_failover: true }}");
}

// At exit: what each joint's input guard refused, by sensor and reason.
void log_rejected(const LoadedConfig& cfg, const std::vector<InputGuard>& guards) {
  for (std::size_t k = 0; k < guards.size(); ++k) {
    const auto& r = guards[k].rejected();
    spdlog::log(r.total() ? spdlog::level::warn : spdlog::level::info, "[input-rejected] joint={} rejected={}{}{}",
                cfg.joints[k].id, r.total(), r.total() ? " " : "",
                r.describe(cfg.joints[k].proximal, cfg.joints[k].distal));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointflow-fitter: online fit of the joint axis and position, per joint, over DDS"};
  CommonOptions co;
  add_common_options(app, co);
  bool exit_at_end = false;
  app.add_flag("--exit-at-end", exit_at_end,
               "Exit once every joint's stream has ended (default: keep serving the last parameters)");
  std::int64_t strength = -1;
  app.add_option("--strength", strength,
                 "Ownership strength of this fitter's parameters (fail-over, live.fitter_failover); "
                 "overrides live.fitter_strength")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{2147483647}));
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("fitter", co.log_level)) return exit_code::kUsage;
  install_shutdown_handlers();
  keep_freed_memory();

  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return exit_code::kUsage;
  }
  if (strength >= 0) cfg.value().pb.mutable_live()->set_fitter_strength(static_cast<std::uint32_t>(strength));
  auto node_r = DdsNode::create(*cfg, co.domain, "jointflow-fitter");
  if (!node_r) {
    spdlog::error("{}", node_r.status().message());
    return exit_code::kDds;
  }
  auto node = std::move(node_r).value();
  ImuInput input(*cfg);  // takes both IMU layouts (frames and per-reading samples)
  const bool imu = input.open(*node);
  const std::optional<Endpoints> out = open_endpoints(*node, cfg->lockstep(), cfg->pb.live().fitter_failover());
  if (!imu || !out) return exit_code::kDds;
  auto failover_cfg = fitter_failover(*cfg);  // checked by DdsNode::create already
  if (!failover_cfg) return exit_code::kUsage;
  ParamsLiveliness liveliness(*failover_cfg, out->params);  // asserts the writer's liveliness (fail-over)

  // A new session id per start lets the fusion tell a restarted fitter from an old one.
  const std::uint64_t session = std::random_device{}() | (std::uint64_t(std::random_device{}()) << 32);
  std::vector<JointFitState> fits;
  std::vector<InputGuard> guards;  // per joint: an implausible pair never reaches the fitter
  for (const auto& j : cfg->joints) {
    fits.emplace_back(j.params.fitter, j.params.zero);
    guards.emplace_back(j.params.input);
  }
  ProgressReporter progress(out->progress, "fitter", cfg->progress_every());
  if (cfg->lockstep())
    for (const auto& j : cfg->joints) progress.publish(j.id, 0, false);
  log_start(*cfg, *node, session, *failover_cfg, strength);

  ParamsPublisher pub(*cfg, *out, session, fits);
  const GuidPrefix self = node->participant()->guid().guidPrefix;
  // Live without fail-over, the fitter is not latency-bound: its fits run in the background and
  // it takes its input at most every few tens of ms. With fail-over this thread also writes the
  // takeover's parameters, which is latency-bound: integration.kill_primary.shm failed with both
  // (the takeover 295 ms late) and with SCHED_IDLE alone (ownership flipped between two healthy
  // fitters, likely the writer's mutex held while preempted delaying the liveliness assertions).
  const bool background = !cfg->lockstep() && !cfg->pb.live().fitter_failover();
  // The fits at SCHED_IDLE, after every DDS thread is running (they keep their priority; only
  // this thread changes), see process.hpp.
  if (background && !cfg->pb.live().fitter_normal_priority()) {
    if (run_thread_in_background())
      spdlog::info("fits run in the background (SCHED_IDLE; live.fitter_normal_priority: true keeps normal priority)");
    else
      spdlog::warn("cannot run the fits at SCHED_IDLE ({}): normal priority", std::strerror(errno));
  }
  std::size_t next_prepare = 0;  // the joint whose window is prepared first after the next pass
  std::optional<CoalescingPeriod> coalesce;  // the wait between passes (coalescing_period.hpp)
  if (background) coalesce.emplace(node->live_imu_depth(), kLivePassMs);
  while (!shutdown_requested()) {
    const auto pass_start = std::chrono::steady_clock::now();
    input.wait_and_take(100);
    if (out->params_r) pub.watch_liveliness(self);
    bool all_done = true;
    for (std::size_t k = 0; k < fits.size(); ++k) {
      feed_joint(k, input, fits[k], guards[k], pub, progress);
      all_done = all_done && fits[k].finished;
    }
    if (exit_at_end && all_done) break;
    // Between passes: one joint's next window block (round robin), so that the page faults of
    // all joints' windows do not come in one pass (SampleWindow::prepare_ahead).
    for (std::size_t n = 0; n < fits.size(); ++n) {
      const std::size_t k = (next_prepare + n) % fits.size();
      if (fits[k].fitter.prepare_window()) {
        next_prepare = k + 1;
        break;
      }
    }
    // Live without fail-over: the wait before the next pass, sized to the live history. Lockstep is
    // not delayed: its flow control waits for this fitter's progress.
    if (coalesce && !shutdown_requested())
      std::this_thread::sleep_until(pass_start +
                                    std::chrono::milliseconds(coalesce->after_pass(input.last_take_per_instance())));
  }
  // Let reliable readers get the last boundaries before the writers go away.
  out->params->wait_for_acknowledgments({2, 0});
  if (out->boundary) out->boundary->wait_for_acknowledgments({5, 0});
  log_rejected(*cfg, guards);
  for (std::size_t k = 0; k < fits.size(); ++k) save_last_params(cfg->joints[k], fits[k].fitter);
  spdlog::info("shutting down{}", shutdown_note());
  input.close();  // before the node deletes the readers its wait set holds
  liveliness.stop();  // before the node deletes the writer it asserts
  node.reset();
  return 0;
}
