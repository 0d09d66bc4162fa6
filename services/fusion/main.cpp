// jointflow-fusion: gyro integration, accelerometer angle and complementary filter per joint,
// publishing one JointAngle per paired sample. Parameters change only at batch boundaries:
// - live: at each boundary adopt the newest JointParameters received (never wait); angles are
//   marked Stale when the fitter has gone quiet or was restarted and has no parameters yet;
// - lockstep: at each boundary wait (bounded) for that boundary's update on jointflow/boundary,
//   exactly as core::Pipeline wires fitter and fusion, so the output equals jointflow-offline.
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <optional>

#include "command_handler.hpp"
#include "jointflow/exit_codes.hpp"
#include "jointflow/live_adoption.hpp"
#include "jointflow/svc/angle_csv.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/convert.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/imu_input.hpp"
#include "jointflow/svc/publisher_watch.hpp"
#include "lost_sensors.hpp"
#include "jointflow/svc/process.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

struct Meta {
  std::uint64_t seq;
  std::int64_t timestamp_ns;
  std::int64_t publish_ns;
};

// The boundary grid is not known here when it is a duration (it needs the stream's rate): it is
// given to LiveAdoption::set_grid once the fusion knows it (is_boundary).
LiveAdoptionParams live_params(const JointSpec&, const LoadedConfig& cfg) {
  LiveAdoptionParams p;
  p.stale_after_boundaries = cfg.stale_after_boundaries();
  return p;
}

struct FusionJoint {
  FusionJoint(const JointSpec& s, const LoadedConfig& cfg)
      : fusion(s.params.fusion), fusion_params(s.params.fusion), fitter_params(s.params.fitter),
        live(live_params(s, cfg)) {}
  AngleFusion fusion;
  FusionParams fusion_params;
  FitterParams fitter_params;
  // The fitter's own grid: a boundary ends at every check_every-th sample. Derived, as the fitter
  // derives it, from the rate of the stream's first time stamps (sample_rate.hpp); 0 until the
  // fusion has seen them (no boundary can fall before).
  std::uint64_t check_every = 0;
  std::deque<Meta> meta;           // pushed samples not yet output
  std::uint64_t meta_base = 0;     // output index of meta.front()
  bool started = false;
  std::uint64_t first_seq = 0;
  bool finished = false;
  std::uint64_t outputs = 0;
  std::uint64_t last_seq = 0;
  std::int64_t input_publish_ns = 0;  // gateway publish of the newest pushed pair (it releases the output)
  // lockstep
  std::deque<msg::JointParameters> boundaries;  // received, not yet adopted
  bool boundary_eos = false;
  // live
  LiveAdoption live;                  // which parameters to adopt, and staleness (core)
  std::uint64_t pushed = 0;           // pairs pushed: the local index of the next one
  std::optional<std::uint64_t> last_received_session;
  bool stale = false;                 // as last marked (logged on change)
  bool ever_fresh = false;            // has been tracking with parameters since start
};

bool is_boundary(FusionJoint& j, std::uint64_t index) {
  if (j.check_every == 0) {
    if (!needs_rate(j.fitter_params))
      j.check_every = static_cast<std::uint64_t>(resolved_for_rate(j.fitter_params, kFallbackRateHz).check_every);
    else if (j.fusion.rate_known())
      j.check_every = static_cast<std::uint64_t>(resolved_for_rate(j.fitter_params, j.fusion.rate_hz()).check_every);
    else
      return false;
    // The fusion history bounds how far back a fit range can be placed anyway; capped so that an
    // absurd history cannot make the per-boundary search (linear, newest first) slow.
    const FusionParams& fp = j.fusion_params;
    const double rate = j.fusion.rate_known() ? j.fusion.rate_hz() : kFallbackRateHz;
    const double history = fp.history > 0 ? double(fp.history) : fp.history_s * rate;
    j.live.set_grid(j.check_every, static_cast<std::size_t>(std::clamp(history, 64.0, 65536.0)));
  }
  return (index + 1) % j.check_every == 0;
}

