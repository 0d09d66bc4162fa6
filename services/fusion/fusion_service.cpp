#include "fusion_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "jointflow/pending_updates.hpp"
#include "jointflow/svc/convert.hpp"
#include "jointflow/svc/process.hpp"

namespace jointflow::svc {

FusionService::FusionService(const LoadedConfig& cfg, DdsNode& node, AngleCsvFiles* csv, unsigned print_every)
    : cfg_(cfg), csv_(csv), print_every_(print_every), lockstep_mode_(cfg.lockstep()), input_(cfg) {
  imu_ = input_.open(node);  // both IMU layouts (frames and per-reading samples)
  // Lockstep: never overwrite an angle a reliable reader (a recorder) has not acknowledged.
  angles_ = std::make_unique<AnglePublisher>(node, cfg.angle_frames(), lockstep_mode_,
                                             static_cast<int>(cfg.joints.size()));
  if (angles_->ok())
    spdlog::info("publishing angles {}", cfg.angle_frames() ? "in AngleFrames on jointflow/angle_frame (one per pass)"
                                                             : "one JointAngle each on jointflow/angle (dds.angle_layout PER_SAMPLE)");
  if (lockstep_mode_) {
    boundary_ = node.reader(TopicId::Boundary);
    progress_w_ = node.writer(TopicId::Progress);
  } else {
    params_ = node.reader(TopicId::Params);
  }
  fitters_ = watch_publishers(lockstep_mode_ ? boundary_ : params_, "joint", cfg.pb.dds().system_id());
  for (const auto& j : cfg.joints) joints_.push_back(std::make_unique<JointFusionState>(j, cfg));
  for (const auto& j : cfg.joints) guards_.emplace_back(j.params.input);
  if (lockstep_mode_ && boundary_)
    lockstep_ = std::make_unique<LockstepBoundaries>(boundary_, cfg, joints_, fitters_.get());
  if (!lockstep_mode_ && params_)
    live_ = std::make_unique<LiveParams>(params_, cfg.pb.live().fitter_failover(), cfg, joints_, fitters_.get());
  SensorLivenessParams lp;
  lp.lost_after_ns = static_cast<std::int64_t>(cfg.sensor_lost_ms()) * 1'000'000;
  if (!lockstep_mode_)  // lockstep flow control holds sensors back on purpose: never a loss
    for (const auto& j : cfg.joints) lost_.emplace_back(j, lp);
  live_wake_ms_ = std::clamp(static_cast<int>(cfg.sensor_lost_ms() / 3), 5, 50);
  progress_ = std::make_unique<ProgressReporter>(progress_w_, "fusion", cfg.progress_every());
  std::vector<std::string> ids;
  for (const auto& j : cfg.joints) ids.push_back(j.id);
  commands_ = std::make_unique<CommandHandler>(node, ids);  // re-zero commands (command_handler.hpp)
}

bool FusionService::ok() const {
  return imu_ && angles_->ok() && commands_->ok() && (lockstep_mode_ ? lockstep_ && progress_w_ : live_ != nullptr);
}

void FusionService::log_rejected() const {
  for (std::size_t k = 0; k < guards_.size(); ++k) {
    const auto& r = guards_[k].rejected();
    spdlog::log(r.total() ? spdlog::level::warn : spdlog::level::info, "[input-rejected] joint={} rejected={}{}{}",
                cfg_.joints[k].id, r.total(), r.total() ? " " : "",
                r.describe(cfg_.joints[k].proximal, cfg_.joints[k].distal));
  }
}

void FusionService::announce() {
  if (!lockstep_mode_) return;
  for (const auto& j : cfg_.joints) progress_->publish(j.id, 0, false);
}

bool FusionService::step() {
  // Live: wake at least every third of live.sensor_lost_ms (5-50 ms; 20 ms at the default 60), so
  // that a lost sensor is seen even when none sends, within sensor_lost_ms + that. Not shorter:
  // with frames every 10 ms (K = 10 at 1 kHz) a 10 ms bound expired before nearly every frame,
  // a second wake-up per frame (docs/SERVICES-BENCH.md, "Wake-ups").
  input_.wait_and_take(lockstep_mode_ ? 100 : live_wake_ms_);
  if (live_) live_->poll();
  poll_commands();
  report_lost_sensors();
  bool all = true;
  for (std::size_t k = 0; k < joints_.size() && !shutdown_requested(); ++k) {
    auto& in = input_.joints()[k];
    auto& j = *joints_[k];
    while (auto p = in.pairer.next())
      if (push_pair(k, *p) && shutdown_requested()) break;
    commands_->answer(k, j.fusion);
    if (!j.finished && in.pairer.finished()) finish_joint(k);
    all = all && j.finished;
  }
  angles_->flush();  // the pass's angles, one frame
  if (csv_) csv_->flush();
  prepare_one_history();
  return all;
}

// After the pass's angles are out: the next history block of one joint (round robin) is allocated
// now, so that its page faults do not fall into a pass (SampleWindow::prepare_ahead). One per
// pass is enough: a joint needs one every 256 samples, a pass brings each joint at least one.
void FusionService::prepare_one_history() {
  for (std::size_t n = 0; n < joints_.size(); ++n) {
    const std::size_t k = (next_prepare_ + n) % joints_.size();
    if (joints_[k]->fusion.prepare_history()) {
      next_prepare_ = k + 1;
      return;
    }
  }
}

void FusionService::poll_commands() {
  std::vector<AngleFusion*> fusions;
  std::vector<std::uint64_t> next;
  for (auto& j : joints_) {
    fusions.push_back(&j->fusion);
    next.push_back(j->outputs);  // outputs are numbered from 0 without gaps
  }
  commands_->poll(fusions, next);
}

bool FusionService::push_pair(std::size_t k, const PairedSample& p) {
  auto& j = *joints_[k];
  const auto& id = input_.joints()[k].config.id;
  if (!j.started) {
    j.started = true;
    j.first_seq = p.seq;
  }
  j.last_seq = p.seq;
  if (!guards_[k].accept(p.pair)) {  // an implausible pair never reaches the fusion
    progress_->processed(id, p.seq);
    return false;
  }
  j.origins.push({p.seq, p.timestamp_ns, p.publish_ns});
  j.input_publish_ns = p.publish_ns;
  if (!lockstep_mode_) j.live.adoption.sample(j.live.pushed++, p.timestamp_ns);
  if (auto out = j.fusion.push(p.pair)) after_output(k, *out);
  progress_->processed(id, p.seq);
  return true;
}

void FusionService::after_output(std::size_t k, const AngleOutput& out) {
  auto& j = *joints_[k];
  emit(k, out);
  if (!j.is_boundary(out.index)) return;
  if (lockstep_) {
    if (auto u = lockstep_->wait_for(k, out.index)) j.fusion.adopt(*u);
  } else {
    live_->adopt_at_boundary(k, out.index);
  }
}

void FusionService::emit(std::size_t k, const AngleOutput& out) {
  auto& j = *joints_[k];
  write_angle(k, out, j.origins.take(out.index), j.input_publish_ns);  // waits in lockstep
  ++j.outputs;
  if (!lost_.empty()) lost_[k].note_output(out);
  if (print_every_ && out.index % print_every_ == 0)
    spdlog::info("[angle] joint={} t={:.3f} angle={:.2f} deg (gyro {:.2f}, acc {:.2f}) v{} {}", cfg_.joints[k].id,
                 out.t, out.angle * 180.0 / M_PI, out.angle_gyro * 180.0 / M_PI, out.angle_acc * 180.0 / M_PI,
                 out.params_version, to_string(out.status));
}

// The JointAngle (and the --angles-out row) of one output or status sample.
void FusionService::write_angle(std::size_t k, const AngleOutput& o, const OutputOrigin& origin,
                                std::int64_t input_publish_ns) {
  const auto& id = cfg_.joints[k].id;
  to_msg(o, angle_msg_);
  angle_msg_.joint_id(id);
  angle_msg_.seq(origin.seq);
  angle_msg_.timestamp_ns(origin.timestamp_ns);
  angle_msg_.source_publish_ns(origin.publish_ns);
  angle_msg_.input_publish_ns(input_publish_ns);
  angles_->publish(angle_msg_);  // per sample: written now (waits in lockstep); frames: at flush()
  if (csv_) csv_->write(id, o);
}

// Live: core::SensorLiveness (via LostSensorWatch) says which sensors stopped; while one is lost
// no pair can be made, so status samples say it instead of angles (lost_sensors.hpp).
void FusionService::report_lost_sensors() {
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
    OutputOrigin origin;
    const AngleOutput o = lost_[k].status_sample(input_, joints_[k]->fusion.status_inputs(), &origin.timestamp_ns);
    write_angle(k, o, origin, 0);
  }
}

