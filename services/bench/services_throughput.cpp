// services_throughput: the 3-service benchmark (issue 3, section 7). Starts jointflow-gateway,
// -fitter and -fusion on loopback with J joints (2J sensors) replayed in real time at R Hz, listens
// to jointflow/angle and reports loss and the gateway-publish -> angle-publish latency (both
// stamps are CLOCK_MONOTONIC on this host, written into ImuSample/JointAngle by the services).
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflowPubSubTypes.h"

using namespace jointflow;
using namespace jointflow::svc;
namespace fs = std::filesystem;

namespace {
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    std::vector<char*> av;
    for (const auto& a : args) av.push_back(const_cast<char*>(a.c_str()));
    av.push_back(nullptr);
    execv(av[0], av.data());
    _exit(127);
  }
  return pid;
}
int stop(pid_t pid) {
  if (pid <= 0) return -1;
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
// CPU seconds (user + system) a live child has used so far, from /proc/PID/stat fields 14-15.
double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto rp = all.rfind(')');  // the command name may contain spaces
  if (rp == std::string::npos) return 0;
  std::istringstream in(all.substr(rp + 2));
  std::string tok;
  unsigned long long ut = 0, st = 0;
  for (int field = 3; field <= 15 && in >> tok; ++field) {
    if (field == 14) ut = std::stoull(tok);
    if (field == 15) st = std::stoull(tok);
  }
  return static_cast<double>(ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}
double pct(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"services_throughput: loss and latency of gateway -> fitter/fusion -> angle over DDS"};
  int joints = 4, domain = 60;
  double rate = 1000, duration = 20;
  std::string bin = fs::absolute(fs::path(argv[0])).parent_path().string();
  std::string qos = JF_DEFAULT_QOS, log_level = "warn";
  app.add_option("--joints", joints, "Joints (2 sensors each)")->capture_default_str()->check(CLI::Range(1, 16));
  app.add_option("--rate-hz", rate, "Sample rate of every sensor, Hz")->capture_default_str();
  app.add_option("--duration", duration, "Seconds of data, replayed in real time")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain")->capture_default_str();
  app.add_option("--bin-dir", bin, "Directory of the jointflow executables")->capture_default_str();
  app.add_option("--qos", qos, "Fast DDS XML profiles")->capture_default_str();
  app.add_option("--log-level", log_level, "Log level")->capture_default_str();
  bool best_effort = false;
  app.add_flag("--imu-best-effort", best_effort, "Config dds.imu_best_effort: IMU samples BEST_EFFORT");
  std::string imu_layout = "frames";
  unsigned batch_ticks = 1;
  app.add_option("--imu-layout", imu_layout, "Config gateway.imu_layout: frames or per-reading")
      ->capture_default_str()->check(CLI::IsMember({"frames", "per-reading"}));
  app.add_option("--batch-ticks", batch_ticks, "Config gateway.batch_ticks (frames only)")
      ->capture_default_str()->check(CLI::Range(1u, 128u));
  JF_PARSE_CLI(app, argc, argv);
  setup_logging("bench", log_level);
  install_shutdown_handlers();

  const fs::path work = fs::temp_directory_path() / ("jf-bench-" + std::to_string(getpid()));
  fs::create_directories(work);
  const std::string sim_csv = (work / "sim.csv").string();
  {
    const pid_t p = spawn({bin + "/jointflow-sim", "--out", sim_csv, "--rate", std::to_string(rate), "--duration",
                           std::to_string(duration)}, (work / "sim.log").string());
    int st = 0;
    waitpid(p, &st, 0);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
      spdlog::error("jointflow-sim failed (see {})", (work / "sim.log").string());
      return 1;
    }
  }
  const std::string cfg_path = (work / "bench.pbtxt").string();
  {
    std::ofstream c(cfg_path);
    for (int j = 0; j < joints; ++j) c << "sensor { id: \"p" << j << "\" }\nsensor { id: \"d" << j << "\" }\n";
    for (int j = 0; j < joints; ++j) c << "joint { id: \"j" << j << "\" proximal: \"p" << j << "\" distal: \"d" << j << "\" }\n";
    c << "dds { domain_id: " << domain << " profiles_file: \"" << qos << "\" participant_profile: \"jointflow_localhost\"" << (best_effort ? " imu_best_effort: true" : "") << " }\n";
    c << "mode: LIVE\ngateway { source: SOURCE_CSV rate: 1 imu_layout: "
      << (imu_layout == "frames" ? "IMU_LAYOUT_FRAMES" : "IMU_LAYOUT_PER_READING") << " batch_ticks: " << batch_ticks << "\n";
    for (int j = 0; j < joints; ++j)
      c << "  csv { path: \"" << sim_csv << "\" t_sensor: \"p" << j << "\" s_sensor: \"d" << j << "\" }\n";
    c << "}\n";
  }
  auto cfg = load_config(cfg_path);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 1;
  }
  std::size_t rows = 0;
  {
    std::ifstream f(sim_csv);
    std::string line;
    while (std::getline(f, line)) ++rows;
    rows -= 1;
  }
  auto node_r = DdsNode::create(*cfg, -1, "services_throughput");
  if (!node_r) return 1;
  auto node = std::move(node_r).value();
  auto* reader = node->reader(TopicId::Angle);
  const pid_t fitter = spawn({bin + "/jointflow-fitter", "-c", cfg_path, "--log-level", log_level}, (work / "fitter.log").string());
  const pid_t fusion = spawn({bin + "/jointflow-fusion", "-c", cfg_path, "--log-level", log_level}, (work / "fusion.log").string());
  if (!wait_for_writers(reader, 1, 20000)) {
    spdlog::error("fusion did not appear");
    stop(fitter);
    stop(fusion);
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const pid_t gateway = spawn({bin + "/jointflow-gateway", "-c", cfg_path, "--wait-readers", "2", "--log-level", log_level},
                              (work / "gateway.log").string());
  std::map<std::string, std::uint64_t> count;
  std::vector<double> lat_us, proc_us;  // from the sample's own publish / from the look-ahead's
  lat_us.reserve(rows * static_cast<std::size_t>(joints));
  proc_us.reserve(rows * static_cast<std::size_t>(joints));
  double gw_cpu = 0;
  msg::JointAngle a;
  svc::dds::SampleInfo info;
  bool gw_done = false;
  auto last_rx = std::chrono::steady_clock::now();
  const auto t_start = last_rx;
  auto first_rx = last_rx;
  while (!shutdown_requested()) {
    reader->wait_for_unread_message({0, 100'000'000});
    while (reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++count[a.joint_id()];
      lat_us.push_back(static_cast<double>(a.publish_ns() - a.source_publish_ns()) * 1e-3);
      proc_us.push_back(static_cast<double>(a.publish_ns() - a.input_publish_ns()) * 1e-3);
      if (count.size() == 1 && count.begin()->second == 1) first_rx = std::chrono::steady_clock::now();
      last_rx = std::chrono::steady_clock::now();
    }
    if (!gw_done) {
      const double c = cpu_seconds(gateway);  // sampled while alive: a reaped child has no /proc entry
      int st = 0;
      if (waitpid(gateway, &st, WNOHANG) == gateway) gw_done = true;
      else gw_cpu = c;
    }
    if (gw_done && std::chrono::steady_clock::now() - last_rx > std::chrono::seconds(2)) break;
  }
  const double elapsed = std::chrono::duration<double>(last_rx - t_start).count();
  const double streaming = std::chrono::duration<double>(last_rx - first_rx).count();
  const double fitter_cpu = cpu_seconds(fitter), fusion_cpu = cpu_seconds(fusion);
  stop(fitter);
  stop(fusion);
  if (!gw_done) stop(gateway);
  std::uint64_t total = 0;
  for (auto& [j, n] : count) total += n;
  const std::uint64_t expected = rows * static_cast<std::uint64_t>(joints);
  std::vector<double> l = lat_us, q = proc_us;
  std::printf("services_throughput: %d joints = %d sensors x %.0f Hz (%.0f IMU samples/s), %.0f s of data, IMU %s\n",
              joints, 2 * joints, rate, 2 * joints * rate, duration, best_effort ? "BEST_EFFORT" : "RELIABLE");
  std::printf("  IMU layout: %s, batch_ticks %u\n", imu_layout.c_str(), batch_ticks);
  std::printf("  angles: %llu of %llu received (loss %llu = %.4f %%), %.1f s wall\n",
              static_cast<unsigned long long>(total), static_cast<unsigned long long>(expected),
              static_cast<unsigned long long>(expected - std::min(total, expected)),
              expected ? 100.0 * static_cast<double>(expected - std::min(total, expected)) / static_cast<double>(expected) : 0.0,
              elapsed);
  std::printf("  streaming: first to last angle %.2f s for %.2f s of data (%.3f x real time)\n", streaming,
              static_cast<double>(rows - 1) / rate, streaming / (static_cast<double>(rows - 1) / rate));
  std::printf("  latency, publish of the sample's own pair -> angle publish (includes the 2-sample look-ahead, "
              "%.0f us):\n    median %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us\n", 2e6 / rate,
              pct(l, 0.5), pct(l, 0.99), pct(l, 0.999), l.empty() ? 0.0 : *std::max_element(l.begin(), l.end()));
  std::printf("  latency, publish of the look-ahead pair that released the angle -> angle publish (processing):\n"
              "    median %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us\n",
              pct(q, 0.5), pct(q, 0.99), pct(q, 0.999), q.empty() ? 0.0 : *std::max_element(q.begin(), q.end()));
  std::printf("  CPU (user+system) over %.1f s of streaming: gateway %.2f s (%.0f %%), fitter %.2f s (%.0f %%), "
              "fusion %.2f s (%.0f %%) of one core\n", streaming, gw_cpu, 100 * gw_cpu / std::max(streaming, 1e-9),
              fitter_cpu, 100 * fitter_cpu / std::max(streaming, 1e-9), fusion_cpu,
              100 * fusion_cpu / std::max(streaming, 1e-9));
  node.reset();
  if (total == expected) {
    fs::remove_all(work);
    return 0;
  }
  std::printf("  loss: the services' logs are kept in %s\n", work.string().c_str());
  return 1;
}