class FusionService {
 public:
  FusionService(const LoadedConfig& cfg, DdsNode& node, AngleCsvFiles* csv, unsigned print_every)
      : cfg_(cfg), csv_(csv), print_every_(print_every), input_(cfg) {
    lockstep_ = cfg.lockstep();
    imu_ = input_.open(node);  // both IMU layouts (frames and per-reading samples)
    // Lockstep: never overwrite an angle a reliable reader (a recorder) has not acknowledged.
    angle_ = node.writer(TopicId::Angle,
                         lockstep_ ? flow_window_per_instance(static_cast<int>(cfg.joints.size())) : 0);
    if (lockstep_) {
      boundary_ = node.reader(TopicId::Boundary);
      progress_w_ = node.writer(TopicId::Progress);
    } else {
      params_ = node.reader(TopicId::Params);
      failover_ = cfg.pb.live().fitter_failover();
    }
    fitters_ = watch_publishers(lockstep_ ? boundary_ : params_, "joint", cfg.pb.dds().system_id());
    for (const auto& j : cfg.joints) joints_.push_back(std::make_unique<FusionJoint>(j, cfg));
    for (const auto& j : cfg.joints) guards_.emplace_back(j.params.input);
    SensorLivenessParams lp;
    lp.lost_after_ns = static_cast<std::int64_t>(cfg.sensor_lost_ms()) * 1'000'000;
    if (!lockstep_)  // lockstep flow control holds sensors back on purpose: never a loss
      for (const auto& j : cfg.joints) lost_.emplace_back(j, lp);
    progress_ = std::make_unique<ProgressReporter>(progress_w_, "fusion", cfg.progress_every());
    std::vector<std::string> ids;
    for (const auto& j : cfg.joints) ids.push_back(j.id);
    commands_ = std::make_unique<CommandHandler>(node, ids);  // re-zero commands (command_handler.hpp)
  }
  bool ok() const {
    return imu_ && angle_ && commands_->ok() && (lockstep_ ? boundary_ && progress_w_ : params_ != nullptr);
  }
  void log_commands() const { commands_->log_totals(); }
  std::uint64_t angle_write_failures() const { return angle_write_failures_; }
  // Lockstep boundaries whose parameters never came within dds params_wait_ms: the run went on
  // without them and exits exit_code::kStalled (README, "Exit codes").
  std::uint64_t stalled_boundaries() const { return stalled_boundaries_; }
  void log_rejected() const {
    for (std::size_t k = 0; k < guards_.size(); ++k) {
      const auto& r = guards_[k].rejected();
      spdlog::log(r.total() ? spdlog::level::warn : spdlog::level::info, "[input-rejected] joint={} rejected={}{}{}",
                  cfg_.joints[k].id, r.total(), r.total() ? " " : "",
                  r.describe(cfg_.joints[k].proximal, cfg_.joints[k].distal));
    }
  }

  void announce() {
    if (!lockstep_) return;
    for (const auto& j : cfg_.joints) progress_->publish(j.id, 0, false);
  }

  // One pass: take IMU samples, process every complete pair. Returns true when all joints ended.
  bool step() {
    // Live: wake at least every 10 ms, so that a lost sensor is seen even when none sends.
    input_.wait_and_take(lockstep_ ? 100 : 10);
    if (!lockstep_) poll_params();
    poll_commands();
    report_lost_sensors();
    bool all = true;
    for (std::size_t k = 0; k < joints_.size() && !shutdown_requested(); ++k) {
      auto& in = input_.joints()[k];
      auto& j = *joints_[k];
      while (auto p = in.pairer.next()) {
        if (!j.started) {
          j.started = true;
          j.first_seq = p->seq;
        }
        j.last_seq = p->seq;
        if (!guards_[k].accept(p->s)) {  // an implausible pair never reaches the fusion
          progress_->processed(in.spec.id, p->seq);
          continue;
        }
        j.meta.push_back({p->seq, p->timestamp_ns, p->publish_ns});
        j.input_publish_ns = p->publish_ns;
        if (!lockstep_) j.live.sample(j.pushed, p->timestamp_ns);
        ++j.pushed;
        if (auto out = j.fusion.push(p->s)) after_output(k, *out);
        progress_->processed(in.spec.id, p->seq);
        if (shutdown_requested()) break;
      }
      commands_->answer(k, j.fusion);
      if (!j.finished && in.pairer.finished()) finish_joint(k);
      all = all && j.finished;
    }
    csv_flush();
    return all;
  }

