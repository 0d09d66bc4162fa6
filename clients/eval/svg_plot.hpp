#pragma once
// A small SVG writer for the evaluation plots: line charts with axes, ticks, a legend above the
// plot area (never on the data) and vertical markers, and annotated heatmaps with a colour bar. Output is plain standalone SVG text (or HTML
// with the SVG inline), so the plots open in any browser without scripts or Python.
//
// Coordinates: every public input is in data units (x usually s, y usually deg); pixel layout is
// handled here. A figure is an SvgDocument of a fixed pixel size holding one or more panels, each
// drawn into a Rect (px) of the document.
#include <optional>
#include <string>
#include <vector>

namespace jointflow::plot {

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;  // px, top-left corner and size
};

struct Range {
  double lo = 0, hi = 1;  // data units
};

// "Nice" tick positions (multiples of 1, 2 or 5 x 10^k) covering [lo, hi], about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// Tick label with as many decimals as the tick step needs ("-0" is printed as "0").
std::string format_tick(double v, double step);
// Escapes &, <, >, " and ' for XML text and attributes.
std::string xml_escape(const std::string& s);

// One data series drawn as a polyline. NaN in y breaks the line.
struct Line {
  std::string label;          // legend text; empty = not in the legend
  std::vector<double> x, y;   // data units
  std::string color = "#1f77b4";
  double width = 1.5;         // px
  std::string dash;           // SVG stroke-dasharray, e.g. "6,3"; empty = solid
};

// A vertical line at x spanning the panel (window boundaries, events, recovery instants).
struct VMarker {
  double x = 0;                // data units
  std::string color = "#999999";
  double width = 1.0;          // px
  std::string dash;            // stroke-dasharray
  std::string label;           // drawn beside the top end when non-empty
  double opacity = 1.0;
};

// A horizontal line at y (thresholds, zero).
struct HMarker {
  double y = 0;                // data units
  std::string color = "#999999";
  double width = 1.0;          // px
  std::string dash;
  std::string label;           // drawn above the line at its left end when non-empty
};

// Legend entry for something that is not a Line (e.g. a kind of VMarker).
struct LegendEntry {
  std::string label;
  std::string color;
  std::string dash;
  double width = 1.5;
};

// Where a legend's entries go: a box of rows of entries, each a line sample and its label.
// Entries flow left to right and wrap at the width given.
inline constexpr double kLegendRow = 16;      // px per row
inline constexpr double kLegendPad = 6;       // px inside the box
inline constexpr double kLegendSample = 24;   // px, the line sample of an entry
inline constexpr double kLegendGap = 18;      // px between two entries of a row
inline constexpr double kLegendCharPx = 6.5;  // px per character of the 11 px label text (estimate)
struct LegendLayout {
  Rect box;                      // px, the legend's frame
  std::vector<double> entry_x;   // px, left end of each entry's line sample
  std::vector<int> entry_row;    // row of each entry, 0 = top
  int rows = 0;
};
// Lays out `entries` in a box whose top-left corner is (x, y) and at most max_w px wide.
LegendLayout layout_legend(const std::vector<LegendEntry>& entries, double x, double y, double max_w);

struct Axes {
  std::string title;
  std::string x_label;   // include the unit, e.g. "time (s)"
  std::string y_label;   // e.g. "angle (deg)"
  std::vector<Line> lines;
  std::vector<VMarker> vmarkers;
  std::vector<HMarker> hmarkers;
  std::vector<LegendEntry> extra_legend;
  std::optional<Range> x_range;  // default: data extent
  std::optional<Range> y_range;  // default: data extent (of points inside x_range) plus 5 %
  bool legend = true;
};

struct Heatmap {
  std::string title;
  std::string x_label, y_label;      // e.g. "order (EKF iterations)", "window s_w (samples)"
  std::string colorbar_label;        // e.g. "cost_j (rad/s)"
  std::vector<std::string> x_categories;  // column labels, left to right
  std::vector<std::string> y_categories;  // row labels, top to bottom
  std::vector<std::vector<double>> values;  // [row][col]; NaN = no value (hatched grey)
  bool higher_is_better = false;     // colours run so that the best cell is always the bright end
  bool mark_best = true;             // outline the best cell
  int value_digits = 3;              // significant digits of the cell annotations
};

class SvgDocument {
 public:
  SvgDocument(double width_px, double height_px, std::string title);
  double width() const { return w_; }
  double height() const { return h_; }
  // Draws a line chart whose frame (including its labels) fills `area`.
  void draw_axes(const Axes& a, const Rect& area);
  // Draws a heatmap with its colour bar inside `area`.
  void draw_heatmap(const Heatmap& hm, const Rect& area);
  // Free text (px position, anchor "start" | "middle" | "end").
  void text(double x, double y, const std::string& s, double size_px = 12,
            const std::string& anchor = "start", const std::string& weight = "normal");
  std::string str() const;  // the complete <svg> element

 private:
  void legend(const std::vector<LegendEntry>& entries, const LegendLayout& layout);
  double w_, h_;
  std::string title_;
  std::string body_;
  int clip_id_ = 0;
};

// Colour for t in [0, 1] on the project's sequential colour map (dark blue -> teal -> yellow).
std::string colormap(double t);

// A standalone HTML page with the given SVG elements inline and a caption paragraph; `title`
// is the page title (the figures carry their own visible titles).
std::string html_page(const std::string& title, const std::vector<std::string>& svgs,
                      const std::string& caption = "");

// Writes text to a file; false (with errno left set) on failure.
bool write_text_file(const std::string& path, const std::string& content);

}  // namespace jointflow::plot
