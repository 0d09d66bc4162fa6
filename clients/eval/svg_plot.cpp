// SVG writer for the evaluation plots (see svg_plot.hpp). Hand-written, no dependencies.
#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace jointflow::plot {
namespace {

// Fixed number formatting for coordinates: 2 decimals is sub-pixel and keeps files small.
std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string dash_attr(const std::string& dash) {
  return dash.empty() ? std::string() : " stroke-dasharray=\"" + dash + "\"";
}

// Maps data to pixels inside one plot rectangle (y grows downwards on screen).
struct Mapper {
  Range xr, yr;
  Rect r;
  double x(double v) const { return r.x + (v - xr.lo) / (xr.hi - xr.lo) * r.w; }
  double y(double v) const { return r.y + r.h - (v - yr.lo) / (yr.hi - yr.lo) * r.h; }
};

// Widens a degenerate range so that it can be mapped.
Range widen(Range r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return {0, 1};
  if (r.hi - r.lo <= 0) {
    const double d = std::max(1e-9, std::fabs(r.lo) * 0.05 + 0.5);
    return {r.lo - d, r.hi + d};
  }
  return r;
}

// Polyline path data with NaN breaks and min/max decimation per pixel column, so long
// recordings stay a few thousand points while keeping every peak visible.
std::string path_data(const Line& l, const Mapper& m) {
  std::ostringstream d;
  const std::size_t n = std::min(l.x.size(), l.y.size());
  bool pen_down = false;
  const bool decimate = n > static_cast<std::size_t>(m.r.w * 3);
  long column = std::numeric_limits<long>::min();
  double cmin = 0, cmax = 0, cfirst = 0, clast = 0, cx = 0;
  bool have_col = false;
  auto emit = [&](double X, double Y) {
    d << (pen_down ? 'L' : 'M') << px(X) << ',' << px(Y) << ' ';
    pen_down = true;
  };
  auto flush_col = [&]() {
    if (!have_col) return;
    emit(cx, cfirst);
    if (cmin != cfirst && cmin != clast) emit(cx, cmin);
    if (cmax != cfirst && cmax != clast) emit(cx, cmax);
    if (clast != cfirst) emit(cx, clast);
    have_col = false;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const double xv = l.x[k], yv = l.y[k];
    if (!std::isfinite(xv) || !std::isfinite(yv)) {
      flush_col();
      pen_down = false;
      continue;
    }
    const double X = m.x(xv), Y = m.y(yv);
    if (!decimate) {
      emit(X, Y);
      continue;
    }
    const long col = static_cast<long>(std::floor(X));
    if (!have_col || col != column) {
      flush_col();
      column = col;
      cx = X;
      cmin = cmax = cfirst = clast = Y;
      have_col = true;
    } else {
      cmin = std::min(cmin, Y);
      cmax = std::max(cmax, Y);
      clast = Y;
    }
  }
  flush_col();
  return d.str();
}

struct Rgb {
  double r, g, b;  // 0..255
};

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || target < 1) return out;
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + step * 1e-9; v += step) {
    out.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
    if (out.size() > 1000) break;
  }
  return out;
}

std::string format_tick(double v, double step) {
  int decimals = 0;
  if (step > 0 && std::isfinite(step)) {
    decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    decimals = std::min(decimals, 10);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.rfind("-0", 0) == 0 && std::strtod(s.c_str(), nullptr) == 0.0) s = s.substr(1);
  return s;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string colormap(double t) {
  // Own anchor colours: dark blue, blue, teal, green, yellow (perceptually rising lightness).
  static const Rgb anchors[] = {{37, 23, 94}, {44, 94, 168}, {31, 150, 150}, {96, 190, 90}, {250, 228, 60}};
  constexpr int n = 5;
  if (!std::isfinite(t)) return "#cccccc";
  t = std::clamp(t, 0.0, 1.0);
  const double pos = t * (n - 1);
  const int i = std::min(n - 2, static_cast<int>(pos));
  const double f = pos - i;
  const Rgb a = anchors[i], b = anchors[i + 1];
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(a.r + f * (b.r - a.r))),
                static_cast<int>(std::lround(a.g + f * (b.g - a.g))),
                static_cast<int>(std::lround(a.b + f * (b.b - a.b))));
  return buf;
}

SvgDocument::SvgDocument(double width_px, double height_px, std::string title)
    : w_(width_px), h_(height_px), title_(std::move(title)) {}