 private:
  void poll_commands() {
    std::vector<AngleFusion*> fusions;
    std::vector<std::uint64_t> next;
    for (auto& j : joints_) {
      fusions.push_back(&j->fusion);
      next.push_back(j->outputs);  // outputs are numbered from 0 without gaps
    }
    commands_->poll(fusions, next);
  }

  void after_output(std::size_t k, const AngleOutput& out) {
    auto& j = *joints_[k];
    emit(k, out);
    if (!is_boundary(j, out.index)) return;
    if (lockstep_) {
      if (auto u = wait_boundary(k, out.index)) j.fusion.adopt(*u);
    } else {
      live_adopt(k, out.index);
    }
  }

  void emit(std::size_t k, const AngleOutput& out) {
    auto& j = *joints_[k];
    const auto& id = cfg_.joints[k].id;
    Meta mt{0, 0, 0};
    if (!j.meta.empty() && out.index >= j.meta_base) {
      mt = j.meta[out.index - j.meta_base];
      while (!j.meta.empty() && j.meta_base <= out.index) {
        j.meta.pop_front();
        ++j.meta_base;
      }
    }
    to_msg(out, angle_msg_);
    angle_msg_.joint_id(id);
    angle_msg_.seq(mt.seq);
    angle_msg_.timestamp_ns(mt.timestamp_ns);
    angle_msg_.source_publish_ns(mt.publish_ns);
    angle_msg_.input_publish_ns(j.input_publish_ns);
    angle_msg_.publish_ns(monotonic_ns());
    if (!write_flow_controlled(angle_, &angle_msg_)) ++angle_write_failures_;  // waits in lockstep
    ++j.outputs;
    if (!lost_.empty()) lost_[k].note_output(out);
    if (csv_) csv_->write(id, out);
    if (print_every_ && out.index % print_every_ == 0)
      spdlog::info("[angle] joint={} t={:.3f} angle={:.2f} deg (gyro {:.2f}, acc {:.2f}) v{} {}", id,
                   out.t, out.angle * 180.0 / M_PI, out.angle_gyro * 180.0 / M_PI,
                   out.angle_acc * 180.0 / M_PI, out.params_version, to_string(out.status));
  }

  // Live: core::SensorLiveness (via LostSensorWatch) says which sensors stopped; while one is lost
  // no pair can be made, so status samples say it instead of angles (lost_sensors.hpp).
  void report_lost_sensors() {
    const std::int64_t now = monotonic_ns();
    for (std::size_t k = 0; k < lost_.size(); ++k) {
      const auto ev = lost_[k].poll(input_, now);
      if (ev == LostSensorWatch::Event::None || joints_[k]->finished) continue;
      const auto& id = cfg_.joints[k].id;
      if (ev == LostSensorWatch::Event::Found) {
        spdlog::info("joint {}: every sensor heard again (lost for {} ms): angles resume", id,
                     lost_[k].found_after_ns() / 1'000'000);
        continue;
      }
      if (ev == LostSensorWatch::Event::Lost)
        spdlog::warn("[sensor-lost] joint={} sensors={}: no sample for {} ms; status sensor_lost until heard again", id,
                     lost_[k].lost_names(), cfg_.sensor_lost_ms());
      std::int64_t ts = 0;
      const AngleOutput o = lost_[k].status_sample(input_, &ts);
      to_msg(o, angle_msg_);
      angle_msg_.joint_id(id);
      angle_msg_.seq(0);
      angle_msg_.timestamp_ns(ts);
      angle_msg_.source_publish_ns(0);
      angle_msg_.input_publish_ns(0);
      angle_msg_.publish_ns(monotonic_ns());
      if (!write_flow_controlled(angle_, &angle_msg_)) ++angle_write_failures_;
      if (csv_) csv_->write(id, o);
    }
  }

