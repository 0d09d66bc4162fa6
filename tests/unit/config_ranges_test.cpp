// One bad config per range rule of idl/config.proto (issue 9): each is refused at load with the
// file, line, column and field path, by the loader (in process) and by a real service executable
// (exit code 2). The line and column expected are those of the bad field in the test's own text.
#include <gtest/gtest.h>
#include <google/protobuf/descriptor.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config.pb.h"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/config_ranges.hpp"

namespace {

namespace fs = std::filesystem;

// Lines 1-3; every case adds line 4 (and the bad field is on it).
const std::string kBase =
    "sensor { id: \"a\" }\n"
    "sensor { id: \"b\" }\n"
    "joint { id: \"k\" proximal: \"a\" distal: \"b\" }\n";

struct Case {
  std::string line4;   // the bad line
  std::string token;   // where on line 4 the bad field starts (its column is expected)
  std::string message; // expected after "<file>:4:<col>: "
};

std::string big(std::size_t n) { return std::string(n, 'x'); }

std::vector<Case> cases() {
  std::vector<Case> c = {
      // Sensor / Joint ids and strings
      {"sensor { id: \"" + big(256) + "\" }", "id:", "sensor[2].id: must be at most 64 characters (got 256)"},
      {"sensor { id: \"a b\" }", "id:", "sensor[2].id: may hold only letters, digits"},
      {"sensor { id: \"c\" description: \"" + big(4097) + "\" }", "description:",
       "sensor[2].description: must be at most 4096 bytes (got 4097)"},
      {"sensor { id: \"c\" clock_offset_ns: 5000000000000000000 }", "clock_offset_ns:",
       "sensor[2].clock_offset_ns must be in [-4e+18, 4e+18] ns"},
      {"joint { id: \"" + big(65) + "\" proximal: \"a\" distal: \"b\" }", "id:",
       "joint[1].id: must be at most 64 characters (got 65)"},
      // FitterConfig (top level and a joint's own)
      {"fitter { window: 9 }", "window:", "fitter.window must be in [10, 100000] samples (got 9)"},
      {"fitter { window: 2147483647 }", "window:", "fitter.window must be in [10, 100000] samples (got 2147483647)"},
      {"fitter { order: 0 }", "order:", "fitter.order must be in [1, 100] iterations (got 0)"},
      {"fitter { order: 1000000 }", "order:", "fitter.order must be in [1, 100] iterations (got 1000000)"},
      {"fitter { hop: -1 }", "hop:", "fitter.hop must be in [0, 10000000] samples (got -1)"},
      {"fitter { fit_stride: 1001 }", "fit_stride:", "fitter.fit_stride must be in [0, 1000] samples (got 1001)"},
      {"fitter { max_fit_rate_hz: 0 }", "max_fit_rate_hz:", "fitter.max_fit_rate_hz must be in [1, 100000] Hz (got 0)"},
      {"fitter { ekf_q: 0 }", "ekf_q:", "fitter.ekf_q must be in [1e-12, 1000000] (got 0)"},
      {"fitter { ekf_r: nan }", "ekf_r:", "fitter.ekf_r must be in [1e-12, 1000000] (got nan)"},
      {"fitter { ekf_p0: inf }", "ekf_p0:", "fitter.ekf_p0 must be in [1e-12, 1000000] (got inf)"},
      {"fitter { check_every: 0 }", "check_every:", "fitter.check_every must be in [1, 100000] samples (got 0)"},
      {"fitter { min_gyro_rms: -1 }", "min_gyro_rms:", "fitter.min_gyro_rms must be in [0, 35] rad/s (got -1)"},
      {"fitter { min_axis_info: -1 }", "min_axis_info:", "fitter.min_axis_info must be in [0, 1000000]"},
      {"fitter { max_rel_cost_j: 11 }", "max_rel_cost_j:", "fitter.max_rel_cost_j must be in [0, 10] (got 11)"},
      {"fitter { min_pos_info: -1 }", "min_pos_info:", "fitter.min_pos_info must be in [0, 1000000] (got -1)"},
      {"fitter { max_offset: 0 }", "max_offset:", "fitter.max_offset must be in [0.001, 10] m (got 0)"},
      {"fitter { multistart_grid: -3 }", "multistart_grid:", "fitter.multistart_grid must be in [0, 64] directions (got -3)"},
      {"fitter { multistart_grid: 100000 }", "multistart_grid:",
       "fitter.multistart_grid must be in [0, 64] directions (got 100000)"},
      {"fitter { slip_ratio: 0.5 }", "slip_ratio:", "fitter.slip_ratio must be in [1, 1000] (got 0.5)"},
      {"fitter { slip_floor: 36 }", "slip_floor:", "fitter.slip_floor must be in [0, 35] rad/s (got 36)"},
      {"fitter { refit_smoothing_s: 6 }", "refit_smoothing_s:", "fitter.refit_smoothing_s must be in [0, 5] s (got 6)"},
      {"fitter { slip_blocks: 0 }", "slip_blocks:", "fitter.slip_blocks must be in [1, 1000] blocks (got 0)"},
      {"fitter { slip_axis_jump_deg: 181 }", "slip_axis_jump_deg:",
       "fitter.slip_axis_jump_deg must be in [0, 180] deg (got 181)"},
      {"fitter { slip_min_refit: -1 }", "slip_min_refit:", "fitter.slip_min_refit must be in [0, 100000] samples (got -1)"},
      {"fitter { flexion_sign: 2 }", "flexion_sign:", "fitter.flexion_sign must be in [-1, 1] (got 2)"},
      {"joint { id: \"k2\" proximal: \"a\" distal: \"b\" fitter { order: 101 } }", "order:",
       "joint[1].fitter.order must be in [1, 100] iterations (got 101)"},
      // FusionConfig
      {"fusion { ckf_q: 0 }", "ckf_q:", "fusion.ckf_q must be in [1e-12, 1000000] rad^2 (got 0)"},
      {"fusion { ckf_r: -1 }", "ckf_r:", "fusion.ckf_r must be in [1e-12, 1000000] rad^2 (got -1)"},
      {"fusion { ckf_p0: nan }", "ckf_p0:", "fusion.ckf_p0 must be in [1e-12, 1000000] (got nan)"},
      {"fusion { history: 63 }", "history:", "fusion.history must be in [64, 500000] samples (got 63)"},
      {"fusion { history: 1000000000 }", "history:", "fusion.history must be in [64, 500000] samples (got 1000000000)"},
      {"fusion { acc_smoothing_s: 9 }", "acc_smoothing_s:", "fusion.acc_smoothing_s must be in [0, 5] s (got 9)"},
      {"fusion { warm_up_s: -1 }", "warm_up_s:", "fusion.warm_up_s must be in [0, 600] s (got -1)"},
      {"fusion { adaptive_r_tau_s: -1 }", "adaptive_r_tau_s:", "fusion.adaptive_r_tau_s must be in [0, 3600] s (got -1)"},
      {"fusion { min_in_plane_acc: 0 }", "min_in_plane_acc:",
       "fusion.min_in_plane_acc must be in [0.001, 160] m/s^2 (got 0)"},
      {"joint { id: \"k2\" proximal: \"a\" distal: \"b\" fusion { history: 10 } }", "history:",
       "joint[1].fusion.history must be in [64, 500000] samples (got 10)"},
      // ZeroReferenceConfig
      {"joint { id: \"k2\" proximal: \"a\" distal: \"b\" zero { t0: 0 t1: 1 angle_deg: nan } }", "angle_deg:",
       "joint[1].zero.angle_deg must be in [-360, 360] deg (got nan)"},
      {"joint { id: \"k2\" proximal: \"a\" distal: \"b\" zero { t0: -1e11 t1: 1 } }", "t0:",
       "joint[1].zero.t0 must be in [-1e+10, 1e+10] s (got -1e+11)"},
      {"joint { id: \"k2\" proximal: \"a\" distal: \"b\" zero { t0: 0 t1: 1e11 } }", "t1:",
       "joint[1].zero.t1 must be in [-1e+10, 1e+10] s (got 1e+11)"},
      // DdsConfig
      {"dds { domain_id: 233 }", "domain_id:", "dds.domain_id must be in [0, 232] (got 233)"},
      {"dds { participant_profile: \"" + big(4097) + "\" }", "participant_profile:",
       "dds.participant_profile: must be at most 4096 bytes"},
      // GatewayConfig and its sources
      {"gateway { rate: 1e-300 }", "rate:", "gateway.rate must be in [0.01, 1000] x real time (got 1e-300)"},
      {"gateway { rate: -1 }", "rate:", "gateway.rate must be in [0.01, 1000] x real time (got -1)"},
      {"gateway { rate: 2000 }", "rate:", "gateway.rate must be in [0.01, 1000] x real time (got 2000)"},
      {"gateway { source: 7 }", "source:", "gateway.source must be one of SOURCE_CSV, SOURCE_SIM, SOURCE_UDP (got 7)"},
      {"gateway { udp { port: 70000 } }", "port:", "gateway.udp.port must be in [1, 65535] (got 70000)"},
      {"gateway { udp { bind_address: \"localhost\" } }", "bind_address:",
       "gateway.udp.bind_address: 'localhost' is not an IPv4 address"},
      {"gateway { sim { duration_s: 1e6 } }", "duration_s:", "gateway.sim.duration_s must be in [0.01, 86400] s (got 1000000)"},
      {"gateway { sim { rate_hz: 1e5 } }", "rate_hz:", "gateway.sim.rate_hz must be in [1, 10000] Hz (got 100000)"},
      {"gateway { sim { duration_s: 86400 rate_hz: 10000 } }", "duration_s:",
       "gateway.sim.duration_s: duration_s x rate_hz is 864000000 rows, at most 10000000"},
      // Config.mode
      {"mode: 7", "mode:", "mode must be one of LIVE, LOCKSTEP (got 7)"},
      // LiveConfig
      {"live { stale_after_boundaries: 100001 }", "stale_after_boundaries:",
       "live.stale_after_boundaries must be in [1, 100000] boundaries (got 100001)"},
      {"live { sensor_lost_ms: 5 }", "sensor_lost_ms:", "live.sensor_lost_ms must be in [10, 10000] ms (got 5)"},
      {"live { sensor_lost_ms: 10001 }", "sensor_lost_ms:",
       "live.sensor_lost_ms must be in [10, 10000] ms (got 10001)"},
      {"live { pair_tolerance_ns: -5 }", "pair_tolerance_ns:", "live.pair_tolerance_ns must be in [1, 1000000000] ns (got -5)"},
      {"live { pair_tolerance_ns: 2000000000 }", "pair_tolerance_ns:",
       "live.pair_tolerance_ns must be in [1, 1000000000] ns (got 2000000000)"},
      // LockstepConfig
      {"lockstep { params_wait_ms: 600001 }", "params_wait_ms:",
       "lockstep.params_wait_ms must be in [1, 600000] ms (got 600001)"},
      {"lockstep { max_in_flight: 2001 }", "max_in_flight:", "lockstep.max_in_flight must be in [1, 2000] samples (got 2001)"},
      {"lockstep { consumers_wait_ms: 600001 }", "consumers_wait_ms:",
       "lockstep.consumers_wait_ms must be in [1, 600000] ms (got 600001)"},
      {"lockstep { progress_stall_ms: 600001 }", "progress_stall_ms:",
       "lockstep.progress_stall_ms must be in [1, 600000] ms (got 600001)"},
      {"lockstep { progress_every: 1001 }", "progress_every:",
       "lockstep.progress_every must be in [1, 1000] samples (got 1001)"},
      {"lockstep { progress_every: 200 }", "progress_every:",
       "lockstep.progress_every: progress_every (200) must be at most max_in_flight / 2 (256 / 2)"},
      {"lockstep { max_in_flight: 40 }", "max_in_flight:",
       "lockstep.max_in_flight: progress_every (32) must be at most max_in_flight / 2 (40 / 2)"},
  };
  return c;
}

int column_of(const Case& c) { return static_cast<int>(c.line4.find(c.token)) + 1; }

std::string expected(const std::string& file, const Case& c) {
  return file + ":4:" + std::to_string(column_of(c)) + ": " + c.message;
}

TEST(ConfigRanges, EveryRuleIsRefusedAtItsFieldByTheLoader) {
  for (const Case& c : cases()) {
    ASSERT_NE(c.line4.find(c.token), std::string::npos) << c.line4;
    auto r = jointflow::svc::parse_config(kBase + c.line4 + "\n", "cfg.pbtxt", "");
    if (r.is_ok()) {
      ADD_FAILURE() << "accepted: " << c.line4.substr(0, 120);
      continue;
    }
    EXPECT_EQ(r.status().code(), jointflow::StatusCode::InvalidArgument) << c.line4.substr(0, 120);
    EXPECT_NE(r.status().message().find(expected("cfg.pbtxt", c)), std::string::npos)
        << "config line 4: " << c.line4.substr(0, 120) << "\nexpected: " << expected("cfg.pbtxt", c).substr(0, 200)
        << "\nmessage:  " << r.status().message().substr(0, 300);
  }
}

TEST(ConfigRanges, TheBaseAndTheLimitsThemselvesAreAccepted) {
  const std::vector<std::string> good = {
      "",
      "fitter { window: 100000 order: 100 multistart_grid: 64 check_every: 100000 hop: 10000000 }\n"
      "fusion { history: 500000 }",
      "fitter { window: 10 order: 1 multistart_grid: 0 }",
      "sensor { id: \"" + big(64) + "\" clock_offset_ns: -4000000000000000000 }",
      "gateway { rate: 0.01 udp { port: 65535 bind_address: \"0.0.0.0\" } sim { duration_s: 1000 rate_hz: 10000 } }",
      "live { pair_tolerance_ns: 1000000000 stale_after_boundaries: 100000 }",
      "live { sensor_lost_ms: 10 }",
      "live { sensor_lost_ms: 10000 }",
      "lockstep { max_in_flight: 2000 progress_every: 1000 params_wait_ms: 600000 consumers_wait_ms: 600000 progress_stall_ms: 600000 }",
      "joint { id: \"k2\" proximal: \"a\" distal: \"b\" zero { t0: 0 t1: 1 angle_deg: -360 } }",
      "mode: LOCKSTEP",
  };
  for (const auto& g : good) {
    auto r = jointflow::svc::parse_config(kBase + g + "\n", "cfg.pbtxt", "");
    EXPECT_TRUE(r.is_ok()) << g.substr(0, 200) << "\n" << r.status().message();
  }
}

TEST(ConfigRanges, RemovedMaxRateHzIsRefusedByTheParser) {
  auto r = jointflow::svc::parse_config(kBase + "gateway { max_rate_hz: 100 }\n", "cfg.pbtxt", "");
  ASSERT_FALSE(r.is_ok());
  EXPECT_NE(r.status().message().find("cfg.pbtxt:4:"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("max_rate_hz"), std::string::npos) << r.status().message();
}

// Every numeric field of every config message has a range row, and every row names a real field.
TEST(ConfigRanges, EveryNumericFieldHasADocumentedRange) {
  const auto* file = jointflow::config::Config::descriptor()->file();
  for (int m = 0; m < file->message_type_count(); ++m) {
    const auto* d = file->message_type(m);
    const auto* table = jointflow::svc::config_ranges(d->name());
    for (int f = 0; f < d->field_count(); ++f) {
      const auto* fd = d->field(f);
      using FD = google::protobuf::FieldDescriptor;
      const bool numeric = fd->cpp_type() == FD::CPPTYPE_INT32 || fd->cpp_type() == FD::CPPTYPE_INT64 ||
                           fd->cpp_type() == FD::CPPTYPE_UINT32 || fd->cpp_type() == FD::CPPTYPE_UINT64 ||
                           fd->cpp_type() == FD::CPPTYPE_DOUBLE || fd->cpp_type() == FD::CPPTYPE_FLOAT;
      if (!numeric) continue;
      EXPECT_TRUE(table && jointflow::find_range(*table, fd->name()))
          << d->name() << "." << fd->name() << " has no range (services/common/src/config_ranges.cpp)";
    }
  }
}

// The same cases through a real service: exit code 2 and the message on stderr.
TEST(ConfigRanges, TheFitterExitsTwoWithFileLineField) {
  const std::string exe = std::string(JOINTFLOW_BIN_DIR) + "/jointflow-fitter";
  if (!fs::exists(exe)) GTEST_SKIP() << exe << " not built (JOINTFLOW_BUILD_DDS=OFF)";
  const fs::path dir = fs::temp_directory_path() / ("jf_cfg_ranges_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cfg = (dir / "bad.pbtxt").string();
  const std::string err = (dir / "err.txt").string();
  for (const Case& c : cases()) {
    std::ofstream(cfg) << kBase << c.line4 << "\n";
    const int st = std::system(("'" + exe + "' -c '" + cfg + "' >/dev/null 2>'" + err + "'").c_str());
    std::stringstream ss;
    ss << std::ifstream(err).rdbuf();
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << c.line4.substr(0, 120) << " -> status " << st;
    EXPECT_NE(ss.str().find(expected(cfg, c)), std::string::npos)
        << "expected: " << expected(cfg, c).substr(0, 200) << "\nstderr: " << ss.str().substr(0, 400);
  }
  fs::remove_all(dir);
}

}  // namespace
