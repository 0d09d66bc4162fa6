// The web view's parameter markers (issue 11, 5), on the server's Feed (clients/webview/live_feed.hpp):
//   - a page that connects late gets the marker history, not only the angle history: the same
//     markers, in the same order, with the same times and labels, as a page open from the start;
//   - two markers never have the same label (a held window keeps the version: "v2", "v2 #2");
//   - the kept history is bounded (FeedOptions::marker_history), and labels stay unique among
//     what is kept.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../../clients/webview/live_feed.hpp"
#include "sse_payloads.hpp"

using namespace jointflow::webview;
using namespace std::chrono_literals;

namespace {

std::string drain(ClientQueue& q) {
  std::string s;
  q.pop_all(s, 0ms);
  return s;
}

// Every "params" object in a text: its t and label fields.
struct Mark {
  std::string t, label, status;
  bool operator==(const Mark& o) const { return t == o.t && label == o.label && status == o.status; }
};
std::vector<Mark> marks_in(const std::string& text) {
  std::vector<Mark> out;
  const std::regex re("\"status\":\"([a-z_]+)\",\"has_params\":(?:true|false),\"t\":([^,]+),.*?\"label\":\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({(*it)[2].str(), (*it)[3].str(), (*it)[1].str()});
  return out;
}

// A fitter's run: windows every 5 s; version 1 fitted at 5 s, held at 10 s and 15 s (same
// version), slip refit at a check boundary at 17.5 s (version 2), window held at 20 s, fitted
// (version 3) at 25 s.
void feed_run(Feed& f) {
  struct Step {
    double t;
    int kind, status;
    std::uint64_t version;
  };
  const Step steps[] = {{5, 0, 1, 1}, {7.5, 1, 1, 1}, {10, 0, 2, 1}, {15, 0, 2, 1},
                        {17.5, 1, 3, 2}, {20, 0, 2, 2}, {25, 0, 1, 3}};
  double t = 0;
  for (const Step& s : steps) {
    for (; t < s.t; t += 0.01) f.on_angle("knee", t, 0.5, s.version, 1);
    f.flush();
    ParamsInfo p;
    p.kind = s.kind;
    p.status = s.status;
    p.version = s.version;
    p.has_params = true;
    f.on_params("knee", p);
  }
  for (; t < 27; t += 0.01) f.on_angle("knee", t, 0.5, 3, 1);
  f.flush();
}

}  // namespace

TEST(WebviewMarkers, LatePageGetsTheSameMarkersAsAPageOpenFromTheStart) {
  Feed f(FeedOptions{});
  auto early = f.connect();
  feed_run(f);
  const std::vector<Mark> seen_live = marks_in([&] {
    std::string all;
    for (const auto& p : sse_payloads(drain(*early), "params")) all += p + "\n";
    return all;
  }());
  ASSERT_EQ(seen_live.size(), 6u);  // the check boundary at 7.5 s changes nothing: not forwarded

  auto late = f.connect();
  const std::string backlog = drain(*late);
  ASSERT_EQ(sse_payloads(backlog, "history").size(), 1u);
  const auto m = sse_payloads(backlog, "markers");
  ASSERT_EQ(m.size(), 1u) << backlog.substr(0, 500);
  EXPECT_EQ(m[0].rfind("{\"joint\":\"knee\",\"markers\":[", 0), 0u) << m[0];
  const std::vector<Mark> late_marks = marks_in(m[0]);
  EXPECT_EQ(late_marks, seen_live) << m[0];
  // After "history": the page's markers are trimmed against the angles it already holds.
  EXPECT_LT(backlog.find("event: history"), backlog.find("event: markers"));
}

TEST(WebviewMarkers, LabelsAreUnique) {
  Feed f(FeedOptions{});
  auto c = f.connect();
  feed_run(f);
  const std::vector<Mark> marks = marks_in(drain(*c));
  std::vector<std::string> labels;
  for (const auto& mk : marks) labels.push_back(mk.label);
  const std::vector<std::string> expected{"v1", "v1 #2", "v1 #3", "v2", "v2 #2", "v3"};
  EXPECT_EQ(labels, expected);
  EXPECT_EQ(std::set<std::string>(labels.begin(), labels.end()).size(), labels.size());
}

TEST(WebviewMarkers, HistoryIsBoundedAndLabelsStayUniqueInIt) {
  FeedOptions o;
  o.marker_history = 4;
  Feed f(o);
  ParamsInfo p;
  p.has_params = true;
  p.version = 7;
  p.status = 2;  // held windows: the version never changes
  for (int k = 0; k < 10; ++k) {
    f.on_angle("knee", k, 0.1, 7, 1);
    f.on_params("knee", p);
  }
  auto late = f.connect();
  const auto m = sse_payloads(drain(*late), "markers");
  ASSERT_EQ(m.size(), 1u);
  const auto marks = marks_in(m[0]);
  ASSERT_EQ(marks.size(), 4u);  // the newest 4 of 10
  EXPECT_EQ(marks.front().t, "6");
  EXPECT_EQ(marks.back().t, "9");
  std::set<std::string> labels;
  for (const auto& mk : marks) labels.insert(mk.label);
  EXPECT_EQ(labels.size(), 4u) << m[0];
}

TEST(WebviewMarkers, NoMarkersNoMessage) {
  Feed f(FeedOptions{});
  f.on_angle("knee", 1.0, 0.1, 0, 0);
  f.flush();
  auto c = f.connect();
  EXPECT_TRUE(sse_payloads(drain(*c), "markers").empty());
}

// A restarted fitter counts versions from 1 again: its "v1" must not read like the kept one.
TEST(WebviewMarkers, RestartedVersionsStayUnique) {
  Feed f(FeedOptions{});
  ParamsInfo p;
  p.has_params = true;
  p.status = 1;
  for (std::uint64_t v : {1, 2, 1, 2}) {
    p.version = v;
    f.on_angle("knee", static_cast<double>(v), 0.1, v, 1);
    f.on_params("knee", p);
  }
  auto late = f.connect();
  std::vector<std::string> labels;
  for (const auto& mk : marks_in(sse_payloads(drain(*late), "markers").at(0))) labels.push_back(mk.label);
  const std::vector<std::string> expected{"v1", "v2", "v1 #2", "v2 #2"};
  EXPECT_EQ(labels, expected);
}
