// `jointflow-eval sweep INPUT.csv --windows ... --orders ...`: runs the core pipeline over one
// recording for every (s_w, order) cell and reports the j cost, the o cost and the agreement with
// the recording's ref_deg (the paper's Figs. 5-7).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "eval_inputs.hpp"
#include "figures.hpp"
#include "json_writer.hpp"
#include "jointflow/eval/report.hpp"
#include "jointflow/io/interchange_csv.hpp"
#include "jointflow/pipeline.hpp"
#include "sweep_table.hpp"

namespace jointflow::evaltool {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

SweepCell run_cell(const io::InterchangeRecording& rec, int window, int order, const eval::EvalOptions& opt) {
  SweepCell c;
  c.window = window;
  c.order = order;
  PipelineParams p;
  p.fitter.window = window;
  p.fitter.order = order;
  // The fusion keeps history for slip re-anchoring; it must cover a window.
  p.fusion.history = std::max(2048, 2 * window + 64);
  const auto t0 = std::chrono::steady_clock::now();
  const PipelineRun run = run_pipeline(p, rec.samples);
  c.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Costs: mean over scheduled windows that had parameters (the cost of the parameters in use).
  double sj = 0, so = 0;
  std::size_t nj = 0, no = 0;
  for (const auto& u : run.updates) {
    if (u.kind != BoundaryKind::Window) continue;
    ++c.windows;
    if (u.status == FitStatus::Fitted || u.status == FitStatus::SlipRefit) ++c.fitted;
    if (!u.has_params) continue;
    if (std::isfinite(u.cost_j)) {
      sj += u.cost_j;
      ++nj;
    }
    if (std::isfinite(u.cost_o)) {
      so += u.cost_o;
      ++no;
    }
  }
  c.cost_j_rad_s = nj ? sj / static_cast<double>(nj) : std::nan("");
  c.cost_o_m_s2 = no ? so / static_cast<double>(no) : std::nan("");
  eval::Series est, ref;
  for (const auto& a : run.angles) {
    est.t.push_back(a.t);
    est.v.push_back(a.angle * kRadToDeg);
  }
  for (std::size_t k = 0; k < rec.samples.size(); ++k) {
    ref.t.push_back(rec.samples[k].t);
    ref.v.push_back(k < rec.ref_deg.size() ? rec.ref_deg[k] : std::nan(""));
  }
  auto rep = eval::evaluate(est, ref, opt);
  if (!rep) {
    c.error = rep.status().message();
    c.pearson_r = c.rmse_deg = c.offset_deg = std::nan("");
    return c;
  }
  c.pearson_r = rep->pearson_r;
  c.rmse_deg = rep->fit.rmse_deg;
  c.offset_deg = rep->fit.offset_deg;
  c.sign = rep->fit.sign;
  return c;
}

void print_human(const std::string& input, const std::vector<SweepCell>& cells, const eval::EvalOptions& opt) {
  std::printf("jointflow-eval sweep: %s (first %.3g s excluded%s)\n", input.c_str(), opt.exclude_first_s,
              opt.allow_sign_flip ? ", either reference sign" : "");
  std::printf("  %7s %5s  %14s  %14s  %9s  %10s  %11s  %8s\n", "s_w", "order", "cost_j (rad/s)", "cost_o (m/s^2)",
              "r", "RMSE (deg)", "fitted/win", "time (s)");
  for (const auto& c : cells) {
    std::printf("  %7d %5d  %14.5f  %14.5f  %9.5f  %10.4f  %5zu/%-5zu  %8.3f%s%s\n", c.window, c.order, c.cost_j_rad_s,
                c.cost_o_m_s2, c.pearson_r, c.rmse_deg, c.fitted, c.windows, c.runtime_s, c.error.empty() ? "" : "  ",
                c.error.c_str());
  }
}

std::string to_json(const std::string& input, const std::vector<SweepCell>& cells, const eval::EvalOptions& opt) {
  JsonWriter j;
  j.begin_object();
  j.kv("input", input).kv("exclude_first_s", opt.exclude_first_s).kv("allow_sign_flip", opt.allow_sign_flip);
  j.key("cells").begin_array();
  for (const auto& c : cells) {
    j.begin_object();
    j.kv("window", c.window).kv("order", c.order).kv("cost_j_rad_s", c.cost_j_rad_s).kv("cost_o_m_s2", c.cost_o_m_s2);
    j.kv("pearson_r", c.pearson_r).kv("rmse_deg", c.rmse_deg).kv("offset_deg", c.offset_deg).kv("sign", c.sign);
    j.kv("windows", c.windows).kv("fitted", c.fitted).kv("runtime_s", c.runtime_s);
    if (c.error.empty()) j.key("error").null(); else j.kv("error", c.error);
    j.end_object();
  }
  j.end_array().end_object();
  return j.str();
}

}  // namespace

