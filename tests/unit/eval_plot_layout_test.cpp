// Layout of jointflow-eval's plots, checked on the SVG the program writes (issue 11, 5):
//   - no legend box covers a drawn data point (every point of every series inside its panel's
//     clip rectangle is tested against every legend box of the panel), on a real recording run
//     through jointflow-offline and on a synthetic slip;
//   - the slip plot shows the estimate moved into the reference's frame: its y axis covers the
//     reference's range, and the legend says what offset was applied, in words;
//   - the heatmap's title names the sweep file by its base name, not its absolute path.
// Skips when jointflow-eval / jointflow-offline are not built (they are clients of this tree).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;
const std::string kBin = JOINTFLOW_BIN_DIR;
const std::string kData = JOINTFLOW_DATA_DIR;

int run(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::string o;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) o.append(buf, n);
  const int st = pclose(p);
  if (out) *out = o;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

struct Box {
  double x = 0, y = 0, w = 0, h = 0;
  bool contains(double px, double py) const { return px >= x && px <= x + w && py >= y && py <= y + h; }
};

// Numeric attribute ` name="..."` of one tag (no std::regex: libstdc++'s recursive matcher
// overflows the stack on the long path data of a figure).
double attr(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const auto k = tag.find(key);
  if (k == std::string::npos) return std::nan("");
  return std::strtod(tag.c_str() + k + key.size(), nullptr);
}

Box rect_of(const std::string& tag) { return {attr(tag, "x"), attr(tag, "y"), attr(tag, "width"), attr(tag, "height")}; }

// One panel (<g class="axes"> ... </g>) of a figure: its clip rectangle, legend box (if any) and
// the screen positions of every vertex of every data series.
struct Panel {
  Box clip;
  bool has_legend = false;
  Box legend;
  std::vector<std::pair<double, double>> points;
  std::string text;  // the panel's SVG
};

std::vector<Panel> panels_of(const std::string& svg) {
  std::vector<Panel> out;
  std::size_t pos = 0;
  const std::string open = "<g class=\"axes\">";
  while ((pos = svg.find(open, pos)) != std::string::npos) {
    const std::size_t next = svg.find(open, pos + open.size());
    Panel p;
    p.text = svg.substr(pos, next == std::string::npos ? std::string::npos : next - pos);
    pos += open.size();
    const auto cp = p.text.find("<clipPath");
    if (cp == std::string::npos) continue;
    p.clip = rect_of(p.text.substr(p.text.find("<rect", cp), 200));
    const auto lg = p.text.find("<g class=\"legend\">");
    if (lg != std::string::npos) {
      p.has_legend = true;
      p.legend = rect_of(p.text.substr(p.text.find("<rect", lg), 200));
    }
    const std::string path_open = "<path class=\"series\" d=\"";
    for (std::size_t k = p.text.find(path_open); k != std::string::npos; k = p.text.find(path_open, k + 1)) {
      const std::size_t b = k + path_open.size(), e = p.text.find('"', b);
      const std::string d = p.text.substr(b, e - b);
      // "M12.00,34.00 L13.00,35.00 ...": every vertex.
      for (std::size_t q = d.find_first_of("ML"); q != std::string::npos; q = d.find_first_of("ML", q + 1)) {
        char* end = nullptr;
        const double x = std::strtod(d.c_str() + q + 1, &end);
        if (!end || *end != ',') continue;
        const double y = std::strtod(end + 1, nullptr);
        p.points.emplace_back(x, y);
      }
    }
    out.push_back(p);
  }
  return out;
}