void SvgDocument::text(double x, double y, const std::string& s, double size_px,
                       const std::string& anchor, const std::string& weight) {
  body_ += "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" font-size=\"" + px(size_px) +
           "\" text-anchor=\"" + anchor + "\" font-weight=\"" + weight + "\">" + xml_escape(s) +
           "</text>\n";
}

LegendLayout layout_legend(const std::vector<LegendEntry>& entries, double x, double y, double max_w) {
  LegendLayout L;
  L.box = {x, y, 0, 0};
  if (entries.empty()) return L;
  double cx = x + kLegendPad, row_w = 0, widest = 0;
  int row = 0;
  for (const auto& e : entries) {
    const double w = kLegendSample + 6 + kLegendCharPx * static_cast<double>(e.label.size());
    // Wrap when this entry would run past the right end (but never leave a row empty).
    if (cx > x + kLegendPad && cx + w + kLegendPad > x + max_w) {
      widest = std::max(widest, row_w);
      ++row;
      cx = x + kLegendPad;
    }
    L.entry_x.push_back(cx);
    L.entry_row.push_back(row);
    cx += w + kLegendGap;
    row_w = cx - kLegendGap + kLegendPad - x;
  }
  widest = std::max(widest, row_w);
  L.rows = row + 1;
  L.box.w = std::min(max_w, widest);
  L.box.h = kLegendPad * 2 + kLegendRow * static_cast<double>(L.rows);
  return L;
}

void SvgDocument::legend(const std::vector<LegendEntry>& entries, const LegendLayout& L) {
  if (entries.empty()) return;
  body_ += "<g class=\"legend\"><rect x=\"" + px(L.box.x) + "\" y=\"" + px(L.box.y) + "\" width=\"" +
           px(L.box.w) + "\" height=\"" + px(L.box.h) + "\" fill=\"white\" stroke=\"#bbb\"/>\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double x = L.entry_x[i];
    const double y = L.box.y + kLegendPad + kLegendRow * (static_cast<double>(L.entry_row[i]) + 0.5);
    body_ += "<line x1=\"" + px(x) + "\" y1=\"" + px(y) + "\" x2=\"" + px(x + kLegendSample) + "\" y2=\"" +
             px(y) + "\" stroke=\"" + e.color + "\" stroke-width=\"" + px(std::max(e.width, 1.5)) + "\"" +
             dash_attr(e.dash) + "/>\n";
    text(x + kLegendSample + 6, y + 4, e.label, 11);
  }
  body_ += "</g>\n";
}

