// Data logic of jointflow-webview (clients/webview/live_feed.hpp): JSON/SSE encoding, the ring
// buffer, batching into one message per joint, which parameter updates are forwarded, the history
// a new page receives, and the bounded per-client queue (drop oldest, count, never block).
// The header is DDS- and HTTP-free and header-only, hence the relative include (unit tests link
// only jointflow_core).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include "../../clients/webview/live_feed.hpp"
#include "sse_payloads.hpp"

using namespace jointflow::webview;
using namespace std::chrono_literals;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string drain(ClientQueue& q) {
  std::string s;
  EXPECT_EQ(q.pop_all(s, 0ms), ClientQueue::Pop::Data);
  return s;
}
}  // namespace

TEST(WebviewJson, NumbersStringsAndNonFinite) {
  std::string s;
  append_json_number(s, 12.5);
  s += ',';
  append_json_number(s, NAN);
  s += ',';
  append_json_number(s, -INFINITY);
  s += ',';
  append_json_number(s, 1234.56789012, 10);
  EXPECT_EQ(s, "12.5,null,null,1234.56789");
  s.clear();
  append_json_string(s, "a\"b\\c\nd\x01");
  EXPECT_EQ(s, "\"a\\\"b\\\\c\\nd\\u0001\"");
}

TEST(WebviewJson, SseFraming) {
  EXPECT_EQ(sse_event("angles", "{\"x\":1}"), "event: angles\ndata: {\"x\":1}\n\n");
  EXPECT_EQ(sse_event("e", "a\nb"), "event: e\ndata: a\ndata: b\n\n");
  EXPECT_EQ(sse_comment("hb"), ": hb\n\n");
}

TEST(WebviewJson, AnglesBatchEncoding) {
  const std::vector<AnglePoint> pts{{0.01, 10.0}, {0.02, NAN}, {0.03, -5.25}};
  EXPECT_EQ(encode_angles("knee", pts, 3, 1, 42),
            "{\"joint\":\"knee\",\"t\":[0.01,0.02,0.03],\"angle_deg\":[10,null,-5.25],"
            "\"params_version\":3,\"status\":\"tracking\",\"total\":42,\"zero\":\"uncalibrated\"}");
}

TEST(WebviewJson, ParamsEncoding) {
  ParamsInfo p;
  p.version = 2;
  p.window_index = 4;
  p.boundary_index = 79;
  p.kind = 0;
  p.status = 3;
  p.has_params = true;
  p.t_begin = 10;
  p.t_end = 15;
  p.cost_j = 0.0123;
  p.note = "slip";
  p.t_mark = 20.005;
  EXPECT_EQ(encode_params("knee", p),
            "{\"joint\":\"knee\",\"version\":2,\"window\":4,\"boundary\":79,\"kind\":\"window\","
            "\"status\":\"slip_refit\",\"has_params\":true,\"t\":20.005,\"t_begin\":10,\"t_end\":15,"
            "\"cost_j\":0.0123,\"note\":\"slip\"}");
}

TEST(WebviewRing, KeepsTheNewestAndCountsDrops) {
  Ring<int> r(3);
  EXPECT_TRUE(r.empty());
  EXPECT_FALSE(r.push(1));
  EXPECT_FALSE(r.push(2));
  EXPECT_FALSE(r.push(3));
  EXPECT_TRUE(r.push(4));
  EXPECT_TRUE(r.push(5));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], 3);
  EXPECT_EQ(r[1], 4);
  EXPECT_EQ(r[2], 5);
  EXPECT_EQ(r.back(), 5);
  EXPECT_EQ(r.dropped(), 2u);
  r.clear();
  EXPECT_EQ(r.size(), 0u);
  r.push(7);
  EXPECT_EQ(r[0], 7);
}

