#pragma once
// The one config file of the three services (schema: idl/config.proto, Protobuf text format).
// Loading resolves the core parameters of every joint and checks cross references, so each
// service starts from the same numbers; errors name the file, line and field.
#include <string>
#include <vector>

#include "config.pb.h"
#include "jointflow/pipeline.hpp"
#include "jointflow/status.hpp"

namespace jointflow::svc {

// Characters of a sensor or joint id at most (checked at load): the bound of the ids in an
// AngleFrame (idl/jointflow.idl ANGLE_ID_MAX).
inline constexpr std::size_t kMaxIdLength = 64;

// One joint of the config, resolved (defaults and top-level sections applied, paths resolved).
struct JointConfig {
  std::string id;
  std::string proximal;  // sensor id (T)
  std::string distal;    // sensor id (S)
  PipelineParams params;  // core defaults, then top-level fitter/fusion, then the joint's own
  std::string save_params_file;  // resolved; "" = the fitter does not save its last parameters
};

struct LoadedConfig {
  config::Config pb;
  std::string path;            // as given
  std::string dir;             // directory of the file, for relative paths
  std::vector<JointConfig> joints;
  std::string profiles_file;   // resolved, "" = none
  // dds.security with every path resolved; enabled = configured (then every file exists).
  struct Security {
    bool enabled = false;
    std::string identity_ca, identity_certificate, private_key, permissions_ca, governance, permissions;
    std::string log_file;  // "" = off
  } security;
  bool lockstep() const { return pb.mode() == config::Config::LOCKSTEP; }
  // Resolved tunables with their defaults applied.
  unsigned params_wait_ms() const;
  unsigned max_in_flight() const;
  unsigned consumers_wait_ms() const;  // lockstep: for the fitter and the fusion to appear, and to finish
  unsigned progress_stall_ms() const;  // lockstep: consumers without progress for this long end the replay
  unsigned progress_every() const;
  unsigned stale_after_boundaries() const;
  unsigned sensor_lost_ms() const;  // live.sensor_lost_ms, default 60
  long long pair_tolerance_ns() const;
  // gateway.imu_layout / batch_ticks: frames on jointflow/imu_frame (default) or per-reading ImuSamples.
  bool angle_frames() const { return pb.dds().angle_layout() == config::DdsConfig::ANGLE_LAYOUT_FRAMES; }
  bool imu_frames() const { return pb.gateway().imu_layout() == config::GatewayConfig::IMU_LAYOUT_FRAMES; }
  unsigned batch_ticks() const { return pb.gateway().batch_ticks() ? pb.gateway().batch_ticks() : 1; }
  std::string resolve(const std::string& p) const;  // relative to dir
};

Result<LoadedConfig> load_config(const std::string& path);
// The same, from text (tests); `name` stands in for the file name in messages.
Result<LoadedConfig> parse_config(const std::string& text, const std::string& name,
                                  const std::string& dir);

}  // namespace jointflow::svc