  void csv_flush() {
    if (csv_) csv_->flush();
  }

  // ---- lockstep ----
  void drain_boundaries() {
    msg::JointParameters m;
    svc::dds::SampleInfo info;
    while (boundary_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (fitters_) fitters_->observe(m.joint_id(), info);
      for (std::size_t k = 0; k < joints_.size(); ++k) {
        if (cfg_.joints[k].id != m.joint_id()) continue;
        if (m.end_of_stream())
          joints_[k]->boundary_eos = true;
        else
          joints_[k]->boundaries.push_back(m);
      }
    }
  }

  std::optional<ParamsUpdate> wait_boundary(std::size_t k, std::uint64_t b) {
    auto& j = *joints_[k];
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(cfg_.params_wait_ms());
    while (true) {
      drain_boundaries();
      while (!j.boundaries.empty() && j.boundaries.front().boundary_sample() < b) {
        spdlog::warn("joint {}: dropping parameters of boundary sample {} (< {})", cfg_.joints[k].id,
                     j.boundaries.front().boundary_sample(), b);
        j.boundaries.pop_front();
      }
      if (!j.boundaries.empty()) {
        const auto& m = j.boundaries.front();
        if (m.boundary_sample() == b) {
          if (m.first_seq() != j.first_seq)
            spdlog::error("joint {}: fitter started at seq {}, fusion at {}: lockstep needs both from the start",
                          cfg_.joints[k].id, m.first_seq(), j.first_seq);
          ParamsUpdate u = from_msg(m);
          j.boundaries.pop_front();
          return u;
        }
        spdlog::error("joint {}: expected boundary at sample {}, got {}", cfg_.joints[k].id, b, m.boundary_sample());
        return std::nullopt;
      }
      if (j.boundary_eos || shutdown_requested()) return std::nullopt;
      if (std::chrono::steady_clock::now() > deadline) {
        spdlog::error("joint {}: no parameters for the boundary at sample {} within {} ms; going on without "
                      "them (exit code 4 at the end)", cfg_.joints[k].id, b, cfg_.params_wait_ms());
        ++stalled_boundaries_;
        return std::nullopt;
      }
      boundary_->wait_for_unread_message({0, 20'000'000});
    }
  }

  void finish_joint(std::size_t k) {
    auto& j = *joints_[k];
    const auto& id = cfg_.joints[k].id;
    j.finished = true;
    if (lockstep_) {
      // The fitter's finish() updates follow its end-of-stream; wait for its marker (bounded).
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(cfg_.params_wait_ms());
      while (!j.boundary_eos && !shutdown_requested() && std::chrono::steady_clock::now() < deadline) {
        boundary_->wait_for_unread_message({0, 20'000'000});
        drain_boundaries();
      }
      if (!j.boundary_eos) spdlog::error("joint {}: no end-of-stream from the fitter", id);
    }
    // As core::Pipeline::finish: each remaining update right after the output of its boundary.
    while (auto out = j.fusion.finish_next()) {
      emit(k, *out);
      if (lockstep_) {
        while (!j.boundaries.empty() && j.boundaries.front().boundary_sample() <= out->index) {
          j.fusion.adopt(from_msg(j.boundaries.front()));
          j.boundaries.pop_front();
        }
      } else if (is_boundary(j, out->index)) {
        live_adopt(k, out->index);
      }
    }
    while (!j.boundaries.empty()) {
      j.fusion.adopt(from_msg(j.boundaries.front()));
      j.boundaries.pop_front();
    }
    j.fusion.cancel_pending_commands("the stream ended before the command's sample");
    commands_->answer(k, j.fusion);
    progress_->publish(id, j.started ? j.last_seq + 1 : 0, true);
    spdlog::info("joint {}: end of stream, {} angles published ({} unpaired, {} invalid, {} missing)", id,
                 j.outputs, input_.joints()[k].pairer.dropped(), input_.joints()[k].invalid,
                 input_.missing(input_.joints()[k]));
  }