TEST(WebviewQueue, DropsOldestByCountAndBytesNeverBlocks) {
  ClientQueue q(3, 1000);
  for (int i = 0; i < 5; ++i) q.push("m" + std::to_string(i) + ";");
  EXPECT_EQ(q.queued(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(drain(q), "m2;m3;m4;");
  EXPECT_EQ(q.queued(), 0u);
  EXPECT_EQ(q.queued_bytes(), 0u);

  ClientQueue b(100, 10);  // byte bound
  b.push("aaaa");
  b.push("bbbb");
  b.push("cccc");  // 12 bytes > 10: "aaaa" goes
  EXPECT_EQ(b.dropped(), 1u);
  EXPECT_EQ(b.queued_bytes(), 8u);
  b.push(std::string(11, 'x'));  // can never fit: dropped itself, the rest stays
  EXPECT_EQ(b.dropped(), 2u);
  EXPECT_EQ(drain(b), "bbbbcccc");

  // A consumer that never reads: 100000 pushes stay within the bound.
  ClientQueue slow(16, 1 << 20);
  for (int i = 0; i < 100000; ++i) slow.push(std::string(100, 'y'));
  EXPECT_EQ(slow.queued(), 16u);
  EXPECT_EQ(slow.dropped(), 100000u - 16u);
}

TEST(WebviewQueue, TimeoutWakeupAndClose) {
  ClientQueue q(8, 1000);
  std::string out;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(q.pop_all(out, 30ms), ClientQueue::Pop::Timeout);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 25ms);
  std::thread producer([&] {
    std::this_thread::sleep_for(20ms);
    q.push("late");
  });
  EXPECT_EQ(q.pop_all(out, 5000ms), ClientQueue::Pop::Data);
  EXPECT_EQ(out, "late");
  producer.join();
  q.push("last");
  q.close();
  q.push("after close");  // ignored
  EXPECT_EQ(q.pop_all(out, 0ms), ClientQueue::Pop::Data);  // what was queued is still delivered
  EXPECT_EQ(out, "last");
  EXPECT_EQ(q.pop_all(out, 1000ms), ClientQueue::Pop::Closed);  // and then at once: closed
}

TEST(WebviewFeed, BatchesOneMessagePerJointPerFlush) {
  FeedOptions o;
  Feed f(o);
  f.add_joint("knee");
  f.add_joint("ankle");
  auto c = f.connect();
  EXPECT_EQ(f.clients(), 1u);
  const std::string hello = drain(*c);
  ASSERT_EQ(sse_payloads(hello, "hello").size(), 1u);
  EXPECT_NE(hello.find("\"joints\":[\"ankle\",\"knee\"]"), std::string::npos) << hello;
  EXPECT_TRUE(sse_payloads(hello, "history").empty());  // no data yet

  EXPECT_EQ(f.flush(), 0);  // nothing pending: nothing sent
  std::string out;
  EXPECT_EQ(c->pop_all(out, 0ms), ClientQueue::Pop::Timeout);

  for (int k = 0; k < 5; ++k) f.on_angle("knee", 0.01 * k, (10.0 * k) * kPi / 180.0, 1, 1);
  f.on_angle("ankle", 0.0, NAN, 0, 0);
  EXPECT_EQ(f.flush(), 2);
  const std::string s = drain(*c);
  const auto a = sse_payloads(s, "angles");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0], "{\"joint\":\"ankle\",\"t\":[0],\"angle_deg\":[null],\"params_version\":0,"
                  "\"status\":\"initialising\",\"total\":1,\"zero\":\"uncalibrated\"}");
  EXPECT_EQ(a[1], "{\"joint\":\"knee\",\"t\":[0,0.01,0.02,0.03,0.04],\"angle_deg\":[0,10,20,30,40],"
                  "\"params_version\":1,\"status\":\"tracking\",\"total\":5,\"zero\":\"uncalibrated\"}");
  // The next flush carries only what came after.
  f.on_angle("knee", 0.05, 50.0 * kPi / 180.0, 2, 1);
  EXPECT_EQ(f.flush(), 1);
  const auto a2 = sse_payloads(drain(*c), "angles");
  ASSERT_EQ(a2.size(), 1u);
  EXPECT_NE(a2[0].find("\"t\":[0.05],\"angle_deg\":[50],\"params_version\":2"), std::string::npos) << a2[0];
  // The zero state of the newest angle travels with the batch (the page shows "uncalibrated").
  f.on_angle("knee", 0.06, 0.0, 2, 1, /*zero_source=*/1);
  EXPECT_EQ(f.flush(), 1);
  const auto a3 = sse_payloads(drain(*c), "angles");
  ASSERT_EQ(a3.size(), 1u);
  EXPECT_NE(a3[0].find("\"zero\":\"standing\"}"), std::string::npos) << a3[0];
  f.disconnect(c);
  EXPECT_EQ(f.clients(), 0u);
}

TEST(WebviewFeed, BatchIsBoundedBetweenFlushes) {
  FeedOptions o;
  o.max_batch_points = 4;
  Feed f(o);
  auto c = f.connect();
  drain(*c);
  for (int k = 0; k < 10; ++k) f.on_angle("knee", k, 0, 1, 1);
  f.flush();
  const auto a = sse_payloads(drain(*c), "angles");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].find("\"t\":[6,7,8,9]"), std::string::npos) << a[0];
  EXPECT_NE(f.status_json(1).find("\"batch_dropped\":6"), std::string::npos);
}

TEST(WebviewFeed, NewPageGetsHistoryThenContinuesWithoutGapOrDuplicate) {
  FeedOptions o;
  o.history_points = 3;
  Feed f(o);
  for (int k = 0; k < 5; ++k) f.on_angle("knee", k, 0, 1, 1);
  f.flush();                       // history: t = 2, 3, 4
  f.on_angle("knee", 5, 0, 1, 1);  // pending, not yet in history
  auto c = f.connect();
  const std::string first = drain(*c);
  const auto h = sse_payloads(first, "history");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_NE(h[0].find("\"t\":[2,3,4]"), std::string::npos) << h[0];
  EXPECT_NE(h[0].find("\"total\":5"), std::string::npos) << h[0];
  EXPECT_TRUE(sse_payloads(first, "angles").empty());
  f.flush();
  const auto a = sse_payloads(drain(*c), "angles");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NE(a[0].find("\"t\":[5]"), std::string::npos) << a[0];
}

