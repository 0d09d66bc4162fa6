#include "offline_options.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "mot_output.hpp"
#include "zero_spec.hpp"

namespace jointflow::offline {

int parse_command_line(int argc, char** argv, OfflineOptions& opt) {
  CLI::App app{
      "jointflow-offline: estimate a hinge joint angle from two IMUs (thigh T, shank S) in an\n"
      "interchange CSV, running the online pipeline sample by sample exactly as the services do.\n"
      "\n"
      "Output CSV (one row per input row that passes the plausibility checks): t,angle_deg,angle_gyro_deg,angle_acc_deg,params_version,"
      "status,zero,sigma_deg (sigma_deg: the angle's 1-sigma, docs/ACCURACY.md)\n"
      "Numbers as %.17g, 'nan' while initialising. Exit codes: 0 ok, 1 runtime failure, "
      "2 usage error or bad input.",
      "jointflow-offline"};
  app.add_option("INPUT", opt.input,
                 "Interchange CSV (t, gyr_t_*, acc_t_*, gyr_s_*, acc_s_*, "
                 "optional ref_deg); - reads stdin. Or give --thigh and --shank instead");
  app.add_option("--thigh", opt.thigh,
                 "One file per sensor: the thigh (T) sensor's export, joined by time with --shank "
                 "(layout: --vendor)");
  app.add_option("--shank", opt.shank, "One file per sensor: the shank (S) sensor's export");
  app.add_option("--vendor", opt.vendor,
                 "Layout of --thigh/--shank: xsens-dot (Movella DOT CSV export: PacketCounter, "
                 "SampleTimeFine in us, Acc_* in m/s^2, Gyr_* in deg/s)")
      ->check(CLI::IsMember({"xsens-dot"}))
      ->capture_default_str();
  app.add_option("-o,--output", opt.output, "Angle CSV to write (default: stdout)");
  app.add_option("--format", opt.format,
                 "Output format: csv (the angle CSV above) or mot (OpenSim motion file: time and the "
                 "angle in degrees, header OpenSim reads, rows still initialising (nan) left out)")
      ->check(CLI::IsMember({"csv", "mot"}))
      ->capture_default_str();
  app.add_option("--mot-column", opt.mot_column,
                 "--format mot: the OpenSim coordinate the angle is written as (letters, digits, _)")
      ->capture_default_str();
  app.add_option("--params-out", opt.params_out,
                 "Also write one row per scheduled window plus slip refits to this CSV");
  app.add_option("--gyro-unit", opt.gyro_unit, "Gyroscope unit in INPUT")
      ->check(CLI::IsMember({"rad/s", "deg/s"}))
      ->capture_default_str();
  app.add_option("--acc-unit", opt.acc_unit, "Accelerometer unit in INPUT")
      ->check(CLI::IsMember({"m/s2", "g"}))
      ->capture_default_str();
  app.add_option("--time-unit", opt.time_unit,
                 "Unit of INPUT's time column; a median step giving a rate outside 1..20000 Hz is "
                 "refused with the unit that fits")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}))
      ->capture_default_str();
  app.add_option("--columns", opt.columns,
                 "OURS=THEIRS,... names INPUT's columns, e.g. t=Time,gyr_t_x=GyrX_thigh,... "
                 "(ours: t, gyr_t_x..z, acc_t_x..z, gyr_s_x..z, acc_s_x..z, ref_deg; a column not "
                 "named is looked up by our name)");
  app.add_option("--delimiter", opt.delimiter,
                 "Field separator of INPUT: auto (the one the header holds most of), ',', ';' or tab")
      ->capture_default_str();
  app.add_option("--decimal", opt.decimal,
                 "Decimal mark of INPUT: auto (',' if the separator is ';' or tab and the first data "
                 "line has commas), '.' or ','")
      ->capture_default_str();
  app.add_option("--window", opt.window,
                 "Samples per fitting window s_w (>= 10; the paper's 500 at 100 Hz); "
                 "0 = --window-s at the data's rate")
      ->capture_default_str();
  app.add_option("--window-s", opt.window_s,
                 "Seconds per fitting window when --window is 0, turned into samples at the rate of "
                 "the first time stamps (5 s = the paper's 500 samples at 100 Hz)")
      ->capture_default_str();
  app.add_option("--fit-stride", opt.fit_stride,
                 "Samples between the rows of a fit, [0, 1000], each row counting that many (R / stride): "
                 "fewer rows, less CPU, a little less accuracy (docs/SERVICES-BENCH.md, 'Fit stride'); "
                 "1 = every sample (the paper); 0 = floor(rate / 200 Hz) when the window is in seconds")
      ->capture_default_str();
  app.add_option("--order", opt.order, "EKF iterations per window (>= 1)")->capture_default_str();
  app.add_option("--hop", opt.hop, "Samples between scheduled fits (0 = window)")
      ->capture_default_str();
  app.add_option("--history", opt.history,
                 "Samples the fusion keeps for slip re-anchoring and the zero reference, [64, 500000]; "
                 "must be >= --window when the window is in samples (a shorter one is refused). "
                 "Default: max(2048, --window), or --history-s");
  app.add_option("--history-s", opt.history_s,
                 "Seconds the fusion keeps when --history is not given, [1, 600]; must be >= --window-s "
                 "when the window is in seconds. Default: 20 s, raised to --window-s");
  app.add_option("--acc-smoothing", opt.acc_smoothing_s,
                 "Seconds of accelerometer data averaged (gyro-compensated) for each accelerometer "
                 "angle the filter uses; 0 = single samples, as in the paper")
      ->capture_default_str();
  app.add_option("--warm-up", opt.warm_up_s,
                 "Seconds of buffered samples the filter runs over when the first parameters arrive, "
                 "so the first angle has no start transient; 0 = start the filter at the first angle")
      ->capture_default_str();
  app.add_option("--zero-at", opt.zero_at,
                 "T0:T1[=DEG] the joint is at DEG degrees (default 0) between T0 and T1 s; "
                 "makes the angle absolute");
  app.add_flag("--zero-standing{0}", opt.zero_standing,
               "[=DEG] the first span in which both sensors are still for --zero-still-s is taken "
               "as DEG degrees (default 0, a straight knee): automatic standing calibration. "
               "--zero-at, if given, takes precedence once its interval is reached");
  app.add_option("--zero-still-s", opt.zero_still_s,
                 "Seconds both sensors must be still for --zero-standing, (0, 60]")
      ->capture_default_str();
  app.add_option("--rezero-at", opt.rezero_at,
                 "T[:DEG[:LAST_S]] or @N[:DEG[:LAST_S]] (repeatable): re-zero as `jointflow-ctl zero` does, at "
                 "the first sample at or after T s (or at sample index N, as the fusion's command result "
                 "names it): the mean output of the last LAST_S s (default 1) reads DEG deg (default 0)");
  app.add_option("--params-in", opt.params_in,
                 "Joint parameters file (written by --params-save or the fitter service) that "
                 "seeds the fitter: angles from the first boundary, still guarded by the slip check");
  app.add_option("--params-save", opt.params_save,
                 "Write the last joint parameters to this file at the end (jointflow-params v1)");
  app.add_option("--flexion-sign", opt.flexion_sign,
                 "Sign convention: auto (flexion positive), +1 or -1 to force it")
      ->capture_default_str();
  app.add_flag("--no-repair", opt.no_repair,
               "Treat any empty/NaN/Inf sensor value as an error instead of repairing it");
  app.add_flag("--no-unit-check", opt.no_unit_check,
               "Skip the checks that reject magnitudes contradicting --gyro-unit/--acc-unit");
  app.add_option("--max-gyro", opt.max_gyro_rad_s,
                 "Plausibility limit of every gyro axis, rad/s (after --gyro-unit conversion); a row "
                 "beyond it is dropped and counted (default: 2000 deg/s, the largest common range)")
      ->capture_default_str();
  app.add_option("--max-acc", opt.max_acc_m_s2,
                 "Plausibility limit of every accelerometer axis, m/s^2; a row beyond it is dropped "
                 "and counted (default: 16 g)")
      ->capture_default_str();
  app.add_option("--max-warnings", opt.max_warnings,
                 "Reader warnings to print (0 = all); the rest are counted")
      ->capture_default_str();
  app.add_flag("--progress", opt.progress, "Report progress on stderr every 10%");
  app.add_flag("-q,--quiet", opt.quiet, "No warnings, progress or summary on stderr");
  app.set_version_flag("--version", "jointflow-offline 0.1.0");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "jointflow-offline: error: " << e.what() << "\n"
              << "Run with --help for usage.\n";
    return kExitUsage;
  }
  return -1;
}

