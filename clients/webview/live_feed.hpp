#pragma once
// The data logic of jointflow-webview, free of DDS and of HTTP so it can be unit-tested
// (tests/unit/webview_feed_test.cpp): per-joint ring buffers of recent angles, batching of the
// angles received between two flushes into one Server-Sent-Events message per joint, the filter
// that decides which parameter updates the page marks, JSON encoding, and the bounded per-client
// event queues.
//
// Threading: the DDS thread calls on_angle/on_params/flush, each HTTP connection thread pops its
// own ClientQueue. Feed holds one mutex briefly per call (no I/O under it); pushing into a client's
// queue never waits for that client (the queue drops its oldest events when it is full and counts
// them), so a slow or stalled browser can neither block the DDS side nor grow memory without bound.
//
// Header-only on purpose: the unit tests link only jointflow_core (tests/CMakeLists.txt), and this
// file needs nothing but the standard library.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "jointflow/angle_status.hpp"    // AngleStatus, angle_status_name
#include "jointflow/params_update.hpp"   // fit_status_name
#include "jointflow/zero_calibration.hpp"  // zero_source_name

namespace jointflow::webview {

// ---------------------------------------------------------------------------------------------
// JSON and SSE encoding
// ---------------------------------------------------------------------------------------------

// Appends a number; NaN and infinities (e.g. the NaN angles before the first fit) become null,
// which uPlot draws as a gap.
inline void append_json_number(std::string& out, double v, int significant_digits = 7) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", significant_digits, v);
  out += b;
}

inline void append_json_uint(std::string& out, std::uint64_t v) { out += std::to_string(v); }

// Appends a JSON string literal (quotes included), escaping quotes, backslashes and control chars.
inline void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += b;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

// One SSE message: "event: NAME\ndata: LINE\n...\n\n" (a data line per line of `data`).
inline std::string sse_event(std::string_view event, std::string_view data) {
  std::string out;
  out.reserve(data.size() + event.size() + 16);
  out += "event: ";
  out += event;
  out += '\n';
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = data.find('\n', start);
    out += "data: ";
    out += data.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    out += '\n';
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  out += '\n';
  return out;
}

// An SSE comment line (ignored by EventSource; keeps proxies and idle timeouts from closing the
// connection).
inline std::string sse_comment(std::string_view text) {
  std::string out = ": ";
  out += text;
  out += "\n\n";
  return out;
}


// ---------------------------------------------------------------------------------------------
// Ring buffer
// ---------------------------------------------------------------------------------------------

// Fixed-capacity FIFO that overwrites its oldest element when full. Index 0 is the oldest.
template <class T>
class Ring {
 public:
  explicit Ring(std::size_t capacity) : buf_(capacity > 0 ? capacity : 1) {}
  // Returns true when an element had to be dropped to make room.
  bool push(T v) {
    const bool full = size_ == buf_.size();
    buf_[(head_ + size_) % buf_.size()] = std::move(v);
    if (full) {
      head_ = (head_ + 1) % buf_.size();
      ++dropped_;
    } else {
      ++size_;
    }
    return full;
  }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return buf_.size(); }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return buf_[(head_ + i) % buf_.size()]; }
  const T& back() const { return (*this)[size_ - 1]; }
  void clear() { head_ = size_ = 0; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::vector<T> buf_;
  std::size_t head_ = 0, size_ = 0;
  std::uint64_t dropped_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Data
// ---------------------------------------------------------------------------------------------

struct AnglePoint {
  double t = 0;          // s, the source time of the sample (JointAngle.time_s)
  double angle_deg = 0;  // NaN while the fusion has no parameters
};

// What the page needs of a JointParameters sample.
struct ParamsInfo {
  std::uint64_t version = 0;
  std::uint64_t window_index = 0;
  std::uint64_t boundary_index = 0;
  int kind = 0;    // 0 window, 1 check (KIND_*)
  int status = 0;  // FIT_*
  bool has_params = false;
  double t_begin = NAN, t_end = NAN;  // s, time span of the fitted samples
  double cost_j = NAN;                // rad/s
  std::string note;
  // Set by Feed: the marker's text on the page, unique among the joint's kept markers: "v3" for
  // the first marker of version 3, "v3 #2", "v3 #3" for later ones that kept it (held windows,
  // status changes); empty = not set (then no "label" in the JSON).
  std::string label;
  // Set by Feed: where the page draws the marker, the source time of the newest angle of this
  // joint when the update arrived (the fusion adopts an update at its next boundary output, a few
  // samples later, so this is the point from which the new parameters apply, within a few samples).
  double t_mark = NAN;
};

// Encodes the points [first, first + n) of a sequence as {"joint":..,"t":[..],"angle_deg":[..],
// "params_version":..,"status":"..","total":..,"zero":".."}. `at(i)` returns the i-th AnglePoint.
// zero: what made the angle's zero (ZeroSource name; "uncalibrated" = right up to a constant).
// lost: while the status is sensor_lost, the sensors not heard ("thigh"): then ,"lost":"thigh".
template <class At>
std::string encode_angles(const std::string& joint, std::size_t n, At at, std::uint64_t params_version,
                          int angle_status, std::uint64_t total, int zero_source = 0,
                          const std::string& lost = std::string()) {
  std::string out;
  out.reserve(64 + n * 24);
  out += "{\"joint\":";
  append_json_string(out, joint);
  out += ",\"t\":[";
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ',';
    append_json_number(out, at(i).t, 10);  // 10 digits: 0.1 ms resolution up to 1e6 s
  }
  out += "],\"angle_deg\":[";
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ',';
    append_json_number(out, at(i).angle_deg, 7);
  }
  out += "],\"params_version\":";
  append_json_uint(out, params_version);
  out += ",\"status\":";
  append_json_string(out, angle_status_name(angle_status));
  out += ",\"total\":";
  append_json_uint(out, total);
  out += ",\"zero\":";
  append_json_string(out, zero_source_name(zero_source));
  if (!lost.empty()) {
    out += ",\"lost\":";
    append_json_string(out, lost);
  }
  out += '}';
  return out;
}

