// `jointflow-eval plot timeline|slip|heatmap ...`: the evaluation figures as SVG, HTML or PNG.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "eval_inputs.hpp"
#include "figures.hpp"
#include "png_render.hpp"
#include "sweep_table.hpp"

namespace jointflow::evaltool {
namespace {

// Options common to the two time-series figures.
struct SeriesArgs {
  std::string angles, ref, params, out, png, title, events;
  ColumnNames cols;
  eval::EvalOptions opt;
};

void add_series_options(CLI::App* sub, SeriesArgs& a) {
  sub->add_option("ANGLES", a.angles, "angle CSV (jointflow-offline output or any CSV)")->required();
  sub->add_option("--ref", a.ref, "reference CSV (default: the reference column of ANGLES)");
  sub->add_option("--time-col", a.cols.time, "time column, s")->capture_default_str();
  sub->add_option("--angle-col", a.cols.angle, "angle column, deg")->capture_default_str();
  sub->add_option("--ref-col", a.cols.ref, "reference column, deg")->capture_default_str();
  sub->add_option("--ref-time-col", a.cols.ref_time, "time column of the reference file");
  sub->add_option("--params", a.params, "params-out CSV: window boundaries by status");
  sub->add_option("--exclude-first", a.opt.exclude_first_s, "seconds excluded when fitting the offset")->capture_default_str();
  sub->add_flag("--allow-sign-flip", a.opt.allow_sign_flip, "allow the opposite reference sign");
  sub->add_option("--recovery-threshold", a.opt.recovery_threshold_deg, "deg")->capture_default_str();
  sub->add_option("--rms-window", a.opt.moving_window_s, "s")->capture_default_str();
  sub->add_option("--title", a.title, "figure title");
  sub->add_option("-o,--output", a.out, "output file, .svg, .html or .png (PNG: rendered by headless Chromium)");
  sub->add_option("--png", a.png, "also write the figure as a PNG (rendered by headless Chromium)");
}

// Writes the figure to -o and/or --png; at least one of them is required (exit 2 otherwise).
int write_outputs(const std::string& out, const std::string& png, const std::string& title, const std::string& svg,
                  const std::string& caption) {
  for (const std::string* path : {&out, &png}) {
    if (path->empty()) continue;
    if (path == &png && !is_png_path(png)) {
      std::cerr << "jointflow-eval plot: --png " << png << ": the file name must end in .png\n";
      return 2;
    }
    const Status s = write_figure(*path, title, svg, caption);
    if (!s) {
      std::cerr << "jointflow-eval plot: " << s.message() << "\n";
      return 1;
    }
  }
  return 0;
}

int draw_series(SeriesArgs& a, bool slip, double event_s, double before_s, double after_s) {
  if (a.out.empty() && a.png.empty()) {
    std::cerr << "jointflow-eval plot: no output: pass -o FILE (.svg, .html or .png) and/or --png FILE\n";
    return 2;
  }
  if (!a.events.empty() && !parse_number_list(a.events, a.opt.events_s)) {
    std::cerr << "jointflow-eval plot: --events: not a list of seconds\n";
    return 2;
  }
  if (slip) a.opt.events_s.push_back(event_s);
  auto angles = load_angles(a.angles, a.cols);
  if (!angles) {
    std::cerr << "jointflow-eval plot: " << angles.status().message() << "\n";
    return 1;
  }
  const std::string ref_path = a.ref.empty() ? a.angles : a.ref;
  auto ref = load_series(ref_path, a.cols.ref_time_or_time(), a.cols.ref);
  if (!ref) {
    std::cerr << "jointflow-eval plot: " << ref.status().message() << "\n";
    return 1;
  }
  auto rep = eval::evaluate(angles->angle_deg, *ref, a.opt);
  if (!rep) {
    std::cerr << "jointflow-eval plot: " << rep.status().message() << "\n";
    return 1;
  }
  TimelineInput in;
  in.angle_deg = angles->angle_deg;
  in.ref_deg = *ref;
  in.report = &rep.value();
  in.version_change_t_s = angles->version_change_t_s;
  in.recovery_threshold_deg = a.opt.recovery_threshold_deg;
  in.moving_window_s = a.opt.moving_window_s;
  if (!a.params.empty()) {
    auto rows = load_params(a.params);
    if (!rows) {
      std::cerr << "jointflow-eval plot: " << rows.status().message() << "\n";
      return 1;
    }
    in.params = *rows;
  }
  char buf[256];
  std::string caption;
  if (slip) {
    in.x_range = plot::Range{event_s - before_s, event_s + after_s};
    in.focus_event_s = event_s;
    const eval::Recovery* r = nullptr;
    for (const auto& e : rep->recoveries)
      if (e.event_t_s == event_s) r = &e;
    if (r && r->recovered)
      std::snprintf(buf, sizeof buf, "Slip at t = %.2f s: recovered after %.2f s", event_s, r->recovery_s);
    else
      std::snprintf(buf, sizeof buf, "Slip at t = %.2f s: not recovered", event_s);
    in.title = a.title.empty() ? std::string(buf) : a.title;
    std::snprintf(buf, sizeof buf,
                  "Recovery = first time after the event from which the %.3g s moving RMS error stays below %.3g deg.",
                  a.opt.moving_window_s, a.opt.recovery_threshold_deg);
    caption = buf;
  } else {
    std::snprintf(buf, sizeof buf, "Joint angle vs reference: RMSE %.3f deg, r %.4f", rep->fit.rmse_deg, rep->pearson_r);
    in.title = a.title.empty() ? std::string(buf) : a.title;
    std::snprintf(buf, sizeof buf,
                  "%zu samples compared from t = %.2f s; reference sign %+d, offset %.3f deg removed; max |error| %.3f deg.",
                  rep->n_used, rep->t_first_s, rep->fit.sign, rep->fit.offset_deg, rep->max_error.abs_deg);
    caption = std::string(buf) + " Estimate: " + a.angles + "; reference: " + ref_path + ".";
  }
  return write_outputs(a.out, a.png, in.title, timeline_svg(in), caption);
}

}  // namespace

int run_plot(int argc, char** argv) {
  CLI::App app{"jointflow-eval plot: evaluation figures as standalone SVG (or HTML with inline SVG)."};
  app.name("jointflow-eval plot");
  app.require_subcommand(1);

  SeriesArgs tl;
  auto* timeline = app.add_subcommand("timeline", "angle vs reference over time with window boundaries and an error trace (paper Fig. 4)");
  add_series_options(timeline, tl);
  timeline->add_option("--events", tl.events, "event times, s, comma-separated");

  SeriesArgs sl;
  double event_s = 0, before_s = 5, after_s = 15;
  auto* slip = app.add_subcommand("slip", "zoom on a slip event with its recovery time (paper Fig. 8)");
  add_series_options(slip, sl);
  slip->add_option("--event", event_s, "slip time, s")->required();
  slip->add_option("--before", before_s, "seconds shown before the event")->capture_default_str();
  slip->add_option("--after", after_s, "seconds shown after the event")->capture_default_str();

  std::string sweep_csv_path, hm_out, hm_png, hm_title;
  std::vector<std::string> metrics{"cost_j", "cost_o", "r", "rmse"};
  auto* heat = app.add_subcommand("heatmap", "heatmaps of a sweep CSV (paper Figs. 5-7)");
  heat->add_option("SWEEP", sweep_csv_path, "CSV written by 'jointflow-eval sweep --csv'")->required();
  heat->add_option("--metrics", metrics, "panels: cost_j, cost_o, r, rmse")
      ->delimiter(',')
      ->check(CLI::IsMember({"cost_j", "cost_o", "r", "rmse"}))
      ->capture_default_str();
  heat->add_option("--title", hm_title, "figure title");
  heat->add_option("-o,--output", hm_out, "output file, .svg, .html or .png (PNG: rendered by headless Chromium)");
  heat->add_option("--png", hm_png, "also write the figure as a PNG (rendered by headless Chromium)");

  JF_EVAL_PARSE(app, argc, argv);

  if (*timeline) return draw_series(tl, false, 0, 0, 0);
  if (*slip) return draw_series(sl, true, event_s, before_s, after_s);
  if (hm_out.empty() && hm_png.empty()) {
    std::cerr << "jointflow-eval plot: no output: pass -o FILE (.svg, .html or .png) and/or --png FILE\n";
    return 2;
  }
  auto cells = load_sweep_csv(sweep_csv_path);
  if (!cells) {
    std::cerr << "jointflow-eval plot: " << cells.status().message() << "\n";
    return 1;
  }
  // The file name, not the path: a figure is shown to people who do not have the author's disk.
  const std::string title =
      hm_title.empty() ? "Sweep of s_w x order: " + sweep_csv_path.substr(sweep_csv_path.find_last_of('/') + 1)
                       : hm_title;
  return write_outputs(hm_out, hm_png, title, sweep_heatmaps_svg(*cells, metrics, title),
                       "Rows: window size s_w (samples); columns: EKF order. Red outline: best cell.");
}

}  // namespace jointflow::evaltool
