// jointflow-monitor: subscribes to the angle and parameter topics and shows, per joint, the angle
// and its rate, the params version and status, the age of the data, the message rate and the
// latency; the table is redrawn in place on a terminal (plain lines otherwise). --csv logs the
// same values, one row per joint per refresh. The statistics live in jointflow/eval/live_stats.hpp
// (DDS-free, unit-tested); this file only moves DDS samples into them.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>

#include "jointflow.h"
#include "jointflow/eval/live_stats.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/angle_input.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"

namespace {

using namespace jointflow;
using eprosima::fastrtps::types::ReturnCode_t;


std::string num(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// ZERO_* of each joint's newest angle (JointAngle.zero_source); missing = no angle yet.
using ZeroMap = std::map<std::string, int>;
const char* zero_name(const ZeroMap& z, const std::string& id) {
  const auto it = z.find(id);
  return it == z.end() ? "-" : jointflow::zero_source_name(it->second, "unknown");
}

// Sensors named by each joint's newest status sample while it is sensor_lost ("" otherwise).
using LostMap = std::map<std::string, std::string>;
// The angle status as shown: "SENSOR_LOST:thigh" in capitals while a sensor sends nothing.
std::string status_text(int status, const LostMap& lost, const std::string& id) {
  const auto it = lost.find(id);
  if (status == static_cast<int>(AngleStatus::SensorLost))
    return "SENSOR_LOST:" + (it == lost.end() ? std::string("?") : it->second);
  return angle_status_name(status, "-");
}

void print_table(const std::map<std::string, eval::LiveJointStats>& joints, const ZeroMap& zero, const LostMap& lost,
                 std::int64_t now, bool tty, double elapsed_s) {
  std::string out;
  if (tty) out += "\x1b[H\x1b[2J";  // cursor home, clear screen: redraw in place
  char line[512];
  double max_latency = 0.0;  // ms, over the joints (NaN = not stamped, ignored by max)
  std::snprintf(line, sizeof line, "jointflow-monitor  %.1f s  (%zu joint%s)\n", elapsed_s, joints.size(),
                joints.size() == 1 ? "" : "s");
  out += line;
  std::snprintf(line, sizeof line, "%-10s %10s %11s %-13s %-13s %8s %-12s %8s %9s %10s %10s %10s\n", "joint",
                "angle_deg", "rate_deg_s", "angle_status", "zero", "params_v", "fit_status", "age_s", "rate_hz", "lat_ms", "e2e_ms",
                "e2e_max_ms");
  out += line;
  for (const auto& [id, st] : joints) {
    const auto s = st.snapshot(now);
    // "UNCALIBRATED" in capitals: the angle is right up to an unknown constant.
    const std::string z = zero_name(zero, id);
    std::snprintf(line, sizeof line, "%-10s %10s %11s %-13s %-13s %8llu %-12s %8s %9s %10s %10s %10s\n", id.c_str(),
                  num(s.angle_deg, "%.2f").c_str(), num(s.rate_deg_s, "%.1f").c_str(),
                  status_text(s.angle_status, lost, id).c_str(), z == "uncalibrated" ? "UNCALIBRATED" : z.c_str(),
                  static_cast<unsigned long long>(s.has_params ? s.params_version : s.angle_params_version),
                  fit_status_name(s.fit_status, "-"), num(s.age_s, "%.3f").c_str(), num(s.msg_rate_hz, "%.1f").c_str(),
                  num(s.latency_ms, "%.3f").c_str(), num(s.e2e_latency_ms, "%.3f").c_str(),
                  num(s.max_e2e_latency_ms, "%.3f").c_str());
    out += line;
    max_latency = std::max({max_latency, s.latency_ms, s.e2e_latency_ms});
  }
  const std::string hint = eval::stale_latency_hint(max_latency);
  if (!hint.empty()) out += "note: " + hint + "\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
  std::fflush(stdout);
}

void log_csv(FILE* f, const std::map<std::string, eval::LiveJointStats>& joints, const ZeroMap& zero,
             const LostMap& lost, std::int64_t now, double elapsed_s) {
  for (const auto& [id, st] : joints) {
    const auto s = st.snapshot(now);
    std::fprintf(f, "%.3f,%s,%s,%s,%s,%llu,%s,%s,%s,%s,%s,%s,%s,%llu,%llu,%s\n", elapsed_s, id.c_str(),
                 num(s.angle_deg, "%.6f").c_str(), num(s.rate_deg_s, "%.4f").c_str(),
                 status_text(s.angle_status, lost, id).c_str(),
                 static_cast<unsigned long long>(s.has_params ? s.params_version : s.angle_params_version),
                 fit_status_name(s.fit_status, "-"), num(s.age_s, "%.4f").c_str(), num(s.params_age_s, "%.4f").c_str(),
                 num(s.msg_rate_hz, "%.2f").c_str(), num(s.latency_ms, "%.4f").c_str(),
                 num(s.e2e_latency_ms, "%.4f").c_str(), num(s.max_e2e_latency_ms, "%.4f").c_str(),
                 static_cast<unsigned long long>(s.angles_total), static_cast<unsigned long long>(s.params_total),
                 zero_name(zero, id));
  }
  std::fflush(f);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace jointflow::svc;
  CLI::App app{"jointflow-monitor: live angle, rate, parameter version/status, data age, message rate and latency per joint"};
  CommonOptions co;
  add_common_options(app, co);
  std::string csv_path;
  double refresh_s = 0.5, duration_s = 0, window_s = 1.0;
  bool no_table = false;
  app.add_option("--csv", csv_path, "also log every refresh to this CSV file ('-' = stdout, implies --no-table)");
  app.add_option("--refresh", refresh_s, "seconds between refreshes")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--window", window_s, "seconds over which message rate and latency are averaged")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", duration_s, "stop after this many seconds (0 = until Ctrl-C)")->capture_default_str();
  app.add_flag("--no-table", no_table, "do not draw the table");
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("monitor", co.log_level)) return 2;
  install_shutdown_handlers();
  auto cfg = load_config(co.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  FILE* csv = nullptr;
  if (csv_path == "-") {
    csv = stdout;
    no_table = true;
  } else if (!csv_path.empty()) {
    csv = std::fopen(csv_path.c_str(), "w");
    if (!csv) {
      spdlog::error("{}: cannot write", csv_path);
      return 2;
    }
  }
  if (csv)
    std::fprintf(csv, "elapsed_s,joint,angle_deg,rate_deg_s,angle_status,params_version,fit_status,age_s,params_age_s,"
                      "msg_rate_hz,latency_ms,e2e_latency_ms,max_e2e_latency_ms,angles_total,params_total,zero\n");
  auto node_r = DdsNode::create(*cfg, co.domain, "jointflow-monitor");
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
  std::map<std::string, eval::LiveJointStats> joints;
  ZeroMap zero;
  LostMap lost;
  for (const auto& j : cfg->joints) joints.emplace(j.id, eval::LiveJointStats(window_s));
  const bool tty = !no_table && isatty(STDOUT_FILENO);
  const std::int64_t start = monotonic_ns();
  std::int64_t next_refresh = start;
  msg::JointParameters pm;
  jointflow::svc::dds::SampleInfo info;
  while (!shutdown_requested()) {
    bool any = false;
    const int taken = angles.take([&](const msg::JointAngle& am) {
      auto it = joints.try_emplace(am.joint_id(), eval::LiveJointStats(window_s)).first;
      it->second.on_angle(monotonic_ns(), am.time_s(), am.angle(), am.params_version(), am.status(),
                          am.source_publish_ns(), am.publish_ns());
      zero[am.joint_id()] = am.zero_source();
      lost[am.joint_id()] = am.lost_sensors();
    });
    any = taken > 0;
    while (params_r->take_next_sample(&pm, &info) == ReturnCode_t::RETCODE_OK) {
      any = true;
      if (!info.valid_data) continue;
      auto it = joints.try_emplace(pm.joint_id(), eval::LiveJointStats(window_s)).first;
      it->second.on_params(monotonic_ns(), pm.version(), pm.status());
    }
    const std::int64_t now = monotonic_ns();
    const double elapsed = static_cast<double>(now - start) * 1e-9;
    if (now >= next_refresh) {
      if (!no_table) print_table(joints, zero, lost, now, tty, elapsed);
      if (csv) log_csv(csv, joints, zero, lost, now, elapsed);
      next_refresh = now + static_cast<std::int64_t>(refresh_s * 1e9);
    }
    if (duration_s > 0 && elapsed >= duration_s) break;
    // Polling keeps the code simple; 2 ms is well below the 10 ms sample period of the sources.
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (csv && csv != stdout) std::fclose(csv);
  angles.close();  // before the node deletes its readers
  node.reset();
  return 0;
}