inline std::string encode_angles(const std::string& joint, const std::vector<AnglePoint>& pts,
                                 std::uint64_t params_version, int angle_status, std::uint64_t total,
                                 int zero_source = 0) {
  return encode_angles(joint, pts.size(), [&](std::size_t i) -> const AnglePoint& { return pts[i]; },
                       params_version, angle_status, total, zero_source);
}

inline std::string encode_params(const std::string& joint, const ParamsInfo& p) {
  std::string out = "{\"joint\":";
  append_json_string(out, joint);
  out += ",\"version\":";
  append_json_uint(out, p.version);
  out += ",\"window\":";
  append_json_uint(out, p.window_index);
  out += ",\"boundary\":";
  append_json_uint(out, p.boundary_index);
  out += ",\"kind\":";
  append_json_string(out, p.kind == 0 ? "window" : "check");
  out += ",\"status\":";
  append_json_string(out, fit_status_name(p.status));
  out += ",\"has_params\":";
  out += p.has_params ? "true" : "false";
  out += ",\"t\":";
  append_json_number(out, p.t_mark, 10);
  out += ",\"t_begin\":";
  append_json_number(out, p.t_begin, 10);
  out += ",\"t_end\":";
  append_json_number(out, p.t_end, 10);
  out += ",\"cost_j\":";
  append_json_number(out, p.cost_j, 5);
  out += ",\"note\":";
  append_json_string(out, p.note);
  if (!p.label.empty()) {
    out += ",\"label\":";
    append_json_string(out, p.label);
  }
  out += '}';
  return out;
}

// The markers a page that connects late draws: {"joint":..,"markers":[<encode_params>,...]},
// oldest first.
inline std::string encode_markers(const std::string& joint, std::size_t n,
                                  const std::function<const ParamsInfo&(std::size_t)>& at) {
  std::string out = "{\"joint\":";
  append_json_string(out, joint);
  out += ",\"markers\":[";
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ',';
    out += encode_params(joint, at(i));
  }
  out += "]}";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Per-client queue
// ---------------------------------------------------------------------------------------------

// Bounded FIFO of encoded SSE messages for one browser. push() never waits for the consumer:
// when the queue holds max_frames messages or max_bytes bytes, the oldest ones are dropped and
// counted. pop_all() is called by the connection's HTTP thread.
class ClientQueue {
 public:
  enum class Pop { Data, Timeout, Closed };

  ClientQueue(std::size_t max_frames, std::size_t max_bytes)
      : max_frames_(max_frames > 0 ? max_frames : 1), max_bytes_(max_bytes) {}

