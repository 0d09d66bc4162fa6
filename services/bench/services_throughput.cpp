// services_throughput: the 3-service benchmark (issue 3 section 7, issue 12 item 5). Starts
// jointflow-gateway, -fitter and -fusion on one host with J joints (2J sensors) replayed in real
// time at R Hz, over UDP loopback or shared memory, listens to jointflow/angle and reports loss,
// CPU per reading per process and the processing and end-to-end latencies (both stamps are
// CLOCK_MONOTONIC on this host, written into ImuSample/JointAngle by the services).
//
// --stall-fusion AT:DUR adds an overload phase: the fusion is stopped (SIGSTOP) DUR s after AT s of
// streaming, so it is at any multiple of its capacity, then continued; the benchmark reports how
// long after SIGCONT the angles are gap-free and real-time again (the recovery), what was lost
// meanwhile (and whether the fusion counted it), and the loss and latency of the normal phase after.
//
// Whatever happens, the services stop with the benchmark: they run in their own process group,
// get SIGTERM when the benchmark dies (PR_SET_PDEATHSIG, also after SIGKILL of the benchmark),
// and the whole run is bounded by --timeout.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "jointflow/svc/angle_input.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/process.hpp"
#include "jointflowPubSubTypes.h"

using namespace jointflow;
using namespace jointflow::svc;
namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;

pid_t g_group = 0;  // process group of the services (the first one's pid)

// Starts a service in the services' process group. It gets SIGTERM (a clean shutdown) if the
// benchmark dies first, however it dies.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, g_group);  // 0 = a new group led by this process
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the benchmark died before prctl
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    std::vector<char*> av;
    for (const auto& a : args) av.push_back(const_cast<char*>(a.c_str()));
    av.push_back(nullptr);
    execv(av[0], av.data());
    _exit(127);
  }
  if (pid > 0) {
    setpgid(pid, g_group);  // also from the parent: no race with the first kill
    if (g_group == 0) g_group = pid;
  }
  return pid;
}

