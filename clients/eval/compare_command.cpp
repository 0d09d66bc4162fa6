// `jointflow-eval ANGLES.csv [--ref REF.csv]`: accuracy of an angle series against a reference.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "eval_inputs.hpp"
#include "json_writer.hpp"
#include "jointflow/eval/param_change.hpp"
#include "jointflow/eval/report.hpp"

namespace jointflow::evaltool {
namespace {

void print_human(const std::string& angles, const std::string& ref, const eval::EvalOptions& opt,
                 const eval::EvalReport& r, const eval::ParamChangeSummary* pc) {
  std::printf("jointflow-eval: %s vs %s\n", angles.c_str(), ref.c_str());
  std::printf("  samples compared       : %zu of %zu (t = %.3f .. %.3f s", r.n_used, r.n_est, r.t_first_s, r.t_last_s);
  if (opt.exclude_first_s > 0) std::printf("; first %.3g s excluded", opt.exclude_first_s);
  std::printf(")\n");
  std::printf("  reference sign         : %+d%s\n", r.fit.sign, opt.allow_sign_flip ? " (either sign allowed)" : "");
  std::printf("  offset removed         : %.4f deg\n", r.fit.offset_deg);
  std::printf("  RMSE (offset removed)  : %.4f deg\n", r.fit.rmse_deg);
  std::printf("  Pearson r              : %.5f\n", r.pearson_r);
  std::printf("  max |error|            : %.4f deg at t = %.3f s\n", r.max_error.abs_deg, r.max_error.t_s);
  std::printf("  absolute RMSE          : %.4f deg (no offset removed)\n", r.abs_rmse_deg);
  if (!r.recoveries.empty()) {
    std::printf("  recovery (moving RMS over %.3g s below %.3g deg):\n", opt.moving_window_s, opt.recovery_threshold_deg);
    for (const auto& e : r.recoveries) {
      if (e.recovered)
        std::printf("    event at %.3f s: recovered after %.3f s (at %.3f s), peak moving RMS %.3f deg\n",
                    e.event_t_s, e.recovery_s, e.recovered_t_s, e.peak_rms_deg);
      else
        std::printf("    event at %.3f s: NOT recovered by %.3f s, peak moving RMS %.3f deg\n", e.event_t_s,
                    e.span_end_t_s, e.peak_rms_deg);
    }
  }
  if (pc) {
    std::printf("  parameter change between %zu successive parameter sets:\n", pc->steps);
    std::printf("    j_t: mean %.4f deg, max %.4f deg\n", pc->mean_dj_t_deg, pc->max_dj_t_deg);
    std::printf("    j_s: mean %.4f deg, max %.4f deg\n", pc->mean_dj_s_deg, pc->max_dj_s_deg);
    std::printf("    o_t: mean %.5f m, max %.5f m\n", pc->mean_do_t_m, pc->max_do_t_m);
    std::printf("    o_s: mean %.5f m, max %.5f m\n", pc->mean_do_s_m, pc->max_do_s_m);
  }
}

std::string to_json(const std::string& angles, const std::string& ref, const eval::EvalOptions& opt,
                    const eval::EvalReport& r, const eval::ParamChangeSummary* pc,
                    const std::vector<eval::ParamStep>* steps) {
  JsonWriter j;
  j.begin_object();
  j.kv("angles", angles).kv("reference", ref);
  j.kv("n_est", r.n_est).kv("n_used", r.n_used).kv("t_first_s", r.t_first_s).kv("t_last_s", r.t_last_s);
  j.kv("exclude_first_s", opt.exclude_first_s).kv("allow_sign_flip", opt.allow_sign_flip);
  j.kv("sign", r.fit.sign).kv("offset_deg", r.fit.offset_deg).kv("rmse_deg", r.fit.rmse_deg);
  j.kv("pearson_r", r.pearson_r).kv("max_abs_error_deg", r.max_error.abs_deg).kv("max_error_t_s", r.max_error.t_s);
  j.kv("abs_rmse_deg", r.abs_rmse_deg);
  j.key("recovery").begin_object();
  j.kv("moving_window_s", opt.moving_window_s).kv("threshold_deg", opt.recovery_threshold_deg);
  j.key("events").begin_array();
  for (const auto& e : r.recoveries) {
    j.begin_object();
    j.kv("event_t_s", e.event_t_s).kv("recovered", e.recovered).kv("recovered_t_s", e.recovered_t_s);
    j.kv("recovery_s", e.recovery_s).kv("peak_rms_deg", e.peak_rms_deg).kv("span_end_t_s", e.span_end_t_s);
    j.end_object();
  }
  j.end_array().end_object();
  if (pc) {
    j.key("param_change").begin_object();
    j.kv("steps", pc->steps);
    j.kv("mean_dj_t_deg", pc->mean_dj_t_deg).kv("max_dj_t_deg", pc->max_dj_t_deg);
    j.kv("mean_dj_s_deg", pc->mean_dj_s_deg).kv("max_dj_s_deg", pc->max_dj_s_deg);
    j.kv("mean_do_t_m", pc->mean_do_t_m).kv("max_do_t_m", pc->max_do_t_m);
    j.kv("mean_do_s_m", pc->mean_do_s_m).kv("max_do_s_m", pc->max_do_s_m);
    j.key("per_step").begin_array();
    for (const auto& s : *steps) {
      j.begin_object();
      j.kv("t_s", s.t_s).kv("dj_t_deg", s.dj_t_deg).kv("dj_s_deg", s.dj_s_deg).kv("do_t_m", s.do_t_m).kv("do_s_m", s.do_s_m);
      j.end_object();
    }
    j.end_array().end_object();
  }
  j.end_object();
  return j.str();
}

}  // namespace

int run_compare(int argc, char** argv) {
  CLI::App app{
      "jointflow-eval: accuracy of a joint-angle series against a reference.\n"
      "Other forms: 'jointflow-eval sweep INPUT.csv ...' (s_w x order grid), "
      "'jointflow-eval plot timeline|slip|heatmap ...' (SVG/HTML plots)."};
  app.name("jointflow-eval");
  std::string angles, ref;
  ColumnNames cols;
  eval::EvalOptions opt;
  std::string events, params_path;
  bool json = false, sign_invariant = false;
  app.add_option("ANGLES", angles, "angle CSV (jointflow-offline output, a recording, or any CSV)")->required();
  app.add_option("--ref", ref, "reference CSV (default: the reference column of ANGLES itself)");
  app.add_option("--time-col", cols.time, "time column, s")->capture_default_str();
  app.add_option("--angle-col", cols.angle, "angle column of ANGLES, deg")->capture_default_str();
  app.add_option("--ref-col", cols.ref, "reference column, deg")->capture_default_str();
  app.add_option("--ref-time-col", cols.ref_time, "time column of the reference file (default: --time-col)");
  app.add_option("--exclude-first", opt.exclude_first_s, "seconds excluded from the start of ANGLES")->capture_default_str();
  app.add_flag("--allow-sign-flip", opt.allow_sign_flip, "also try the opposite sign of the reference; keep the better");
  app.add_option("--events", events, "event times, s, comma-separated (recovery time for each)");
  app.add_option("--recovery-threshold", opt.recovery_threshold_deg, "moving RMS error, deg, under which the estimate has recovered")->capture_default_str();
  app.add_option("--rms-window", opt.moving_window_s, "moving RMS window, s")->capture_default_str();
  app.add_option("--max-ref-gap", opt.align.max_ref_gap_s, "largest reference gap, s, to interpolate across (default: any)");
  app.add_option("--params", params_path, "params-out CSV of jointflow-offline (window-to-window parameter change)");
  app.add_flag("--axis-sign-invariant", sign_invariant, "count j and -j as the same axis in the parameter change");
  app.add_flag("--json", json, "print JSON instead of text");
  JF_EVAL_PARSE(app, argc, argv);

  if (!events.empty() && !parse_number_list(events, opt.events_s)) {
    std::cerr << "jointflow-eval: --events: not a comma-separated list of seconds: " << events << "\n";
    return 2;
  }
  auto a = load_angles(angles, cols);
  if (!a) {
    std::cerr << "jointflow-eval: " << a.status().message() << "\n";
    return 1;
  }
  const std::string ref_path = ref.empty() ? angles : ref;
  auto rs = load_series(ref_path, cols.ref_time_or_time(), cols.ref);
  if (!rs) {
    std::cerr << "jointflow-eval: " << rs.status().message() << "\n";
    // The common case: jointflow-offline's output has no reference column; the reference is in
    // the recording it was made from.
    if (ref.empty())
      std::cerr << "jointflow-eval: " << angles << " has no reference column '" << cols.ref
                << "'; give the file holding the reference: jointflow-eval " << angles
                << " --ref RECORDING.csv (e.g. the interchange CSV the angles were estimated from; "
                   "--ref-col names its column)\n";
    return 1;
  }
  auto rep = eval::evaluate(a->angle_deg, *rs, opt);
  if (!rep) {
    std::cerr << "jointflow-eval: " << rep.status().message() << "\n";
    return 1;
  }
  std::vector<eval::ParamStep> steps;
  eval::ParamChangeSummary pc;
  bool have_pc = false;
  if (!params_path.empty()) {
    auto rows = load_params(params_path);
    if (!rows) {
      std::cerr << "jointflow-eval: " << rows.status().message() << "\n";
      return 1;
    }
    steps = eval::param_steps(distinct_param_sets(*rows), sign_invariant);
    pc = eval::summarise(steps);
    have_pc = true;
  }
  if (json)
    std::cout << to_json(angles, ref_path, opt, *rep, have_pc ? &pc : nullptr, &steps) << "\n";
  else
    print_human(angles, ref_path, opt, *rep, have_pc ? &pc : nullptr);
  return 0;
}

}  // namespace jointflow::evaltool