TEST(WebviewFeed, ParamsForwardedOnNewVersionStatusOrWindowOnly) {
  Feed f(FeedOptions{});
  auto c = f.connect();
  drain(*c);
  f.on_angle("knee", 4.99, NAN, 0, 0);
  ParamsInfo p;
  p.kind = 1;  // check boundary, initialising
  EXPECT_TRUE(f.on_params("knee", p));   // first one: forwarded (the page shows the status)
  EXPECT_FALSE(f.on_params("knee", p));  // same again: counted only
  p.kind = 0;
  p.status = 1;
  p.version = 1;
  p.has_params = true;
  EXPECT_TRUE(f.on_params("knee", p));  // first fit
  p.kind = 1;
  EXPECT_FALSE(f.on_params("knee", p));  // check boundary, nothing changed
  p.status = 3;
  p.version = 2;
  EXPECT_TRUE(f.on_params("knee", p));  // slip refit at a check boundary
  p.kind = 0;
  p.status = 2;
  EXPECT_TRUE(f.on_params("knee", p));  // scheduled window, held
  const auto ps = sse_payloads(drain(*c), "params");
  ASSERT_EQ(ps.size(), 4u);
  EXPECT_NE(ps[1].find("\"version\":1,"), std::string::npos) << ps[1];
  EXPECT_NE(ps[1].find("\"status\":\"fitted\""), std::string::npos) << ps[1];
  EXPECT_NE(ps[1].find("\"t\":4.99,"), std::string::npos) << ps[1];  // marked at the newest angle
  EXPECT_NE(ps[2].find("\"status\":\"slip_refit\""), std::string::npos) << ps[2];
  EXPECT_NE(ps[3].find("\"status\":\"held\""), std::string::npos) << ps[3];
  const std::string st = f.status_json(2.5);
  EXPECT_NE(st.find("\"params\":6,\"params_forwarded\":4"), std::string::npos) << st;
  // A page connecting now gets every forwarded update (the markers; webview_markers_test.cpp),
  // the last one last.
  auto late = f.connect();
  const std::string backlog = drain(*late);
  EXPECT_TRUE(sse_payloads(backlog, "params").empty());
  const auto lp = sse_payloads(backlog, "markers");
  ASSERT_EQ(lp.size(), 1u);
  EXPECT_NE(lp[0].rfind("\"status\":\"held\""), std::string::npos);
  EXPECT_GT(lp[0].rfind("\"status\":\"held\""), lp[0].rfind("\"status\":\"slip_refit\""));
}

TEST(WebviewFeed, SlowClientDropsWithoutAffectingOthers) {
  FeedOptions o;
  o.queue_max_frames = 8;
  Feed f(o);
  auto slow = f.connect();
  auto fast = f.connect();
  drain(*slow);
  drain(*fast);
  int fast_batches = 0;
  for (int b = 0; b < 100; ++b) {
    f.on_angle("knee", b, 0, 1, 1);
    f.flush();
    fast_batches += static_cast<int>(sse_payloads(drain(*fast), "angles").size());
  }
  EXPECT_EQ(fast_batches, 100);
  EXPECT_EQ(fast->dropped(), 0u);
  EXPECT_EQ(slow->queued(), 8u);
  EXPECT_EQ(slow->dropped(), 92u);
  const auto kept = sse_payloads(drain(*slow), "angles");
  ASSERT_EQ(kept.size(), 8u);
  EXPECT_NE(kept.front().find("\"t\":[92]"), std::string::npos) << kept.front();  // oldest dropped
  const std::string st = f.status_json(0);
  EXPECT_NE(st.find("\"clients\":2,\"clients_total\":2,\"angles_total\":100"), std::string::npos) << st;
  EXPECT_NE(st.find("\"dropped_events\":92"), std::string::npos) << st;
  f.disconnect(slow);
  EXPECT_NE(f.status_json(0).find("\"dropped_events\":92"), std::string::npos);  // kept after it leaves
  f.close_all();
  std::string out;
  EXPECT_EQ(fast->pop_all(out, 1000ms), ClientQueue::Pop::Closed);
}

TEST(WebviewFeed, StatusJsonBeforeAnyData) {
  Feed f(FeedOptions{});
  f.add_joint("knee");
  EXPECT_EQ(f.status_json(0.5),
            "{\"uptime_s\":0.5,\"clients\":0,\"clients_total\":0,\"angles_total\":0,\"params_total\":0,"
            "\"dropped_events\":0,\"joints\":[{\"id\":\"knee\",\"angles\":0,\"params\":0,\"params_forwarded\":0,"
            "\"t\":null,\"angle_deg\":null,\"params_version\":0,\"status\":\"none\",\"zero\":\"none\",\"fit_status\":\"none\","
            "\"batch_dropped\":0}]}");
}