Status build_params(const OfflineOptions& opt, PipelineParams& pipeline, io::CsvReadOptions& read) {
  if (!io::parse_gyro_unit(opt.gyro_unit, read.gyro_unit)) {
    return Status::invalid("--gyro-unit must be rad/s or deg/s (got '" + opt.gyro_unit + "')");
  }
  if (!io::parse_acc_unit(opt.acc_unit, read.acc_unit)) {
    return Status::invalid("--acc-unit must be m/s2 or g (got '" + opt.acc_unit + "')");
  }
  const bool pair = !opt.thigh.empty() || !opt.shank.empty();
  if (pair && (opt.thigh.empty() || opt.shank.empty())) {
    return Status::invalid("--thigh and --shank go together (one file per sensor)");
  }
  if (pair == !opt.input.empty()) {
    return Status::invalid(pair ? "give either INPUT or --thigh/--shank, not both"
                 : "INPUT is required (an interchange CSV, - for stdin), or --thigh and --shank");
  }
  if (opt.format == "mot" && !valid_mot_column(opt.mot_column)) {
    return Status::invalid("--mot-column must be letters, digits and _ (an OpenSim coordinate name; got '" +
            opt.mot_column + "')");
  }
  if (!io::parse_time_unit(opt.time_unit, read.time_unit)) {
    return Status::invalid("--time-unit must be s, ms, us or ns (got '" + opt.time_unit + "')");
  }
  if (!io::parse_delimiter(opt.delimiter, read.delimiter)) {
    return Status::invalid("--delimiter must be auto, ',', ';' or tab (got '" + opt.delimiter + "')");
  }
  if (!io::parse_decimal(opt.decimal, read.decimal_comma)) {
    return Status::invalid("--decimal must be auto, '.' or ',' (got '" + opt.decimal + "')");
  }
  if (!opt.columns.empty()) {
    auto map = io::parse_column_map(opt.columns);
    if (!map) {
      return Status::invalid("--columns: " + map.status().message());
    }
    read.columns = *map;
  }
  read.repair = !opt.no_repair;
  read.check_units = !opt.no_unit_check;
  read.limits_t.max_gyro_rad_s = opt.max_gyro_rad_s;
  read.limits_t.max_acc_m_s2 = opt.max_acc_m_s2;
  if (Status limits = check_input_limits(read.limits_t); !limits) {
    return Status::invalid("--max-gyro / --max-acc: " + limits.message() + " (got " + std::to_string(opt.max_gyro_rad_s) + ", " +
            std::to_string(opt.max_acc_m_s2) + ")");
  }
  read.limits_s = read.limits_t;
  // The core's guard uses the same limits: the reader already dropped what they refuse, so on
  // what the reader returns it rejects nothing, and offline stays equal to the services.
  pipeline.input.t = read.limits_t;
  pipeline.input.s = read.limits_s;
  if (opt.window != 0 && opt.window < 10) {
    return Status::invalid("--window must be >= 10 samples, or 0 for --window-s (got " + std::to_string(opt.window) +
            "; the paper uses 500, below 100 the fit is poor)");
  }
  if (opt.window == 0 && !(opt.window_s >= 0.1 && opt.window_s <= 120.0)) {
    return Status::invalid("--window-s must be in [0.1, 120] s (got " + std::to_string(opt.window_s) + ")");
  }
  if (opt.order < 1) {
    return Status::invalid("--order must be >= 1 (got " + std::to_string(opt.order) + ")");
  }
  if (opt.fit_stride < 0 || opt.fit_stride > 1000) {
    return Status::invalid("--fit-stride must be in [0, 1000] (got " + std::to_string(opt.fit_stride) + ")");
  }
  if (opt.hop < 0) {
    return Status::invalid("--hop must be >= 0 (got " + std::to_string(opt.hop) + "; 0 means one window)");
  }
  if (opt.max_warnings < 0) {
    return Status::invalid("--max-warnings must be >= 0 (got " + std::to_string(opt.max_warnings) + ")");
  }
  FitterParams& f = pipeline.fitter;
  f.window = opt.window;
  f.window_s = opt.window_s;
  f.fit_stride = opt.fit_stride;
  f.order = opt.order;
  f.hop = opt.hop;
  if (opt.flexion_sign == "auto")
    f.flexion_sign = 0;
  else if (opt.flexion_sign == "+1" || opt.flexion_sign == "1")
    f.flexion_sign = 1;
  else if (opt.flexion_sign == "-1")
    f.flexion_sign = -1;
  else {
    return Status::invalid("--flexion-sign must be auto, +1 or -1 (got '" + opt.flexion_sign + "')");
  }
  if (!opt.zero_at.empty()) {
    const auto z = parse_zero_spec(opt.zero_at);
    if (!z) return z.status();
    pipeline.zero.at = *z;
  }
  if (!opt.zero_standing.empty()) {
    const auto z = parse_standing_spec(opt.zero_standing, opt.zero_still_s);
    if (!z) return z.status();
    pipeline.zero.standing = *z;
  }
  pipeline.fusion.history = opt.history;
  if (opt.history_s != 0.0) pipeline.fusion.history_s = opt.history_s;
  pipeline.fusion.acc_smoothing_s = opt.acc_smoothing_s;
  pipeline.fusion.warm_up_s = opt.warm_up_s;
  // Whatever the estimator itself refuses (each field's range, core/src/fitter.cpp), with its own
  // explanation; first, so that an out-of-range --window is named as such and not as the history
  // it sizes.
  if (Status s = validate(f); !s) {
    return Status::invalid("invalid parameters: " + s.message());
  }
  if (Status s = validate(pipeline.zero); !s) {
    return Status::invalid("invalid parameters: " + s.message());
  }
  if (Status s = validate(pipeline.fusion); !s) {
    const std::string& m = s.message();
    const char* option = m.rfind("history_s", 0) == 0   ? "--history-s"
                         : m.rfind("history", 0) == 0   ? "--history"
                         : m.rfind("warm_up_s", 0) == 0 ? "--warm-up"
                                                        : "--acc-smoothing";
    return Status::invalid(std::string("invalid parameters: ") + option + ": " + m);
  }
  // The fusion's history holds a whole window: derived when not given, a shorter one refused (the
  // services' config loader applies the same rule).
  if (Status s = fit_history_to_window(pipeline, opt.history_s != 0.0); !s) {
    return Status::invalid(std::string("invalid parameters: ") + (opt.history > 0 ? "--history" : "--history-s") +
                           ": " + s.message());
  }
  if (!opt.output.empty() && opt.output != "-" && opt.output == opt.input) {
    return Status::invalid("-o/--output is the input file; refusing to overwrite the recording");
  }
  if (!opt.params_out.empty() && (opt.params_out == opt.input || opt.params_out == opt.output)) {
    return Status::invalid("--params-out must differ from INPUT and --output");
  }
  if (!opt.params_save.empty() &&
      (opt.params_save == opt.input || opt.params_save == opt.output || opt.params_save == opt.params_out)) {
    return Status::invalid("--params-save must differ from INPUT, --output and --params-out");
  }
  return Status::ok();
}

}  // namespace jointflow::offline