  void push(std::string frame) {
    {
      std::lock_guard<std::mutex> lk(m_);
      if (closed_) return;
      if (frame.size() > max_bytes_) {  // can never fit: drop it rather than everything else
        ++dropped_;
        return;
      }
      while (!q_.empty() && (q_.size() >= max_frames_ || bytes_ + frame.size() > max_bytes_)) {
        bytes_ -= q_.front().size();
        q_.pop_front();
        ++dropped_;
      }
      bytes_ += frame.size();
      q_.push_back(std::move(frame));
      ++pushed_;
    }
    cv_.notify_one();
  }

  // Moves every queued message into `out` (concatenated), waiting up to `timeout` for the first.
  // Closed is returned only once the queue is closed and empty.
  Pop pop_all(std::string& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait_for(lk, timeout, [&] { return closed_ || !q_.empty(); });
    if (q_.empty()) return closed_ ? Pop::Closed : Pop::Timeout;
    out.clear();
    out.reserve(bytes_);
    for (auto& f : q_) out += f;
    q_.clear();
    bytes_ = 0;
    return Pop::Data;
  }

  void close() {
    {
      std::lock_guard<std::mutex> lk(m_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lk(m_);
    return dropped_;
  }
  std::uint64_t pushed() const {
    std::lock_guard<std::mutex> lk(m_);
    return pushed_;
  }
  std::size_t queued() const {
    std::lock_guard<std::mutex> lk(m_);
    return q_.size();
  }
  std::size_t queued_bytes() const {
    std::lock_guard<std::mutex> lk(m_);
    return bytes_;
  }

 private:
  const std::size_t max_frames_, max_bytes_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::string> q_;
  std::size_t bytes_ = 0;
  std::uint64_t dropped_ = 0, pushed_ = 0;
  bool closed_ = false;
};

// ---------------------------------------------------------------------------------------------
// Feed: joints, batching, history, clients
// ---------------------------------------------------------------------------------------------

struct FeedOptions {
  std::size_t history_points = 3000;     // per joint, sent to a page when it connects
  std::size_t max_batch_points = 4096;   // per joint between two flushes (oldest dropped beyond)
  std::size_t queue_max_frames = 1024;   // per client
  std::size_t queue_max_bytes = 4u << 20;  // per client
  std::size_t marker_history = 256;      // per joint: forwarded parameter updates kept for late pages
  double window_s = 20;                  // the chart's rolling span, told to the page
  int batch_ms = 50;                     // told to the page (for its status line)
};

class Feed {
 public:
  static constexpr int kSensorLostStatus = static_cast<int>(AngleStatus::SensorLost);  // ANGLE_SENSOR_LOST
  explicit Feed(FeedOptions o) : o_(o) {}

  // Declares a joint (from the config) so that it is shown before its first sample.
  void add_joint(const std::string& id) {
    std::lock_guard<std::mutex> lk(m_);
    joint(id);
  }

  // status 5 (ANGLE_SENSOR_LOST) is a status sample, not an angle: no point is added, the next
  // flush tells the pages (an "angles" message without points, with "lost").
  void on_angle(const std::string& id, double t, double angle_rad, std::uint64_t params_version, int status,
                int zero_source = 0, const std::string& lost = std::string()) {
    std::lock_guard<std::mutex> lk(m_);
    Joint& j = joint(id);
    if (status == kSensorLostStatus) {
      j.status_news = j.angle_status != status || j.lost != lost;
      j.angle_status = status;
      j.lost = lost;
      return;
    }
    j.lost.clear();
    if (j.pending.push({t, angle_rad * (180.0 / 3.14159265358979323846)})) ++j.batch_dropped;
    j.last_t = t;
    j.params_version = params_version;
    j.angle_status = status;
    j.zero_source = zero_source;
    ++j.angles;
  }

  // Records a parameter update; returns true when it is forwarded to the pages (a new version, a
  // new fit status, or a scheduled window boundary; the slip checks in between that change
  // nothing are only counted).
  bool on_params(const std::string& id, ParamsInfo p) {
    std::lock_guard<std::mutex> lk(m_);
    Joint& j = joint(id);
    ++j.params;
    p.t_mark = j.last_t;
    const bool forward = !j.has_forwarded || p.version != j.last_params.version ||
                         p.status != j.last_params.status || p.kind == 0;
    j.last_params = p;
    j.has_forwarded = j.has_forwarded || forward;
    if (!forward) return false;
    ++j.params_forwarded;
    j.label_count = j.label_count > 0 && p.version == j.label_version ? j.label_count + 1 : 1;
    j.label_version = p.version;
    p.label = unique_label(j.markers, p.version, j.label_count);
    j.last_params.label = p.label;
    j.markers.push(p);
    broadcast(sse_event("params", encode_params(id, p)));
    return true;
  }

  // The n-th marker in a row of one version reads "v<version>" (n = 1) or "v<version> #n": a held
  // window keeps the version, and two markers must not read the same on the page. Should that
  // label be taken by a kept marker all the same (a restarted fitter counts versions from 1
  // again), the next free #k is used.
  static std::string unique_label(const Ring<ParamsInfo>& kept, std::uint64_t version, std::uint64_t n) {
    const std::string base = "v" + std::to_string(version);
    auto taken = [&](const std::string& l) {
      for (std::size_t i = 0; i < kept.size(); ++i)
        if (kept[i].label == l) return true;
      return false;
    };
    for (std::uint64_t k = n;; ++k) {
      std::string l = k <= 1 ? base : base + " #" + std::to_string(k);
      if (!taken(l)) return l;
    }
  }

  // Sends one "angles" message per joint holding the points received since the last flush and
  // moves them into the joint's history. Returns the number of messages sent.
  int flush() {
    std::lock_guard<std::mutex> lk(m_);
    int n = 0;
    for (auto& [id, j] : joints_) {
      if (j.pending.empty() && !j.status_news) continue;
      j.status_news = false;
      const Ring<AnglePoint>& b = j.pending;
      broadcast(sse_event("angles", encode_angles(id, b.size(), [&](std::size_t i) -> const AnglePoint& { return b[i]; },
                                                  j.params_version, j.angle_status, j.angles, j.zero_source, j.lost)));
      for (std::size_t i = 0; i < b.size(); ++i) j.history.push(b[i]);
      j.pending.clear();
      ++n;
    }
    return n;
  }

  // A new page: its queue starts with "hello" (joints, window), then per joint a "history"
  // message (the recent angles) and a "markers" message (the kept parameter updates, the last
  // forwarded one included: a late page draws the same markers as one open from the start), all
  // taken under the lock so that the next flush continues exactly where the history ends.
  std::shared_ptr<ClientQueue> connect() {
    std::lock_guard<std::mutex> lk(m_);
    auto q = std::make_shared<ClientQueue>(o_.queue_max_frames, o_.queue_max_bytes);
    std::string hello = "{\"server\":\"jointflow-webview\",\"joints\":[";
    bool first = true;
    for (const auto& [id, j] : joints_) {
      if (!first) hello += ',';
      first = false;
      append_json_string(hello, id);
    }
    hello += "],\"window_s\":";
    append_json_number(hello, o_.window_s);
    hello += ",\"batch_ms\":";
    hello += std::to_string(o_.batch_ms);
    hello += '}';
    q->push(sse_event("hello", hello));
    for (const auto& [id, j] : joints_) {
      if (!j.history.empty()) {
        const Ring<AnglePoint>& h = j.history;
        q->push(sse_event("history", encode_angles(id, h.size(), [&](std::size_t i) -> const AnglePoint& { return h[i]; },
                                                   j.params_version, j.angle_status, j.angles - j.pending.size(),
                                                   j.zero_source, j.lost)));
      }
      if (!j.markers.empty()) {
        const Ring<ParamsInfo>& m = j.markers;
        q->push(sse_event("markers", encode_markers(id, m.size(), [&](std::size_t i) -> const ParamsInfo& { return m[i]; })));
      }
    }
    clients_.push_back(q);
    ++clients_total_;
    return q;
  }

  void disconnect(const std::shared_ptr<ClientQueue>& q) {
    std::lock_guard<std::mutex> lk(m_);
    for (auto it = clients_.begin(); it != clients_.end(); ++it) {
      if (*it == q) {
        dropped_gone_ += q->dropped();
        clients_.erase(it);
        break;
      }
    }
    q->close();
  }

  // Closes every client queue (shutdown): their HTTP threads finish their responses.
  void close_all() {
    std::lock_guard<std::mutex> lk(m_);
    for (auto& q : clients_) q->close();
  }

  std::size_t clients() const {
    std::lock_guard<std::mutex> lk(m_);
    return clients_.size();
  }

  // {"uptime_s":..,"clients":..,"clients_total":..,"angles_total":..,"params_total":..,
  //  "dropped_events":..,"joints":[{"id":..,"angles":..,"params":..,"params_forwarded":..,"t":..,
  //  "angle_deg":..,"params_version":..,"status":..,"zero":..,"fit_status":..,"batch_dropped":..}]}
  std::string status_json(double uptime_s) const {
    std::lock_guard<std::mutex> lk(m_);
    std::uint64_t angles = 0, params = 0, dropped = dropped_gone_;
    for (const auto& q : clients_) dropped += q->dropped();
    std::string js;
    for (const auto& [id, j] : joints_) {
      angles += j.angles;
      params += j.params;
      if (!js.empty()) js += ',';
      js += "{\"id\":";
      append_json_string(js, id);
      js += ",\"angles\":";
      append_json_uint(js, j.angles);
      js += ",\"params\":";
      append_json_uint(js, j.params);
      js += ",\"params_forwarded\":";
      append_json_uint(js, j.params_forwarded);
      js += ",\"t\":";
      append_json_number(js, j.last_t, 10);
      js += ",\"angle_deg\":";
      const AnglePoint* last = !j.pending.empty() ? &j.pending.back() : (!j.history.empty() ? &j.history.back() : nullptr);
      append_json_number(js, last ? last->angle_deg : NAN);
      js += ",\"params_version\":";
      append_json_uint(js, j.has_forwarded ? j.last_params.version : j.params_version);
      js += ",\"status\":";
      append_json_string(js, j.angles || !j.lost.empty() ? angle_status_name(j.angle_status) : "none");
      if (!j.lost.empty()) {
        js += ",\"lost\":";
        append_json_string(js, j.lost);
      }
      js += ",\"zero\":";
      append_json_string(js, j.angles ? zero_source_name(j.zero_source) : "none");
      js += ",\"fit_status\":";
      append_json_string(js, j.has_forwarded ? fit_status_name(j.last_params.status) : "none");
      js += ",\"batch_dropped\":";
      append_json_uint(js, j.batch_dropped);
      js += '}';
    }
    std::string out = "{\"uptime_s\":";
    append_json_number(out, uptime_s, 6);
    out += ",\"clients\":";
    append_json_uint(out, clients_.size());
    out += ",\"clients_total\":";
    append_json_uint(out, clients_total_);
    out += ",\"angles_total\":";
    append_json_uint(out, angles);
    out += ",\"params_total\":";
    append_json_uint(out, params);
    out += ",\"dropped_events\":";
    append_json_uint(out, dropped);
    out += ",\"joints\":[";
    out += js;
    out += "]}";
    return out;
  }

 private:
  struct Joint {
    Joint(std::size_t history_points, std::size_t batch_points, std::size_t marker_points)
        : history(history_points), pending(batch_points), markers(marker_points) {}
    Ring<AnglePoint> history;
    Ring<AnglePoint> pending;  // received since the last flush
    Ring<ParamsInfo> markers;  // forwarded parameter updates (with labels), for late pages
    std::uint64_t label_version = 0, label_count = 0;  // markers in a row of this version so far
    double last_t = NAN;
    std::uint64_t params_version = 0;
    int angle_status = 0;
    int zero_source = 0;  // ZERO_* of the newest angle
    std::string lost;     // sensors named by the newest status sample while sensor_lost
    bool status_news = false;  // a status change without points, for the next flush
    std::uint64_t angles = 0, params = 0, params_forwarded = 0, batch_dropped = 0;
    bool has_forwarded = false;
    ParamsInfo last_params;
  };

  Joint& joint(const std::string& id) {
    auto it = joints_.find(id);
    if (it == joints_.end()) it = joints_.emplace(id, Joint(o_.history_points, o_.max_batch_points, o_.marker_history)).first;
    return it->second;
  }

  void broadcast(const std::string& frame) {
    for (auto& q : clients_) q->push(frame);
  }

  const FeedOptions o_;
  mutable std::mutex m_;
  std::map<std::string, Joint> joints_;
  std::vector<std::shared_ptr<ClientQueue>> clients_;
  std::uint64_t clients_total_ = 0, dropped_gone_ = 0;
};

}  // namespace jointflow::webview