  // ---- live ----
  // Fail-over: the reader's liveliness status. Fast DDS has already handed the joints of a writer
  // that lost its liveliness to the next strongest fitter; this only says so (when, at which
  // sample), so that an operator (and integration.kill_primary) sees the detection.
  void watch_fitter_liveliness() {
    svc::dds::LivelinessChangedStatus st;
    if (params_->get_liveliness_changed_status(st) != ReturnCode_t::RETCODE_OK) return;
    if (st.not_alive_count_change <= 0 && st.alive_count_change <= 0) return;
    std::string at;
    for (std::size_t k = 0; k < joints_.size(); ++k)
      at += fmt::format("{}{}={}", k ? " " : "", cfg_.joints[k].id, joints_[k]->outputs);
    std::string prefix;
    for (int i = 0; i < 12; ++i) prefix += fmt::format("{}{:02x}", i ? "." : "", st.last_publication_handle.value[i]);
    if (st.not_alive_count_change > 0)
      spdlog::warn("[fitter-lost] a fitter's parameters writer (GUID prefix {}) lost its liveliness ({} alive, {} not "
                   "alive) at sample {}: its joints go to the next strongest fitter", prefix, st.alive_count,
                   st.not_alive_count, at);
    else if (lost_seen_)
      spdlog::info("[fitter-alive] a fitter's parameters writer (GUID prefix {}) asserts its liveliness ({} alive, {} "
                   "not alive) at sample {}", prefix, st.alive_count, st.not_alive_count, at);
    lost_seen_ = lost_seen_ || st.not_alive_count_change > 0;
  }

  void poll_params() {
    if (failover_) watch_fitter_liveliness();
    msg::JointParameters m;
    svc::dds::SampleInfo info;
    while (params_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (fitters_) fitters_->observe(m.joint_id(), info);
      for (std::size_t k = 0; k < joints_.size(); ++k) {
        if (cfg_.joints[k].id != m.joint_id()) continue;
        auto& j = *joints_[k];
        if (j.last_received_session != m.session())
          spdlog::info("[received] joint={} session={:016x} version={} boundary={} status={} has_params={}",
                       m.joint_id(), m.session(), m.version(), m.boundary_index(),
                       to_string(static_cast<FitStatus>(m.status())), m.has_params() ? 1 : 0);
        j.last_received_session = m.session();
        j.live.receive({m.session(), m.boundary_timestamp_ns(), from_msg(m)});
      }
    }
  }

  // At the local boundary ending with sample b: core::LiveAdoption decides (by sample identity).
  void live_adopt(std::size_t k, std::uint64_t b) {
    auto& j = *joints_[k];
    const auto& id = cfg_.joints[k].id;
    poll_params();
    const AdoptionDecision d = j.live.at_boundary(b);
    if (d.adopt) {
      if (d.new_session) spdlog::info("joint {}: adopting parameters of a new fitter session (version {}) at sample {}", id,
                                      d.adopt->version, b + 1);
      j.fusion.adopt(*d.adopt);
    }
    if (d.stale != j.stale && j.live.any_adopted()) {
      if (d.stale)
        spdlog::warn("joint {}: angles stale from sample {} (no recent parameters from a fitter)", id, b + 1);
      else
        spdlog::info("joint {}: tracking {}from sample {} (fitter's boundary {} samples back)", id,
                     j.ever_fresh ? "again " : "", b + 1, d.lag_samples);
    }
    j.ever_fresh = j.ever_fresh || (!d.stale && j.live.any_adopted());
    j.stale = d.stale;
    j.fusion.mark_stale(d.stale);
  }