// Every drawn point (inside the panel's clip rectangle: what is visible) outside every legend box.
void expect_legends_off_the_data(const std::string& svg, const std::string& what) {
  const auto panels = panels_of(svg);
  ASSERT_GE(panels.size(), 2u) << what;
  int legends = 0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const Panel& p = panels[i];
    ASSERT_TRUE(std::isfinite(p.clip.w) && p.clip.w > 100) << what << ": panel " << i << " has no clip rectangle";
    std::size_t visible = 0, covered = 0;
    for (const auto& [x, y] : p.points) {
      if (!p.clip.contains(x, y)) continue;
      ++visible;
      if (p.has_legend && p.legend.contains(x, y)) ++covered;
    }
    EXPECT_GT(visible, 100u) << what << ": panel " << i << " draws too few points for the check to mean anything";
    if (p.has_legend) {
      ++legends;
      EXPECT_GT(p.legend.w, 50) << what;
      EXPECT_EQ(covered, 0u) << what << ": panel " << i << ": the legend (" << p.legend.x << "," << p.legend.y << " "
                             << p.legend.w << "x" << p.legend.h << ") covers " << covered << " of " << visible
                             << " drawn points";
    }
  }
  EXPECT_EQ(legends, static_cast<int>(panels.size())) << what << ": every panel has a legend";
}

// The y values of the tick labels of a panel (right-aligned text left of the plot).
std::vector<double> y_ticks(const Panel& p) {
  std::vector<double> v;
  const std::string key = "text-anchor=\"end\" font-weight=\"normal\">";
  for (std::size_t k = p.text.find(key); k != std::string::npos; k = p.text.find(key, k + 1)) {
    char* end = nullptr;
    const double t = std::strtod(p.text.c_str() + k + key.size(), &end);
    if (end && std::string(end, 7) == "</text>") v.push_back(t);
  }
  return v;
}

class EvalPlotLayout : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* exe : {"jointflow-eval", "jointflow-offline"})
      if (!fs::exists(kBin + "/" + exe)) GTEST_SKIP() << exe << " not built";
    dir_ = fs::temp_directory_path() / ("jf_eval_layout_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string f(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// The bundled OpenAXES recording through jointflow-offline, plotted against its ref_deg.
TEST_F(EvalPlotLayout, LegendsCoverNoDataOnARealRecording) {
  const std::string rec = kData + "/openaxes_circle-100.csv";
  std::string out;
  ASSERT_EQ(run(kBin + "/jointflow-offline " + rec + " -o " + f("angles.csv") + " --params-out " + f("params.csv") + " -q",
                &out), 0) << out;
  const std::string base = kBin + "/jointflow-eval plot ";
  const std::string args = f("angles.csv") + " --ref " + rec + " --params " + f("params.csv") + " --allow-sign-flip";
  ASSERT_EQ(run(base + "timeline " + args + " --events 30 -o " + f("timeline.svg"), &out), 0) << out;
  expect_legends_off_the_data(slurp(f("timeline.svg")), "timeline");
  ASSERT_EQ(run(base + "slip " + args + " --event 30 -o " + f("slip.svg"), &out), 0) << out;
  expect_legends_off_the_data(slurp(f("slip.svg")), "slip");
}

// An uncalibrated estimate (reference - 88.79 deg) with a slip at 20 s.
TEST_F(EvalPlotLayout, SlipPlotShowsTheEstimateInTheReferenceFrame) {
  std::ofstream a(f("angles.csv")), r(f("ref.csv"));
  a << "t,angle_deg\n";
  r << "t,ref_deg\n";
  double ref_lo = 1e9, ref_hi = -1e9;
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 100.0;
    const double ref = 60.0 + 50.0 * std::sin(2 * kPi * 0.3 * t);  // a knee, 10..110 deg
    double err = 0.5 * std::sin(2 * kPi * 3.0 * t);
    if (t > 20.0) err += 20.0 * std::exp(-(t - 20.0) / 1.5);
    a << t << "," << ref - 88.79 + err << "\n";
    r << t << "," << ref << "\n";
    if (t >= 15 && t <= 35) {
      ref_lo = std::min(ref_lo, ref);
      ref_hi = std::max(ref_hi, ref);
    }
  }
  a.close();
  r.close();
  std::string out;
  ASSERT_EQ(run(kBin + "/jointflow-eval plot slip " + f("angles.csv") + " --ref " + f("ref.csv") +
                    " --event 20 --before 5 --after 15 -o " + f("slip.svg"), &out), 0) << out;
  const std::string svg = slurp(f("slip.svg"));
  expect_legends_off_the_data(svg, "synthetic slip");
  const auto panels = panels_of(svg);
  ASSERT_GE(panels.size(), 1u);
  const auto ticks = y_ticks(panels[0]);
  ASSERT_GE(ticks.size(), 3u) << panels[0].text.substr(0, 2000);
  const double lo = *std::min_element(ticks.begin(), ticks.end()), hi = *std::max_element(ticks.begin(), ticks.end());
  // The axis shows the reference's range (10..110 deg; the estimate's after-slip error adds up
  // to 20 deg, the 5 % padding and the tick step ~20 more): not the estimate's -79..21 deg.
  EXPECT_GE(lo, ref_lo - 25) << "y ticks " << lo << ".." << hi;
  EXPECT_LE(lo, ref_lo + 10) << "y ticks " << lo << ".." << hi;
  EXPECT_GE(hi, ref_hi - 10) << "y ticks " << lo << ".." << hi;
  EXPECT_LE(hi, ref_hi + 45) << "y ticks " << lo << ".." << hi;
  // What was applied, in words (offset fitted = mean(est - ref) = -88.79 + the mean error).
  EXPECT_NE(svg.find("estimate, shifted by +88."), std::string::npos) << "no plain-words offset label";
  EXPECT_NE(svg.find("to the reference&apos;s zero"), std::string::npos);
  EXPECT_EQ(svg.find("(-ref"), std::string::npos);
  EXPECT_EQ(svg.find("(ref "), std::string::npos);
}

