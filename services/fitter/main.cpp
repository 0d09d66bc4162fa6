// jointflow-fitter: pairs each joint's proximal/distal ImuSamples, runs the core's windowed fit
// and publishes one JointParameters per boundary: on jointflow/params (newest per joint,
// TRANSIENT_LOCAL, for live fusion and late joiners) and, in lockstep, on jointflow/boundary
// (KEEP_ALL, every boundary, then an end_of_stream marker).
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <spdlog/spdlog.h>

#include <random>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/convert.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/imu_input.hpp"
#include "jointflow/svc/process.hpp"

using namespace jointflow;
using namespace jointflow::svc;

namespace {

struct FitJoint {
  ParameterFitter fitter;
  std::uint64_t first_seq = 0;
  bool started = false;
  bool finished = false;
  std::uint64_t last_seq = 0;
  std::uint64_t updates = 0;
  std::uint64_t last_version = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointflow-fitter: online fit of the joint axis and position, per joint, over DDS"};
  CommonOptions co;
  add_common_options(app, co);
  bool exit_at_end = false;
  app.add_flag("--exit-at-end", exit_at_end,
               "Exit once every joint's stream has ended (default: keep serving the last parameters)");
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("fitter", co.log_level)) return 2;
  install_shutdown_handlers();

  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  const bool lockstep = cfg->lockstep();
  auto node_r = DdsNode::create(*cfg, co.domain, "jointflow-fitter");
  if (!node_r) {
    spdlog::error("{}", node_r.status().message());
    return 3;
  }
  auto node = std::move(node_r).value();
  auto* imu = node->reader(TopicId::Imu);
  auto* params = node->writer(TopicId::Params);
  auto* boundary = lockstep ? node->writer(TopicId::Boundary) : nullptr;
  auto* progress_w = lockstep ? node->writer(TopicId::Progress) : nullptr;
  if (!imu || !params || (lockstep && (!boundary || !progress_w))) return 3;

  // A new session id per start lets the fusion tell a restarted fitter from an old one.
  const std::uint64_t session = std::random_device{}() | (std::uint64_t(std::random_device{}()) << 32);
  ImuInput input(*cfg);
  std::vector<FitJoint> fits;
  for (const auto& j : cfg->joints) fits.push_back({ParameterFitter(j.params.fitter)});
  ProgressReporter progress(progress_w, "fitter", cfg->progress_every());
  if (lockstep)
    for (const auto& j : cfg->joints) progress.publish(j.id, 0, false);
  spdlog::info("ready: {} joint(s), domain {}, {} mode, session {:016x}", cfg->joints.size(),
               node->domain(), lockstep ? "lockstep" : "live", session);

  msg::JointParameters m;
  auto publish = [&](std::size_t k, const ParamsUpdate& u) {
    const auto& spec = cfg->joints[k];
    to_msg(u, m);
    m.joint_id(spec.id);
    m.session(session);
    m.first_seq(fits[k].first_seq);
    m.end_of_stream(false);
    m.boundary_timestamp_ns(0);
    params->write(&m);
    if (boundary) boundary->write(&m);
    ++fits[k].updates;
    fits[k].last_version = u.version;
    spdlog::debug("[params] joint={} version={} boundary={} sample={} kind={} status={}", spec.id,
                  u.version, u.boundary_index, u.boundary_sample,
                  u.kind == BoundaryKind::Window ? "window" : "check", to_string(u.status));
    if (u.kind == BoundaryKind::Window && u.window_index == 0 && u.fit_last_sample > u.fit_first_sample &&
        u.t_end > u.t_begin) {
      const double rate = static_cast<double>(u.fit_last_sample - u.fit_first_sample) / (u.t_end - u.t_begin);
      const std::string advice = window_duration_advice(spec.params.fitter.window, rate);
      if (!advice.empty()) spdlog::warn("joint {}: fitter.{}", spec.id, advice);
    }
    if (u.kind == BoundaryKind::Window && u.status != FitStatus::Held && u.has_params)
      spdlog::info("[params] joint={} version={} window={} status={} cost_j={:.4f}", spec.id,
                   u.version, u.window_index, to_string(u.status), u.cost_j);
  };

  while (!shutdown_requested()) {
    imu->wait_for_unread_message({0, 100'000'000});
    input.take(imu);
    bool all_done = true;
    for (std::size_t k = 0; k < fits.size(); ++k) {
      auto& in = input.joints()[k];
      auto& f = fits[k];
      // Shutdown is checked per sample: a burst of queued samples, each a fit when hop is small,
      // must not keep SIGTERM waiting for longer than one fit.
      while (!shutdown_requested()) {
        auto p = in.pairer.next();
        if (!p) break;
        if (!f.started) {
          f.started = true;
          f.first_seq = p->seq;
        }
        f.last_seq = p->seq;
        if (auto u = f.fitter.push(p->s)) publish(k, *u);
        progress.processed(in.spec.id, p->seq);
      }
      if (!f.finished && in.pairer.finished()) {
        f.finished = true;
        for (const auto& u : f.fitter.finish()) publish(k, u);
        if (boundary) {  // tell the lockstep fusion nothing else is coming for this joint
          m = msg::JointParameters();
          m.joint_id(in.spec.id);
          m.session(session);
          m.end_of_stream(true);
          boundary->write(&m);
        }
        progress.publish(in.spec.id, f.started ? f.last_seq + 1 : 0, true);
        spdlog::info("joint {}: end of stream after {} samples, {} boundaries published ({} unpaired, {} missing), "
                     "last version {}", in.spec.id, f.fitter.samples_pushed(), f.updates, in.pairer.dropped(),
                     input.missing(in), f.last_version);
      }
      all_done = all_done && f.finished;
    }
    if (exit_at_end && all_done) break;
  }
  // Let reliable readers get the last boundaries before the writers go away.
  params->wait_for_acknowledgments({2, 0});
  if (boundary) boundary->wait_for_acknowledgments({5, 0});
  spdlog::info("shutting down{}", signal_received() ? " (signal)" : "");
  node.reset();
  return 0;
}
