#include "ws_messages.hpp"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <cstdio>

namespace jointflow::foxglove {

std::string base64(const std::string& in) {
  static const char* const t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t(std::uint8_t(in[i])) << 16) |
                            (std::uint32_t(std::uint8_t(in[i + 1])) << 8) | std::uint8_t(in[i + 2]);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(in[i])) << 16;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = (std::uint32_t(std::uint8_t(in[i])) << 16) | (std::uint32_t(std::uint8_t(in[i + 1])) << 8);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (std::uint8_t(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(std::uint8_t(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string server_info_json(const std::string& name, const std::string& session_id) {
  return "{\"op\":\"serverInfo\",\"name\":" + json_string(name) +
         ",\"capabilities\":[],\"supportedEncodings\":[],\"metadata\":{},\"sessionId\":" +
         json_string(session_id) + "}";
}

std::string advertise_json(const std::vector<Channel>& channels) {
  std::string s = "{\"op\":\"advertise\",\"channels\":[";
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    if (i > 0) s += ',';
    s += "{\"id\":" + std::to_string(c.id) + ",\"topic\":" + json_string(c.topic) +
         ",\"encoding\":\"protobuf\",\"schemaName\":" + json_string(c.schema_name) +
         ",\"schema\":" + json_string(base64(c.descriptor_set)) + ",\"schemaEncoding\":\"protobuf\"}";
  }
  return s + "]}";
}

std::string status_json(int level, const std::string& message) {
  return "{\"op\":\"status\",\"level\":" + std::to_string(level) + ",\"message\":" + json_string(message) + "}";
}

std::string message_data_frame(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                               const std::string& payload) {
  std::string f;
  f.reserve(13 + payload.size());
  f += char(kOpMessageData);
  for (int i = 0; i < 4; ++i) f += char((subscription_id >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) f += char((timestamp_ns >> (8 * i)) & 0xff);
  f += payload;
  return f;
}

namespace {

using google::protobuf::Value;

// A JSON number that is a u32 (ids); false otherwise.
bool as_u32(const Value& v, std::uint32_t& out) {
  if (v.kind_case() != Value::kNumberValue) return false;
  const double d = v.number_value();
  if (!(d >= 0 && d <= 4294967295.0) || std::floor(d) != d) return false;
  out = std::uint32_t(d);
  return true;
}

}  // namespace

ClientRequest parse_client_request(const std::string& text) {
  ClientRequest r;
  google::protobuf::Struct msg;
  if (text.size() > (1u << 20)) {
    r.error = "message longer than 1 MiB";
    return r;
  }
  if (!google::protobuf::util::JsonStringToMessage(text, &msg).ok()) {
    r.error = "not a JSON object";
    return r;
  }
  const auto& f = msg.fields();
  const auto op = f.find("op");
  if (op == f.end() || op->second.kind_case() != Value::kStringValue) {
    r.error = "no \"op\" string";
    return r;
  }
  const std::string& name = op->second.string_value();
  if (name == "subscribe") {
    const auto subs = f.find("subscriptions");
    if (subs == f.end() || subs->second.kind_case() != Value::kListValue) {
      r.error = "subscribe without a \"subscriptions\" array";
      return r;
    }
    for (const Value& s : subs->second.list_value().values()) {
      std::uint32_t id = 0, channel = 0;
      if (s.kind_case() != Value::kStructValue) {
        r.error = "subscribe: an item is not an object";
        return r;
      }
      const auto& sf = s.struct_value().fields();
      const auto i = sf.find("id");
      const auto c = sf.find("channelId");
      if (i == sf.end() || c == sf.end() || !as_u32(i->second, id) || !as_u32(c->second, channel)) {
        r.error = "subscribe: an item lacks a u32 \"id\" or \"channelId\"";
        return r;
      }
      r.subscriptions.emplace_back(id, channel);
    }
    r.op = ClientRequest::Op::Subscribe;
  } else if (name == "unsubscribe") {
    const auto ids = f.find("subscriptionIds");
    if (ids == f.end() || ids->second.kind_case() != Value::kListValue) {
      r.error = "unsubscribe without a \"subscriptionIds\" array";
      return r;
    }
    for (const Value& v : ids->second.list_value().values()) {
      std::uint32_t id = 0;
      if (!as_u32(v, id)) {
        r.error = "unsubscribe: an id is not a u32";
        return r;
      }
      r.unsubscribe_ids.push_back(id);
    }
    r.op = ClientRequest::Op::Unsubscribe;
  } else {
    r.op = ClientRequest::Op::Unsupported;
    r.error = name;
  }
  return r;
}

}  // namespace jointflow::foxglove
