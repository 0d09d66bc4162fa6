#pragma once
// Command-line options of jointflow-offline and their translation into the estimator's
// parameter structs. All checks that can be made before reading the input are made here, so a
// mistyped option fails in milliseconds rather than after a long run.
#include <string>
#include <vector>

#include "jointflow/exit_codes.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"

namespace jointflow::offline {

// Exit codes, from the table every program shares (jointflow/exit_codes.hpp): 0 success,
// 1 runtime failure (cannot write output, internal error), 2 usage error or bad input file.
inline constexpr int kExitOk = exit_code::kOk;
inline constexpr int kExitFailure = exit_code::kFailure;
inline constexpr int kExitUsage = exit_code::kUsage;

struct OfflineOptions {
  std::string input;       // interchange CSV; empty when thigh/shank are given
  std::string thigh;       // one file per sensor (--thigh/--shank), joined by time
  std::string shank;
  std::string vendor = "xsens-dot";  // layout of --thigh/--shank files
  std::string format = "csv";        // output: csv (angle CSV) or mot (OpenSim motion file)
  std::string mot_column = "knee_angle_r";  // --format mot: the coordinate's column label
  std::string output;      // empty: stdout
  std::string params_out;  // empty: none
  std::string gyro_unit = "rad/s";
  std::string acc_unit = "m/s2";
  std::string time_unit = "s";      // of INPUT's t column: s, ms, us, ns
  std::string columns;              // "" = our names; else "t=Time,gyr_t_x=GyrX,..."
  std::string delimiter = "auto";   // auto, ",", ";", tab
  std::string decimal = "auto";     // auto, ".", ","
  int window = 0;          // samples; 0 = window_s at the data's rate
  double window_s = 5.0;   // s
  int fit_stride = 1;      // samples between a fit's rows; 0 = from the rate (FitterParams::fit_stride)
  int order = 6;
  int hop = 0;
  double acc_smoothing_s = 0.3;  // s, FusionParams::acc_smoothing_s
  double warm_up_s = 10.0;       // s, FusionParams::warm_up_s
  // The fusion's history (FusionParams::history / history_s), as the config's fusion.history /
  // history_s: 0 = not given, derived from the window (core fit_history_to_window).
  int history = 0;         // samples, [64, 500000]
  double history_s = 0.0;  // s, [1, 600]
  std::string zero_at;  // empty: no zero reference
  std::string zero_standing;     // empty: off; else DEG, the angle while standing
  double zero_still_s = 1.0;     // s, StandingZero::min_still_s
  std::vector<std::string> rezero_at;  // run-time re-zeros, T[:DEG[:LAST_S]] or @N[:DEG[:LAST_S]]
  std::string params_in;         // empty: none; joint parameters seeding the fitter (warm start)
  std::string params_save;       // empty: none; the last parameters are written here at the end
  std::string flexion_sign = "auto";
  bool no_repair = false;
  bool no_unit_check = false;
  bool quiet = false;
  bool progress = false;
  int max_warnings = 20;  // reader warnings printed; 0 = all
  // Plausibility limits, per axis, both sensors (jointflow/input_guard.hpp); a row beyond them is
  // dropped and counted. Defaults: the largest common MEMS ranges.
  double max_gyro_rad_s = InputLimits{}.max_gyro_rad_s;  // rad/s (35)
  double max_acc_m_s2 = InputLimits{}.max_acc_m_s2;      // m/s^2 (16 g = 156.9064)
};

// Parses argv. Returns -1 when the program should go on, otherwise the exit code (0 after
// --help / --version, kExitUsage after a parse error, whose message is already on stderr).
int parse_command_line(int argc, char** argv, OfflineOptions& opt);

// Validates option values and fills the estimator and reader parameters. On failure the
// Status names the option.
Status build_params(const OfflineOptions& opt, PipelineParams& pipeline, io::CsvReadOptions& read);

}  // namespace jointflow::offline