int run_sweep(int argc, char** argv) {
  CLI::App app{"jointflow-eval sweep: run the pipeline for every s_w x order cell of one recording and report "
               "the j cost, the o cost and the correlation / RMSE against its ref_deg (paper Figs. 5-7)."};
  app.name("jointflow-eval sweep");
  std::string input, csv_out, plot_out, title_opt;
  std::vector<int> windows{100, 200, 500, 1000}, orders{1, 2, 6};
  eval::EvalOptions opt;
  bool json = false;
  app.add_option("INPUT", input, "interchange CSV with ref_deg")->required();
  app.add_option("--windows", windows, "window sizes s_w, samples")->delimiter(',')->capture_default_str();
  app.add_option("--orders", orders, "EKF orders (iterations per window)")->delimiter(',')->capture_default_str();
  app.add_option("--exclude-first", opt.exclude_first_s, "seconds excluded from the start")->capture_default_str();
  app.add_flag("--allow-sign-flip", opt.allow_sign_flip, "also try the opposite reference sign; keep the better");
  app.add_option("--csv", csv_out, "also write the cells as CSV to this file");
  app.add_option("--plot", plot_out, "also write the heatmaps to this .svg, .html or .png file (PNG: headless Chromium)");
  app.add_option("--title", title_opt,
                 "title of the --plot figure (default: \"Sweep of s_w x order: \" and INPUT's file name)");
  app.add_flag("--json", json, "print JSON instead of text");
  JF_EVAL_PARSE(app, argc, argv);

  auto rec = io::read_interchange_csv(input);
  if (!rec) {
    std::cerr << "jointflow-eval sweep: " << rec.status().message() << "\n";
    return 1;
  }
  if (!rec->has_ref) {
    std::cerr << "jointflow-eval sweep: " << input << ": no ref_deg column to compare with\n";
    return 1;
  }
  std::vector<SweepCell> cells;
  for (int w : windows)
    for (int o : orders) {
      if (w < 1 || o < 1) {
        std::cerr << "jointflow-eval sweep: windows and orders must be >= 1\n";
        return 2;
      }
      cells.push_back(run_cell(*rec, w, o, opt));
    }
  if (json)
    std::cout << to_json(input, cells, opt) << "\n";
  else
    print_human(input, cells, opt);
  if (!csv_out.empty() && !plot::write_text_file(csv_out, sweep_csv(cells))) {
    std::cerr << "jointflow-eval sweep: " << csv_out << ": cannot write\n";
    return 1;
  }
  if (!plot_out.empty()) {
    // The file name, not the path: a figure is shown to people who do not have the author's disk.
    const std::string title =
        !title_opt.empty() ? title_opt : "Sweep of s_w x order: " + input.substr(input.find_last_of('/') + 1);
    const Status s = write_figure(plot_out, title, sweep_heatmaps_svg(cells, {"cost_j", "cost_o", "r", "rmse"}, title),
                                  "Each cell is one pipeline run over the whole recording. Red outline: best cell.");
    if (!s) {
      std::cerr << "jointflow-eval sweep: " << s.message() << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace jointflow::evaltool