// A flipped sign is said too, and the shift is the one applied after the flip.
TEST_F(EvalPlotLayout, FlippedSignIsSaidInWords) {
  std::ofstream a(f("angles.csv"));
  a << "t,angle_deg,ref_deg\n";
  for (int k = 0; k < 2000; ++k) {
    const double t = k / 100.0, ref = 40.0 * std::sin(2 * kPi * 0.5 * t);
    a << t << "," << -ref + 30.0 << "," << ref << "\n";  // est = -ref + 30: shown as -(est - 30)
  }
  a.close();
  std::string out;
  ASSERT_EQ(run(kBin + "/jointflow-eval plot timeline " + f("angles.csv") + " --allow-sign-flip -o " + f("t.svg"), &out), 0)
      << out;
  const std::string svg = slurp(f("t.svg"));
  EXPECT_NE(svg.find("estimate, sign flipped and shifted by +30.00 deg to the reference&apos;s zero"), std::string::npos);
  expect_legends_off_the_data(svg, "flipped timeline");
}

TEST_F(EvalPlotLayout, HeatmapTitleIsTheFileName) {
  std::ofstream s(f("my sweep.csv"));
  s << "window,order,cost_j_rad_s,cost_o_m_s2,pearson_r,rmse_deg,offset_deg,sign,windows,fitted,runtime_s,error\n";
  for (int w : {100, 200})
    for (int o : {1, 2}) s << w << "," << o << ",0.1,1.2,0.99,3.5,0,1,10,9,0.1,\n";
  s.close();
  std::string out;
  ASSERT_EQ(run(kBin + "/jointflow-eval plot heatmap '" + f("my sweep.csv") + "' -o " + f("h.svg"), &out), 0) << out;
  const std::string svg = slurp(f("h.svg"));
  EXPECT_NE(svg.find("Sweep of s_w x order: my sweep.csv"), std::string::npos);
  EXPECT_EQ(svg.find(dir_.string()), std::string::npos) << "absolute path in the figure";
}

}  // namespace
