#pragma once
// The web view's "zero now" endpoint, POST /zero (issue 13 item 2), without HTTP or DDS: which
// requests are taken (checked fields), and the JSON answer for the fusion's outcome. main.cpp
// wires it to cpp-httplib and svc::ZeroClient.
//
// A request must carry the header `X-Jointflow-Command: zero` (the page's fetch sets it). A form
// or a link on another site cannot set a custom header, and a cross-site fetch with one needs a
// CORS preflight this server never grants: without it, any page open in the browser could re-zero
// a joint through a loopback web view. An Origin header, when sent, must name this host.
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "../../services/common/include/jointflow/svc/zero_answers.hpp"
#include "live_feed.hpp"

namespace jointflow::webview {

inline constexpr const char* kZeroHeader = "X-Jointflow-Command";

struct ZeroHttpRequest {
  std::string csrf_header;  // value of X-Jointflow-Command
  std::string origin;       // Origin header ("" when absent)
  std::string host;         // Host header
  bool has_joint = false, has_deg = false, has_from_last = false;
  std::string joint, deg, from_last;  // form/query parameters
};

struct ZeroHttpReply {
  int status = 200;  // 200 applied, 400 bad request, 403 no command header/foreign origin,
                     // 404 unknown joint, 422 rejected by the fusion, 504 no fusion/answer
  std::string json;
};

// The checked command: joint, deg (default 0), from_last (s, default 1).
struct ZeroHttpCommand {
  std::string joint;
  double deg = 0.0;
  double from_last = 1.0;
};

inline ZeroHttpReply zero_http_error(int status, const std::string& reason) {
  ZeroHttpReply r;
  r.status = status;
  r.json = "{\"result\":\"error\",\"reason\":";
  append_json_string(r.json, reason);
  r.json += '}';
  return r;
}

namespace detail {
inline bool parse_finite(const std::string& s, double& v) {
  if (s.empty() || s.size() > 32) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  return res.ec == std::errc() && res.ptr == s.data() + s.size() && std::isfinite(v);
}
// "http://127.0.0.1:8088" names host "127.0.0.1:8088".
inline bool origin_is_host(const std::string& origin, const std::string& host) {
  for (const char* scheme : {"http://", "https://"}) {
    const std::string p = scheme;
    if (origin.rfind(p, 0) == 0) return origin.substr(p.size()) == host;
  }
  return false;
}
}  // namespace detail

// Checks a request. Returns false with the reply to send (an error) in `err`. The ranges of deg
// and from_last are the fusion's to check (it answers with the reason); here they must be numbers.
inline bool check_zero_request(const ZeroHttpRequest& q, const std::vector<std::string>& joints, ZeroHttpCommand& out,
                               ZeroHttpReply& err) {
  if (q.csrf_header != "zero") {
    err = zero_http_error(403, std::string("missing header ") + kZeroHeader + ": zero");
    return false;
  }
  if (!q.origin.empty() && !detail::origin_is_host(q.origin, q.host)) {
    err = zero_http_error(403, "request from another origin");
    return false;
  }
  if (!q.has_joint || q.joint.empty()) {
    err = zero_http_error(400, "missing parameter joint");
    return false;
  }
  bool known = false;
  for (const auto& j : joints) known = known || j == q.joint;
  if (!known) {
    err = zero_http_error(404, "unknown joint (not in this web view's config)");
    return false;
  }
  ZeroHttpCommand c;
  c.joint = q.joint;
  if (q.has_deg && !detail::parse_finite(q.deg, c.deg)) {
    err = zero_http_error(400, "deg is not a finite number");
    return false;
  }
  if (q.has_from_last && !detail::parse_finite(q.from_last, c.from_last)) {
    err = zero_http_error(400, "from_last is not a finite number");
    return false;
  }
  out = c;
  return true;
}

// {"result":"applied","joint":..,"apply_index":..,"time_s":..,"t0":..,"deg":..} or
// {"result":"rejected"|"no_fusion"|"timeout","joint":..,"reason":..}.
inline ZeroHttpReply zero_http_reply(const ZeroHttpCommand& c, const svc::ZeroAnswer& a) {
  using K = svc::ZeroAnswer::Kind;
  ZeroHttpReply r;
  r.status = a.kind == K::Applied ? 200 : a.kind == K::Rejected ? 422 : 504;
  const char* result = a.kind == K::Applied ? "applied" : a.kind == K::Rejected ? "rejected"
                       : a.kind == K::NoFusion ? "no_fusion" : "timeout";
  r.json = "{\"result\":";
  append_json_string(r.json, result);
  r.json += ",\"joint\":";
  append_json_string(r.json, c.joint);
  if (a.kind == K::Applied) {
    r.json += ",\"apply_index\":" + std::to_string(a.apply_index) + ",\"time_s\":";
    append_json_number(r.json, a.time_s, 10);
    r.json += ",\"t0\":";
    append_json_number(r.json, a.t0, 10);
    r.json += ",\"deg\":";
    append_json_number(r.json, c.deg, 10);
  } else {
    r.json += ",\"reason\":";
    append_json_string(r.json, a.kind == K::NoFusion ? "no fusion answers on this domain" : a.reason.empty() ? "no answer in time" : a.reason);
  }
  r.json += '}';
  return r;
}

}  // namespace jointflow::webview
