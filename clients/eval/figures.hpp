#pragma once
// The evaluation figures built from eval results: the angle timeline (paper Fig. 4), the zoom on
// a slip event (Fig. 8) and the sweep heatmaps (Figs. 5-7). Each returns a complete <svg> element.
#include <optional>
#include <string>
#include <vector>

#include "eval_inputs.hpp"
#include "jointflow/eval/report.hpp"
#include "svg_plot.hpp"
#include "sweep_table.hpp"

namespace jointflow::evaltool {

struct TimelineInput {
  std::string title;
  eval::Series angle_deg;                 // the whole estimate (s, deg)
  eval::Series ref_deg;                   // the whole reference as read (s, deg)
  const eval::EvalReport* report = nullptr;  // fit, error and moving RMS (required)
  std::vector<ParamsRow> params;          // window boundaries (t_end) with status; may be empty
  std::vector<double> version_change_t_s; // fallback boundaries when params is empty
  double recovery_threshold_deg = 5.0;    // deg, drawn on the error panel
  double moving_window_s = 1.0;           // s, for the legend text
  std::optional<plot::Range> x_range;     // s; set for the slip zoom
  std::optional<double> focus_event_s;    // s; the event of a slip zoom (its recovery is marked)
};

// The estimate moved into the reference's frame by the fitted sign and offset (offset = mean of
// est - sign * ref): sign * (est - offset), deg.
double to_reference_frame(double estimate_deg, int sign, double offset_deg);
// The estimate's legend text, saying in words what was applied, e.g.
// "estimate, shifted by +88.79 deg to the reference's zero".
std::string estimate_label(int sign, double offset_deg);

// Two stacked panels: estimate (moved by the fitted sign and offset into the reference's frame)
// and reference with window boundaries and events; error and moving RMS error below.
std::string timeline_svg(const TimelineInput& in, double width_px = 1150, double height_px = 740);

// Heatmaps of the sweep, one panel per metric: "cost_j", "cost_o", "r", "rmse".
std::string sweep_heatmaps_svg(const std::vector<SweepCell>& cells, const std::vector<std::string>& metrics,
                               const std::string& title, double width_px = 1150);

// Writes `svg` to `path`: as is for *.svg, wrapped in a standalone HTML page for *.html / *.htm,
// rendered to a PNG of the figure's size by headless Chromium for *.png (png_render.hpp).
Status write_figure(const std::string& path, const std::string& title, const std::string& svg,
                    const std::string& caption);

}  // namespace jointflow::evaltool
