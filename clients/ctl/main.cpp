// jointflow-ctl: operator commands to the running jointflow services over DDS.
//   jointflow-ctl -c CONFIG zero --joint knee [--deg 0] [--from-last 1] [--timeout 5]
// sends a re-zero on jointflow/command (README decision 13): the fusion serving the joint makes
// the mean of its outputs over the last --from-last seconds (the still pose the joint is in now)
// read --deg from its next output on, and answers on jointflow/command_result
// (svc::ZeroClient). The outcome is printed on stdout, one line.
// Exit codes: 0 applied, 1 rejected (the fusion's reason is printed), 2 bad arguments or config,
// 3 DDS cannot start, 4 no fusion, or no answer, within --timeout.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <string>

#include "jointflow/exit_codes.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflow/svc/zero_client.hpp"

using namespace jointflow;

namespace {

// The shared table (jointflow/exit_codes.hpp) in this program's words.
constexpr int kExitApplied = exit_code::kOk, kExitRejected = exit_code::kFailure, kExitUsage = exit_code::kUsage,
              kExitDds = exit_code::kDds, kExitTimeout = exit_code::kStalled;

struct ZeroOptions {
  std::string joint;
  double deg = 0.0;        // deg
  double from_last = 1.0;  // s
  double timeout_s = 5.0;  // s
};

int run_zero(const svc::CommonOptions& co, const ZeroOptions& z) {
  auto cfg = svc::load_config(co.config);
  if (!cfg) {
    std::fprintf(stderr, "jointflow-ctl: %s\n", cfg.status().message().c_str());
    return kExitUsage;
  }
  auto node = svc::DdsNode::create(*cfg, co.domain, "jointflow-ctl");
  if (!node) {
    std::fprintf(stderr, "jointflow-ctl: %s\n", node.status().message().c_str());
    return kExitDds;
  }
  svc::ZeroClient client(**node, "jointflow-ctl");
  if (!client.ok()) return kExitDds;
  const svc::ZeroAnswer a = client.send(z.joint, z.deg, z.from_last, static_cast<int>(z.timeout_s * 1000));
  switch (a.kind) {
    case svc::ZeroAnswer::Kind::Applied:
      std::printf("%s: zero applied at sample %lld (t = %.3f s): the mean over %.3f..%.3f s now reads %g deg\n",
                  z.joint.c_str(), static_cast<long long>(a.apply_index), a.time_s, a.t0, a.time_s, z.deg);
      return kExitApplied;
    case svc::ZeroAnswer::Kind::Rejected:
      std::printf("%s: rejected: %s\n", z.joint.c_str(), a.reason.c_str());
      return kExitRejected;
    case svc::ZeroAnswer::Kind::NoFusion:
      std::printf("%s: no fusion on domain %d within %g s\n", z.joint.c_str(), (*node)->domain(), z.timeout_s);
      return kExitTimeout;
    case svc::ZeroAnswer::Kind::Timeout:
      std::printf("%s: no answer within %g s%s%s\n", z.joint.c_str(), z.timeout_s, a.reason.empty() ? "" : ": ",
                  a.reason.c_str());
      return kExitTimeout;
  }
  return kExitTimeout;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointflow-ctl: commands to the running jointflow services over DDS.\n"
               "Exit codes: 0 applied, 1 rejected, 2 bad arguments/config, 3 DDS, 4 no fusion/answer in time."};
  svc::CommonOptions co;
  co.log_level = "warn";
  svc::add_common_options(app, co, true);
  app.require_subcommand(1);
  ZeroOptions z;
  auto* zero = app.add_subcommand("zero", "Re-zero a joint: the mean of its last --from-last seconds (the still "
                                          "pose it is in now) reads --deg from the fusion's next output on");
  zero->add_option("--joint", z.joint, "joint id (config joint.id)")->required();
  zero->add_option("--deg", z.deg, "deg, the angle the current pose is given ([-360, 360], checked by the fusion)")
      ->capture_default_str();
  zero->add_option("--from-last", z.from_last, "s, the span of recent outputs averaged ((0, 60], checked by the fusion)")
      ->capture_default_str();
  zero->add_option("--timeout", z.timeout_s, "s, how long to wait for a fusion and its answer")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  JF_PARSE_CLI(app, argc, argv);
  if (!svc::setup_logging("jointflow-ctl", co.log_level)) return kExitUsage;
  svc::install_shutdown_handlers();
  if (zero->parsed()) return run_zero(co, z);
  return kExitUsage;
}