  const LoadedConfig& cfg_;
  AngleCsvFiles* csv_;
  unsigned print_every_;
  bool lockstep_ = false;
  ImuInput input_;
  bool imu_ = false;  // both IMU readers created
  svc::dds::DataReader* boundary_ = nullptr;
  svc::dds::DataReader* params_ = nullptr;
  bool failover_ = false;   // live.fitter_failover: params_ is EXCLUSIVE with a liveliness lease
  bool lost_seen_ = false;  // a fitter's writer lost its liveliness once (then regains are logged)
  svc::dds::DataWriter* angle_ = nullptr;
  svc::dds::DataWriter* progress_w_ = nullptr;
  std::unique_ptr<ProgressReporter> progress_;
  std::unique_ptr<PublisherWatch> fitters_;
  std::unique_ptr<CommandHandler> commands_;  // a second fitter for one of our joints (not fail-over)
  std::vector<std::unique_ptr<FusionJoint>> joints_;
  msg::JointAngle angle_msg_;
  std::uint64_t angle_write_failures_ = 0;
  std::uint64_t stalled_boundaries_ = 0;
  std::vector<InputGuard> guards_;  // per joint, the core's input guard (same limits as the fitter's)
  std::vector<LostSensorWatch> lost_;  // live only: per joint, which sensors stopped sending
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointflow-fusion: joint angles from paired IMU samples and the fitter's parameters, over DDS"};
  CommonOptions co;
  add_common_options(app, co);
  std::string angles_out;
  unsigned print_every = 0;
  bool exit_at_end = false;
  app.add_option("--angles-out", angles_out,
                 "Also write angles as jointflow-offline's CSV; '{joint}' in the path = joint id");
  app.add_option("--print-every", print_every, "Log one angle every N samples per joint (0 = never)");
  app.add_flag("--exit-at-end", exit_at_end, "Exit once every joint's stream has ended");
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("fusion", co.log_level)) return exit_code::kUsage;
  install_shutdown_handlers();

  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return exit_code::kUsage;
  }
  std::unique_ptr<AngleCsvFiles> csv;
  if (!angles_out.empty()) {
    csv = std::make_unique<AngleCsvFiles>(angles_out);
    std::vector<std::string> ids;
    for (const auto& j : cfg->joints) ids.push_back(j.id);
    if (const Status opened = csv->open(ids); !opened) {
      spdlog::error("{}", opened.message());
      return exit_code::kUsage;  // the --angles-out path given cannot be written
    }
  }
  auto node_r = DdsNode::create(*cfg, co.domain, "jointflow-fusion");
  if (!node_r) {
    spdlog::error("{}", node_r.status().message());
    return exit_code::kDds;
  }
  auto node = std::move(node_r).value();
  int rc = exit_code::kOk;
  {
    FusionService svc(*cfg, *node, csv.get(), print_every);
    if (!svc.ok()) return exit_code::kDds;
    svc.announce();
    spdlog::info("ready: {} joint(s), domain {}, {} mode", cfg->joints.size(), node->domain(),
                 cfg->lockstep() ? "lockstep" : "live");
    while (!shutdown_requested()) {
      if (svc.step() && exit_at_end) break;
    }
    if (svc.angle_write_failures()) spdlog::warn("{} angles could not be written to DDS", svc.angle_write_failures());
    svc.log_rejected();
    svc.log_commands();
    if (svc.stalled_boundaries()) {
      spdlog::error("lockstep stalled: {} boundary(ies) without parameters", svc.stalled_boundaries());
      rc = exit_code::kStalled;
    }
  }
  spdlog::info("shutting down{}", shutdown_note());
  csv.reset();
  node.reset();
  return rc;
}