// The stream of joint k ended: flush the fusion's look-ahead as core::Pipeline::finish does
// (finish_fusion), each remaining update right after the output of its boundary.
void FusionService::finish_joint(std::size_t k) {
  auto& j = *joints_[k];
  const auto& id = cfg_.joints[k].id;
  j.finished = true;
  if (lockstep_) lockstep_->wait_end_of_stream(k);  // the fitter's finish() updates come before it
  finish_fusion(
      j.fusion, j.lockstep.boundaries,  // empty when live
      [&](const AngleOutput& out) {
        emit(k, out);
        if (live_ && j.is_boundary(out.index)) live_->adopt_at_boundary(k, out.index);
      },
      [&](const ParamsUpdate& u) { j.fusion.adopt(u); });
  commands_->answer(k, j.fusion);
  angles_->flush();  // every angle of the joint is out before its end is announced
  progress_->publish(id, j.started ? j.last_seq + 1 : 0, true);
  const auto& in = input_.joints()[k];
  spdlog::info("joint {}: end of stream, {} angles published ({} unpaired, {} invalid, {} missing)", id, j.outputs,
               in.pairer.dropped(), in.invalid, input_.missing(in));
  // The same counts as key=value, for scripts and tests (docs/ARCHITECTURE.md, "Summary lines").
  spdlog::info("[end-of-stream] joint={} angles={} unpaired={} invalid={} missing={}", id, j.outputs,
               in.pairer.dropped(), in.invalid, input_.missing(in));
}

}  // namespace jointflow::svc
