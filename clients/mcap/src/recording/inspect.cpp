#include "jointflow/recording/inspect.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <ctime>

#include "jointflow/recording/conventions.hpp"
#include "recording.pb.h"

namespace jointflow::recording {

double ChannelInfo::rate_hz() const {
  if (messages < 2 || last_log_time <= first_log_time) return 0.0;
  return double(messages - 1) / (double(last_log_time - first_log_time) * 1e-9);
}

namespace {

void count_seq(KeyInfo& k, std::uint64_t seq) {
  if (k.messages == 0) {
    k.first_seq = k.last_seq = seq;
  } else if (seq > k.last_seq) {
    if (seq > k.last_seq + 1) {
      ++k.gaps;
      k.missing += seq - k.last_seq - 1;
    }
    k.last_seq = seq;
  } else {
    ++k.backwards;
  }
  ++k.messages;
}

std::string iso_time(std::uint64_t ns) {
  const std::time_t s = std::time_t(ns / 1000000000ull);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03uZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, unsigned((ns / 1000000ull) % 1000));
  return buf;
}

std::string human_bytes(std::uint64_t b) {
  char buf[32];
  if (b >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", double(b) / double(1ull << 20));
  else if (b >= 1024) std::snprintf(buf, sizeof buf, "%.1f KiB", double(b) / 1024.0);
  else std::snprintf(buf, sizeof buf, "%" PRIu64 " B", b);
  return buf;
}

}  // namespace

Result<RecordingInfo> inspect(const std::string& path) {
  RecordingInfo info;
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::size_t> channel_at;
  std::map<std::pair<std::string, std::string>, KeyInfo> keys;
  bool any = false;

  auto key_info = [&](const std::string& topic, const std::string& key) -> KeyInfo& {
    KeyInfo& k = keys[{topic, key}];
    k.topic = topic;
    k.key = key;
    return k;
  };

  mcap::ReadVisitor v;
  v.on_schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.on_channel = [&](const mcap::Channel& c) {
    channel_at[c.id] = info.channels.size();
    ChannelInfo ci;
    ci.channel = c;
    ci.schema_name = schema_names.count(c.schema_id) ? schema_names[c.schema_id] : "";
    info.channels.push_back(ci);
  };
  v.on_message = [&](const mcap::Message& m) {
    ChannelInfo& c = info.channels[channel_at.at(m.channel_id)];
    if (c.messages == 0) c.first_log_time = m.log_time;
    c.first_log_time = std::min(c.first_log_time, m.log_time);
    c.last_log_time = std::max(c.last_log_time, m.log_time);
    ++c.messages;
    c.payload_bytes += m.data.size();
    if (!any) info.start_time = info.end_time = m.log_time;
    any = true;
    info.start_time = std::min(info.start_time, m.log_time);
    info.end_time = std::max(info.end_time, m.log_time);

    const std::string& topic = c.channel.topic;
    const int n = int(m.data.size());
    const auto* p = m.data.data();
    if (c.schema_name == "jointflow.recording.ImuSample") {
      ImuSample s;
      if (!s.ParseFromArray(p, n)) { ++info.undecodable; return; }
      count_seq(key_info(topic, s.sensor_id()), s.seq());
    } else if (c.schema_name == "jointflow.recording.JointAngle") {
      JointAngle a;
      if (!a.ParseFromArray(p, n)) { ++info.undecodable; return; }
      count_seq(key_info(topic, a.joint_id()), a.index());
    } else if (c.schema_name == "jointflow.recording.JointParameters") {
      JointParameters jp;
      if (!jp.ParseFromArray(p, n)) { ++info.undecodable; return; }
      // KEEP_LAST 1 on the params topic skips boundaries by design: only the boundary topic counts.
      if (topic == kTopicBoundary && jp.end_of_stream()) ++key_info(topic, jp.joint_id()).messages;
      else if (topic == kTopicBoundary) count_seq(key_info(topic, jp.joint_id()), jp.boundary_index());
      else ++key_info(topic, jp.joint_id()).messages;
    } else if (c.schema_name == "jointflow.recording.RecorderEvent") {
      RecorderEvent e;
      if (!e.ParseFromArray(p, n)) { ++info.undecodable; return; }
      ++info.events[RecorderEvent::Kind_Name(e.kind())];
    }
  };

  mcap::ReadOptions opt;
  opt.tolerate_damage = true;  // show what is there, and say where the damage starts
  auto r = mcap::read_file(path, v, opt);
  if (!r) return r.status();
  info.report = std::move(r).value();
  for (auto& [k, ki] : keys) info.keys.push_back(ki);
  return info;
}

std::string format_info(const std::string& path, const RecordingInfo& info) {
  const mcap::ReadReport& r = info.report;
  std::string out;
  char line[512];
  auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    out += line;
  };
  const char* state = !r.damage.empty() ? "DAMAGED" : r.complete ? "complete" : "TRUNCATED";
  add("file:      %s (%s, %s)\n", path.c_str(), human_bytes(r.file_size).c_str(), state);
  if (!r.damage.empty()) add("damage:    %s\n", r.damage.c_str());
  if (r.truncated) add("           readable up to offset %" PRIu64 "; run `jointflow-record recover`\n",
                       r.valid_data_end);
  add("checks:    %" PRIu64 "/%" PRIu64 " chunk CRCs ok; data section CRC %s; summary CRC %s\n",
      r.chunk_crcs_checked, r.chunks, r.data_crc_checked ? "ok" : "not checked",
      r.summary_crc_checked ? "ok" : "not checked");
  add("library:   %s (profile %s)\n", r.header.library.c_str(),
      r.header.profile.empty() ? "\"\"" : r.header.profile.c_str());
  for (const auto& md : r.metadata) {
    if (md.name != kMetaRecorder && md.name != "jointflow.recovery") continue;
    add("%s:\n", md.name.c_str());
    for (const auto& [k, val] : md.metadata) add("  %-18s %s\n", k.c_str(), val.c_str());
  }
  const double dur = info.end_time > info.start_time ? double(info.end_time - info.start_time) * 1e-9 : 0.0;
  add("duration:  %.3f s", dur);
  if (r.messages > 0)
    add(" (%s .. %s)", iso_time(info.start_time).c_str(), iso_time(info.end_time).c_str());
  add("\nmessages:  %" PRIu64 " in %" PRIu64 " chunks\n", r.messages, r.chunks);
  add("topics:\n");
  for (const auto& c : info.channels)
    add("  %-24s %-36s %9" PRIu64 " msgs %10.1f Hz %10s\n", c.channel.topic.c_str(), c.schema_name.c_str(),
        c.messages, c.rate_hz(), human_bytes(c.payload_bytes).c_str());
  if (!info.keys.empty()) {
    add("keys (sequence accounting):\n");
    for (const auto& k : info.keys) {
      if (k.topic == kTopicParams) {
        add("  %-24s %-12s %9" PRIu64 " msgs (KEEP_LAST 1: gaps not counted)\n", k.topic.c_str(),
            k.key.c_str(), k.messages);
        continue;
      }
      add("  %-24s %-12s %9" PRIu64 " msgs  seq %" PRIu64 "..%" PRIu64 "  gaps %" PRIu64 " (missing %" PRIu64
          ")%s\n",
          k.topic.c_str(), k.key.c_str(), k.messages, k.first_seq, k.last_seq, k.gaps, k.missing,
          k.backwards ? "  OUT OF ORDER/REPEATED" : "");
    }
  }
  if (!info.events.empty()) {
    add("recorder events:\n");
    for (const auto& [kind, n] : info.events) add("  %-18s %" PRIu64 "\n", kind.c_str(), n);
  }
  if (info.undecodable) add("undecodable messages: %" PRIu64 "\n", info.undecodable);
  for (const auto& w : r.warnings) add("warning:   %s\n", w.c_str());
  return out;
}

}  // namespace jointflow::recording