void SvgDocument::draw_axes(const Axes& a, const Rect& area) {
  // Margins for tick labels (left, bottom), axis labels and the title. The legend goes between
  // the title and the plot, outside the plot rectangle, so it can never cover data (issue 11:
  // a legend in the top-right corner hid the estimate at 37-40 s and the RMS error at 42-47 s).
  std::vector<LegendEntry> entries;
  if (a.legend) {
    for (const auto& l : a.lines)
      if (!l.label.empty()) entries.push_back({l.label, l.color, l.dash, l.width});
    entries.insert(entries.end(), a.extra_legend.begin(), a.extra_legend.end());
  }
  const double left = 72, right = 18, top = a.title.empty() ? 8 : 28;
  const LegendLayout lay = layout_legend(entries, area.x + left, area.y + top, area.w - left - right);
  const double legend_h = entries.empty() ? 4 : lay.box.h + 6;
  const Rect plot{area.x + left, area.y + top + legend_h, area.w - left - right, area.h - top - legend_h - 48};
  // Data extent.
  Range xr{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& l : a.lines)
    for (double v : l.x)
      if (std::isfinite(v)) xr = {std::min(xr.lo, v), std::max(xr.hi, v)};
  if (a.x_range) xr = *a.x_range;
  xr = widen(xr);
  Range yr{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& l : a.lines) {
    const std::size_t n = std::min(l.x.size(), l.y.size());
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(l.y[k]) && l.x[k] >= xr.lo && l.x[k] <= xr.hi)
        yr = {std::min(yr.lo, l.y[k]), std::max(yr.hi, l.y[k])};
  }
  if (a.y_range) {
    yr = *a.y_range;
  } else if (std::isfinite(yr.lo)) {
    const double pad = 0.05 * (yr.hi - yr.lo);
    yr = {yr.lo - pad, yr.hi + pad};
  }
  yr = widen(yr);
  const Mapper m{xr, yr, plot};

  body_ += "<g class=\"axes\">\n";
  body_ += "<rect x=\"" + px(plot.x) + "\" y=\"" + px(plot.y) + "\" width=\"" + px(plot.w) +
           "\" height=\"" + px(plot.h) + "\" fill=\"#fcfcfc\" stroke=\"none\"/>\n";
  // Grid and tick labels.
  const auto xt = nice_ticks(xr.lo, xr.hi, std::max(2, static_cast<int>(plot.w / 90)));
  const auto yt = nice_ticks(yr.lo, yr.hi, std::max(2, static_cast<int>(plot.h / 45)));
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double v : xt) {
    const double X = m.x(v);
    body_ += "<line x1=\"" + px(X) + "\" y1=\"" + px(plot.y) + "\" x2=\"" + px(X) + "\" y2=\"" +
             px(plot.y + plot.h + 4) + "\" stroke=\"#e3e3e3\"/>\n";
    text(X, plot.y + plot.h + 17, format_tick(v, xstep), 11, "middle");
  }
  for (double v : yt) {
    const double Y = m.y(v);
    body_ += "<line x1=\"" + px(plot.x - 4) + "\" y1=\"" + px(Y) + "\" x2=\"" + px(plot.x + plot.w) +
             "\" y2=\"" + px(Y) + "\" stroke=\"#e3e3e3\"/>\n";
    text(plot.x - 7, Y + 4, format_tick(v, ystep), 11, "end");
  }
  // Everything data-dependent is clipped to the plot rectangle.
  const std::string clip = "clip" + std::to_string(++clip_id_);
  body_ += "<clipPath id=\"" + clip + "\"><rect x=\"" + px(plot.x) + "\" y=\"" + px(plot.y) +
           "\" width=\"" + px(plot.w) + "\" height=\"" + px(plot.h) + "\"/></clipPath>\n";
  body_ += "<g clip-path=\"url(#" + clip + ")\">\n";
  for (const auto& v : a.vmarkers) {
    if (!(v.x >= xr.lo && v.x <= xr.hi)) continue;
    const double X = m.x(v.x);
    body_ += "<line x1=\"" + px(X) + "\" y1=\"" + px(plot.y) + "\" x2=\"" + px(X) + "\" y2=\"" +
             px(plot.y + plot.h) + "\" stroke=\"" + v.color + "\" stroke-width=\"" + px(v.width) +
             "\" stroke-opacity=\"" + px(v.opacity) + "\"" + dash_attr(v.dash) + "/>\n";
  }
  for (const auto& hmk : a.hmarkers) {
    if (!(hmk.y >= yr.lo && hmk.y <= yr.hi)) continue;
    const double Y = m.y(hmk.y);
    body_ += "<line x1=\"" + px(plot.x) + "\" y1=\"" + px(Y) + "\" x2=\"" + px(plot.x + plot.w) +
             "\" y2=\"" + px(Y) + "\" stroke=\"" + hmk.color + "\" stroke-width=\"" + px(hmk.width) + "\"" +
             dash_attr(hmk.dash) + "/>\n";
  }
  for (const auto& l : a.lines) {
    body_ += "<path class=\"series\" d=\"" + path_data(l, m) + "\" fill=\"none\" stroke=\"" + l.color +
             "\" stroke-width=\"" + px(l.width) + "\" stroke-linejoin=\"round\"" + dash_attr(l.dash) +
             "><title>" + xml_escape(l.label) + "</title></path>\n";
  }
  body_ += "</g>\n";
  // Marker labels outside the clip so they are never cut.
  // Labels of nearby markers would overprint: a label that would start left of the previous
  // label's end (estimated at 5.6 px per character of 10 px text) goes one row lower.
  std::vector<double> row_end;  // px, right end of the last label in each row
  for (const auto& v : a.vmarkers) {
    if (v.label.empty() || !(v.x >= xr.lo && v.x <= xr.hi)) continue;
    const double X = m.x(v.x) + 3, W = 5.6 * static_cast<double>(v.label.size());
    std::size_t row = 0;
    while (row < row_end.size() && X < row_end[row] + 4) ++row;
    if (row == row_end.size()) row_end.push_back(0);
    row_end[row] = X + W;
    text(X, plot.y + 11 + 12 * static_cast<double>(row), v.label, 10, "start");
  }
  for (const auto& hmk : a.hmarkers) {
    if (hmk.label.empty() || !(hmk.y >= yr.lo && hmk.y <= yr.hi)) continue;
    text(plot.x + 4, m.y(hmk.y) - 3, hmk.label, 10, "start");
  }
  // Frame, axis labels, title.
  body_ += "<rect x=\"" + px(plot.x) + "\" y=\"" + px(plot.y) + "\" width=\"" + px(plot.w) +
           "\" height=\"" + px(plot.h) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  text(plot.x + plot.w / 2, plot.y + plot.h + 38, a.x_label, 13, "middle");
  const double ylx = area.x + 16, yly = plot.y + plot.h / 2;
  body_ += "<text x=\"" + px(ylx) + "\" y=\"" + px(yly) + "\" font-size=\"13\" text-anchor=\"middle\" " +
           "transform=\"rotate(-90 " + px(ylx) + " " + px(yly) + ")\">" + xml_escape(a.y_label) + "</text>\n";
  if (!a.title.empty()) text(plot.x + plot.w / 2, area.y + 19, a.title, 15, "middle", "bold");
  legend(entries, lay);
  body_ += "</g>\n";
}

