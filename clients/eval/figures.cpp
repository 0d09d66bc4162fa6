// Evaluation figures (see figures.hpp).
#include "figures.hpp"

#include "png_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

namespace jointflow::evaltool {
namespace {

const char* kEstColor = "#1f77b4";   // estimate
const char* kRefColor = "#ff7f0e";   // reference
const char* kErrColor = "#7f7f7f";   // error trace
const char* kRmsColor = "#d62728";   // moving RMS
const char* kEventColor = "#d62728";
const char* kRecoveryColor = "#2ca02c";

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

// Window boundaries as vertical markers, coloured by the status of the update at that boundary.
void add_boundaries(const TimelineInput& in, plot::Axes& a) {
  bool any_fit = false, any_held = false, any_slip = false;
  std::vector<const ParamsRow*> rows;
  // Slip-check boundaries (kind "check") only matter when they carried a slip refit.
  for (const auto& r : in.params)
    if (r.kind != "check" || contains(r.status, "slip")) rows.push_back(&r);
  // Hundreds of check boundaries would hide the data: then keep only parameter changes.
  if (rows.size() > 150) {
    std::vector<const ParamsRow*> kept;
    double last = std::nan("");
    for (const auto* r : rows)
      if (!(r->version == last) || contains(r->status, "slip")) {
        kept.push_back(r);
        last = r->version;
      }
    rows.swap(kept);
  }
  for (const auto* r : rows) {
    plot::VMarker m;
    m.x = r->t_end_s;
    if (contains(r->status, "slip")) {
      m.color = "#9467bd";
      m.width = 1.5;
      any_slip = true;
    } else if (contains(r->status, "held") || contains(r->status, "init")) {
      m.color = "#bcbd22";
      m.dash = "3,3";
      any_held = true;
    } else {
      m.color = "#aaaaaa";
      any_fit = true;
    }
    a.vmarkers.push_back(m);
  }
  if (rows.empty()) {
    for (double t : in.version_change_t_s) {
      plot::VMarker m;
      m.x = t;
      m.color = "#aaaaaa";
      a.vmarkers.push_back(m);
      any_fit = true;
    }
  }
  if (any_fit) a.extra_legend.push_back({rows.empty() ? "new parameters adopted" : "window boundary (fitted)", "#aaaaaa", "", 1.0});
  if (any_held) a.extra_legend.push_back({"window boundary (held)", "#bcbd22", "3,3", 1.0});
  if (any_slip) a.extra_legend.push_back({"slip refit", "#9467bd", "", 1.5});
}

void add_events(const TimelineInput& in, plot::Axes& a, bool with_labels) {
  const auto& recs = in.report->recoveries;
  for (const auto& r : recs) {
    plot::VMarker m;
    m.x = r.event_t_s;
    m.color = kEventColor;
    m.width = 2;
    m.dash = "8,4";
    if (with_labels) m.label = "event " + fmt("%.2f s", r.event_t_s);
    a.vmarkers.push_back(m);
    if (r.recovered && (!in.focus_event_s || *in.focus_event_s == r.event_t_s)) {
      plot::VMarker rec;
      rec.x = r.recovered_t_s;
      rec.color = kRecoveryColor;
      rec.width = 2;
      if (with_labels) rec.label = "recovered +" + fmt("%.2f s", r.recovery_s);
      a.vmarkers.push_back(rec);
    }
  }
  if (!recs.empty()) {
    a.extra_legend.push_back({"event", kEventColor, "8,4", 2});
    if (std::any_of(recs.begin(), recs.end(), [](const eval::Recovery& r) { return r.recovered; }))
      a.extra_legend.push_back({"recovered", kRecoveryColor, "", 2});
  }
}

}  // namespace

double to_reference_frame(double estimate_deg, int sign, double offset_deg) {
  return sign < 0 ? -(estimate_deg - offset_deg) : estimate_deg - offset_deg;
}

std::string estimate_label(int sign, double offset_deg) {
  // est' = sign * (est - offset) = sign * est - sign * offset: the shift applied after the flip.
  const double shift = sign < 0 ? offset_deg : -offset_deg;
  return std::string(sign < 0 ? "estimate, sign flipped and shifted by " : "estimate, shifted by ") +
         fmt("%+.2f deg to the reference's zero", shift == 0 ? 0.0 : shift);
}

std::string timeline_svg(const TimelineInput& in, double width_px, double height_px) {
  const eval::EvalReport& rep = *in.report;
  plot::SvgDocument doc(width_px, height_px, in.title);
  const double split = height_px * 0.6;

  plot::Axes top;
  top.title = in.title;
  top.x_label = "time (s)";
  top.y_label = "joint angle (deg)";
  top.x_range = in.x_range;
  // The estimate in the reference's frame: sign * (est - offset), the offset the RMSE removes.
  // Not the other way round: the reference is the one with a physical zero, and moving it onto an
  // uncalibrated estimate drew a knee at 150-220 deg (issue 11).
  plot::Line est{estimate_label(rep.fit.sign, rep.fit.offset_deg), in.angle_deg.t, in.angle_deg.v, kEstColor, 1.6, ""};
  for (double& v : est.y) v = to_reference_frame(v, rep.fit.sign, rep.fit.offset_deg);
  plot::Line ref{"reference", in.ref_deg.t, in.ref_deg.v, kRefColor, 1.4, "6,3"};
  top.lines = {ref, est};
  add_boundaries(in, top);
  add_events(in, top, true);
  doc.draw_axes(top, {0, 0, width_px, split});

  plot::Axes bottom;
  bottom.x_label = "time (s)";
  bottom.y_label = "error (deg)";
  bottom.x_range = in.x_range ? in.x_range : std::optional<plot::Range>(plot::Range{
      in.angle_deg.t.empty() ? 0.0 : in.angle_deg.t.front(), in.angle_deg.t.empty() ? 1.0 : in.angle_deg.t.back()});
  // The error as drawn above: shifted estimate - reference = sign * (est - offset - sign * ref).
  plot::Line err{"error = shifted estimate - reference", rep.pair.t, rep.error_deg, kErrColor, 1.0, ""};
  for (double& v : err.y) v *= rep.fit.sign;
  bottom.lines.push_back(err);
  bottom.lines.push_back({fmt("moving RMS error (%.3g s)", in.moving_window_s), rep.pair.t, rep.moving_rms_deg, kRmsColor, 1.8, ""});
  if (!rep.recoveries.empty()) {
    plot::HMarker th;
    th.y = in.recovery_threshold_deg;
    th.color = kRecoveryColor;
    th.dash = "4,3";
    th.label = fmt("recovery threshold %.3g deg", in.recovery_threshold_deg);
    bottom.hmarkers.push_back(th);
  }
  plot::HMarker zero;
  zero.y = 0;
  zero.color = "#444";
  bottom.hmarkers.push_back(zero);
  add_events(in, bottom, false);
  doc.draw_axes(bottom, {0, split, width_px, height_px - split});
  return doc.str();
}

std::string sweep_heatmaps_svg(const std::vector<SweepCell>& cells, const std::vector<std::string>& metrics,
                               const std::string& title, double width_px) {
  std::set<int> windows, orders;
  for (const auto& c : cells) {
    windows.insert(c.window);
    orders.insert(c.order);
  }
  std::map<std::pair<int, int>, const SweepCell*> at;
  for (const auto& c : cells) at[{c.window, c.order}] = &c;
  const std::size_t n = metrics.size();
  const std::size_t cols = n > 1 ? 2 : 1;
  const std::size_t rows_of_panels = (n + cols - 1) / cols;
  const double panel_w = width_px / static_cast<double>(cols), panel_h = 360;
  const double head = 40;
  plot::SvgDocument doc(width_px, head + panel_h * static_cast<double>(rows_of_panels), title);
  doc.text(width_px / 2, 26, title, 17, "middle", "bold");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& m = metrics[i];
    plot::Heatmap hm;
    hm.x_label = "order (EKF iterations per window)";
    hm.y_label = "window s_w (samples)";
    for (int o : orders) hm.x_categories.push_back(std::to_string(o));
    for (int w : windows) hm.y_categories.push_back(std::to_string(w));
    if (m == "cost_j") {
      hm.title = "j cost: mean RMS e_j (rad/s)";
      hm.colorbar_label = "cost_j (rad/s)";
    } else if (m == "cost_o") {
      hm.title = "o cost: mean RMS e_o (m/s^2)";
      hm.colorbar_label = "cost_o (m/s^2)";
    } else if (m == "r") {
      hm.title = "Pearson r against the reference";
      hm.colorbar_label = "r (-)";
      hm.higher_is_better = true;
      hm.value_digits = 5;  // r is usually 0.99x: 4 digits would hide the differences
    } else {
      hm.title = "RMSE against the reference, offset removed (deg)";
      hm.colorbar_label = "RMSE (deg)";
    }
    for (int w : windows) {
      std::vector<double> row;
      for (int o : orders) {
        auto it = at.find({w, o});
        double v = std::nan("");
        if (it != at.end() && it->second->error.empty()) {
          const SweepCell& c = *it->second;
          v = m == "cost_j" ? c.cost_j_rad_s : m == "cost_o" ? c.cost_o_m_s2 : m == "r" ? c.pearson_r : c.rmse_deg;
        }
        row.push_back(v);
      }
      hm.values.push_back(row);
    }
    const double x = panel_w * static_cast<double>(i % cols), y = head + panel_h * static_cast<double>(i / cols);
    doc.draw_heatmap(hm, {x + 4, y, panel_w - 8, panel_h - 8});
  }
  return doc.str();
}

Status write_figure(const std::string& path, const std::string& title, const std::string& svg,
                    const std::string& caption) {
  if (is_png_path(path)) {
    // The size is the figure's own (the <svg> element's width and height, px).
    auto dim = [&](const char* name) {
      const std::string key = std::string(" ") + name + "=\"";
      const auto k = svg.find(key);
      return k == std::string::npos ? 0.0 : std::strtod(svg.c_str() + k + key.size(), nullptr);
    };
    return render_png(svg, dim("width"), dim("height"), path);
  }
  const bool html = path.size() > 5 && (path.rfind(".html") == path.size() - 5 || path.rfind(".htm") == path.size() - 4);
  const std::string content = html ? plot::html_page(title, {svg}, caption) : svg;
  if (!plot::write_text_file(path, content)) return Status::io(path + ": cannot write");
  return Status::ok();
}

}  // namespace jointflow::evaltool
