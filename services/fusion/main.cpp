// jointflow-fusion: joint angles from paired IMU samples and the fitter's parameters, over DDS.
// A thin adapter: options, config and the DDS node here; the service (fusion_service.hpp) turns
// messages into calls of the core (AngleFusion, LiveAdoption, finish_fusion).
#include <spdlog/spdlog.h>

#include <memory>

#include "fusion_service.hpp"
#include "jointflow/exit_codes.hpp"
#include "jointflow/svc/angle_csv.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"

using namespace jointflow;
using namespace jointflow::svc;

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
  keep_freed_memory();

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