// What a reaped service cost: its CPU from wait4's rusage (all of it, start to exit).
struct Reaped {
  bool done = false;
  int exit_code = -1;
  double cpu_s = 0;
};
bool reap(pid_t pid, Reaped& r, bool block) {
  if (r.done || pid <= 0) return r.done;
  int st = 0;
  rusage ru{};
  const pid_t got = wait4(pid, &st, block ? 0 : WNOHANG, &ru);
  if (got != pid) return false;
  r.done = true;
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return true;
}
// SIGINT, then SIGKILL after `grace`; returns when reaped.
void stop(pid_t pid, Reaped& r, std::chrono::seconds grace) {
  if (pid <= 0 || r.done) return;
  kill(pid, SIGINT);
  const auto end = Clock::now() + grace;
  while (!reap(pid, r, false)) {
    if (Clock::now() > end) {
      spdlog::warn("pid {} still running {} s after SIGINT: SIGKILL", pid, grace.count());
      kill(pid, SIGKILL);
      reap(pid, r, true);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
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
// The fusion's own count of IMU samples it never got (sequence gaps), from its end-of-stream lines.
std::uint64_t missing_in_log(const std::string& path) {
  std::ifstream f(path);
  const std::regex rx(R"(end of stream, \d+ angles published \(\d+ unpaired, \d+ invalid, (\d+) missing\))");
  std::uint64_t n = 0;
  for (std::string line; std::getline(f, line);) {
    std::smatch m;
    if (std::regex_search(line, m, rx)) n += std::stoull(m[1]);
  }
  return n;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"services_throughput: loss, CPU and latency of gateway -> fitter/fusion -> angle over DDS "
               "(docs/SERVICES-BENCH.md). Exit 0 = zero loss (with --stall-fusion: recovered, and zero loss after the "
               "recovery), 1 = loss, 2 = usage, 3 = the run failed "
               "or timed out."};
  int joints = 4, domain = 60;
  double rate = 1000, duration = 10, timeout = 0;
  std::string bin = fs::absolute(fs::path(argv[0])).parent_path().string();
  std::string qos = JF_DEFAULT_QOS, log_level = "warn", transport = "shm";
  std::string config_extra, gateway_extra, dds_extra;
  app.add_option("--joints", joints, "Joints (2 sensors each)")->capture_default_str()->check(CLI::Range(1, 32));
  app.add_option("--rate-hz", rate, "Sample rate of every sensor, Hz")->capture_default_str()->check(CLI::Range(1.0, 10000.0));
  app.add_option("--duration", duration, "Seconds of data, replayed in real time")->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  app.add_option("--timeout", timeout, "Bound on the whole run, s (0 = duration + 60); then everything is stopped "
                 "and the run reported as failed")->capture_default_str()->check(CLI::Range(0.0, 7200.0));
  app.add_option("--transport", transport, "udp: participant profile jointflow_localhost_udp (UDP on 127.0.0.1); "
                 "shm: jointflow_localhost (data over shared memory)")->capture_default_str()
      ->check(CLI::IsMember({"udp", "shm"}));
  app.add_option("--domain", domain, "DDS domain")->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--bin-dir", bin, "Directory of the jointflow executables")->capture_default_str();
  app.add_option("--qos", qos, "Fast DDS XML profiles")->capture_default_str();
  app.add_option("--log-level", log_level, "Log level of the benchmark and the services")->capture_default_str();
  app.add_option("--config-extra", config_extra, "Text appended to the services' config (protobuf text, "
                 "top-level fields, e.g. 'live { pair_tolerance_ns: 3000000 }')");
  app.add_option("--gateway-extra", gateway_extra, "Text inserted into the config's gateway { } block");
  app.add_option("--dds-extra", dds_extra, "Text inserted into the config's dds { } block");
  bool best_effort = false;
  app.add_flag("--imu-best-effort", best_effort, "Config dds.imu_best_effort: IMU samples BEST_EFFORT");
  std::string imu_layout = "frames";
  unsigned batch_ticks = 1;
  app.add_option("--imu-layout", imu_layout, "Config gateway.imu_layout: frames or per-reading")
      ->capture_default_str()->check(CLI::IsMember({"frames", "per-reading"}));
  app.add_option("--batch-ticks", batch_ticks, "Config gateway.batch_ticks (frames only)")
      ->capture_default_str()->check(CLI::Range(1u, 128u));
  std::string angle_layout = "frames";
  app.add_option("--angle-layout", angle_layout, "Config dds.angle_layout: frames (one AngleFrame per fusion pass) "
                 "or per-sample (one JointAngle per angle)")
      ->capture_default_str()->check(CLI::IsMember({"frames", "per-sample"}));
  std::string stall_spec;
  std::string latency_out;
  app.add_option("--latency-out", latency_out,
                 "CSV of every angle received: t_s (receive time from the gateway's start), joint, seq, proc_us, e2e_us; "
                 "for where in the run the latency tail lies");
  double realtime_ms = 20, caught_up_s = 1;
  app.add_option("--stall-fusion", stall_spec, "AT:DUR: overload phase, the fusion stopped (SIGSTOP) for DUR s from AT s "
                 "after the gateway's start, then continued (SIGCONT); reports the recovery")
      ->check([](const std::string& v) {
        double a = 0, d = 0;
        char c = 0;
        return std::sscanf(v.c_str(), "%lf:%lf%c", &a, &d, &c) == 2 && a >= 0 && d > 0 && d <= 600
                   ? std::string() : std::string("expected AT:DUR in s, AT >= 0, 0 < DUR <= 600");
      });
  app.add_option("--realtime-ms", realtime_ms, "With --stall-fusion: an angle is real-time when its end-to-end "
                 "latency is at most this, ms")->capture_default_str()->check(CLI::Range(0.1, 10000.0));
  double steady_from = 2;
  app.add_option("--steady-from", steady_from, "Steady state starts this long after the first angle, s: the "
                 "steady_* CPU and proc_steady_* latencies count only what comes after (the first fits, the fast "
                 "start's refits and the filter's warm-up are before 12 s at the defaults)")
      ->capture_default_str()->check(CLI::Range(0.0, 3600.0));
  app.add_option("--caught-up-s", caught_up_s, "With --stall-fusion: recovered = gap-free real-time angles for this "
                 "long, s")->capture_default_str()->check(CLI::Range(0.01, 60.0));
  JF_PARSE_CLI(app, argc, argv);
  if (!setup_logging("bench", log_level)) return 2;
  double stall_at = -1, stall_s = 0;
  if (!stall_spec.empty()) std::sscanf(stall_spec.c_str(), "%lf:%lf", &stall_at, &stall_s);
  install_shutdown_handlers();
  if (timeout <= 0) timeout = duration + 60;
  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long>(timeout * 1000));

  const fs::path work = fs::temp_directory_path() / ("jf-bench-" + std::to_string(getpid()));
  fs::create_directories(work);
  const std::string sim_csv = (work / "sim.csv").string();
  {
    const pid_t p = fork();
    if (p == 0) {
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      std::freopen((work / "sim.log").c_str(), "w", stderr);
      const std::string r = std::to_string(rate), d = std::to_string(duration), exe = bin + "/jointflow-sim";
      execl(exe.c_str(), exe.c_str(), "--out", sim_csv.c_str(), "--rate", r.c_str(), "--duration", d.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    int st = 0;
    waitpid(p, &st, 0);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
      spdlog::error("jointflow-sim failed (see {})", (work / "sim.log").string());
      return 3;
    }
  }
  const std::string cfg_path = (work / "bench.pbtxt").string();
  {
    std::ofstream c(cfg_path);
    for (int j = 0; j < joints; ++j) c << "sensor { id: \"p" << j << "\" }\nsensor { id: \"d" << j << "\" }\n";
    for (int j = 0; j < joints; ++j) c << "joint { id: \"j" << j << "\" proximal: \"p" << j << "\" distal: \"d" << j << "\" }\n";
    c << "dds { domain_id: " << domain << " profiles_file: \"" << qos << "\" participant_profile: \""
      << (transport == "udp" ? "jointflow_localhost_udp" : "jointflow_localhost") << "\""
      << (best_effort ? " imu_best_effort: true" : "") << " angle_layout: "
      << (angle_layout == "frames" ? "ANGLE_LAYOUT_FRAMES" : "ANGLE_LAYOUT_PER_SAMPLE") << " " << dds_extra << " }\n";
    c << "mode: LIVE\ngateway { source: SOURCE_CSV rate: 1 imu_layout: "
      << (imu_layout == "frames" ? "IMU_LAYOUT_FRAMES" : "IMU_LAYOUT_PER_READING") << " batch_ticks: " << batch_ticks << "\n";
    for (int j = 0; j < joints; ++j)
      c << "  csv { path: \"" << sim_csv << "\" t_sensor: \"p" << j << "\" s_sensor: \"d" << j << "\" }\n";
    c << "  " << gateway_extra << "\n}\n" << config_extra << "\n";
  }
  auto cfg = load_config(cfg_path);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  std::size_t rows = 0;
  {
    std::ifstream f(sim_csv);
    std::string line;
    while (std::getline(f, line)) ++rows;
    rows -= 1;
  }
  const std::uint64_t readings = rows * 2 * static_cast<std::uint64_t>(joints);
  auto node_r = DdsNode::create(*cfg, -1, "services_throughput");
  if (!node_r) return 3;
  auto node = std::move(node_r).value();
  AngleInput angles;  // both layouts (the fusion writes the one of dds.angle_layout)
  if (!angles.open(*node)) return 3;
  auto* reader = cfg->angle_frames() ? angles.frame_reader() : angles.per_sample_reader();
  const pid_t fitter = spawn({bin + "/jointflow-fitter", "-c", cfg_path, "--log-level", log_level}, (work / "fitter.log").string());
  const pid_t fusion = spawn({bin + "/jointflow-fusion", "-c", cfg_path, "--log-level", "info"}, (work / "fusion.log").string());
  Reaped r_fitter, r_fusion, r_gateway;
  pid_t gateway = -1;
  const auto stop_all = [&] {
    stop(gateway, r_gateway, std::chrono::seconds(10));
    stop(fitter, r_fitter, std::chrono::seconds(10));
    stop(fusion, r_fusion, std::chrono::seconds(10));
  };
  if (!wait_for_writers(reader, 1, 20000)) {
    spdlog::error("fusion did not appear (logs in {})", work.string());
    stop_all();
    return 3;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // CPU from here on is what the stream costs (the fitter's and the fusion's start-up excluded).
  const double fitter_cpu0 = cpu_seconds(fitter), fusion_cpu0 = cpu_seconds(fusion);
  const auto t_start = Clock::now();
  gateway = spawn({bin + "/jointflow-gateway", "-c", cfg_path, "--wait-readers", "2", "--log-level", "info"},
                  (work / "gateway.log").string());
  std::map<std::string, std::uint64_t> count;
  std::uint64_t status_samples = 0;  // samples without an IMU origin (sensor_lost status)
  std::vector<double> lat_us, proc_us;  // from the sample's own publish / from the look-ahead's
  std::vector<double> proc_steady_us;    // proc_us of the angles received from --steady-from on
  lat_us.reserve(rows * static_cast<std::size_t>(joints));
  proc_us.reserve(rows * static_cast<std::size_t>(joints));
  // Every angle as received, for the recovery (--stall-fusion).
  struct Rx {
    Clock::time_point at;
    std::uint32_t joint;
    std::uint64_t seq;
    double e2e_us;
  };
  std::vector<Rx> rx;
  if (stall_at >= 0) rx.reserve(rows * static_cast<std::size_t>(joints));
  std::map<std::string, std::uint32_t> joint_index;
  for (int j = 0; j < joints; ++j) joint_index["j" + std::to_string(j)] = static_cast<std::uint32_t>(j);
  // The overload phase runs on its own thread, so that its timing does not depend on the angles.
  enum class Stall { Before, Stopped, Continued };
  std::atomic<Stall> stall{Stall::Before};
  std::atomic<bool> stall_quit{false};
  Clock::time_point t_stop{}, t_cont{};  // written by the stall thread before `stall` changes
  std::thread staller;
  if (stall_at >= 0)
    staller = std::thread([&] {
      const auto sleep_until = [&](Clock::time_point t) {
        while (!stall_quit && Clock::now() < t) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      };
      sleep_until(t_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(stall_at)));
      if (stall_quit) return;
      kill(fusion, SIGSTOP);
      t_stop = Clock::now();
      stall = Stall::Stopped;
      sleep_until(t_stop + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(stall_s)));
      kill(fusion, SIGCONT);  // also when quitting early: never leave it stopped
      t_cont = Clock::now();
      stall = Stall::Continued;
    });
  std::ofstream lat_file;
  if (!latency_out.empty()) {
    lat_file.open(latency_out);
    if (!lat_file) {
      spdlog::error("--latency-out {}: cannot write", latency_out);
      stop_all();
      return 2;
    }
    lat_file << "t_s,joint,seq,proc_us,e2e_us\n";
  }
  auto last_rx = t_start, first_rx = t_start;
  bool any = false, timed_out = false;
  // Steady-state CPU: /proc of all three services from --steady-from s after the first angle
  // (default 2: start-up behind; 12: also the first fits, the fast start's refits and the filter's
  // warm-up) to the last angle, per reading in between (each angle is one pair = 2 readings). The
  // whole-run figures below also count the start. The processing latencies of the angles received
  // in that span are kept apart too (proc_steady_*).
  struct CpuMark {
    bool set = false;
    double gateway = 0, fitter = 0, fusion = 0;
    std::uint64_t angles = 0;
  };
  CpuMark steady0, steady1;
  std::uint64_t angles_rx = 0;
  const auto mark = [&](CpuMark& m) {
    m = {true, cpu_seconds(gateway), cpu_seconds(fitter), cpu_seconds(fusion), angles_rx};
  };
  while (!shutdown_requested()) {
    angles.wait(stall_at >= 0 ? 5 : 100);
    const std::uint64_t before_take = angles_rx;
    angles.take([&](const msg::JointAngle& a) {
      // A status sample without an IMU origin (sensor_lost while the fusion hears nothing) is not
      // an angle: counted apart, and kept out of the latencies (its stamps are 0, so it read as a
      // latency of the host's uptime) and of the recovery's seq order.
      if (a.source_publish_ns() == 0) {
        ++status_samples;
        return;
      }
      ++count[a.joint_id()];
      lat_us.push_back(static_cast<double>(a.publish_ns() - a.source_publish_ns()) * 1e-3);
      if (stall_at >= 0) {
        const auto it = joint_index.find(a.joint_id());
        if (it != joint_index.end()) rx.push_back({Clock::now(), it->second, a.seq(), lat_us.back()});
      }
      proc_us.push_back(static_cast<double>(a.publish_ns() - a.input_publish_ns()) * 1e-3);
      if (any && Clock::now() - first_rx >= std::chrono::duration<double>(steady_from))
        proc_steady_us.push_back(proc_us.back());
      if (lat_file.is_open())
        lat_file << std::chrono::duration<double>(Clock::now() - t_start).count() << ',' << a.joint_id() << ','
                 << a.seq() << ',' << proc_us.back() << ',' << lat_us.back() << '\n';
      last_rx = Clock::now();
      if (!any) first_rx = last_rx;
      any = true;
      ++angles_rx;
    });
    if (angles_rx > before_take && !r_gateway.done && last_rx - first_rx >= std::chrono::duration<double>(steady_from))
      mark(steady0.set ? steady1 : steady0);
    reap(gateway, r_gateway, false);
    // Done when the gateway has exited and nothing came for 2 s (the last angles drained).
    if (r_gateway.done && Clock::now() - std::max(last_rx, t_start) > std::chrono::seconds(2) &&
        stall != Stall::Stopped)
      break;
    if (Clock::now() > deadline) {
      timed_out = true;
      spdlog::error("--timeout {} s reached: stopping the services", timeout);
      break;
    }
  }
  if (staller.joinable()) {
    stall_quit = true;
    staller.join();
  }
  // The fitter's and fusion's stream cost: sampled now, before their shutdown (which is not the stream's).
  const double fitter_cpu = cpu_seconds(fitter) - fitter_cpu0, fusion_cpu = cpu_seconds(fusion) - fusion_cpu0;
  stop_all();
  const double gw_cpu = r_gateway.cpu_s;  // whole life: start-up, stream, shutdown (rusage at exit)
  // Wall time the stream occupied: gateway start to last angle; at least the data's own length.
  const double data_s = static_cast<double>(rows - 1) / rate;
  const double wall = std::max(std::chrono::duration<double>(last_rx - t_start).count(), data_s);
  const double streaming = any ? std::chrono::duration<double>(last_rx - first_rx).count() : 0.0;
  std::uint64_t total = 0;
  for (auto& [j, n] : count) total += n;
  const std::uint64_t expected = rows * static_cast<std::uint64_t>(joints);
  const std::uint64_t lost = expected - std::min(total, expected);
  const std::uint64_t counted = missing_in_log((work / "fusion.log").string());
  std::vector<double> l = lat_us, q = proc_us, qs = proc_steady_us;
  // Recovery: the first angle after SIGCONT from which, for caught_up_s of receive time, every
  // angle follows its joint's previous one by one seq and is at most realtime_ms old.
  bool recovered = false;
  double recovery_ms = -1, after_e2e_p99 = 0;
  std::uint64_t lost_after = 0, after_angles = 0;
  if (stall == Stall::Continued) {
    std::vector<std::int64_t> last(static_cast<std::size_t>(joints), -1);
    std::vector<bool> good(rx.size(), false);
    for (std::size_t i = 0; i < rx.size(); ++i) {
      auto& prev = last[rx[i].joint];
      good[i] = (prev < 0 || rx[i].seq == static_cast<std::uint64_t>(prev) + 1) && rx[i].e2e_us <= 1e3 * realtime_ms;
      prev = static_cast<std::int64_t>(rx[i].seq);
    }
    std::size_t streak = rx.size();  // start of the current good streak (index), rx.size() = none
    std::size_t rec = rx.size();
    for (std::size_t i = 0; i < rx.size(); ++i) {
      if (rx[i].at < t_cont) continue;
      if (!good[i]) {
        streak = rx.size();
        continue;
      }
      if (streak == rx.size()) streak = i;
      if (rx[i].at - rx[streak].at >= std::chrono::duration<double>(caught_up_s)) {
        rec = streak;
        break;
      }
    }
    if (rec < rx.size()) {
      recovered = true;
      recovery_ms = 1e3 * std::chrono::duration<double>(rx[rec].at - t_cont).count();
      // The normal phase, from the recovery on: every joint's seqs must follow without a gap.
      std::vector<std::int64_t> seen(static_cast<std::size_t>(joints), -1);
      std::vector<double> e2e;
      for (std::size_t i = rec; i < rx.size(); ++i) {
        auto& prev = seen[rx[i].joint];
        if (prev >= 0 && rx[i].seq > static_cast<std::uint64_t>(prev) + 1) lost_after += rx[i].seq - prev - 1;
        prev = static_cast<std::int64_t>(rx[i].seq);
        e2e.push_back(rx[i].e2e_us);
        ++after_angles;
      }
      // Joints whose last angle is not the stream's last row lost their tail too.
      for (const auto p : seen)
        if (p >= 0 && static_cast<std::uint64_t>(p) + 1 < rows) lost_after += rows - 1 - static_cast<std::uint64_t>(p);
      after_e2e_p99 = pct(e2e, 0.99);
    }
  }
  const double per_reading = 1e6 / static_cast<double>(readings);
  const std::uint64_t steady_readings = steady1.set ? 2 * (steady1.angles - steady0.angles) : 0;
  const auto steady_us = [&](double CpuMark::*f) {
    return steady_readings ? (steady1.*f - steady0.*f) * 1e6 / static_cast<double>(steady_readings) : 0.0;
  };
  const double st_g = steady_us(&CpuMark::gateway), st_f = steady_us(&CpuMark::fitter),
               st_u = steady_us(&CpuMark::fusion);
  std::printf("services_throughput: %d joints = %d sensors x %.0f Hz (%.0f IMU samples/s), %.0f s of data, "
              "transport %s, IMU %s%s\n", joints, 2 * joints, rate, 2 * joints * rate, duration, transport.c_str(),
              best_effort ? "BEST_EFFORT" : "RELIABLE", timed_out ? ", TIMED OUT" : "");
  std::printf("  angles: %llu of %llu received (loss %llu = %.4f %%; the fusion counted %llu IMU samples missing; "
              "%llu status samples without an IMU origin, not counted as angles)\n",
              static_cast<unsigned long long>(total), static_cast<unsigned long long>(expected),
              static_cast<unsigned long long>(lost), expected ? 100.0 * static_cast<double>(lost) / static_cast<double>(expected) : 0.0,
              static_cast<unsigned long long>(counted), static_cast<unsigned long long>(status_samples));
  std::printf("  streaming: first to last angle %.2f s for %.2f s of data (%.3f x real time)\n", streaming, data_s,
              streaming / data_s);
  std::printf("  processing latency (look-ahead pair's publish -> angle publish): p50 %.0f us, p99 %.0f us, "
              "p99.9 %.0f us, max %.0f us\n", pct(q, 0.5), pct(q, 0.99), pct(q, 0.999),
              q.empty() ? 0.0 : *std::max_element(q.begin(), q.end()));
  std::printf("  end-to-end latency (own pair's publish -> angle publish, includes the %.0f us look-ahead): "
              "p50 %.0f us, p99 %.0f us, p99.9 %.0f us\n", 2e6 / rate, pct(l, 0.5), pct(l, 0.99), pct(l, 0.999));
  std::printf("  CPU (user+system) per IMU reading (%llu readings) and share of one core over %.1f s: gateway %.1f us "
              "(%.0f %%), fitter %.1f us (%.0f %%), fusion %.1f us (%.0f %%), all three %.1f us\n",
              static_cast<unsigned long long>(readings), wall, gw_cpu * per_reading, 100 * gw_cpu / wall,
              fitter_cpu * per_reading, 100 * fitter_cpu / wall, fusion_cpu * per_reading, 100 * fusion_cpu / wall,
              (gw_cpu + fitter_cpu + fusion_cpu) * per_reading);
  std::printf("  steady-state CPU per IMU reading (from %.1f s after the first angle to the last, %llu readings): "
              "gateway %.1f us, fitter %.1f us, fusion %.1f us, all three %.1f us\n",
              steady_from, static_cast<unsigned long long>(steady_readings), st_g, st_f, st_u, st_g + st_f + st_u);
  std::printf("  steady-state processing latency (angles received from %.1f s after the first): p50 %.0f us, p99 %.0f us, "
              "p99.9 %.0f us, max %.0f us\n", steady_from, pct(qs, 0.5), pct(qs, 0.99), pct(qs, 0.999),
              qs.empty() ? 0.0 : *std::max_element(qs.begin(), qs.end()));
  if (stall != Stall::Before) {
    if (recovered)
      std::printf("  overload: fusion stopped %.2f s from %.1f s; recovered (gap-free, end-to-end <= %.0f ms for %.1f s) "
                  "%.0f ms after SIGCONT; normal phase after: %llu angles, %llu lost, end-to-end p99 %.0f us\n",
                  std::chrono::duration<double>(t_cont - t_stop).count(), stall_at, realtime_ms, caught_up_s, recovery_ms,
                  static_cast<unsigned long long>(after_angles), static_cast<unsigned long long>(lost_after), after_e2e_p99);
    else
      std::printf("  overload: fusion stopped %.2f s from %.1f s; NOT recovered (no %.1f s of gap-free angles within "
                  "%.0f ms end-to-end after SIGCONT)\n", std::chrono::duration<double>(t_cont - t_stop).count(),
                  stall_at, caught_up_s, realtime_ms);
  }
  // One line per run for tables (services/bench/run_matrix.sh).
  std::printf("RESULT sensors=%d transport=%s layout=%s angle_layout=%s batch_ticks=%u imu=%s loss_pct=%.4f counted=%llu status=%llu proc_p50=%.0f proc_p99=%.0f "
              "proc_p999=%.0f e2e_p50=%.0f e2e_p99=%.0f e2e_p999=%.0f cpu_us_gateway=%.1f cpu_us_fitter=%.1f "
              "cpu_us_fusion=%.1f cpu_us_all=%.1f steady_us_gateway=%.1f steady_us_fitter=%.1f steady_us_fusion=%.1f "
              "steady_us_all=%.1f steady_from=%.1f proc_steady_p50=%.0f proc_steady_p99=%.0f proc_steady_p999=%.0f "
              "realtime=%.3f timed_out=%d%s\n",
              2 * joints, transport.c_str(), imu_layout.c_str(), angle_layout.c_str(), batch_ticks, best_effort ? "best_effort" : "reliable",
              expected ? 100.0 * static_cast<double>(lost) / static_cast<double>(expected) : 0.0,
              static_cast<unsigned long long>(counted), static_cast<unsigned long long>(status_samples), pct(q, 0.5), pct(q, 0.99), pct(q, 0.999), pct(l, 0.5),
              pct(l, 0.99), pct(l, 0.999), gw_cpu * per_reading, fitter_cpu * per_reading, fusion_cpu * per_reading,
              (gw_cpu + fitter_cpu + fusion_cpu) * per_reading, st_g, st_f, st_u, st_g + st_f + st_u,
              steady_from, pct(qs, 0.5), pct(qs, 0.99), pct(qs, 0.999), streaming / data_s, timed_out ? 1 : 0,
              stall == Stall::Before ? ""
                  : fmt::format(" stall_s={:.2f} recovery_ms={:.0f} lost_after={} after_e2e_p99={:.0f}",
                                std::chrono::duration<double>(t_cont - t_stop).count(), recovery_ms, lost_after,
                                after_e2e_p99).c_str());
  std::fflush(stdout);
  angles.close();
  node.reset();
  // With an overload phase, loss during it is expected: the result is the recovery.
  const bool ok = stall_at >= 0 ? recovered && lost_after == 0 : total == expected;
  if (ok && !timed_out) {
    fs::remove_all(work);
    return 0;
  }
  std::printf("  the services' logs are kept in %s\n", work.string().c_str());
  return timed_out ? 3 : 1;
}