void SvgDocument::draw_heatmap(const Heatmap& hm, const Rect& area) {
  const std::size_t rows = hm.y_categories.size(), cols = hm.x_categories.size();
  const double cb_w = 16, cb_gap = 18, cb_labels = 64;
  const Rect plot{area.x + 88, area.y + 34, area.w - 88 - cb_gap - cb_w - cb_labels, area.h - 34 - 52};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::size_t best_r = rows, best_c = cols;
  for (std::size_t r = 0; r < rows && r < hm.values.size(); ++r)
    for (std::size_t c = 0; c < cols && c < hm.values[r].size(); ++c) {
      const double v = hm.values[r][c];
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      const bool better = best_r == rows || (hm.higher_is_better ? v > hm.values[best_r][best_c]
                                                                  : v < hm.values[best_r][best_c]);
      if (better) {
        best_r = r;
        best_c = c;
      }
    }
  const Range vr = widen({lo, hi});
  // t = 1 is the bright (best) end.
  auto tval = [&](double v) {
    const double t = (v - vr.lo) / (vr.hi - vr.lo);
    return hm.higher_is_better ? t : 1.0 - t;
  };
  body_ += "<g class=\"heatmap\">\n";
  const double cw = cols ? plot.w / static_cast<double>(cols) : plot.w;
  const double ch = rows ? plot.h / static_cast<double>(rows) : plot.h;
  char buf[64];
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double v = (r < hm.values.size() && c < hm.values[r].size()) ? hm.values[r][c]
                                                                         : std::numeric_limits<double>::quiet_NaN();
      const double X = plot.x + cw * static_cast<double>(c), Y = plot.y + ch * static_cast<double>(r);
      const std::string fill = std::isfinite(v) ? colormap(tval(v)) : "#d9d9d9";
      body_ += "<rect x=\"" + px(X) + "\" y=\"" + px(Y) + "\" width=\"" + px(cw) + "\" height=\"" + px(ch) +
               "\" fill=\"" + fill + "\" stroke=\"white\"><title>" +
               xml_escape(hm.y_categories[r] + " x " + hm.x_categories[c]) + "</title></rect>\n";
      if (std::isfinite(v)) {
        std::snprintf(buf, sizeof buf, "%.*g", hm.value_digits, v);
        // Dark text on the bright half of the map, white on the dark half.
        const std::string col = tval(v) > 0.6 ? "#111" : "#fff";
        body_ += "<text x=\"" + px(X + cw / 2) + "\" y=\"" + px(Y + ch / 2 + 4) +
                 "\" font-size=\"12\" text-anchor=\"middle\" fill=\"" + col + "\">" + buf + "</text>\n";
      } else {
        text(X + cw / 2, Y + ch / 2 + 4, "n/a", 11, "middle");
      }
    }
  }
  if (hm.mark_best && best_r < rows) {
    body_ += "<rect x=\"" + px(plot.x + cw * static_cast<double>(best_c) + 1.5) + "\" y=\"" +
             px(plot.y + ch * static_cast<double>(best_r) + 1.5) + "\" width=\"" + px(cw - 3) +
             "\" height=\"" + px(ch - 3) + "\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"3\"/>\n";
  }
  // Category labels.
  for (std::size_t c = 0; c < cols; ++c)
    text(plot.x + cw * (static_cast<double>(c) + 0.5), plot.y + plot.h + 17, hm.x_categories[c], 11, "middle");
  for (std::size_t r = 0; r < rows; ++r)
    text(plot.x - 7, plot.y + ch * (static_cast<double>(r) + 0.5) + 4, hm.y_categories[r], 11, "end");
  text(plot.x + plot.w / 2, plot.y + plot.h + 38, hm.x_label, 13, "middle");
  const double ylx = area.x + 16, yly = plot.y + plot.h / 2;
  body_ += "<text x=\"" + px(ylx) + "\" y=\"" + px(yly) + "\" font-size=\"13\" text-anchor=\"middle\" " +
           "transform=\"rotate(-90 " + px(ylx) + " " + px(yly) + ")\">" + xml_escape(hm.y_label) + "</text>\n";
  if (!hm.title.empty()) text(plot.x + plot.w / 2, area.y + 20, hm.title, 15, "middle", "bold");
  // Colour bar: a stack of thin bands from vr.lo (bottom) to vr.hi (top), with ticks.
  const Rect cb{plot.x + plot.w + cb_gap, plot.y, cb_w, plot.h};
  const int bands = 64;
  for (int i = 0; i < bands; ++i) {
    const double v = vr.lo + (vr.hi - vr.lo) * (i + 0.5) / bands;
    const double y1 = cb.y + cb.h - cb.h * (i + 1) / bands;
    body_ += "<rect x=\"" + px(cb.x) + "\" y=\"" + px(y1) + "\" width=\"" + px(cb.w) + "\" height=\"" +
             px(cb.h / bands + 0.6) + "\" fill=\"" + colormap(tval(v)) + "\" stroke=\"none\"/>\n";
  }
  body_ += "<rect x=\"" + px(cb.x) + "\" y=\"" + px(cb.y) + "\" width=\"" + px(cb.w) + "\" height=\"" +
           px(cb.h) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  const auto ticks = nice_ticks(vr.lo, vr.hi, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : (vr.hi - vr.lo);
  for (double v : ticks) {
    const double Y = cb.y + cb.h - (v - vr.lo) / (vr.hi - vr.lo) * cb.h;
    body_ += "<line x1=\"" + px(cb.x + cb.w) + "\" y1=\"" + px(Y) + "\" x2=\"" + px(cb.x + cb.w + 4) +
             "\" y2=\"" + px(Y) + "\" stroke=\"#333\"/>\n";
    text(cb.x + cb.w + 6, Y + 4, format_tick(v, step / 10.0 < 1e-12 ? 1 : step), 10);
  }
  const double clx = cb.x + cb.w + cb_labels - 6, cly = cb.y + cb.h / 2;
  body_ += "<text x=\"" + px(clx) + "\" y=\"" + px(cly) + "\" font-size=\"12\" text-anchor=\"middle\" " +
           "transform=\"rotate(-90 " + px(clx) + " " + px(cly) + ")\">" + xml_escape(hm.colorbar_label) + "</text>\n";
  body_ += "</g>\n";
}

std::string SvgDocument::str() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(w_) + "\" height=\"" + px(h_) +
         "\" viewBox=\"0 0 " + px(w_) + " " + px(h_) + "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n" +
         "<title>" + xml_escape(title_) + "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
         body_ + "</svg>\n";
}

std::string html_page(const std::string& title, const std::vector<std::string>& svgs,
                      const std::string& caption) {
  // The figures carry their own titles, so the page title only goes into <title>.
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  xml_escape(title) +
                  "</title>\n<style>body{font-family:'DejaVu Sans',Arial,sans-serif;background:#fff;"
                  "color:#222;margin:8px}svg{display:block;margin:0 0 6px}"
                  "p.caption{font-size:13px;color:#444;max-width:1100px;margin:4px 8px}</style>\n</head>\n<body>\n";
  for (const auto& s : svgs) h += s;
  if (!caption.empty()) h += "<p class=\"caption\">" + xml_escape(caption) + "</p>\n";
  h += "</body>\n</html>\n";
  return h;
}

bool write_text_file(const std::string& path, const std::string& content) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return false;
  f << content;
  return static_cast<bool>(f);
}

}  // namespace jointflow::plot
