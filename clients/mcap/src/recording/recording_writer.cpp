#include "jointflow/recording/recording_writer.hpp"

#include "jointflow/recording/conventions.hpp"
#include "jointflow/recording/descriptor_set.hpp"
#include "recording.pb.h"

namespace jointflow::recording {

Result<std::unique_ptr<RecordingWriter>> RecordingWriter::create(const RecordingOptions& opt) {
  std::unique_ptr<RecordingWriter> r(new RecordingWriter(opt));
  mcap::WriterOptions wopt = opt.writer;
  wopt.header = {kProfile, writer_library()};
  auto w = mcap::SplitWriter::create(opt.path, wopt, opt.split);
  if (!w) return w.status();
  r->w_ = std::move(w).value();

  // Header metadata, repeated in every split part.
  mcap::KeyValues rec = opt.session;
  rec["writer"] = writer_library();
  if (!rec.count("host")) rec["host"] = host_name();
  rec["chunk_max_age_ms"] =
      std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(wopt.chunk_max_age).count());
  rec["chunk_size"] = std::to_string(wopt.chunk_size);
  rec["split_max_bytes"] = std::to_string(opt.split.max_bytes);
  rec["split_max_duration_ns"] = std::to_string(opt.split.max_duration_ns);
  rec["log_time"] = "reception time at the recorder, ns since the Unix epoch (CLOCK_REALTIME)";
  rec["publish_time"] = "DDS source timestamp of the sample, ns since the Unix epoch";
  if (Status s = r->w_->add_metadata({kMetaRecorder, rec}); !s) return s;

  mcap::KeyValues units;
  for (const auto& t : known_topics()) units[t.topic] = t.units;
  if (Status s = r->w_->add_metadata({kMetaUnits, units}); !s) return s;

  if (!opt.qos.empty()) {
    mcap::KeyValues q;
    for (const auto& [topic, kv] : opt.qos)
      for (const auto& [k, v] : kv) q[topic + " " + k] = v;
    if (Status s = r->w_->add_metadata({kMetaQos, q}); !s) return s;
  }
  if (!opt.config_text.empty() || !opt.config_path.empty()) {
    mcap::Metadata cfg{kMetaConfig, {{"path", opt.config_path}, {"format", "protobuf text (jointflow.config.Config)"},
                                     {"text", opt.config_text}}};
    if (Status s = r->w_->add_metadata(cfg); !s) return s;
  }
  return r;
}

Status RecordingWriter::register_topic(const std::string& topic, const google::protobuf::Descriptor* d,
                                       mcap::KeyValues metadata, std::uint16_t& id) {
  auto sit = schemas_.find(d->full_name());
  if (sit == schemas_.end()) {
    const std::uint16_t sid = next_schema_++;
    if (Status s = w_->add_schema(protobuf_schema(sid, d)); !s) return s;
    sit = schemas_.emplace(d->full_name(), sid).first;
  }
  id = next_channel_++;
  if (Status s = w_->add_channel({id, sit->second, topic, "protobuf", std::move(metadata)}); !s) return s;
  channels_[topic] = id;
  return Status::ok();
}

Result<std::uint16_t> RecordingWriter::channel(const std::string& topic) {
  if (auto it = channels_.find(topic); it != channels_.end()) return it->second;
  const TopicSpec* spec = find_topic(topic);
  if (!spec) return Status::invalid("unknown topic '" + topic + "'");
  mcap::KeyValues md{{kChanDdsType, spec->dds_type}, {kChanKey, spec->key_field}, {kChanUnits, spec->units}};
  if (auto q = opt_.qos.find(topic); q != opt_.qos.end()) md.insert(q->second.begin(), q->second.end());
  std::uint16_t id = 0;
  if (Status s = register_topic(topic, spec->descriptor, md, id); !s) return s;
  return id;
}

Status RecordingWriter::write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                              std::uint64_t publish_time, const google::protobuf::MessageLite& msg) {
  buf_.clear();
  if (!msg.SerializeToString(&buf_)) return Status::data("cannot encode " + msg.GetTypeName());
  return w_->write(channel, sequence, log_time, publish_time,
                   reinterpret_cast<const std::uint8_t*>(buf_.data()), buf_.size());
}

Status RecordingWriter::write_event(const RecorderEvent& e, std::uint64_t log_time) {
  auto it = channels_.find(kTopicEvents);
  std::uint16_t id = 0;
  if (it == channels_.end()) {
    mcap::KeyValues md{{kChanUnits, "time_ns=ns (CLOCK_REALTIME); count=samples"}};
    if (Status s = register_topic(kTopicEvents, RecorderEvent::descriptor(), md, id); !s) return s;
  } else {
    id = it->second;
  }
  return write(id, event_seq_++, log_time, log_time, e);
}

Status RecordingWriter::close(const mcap::KeyValues& final_stats) {
  if (closed_) return Status::ok();
  closed_ = true;
  // Only in the last part: the counts cover the whole session.
  if (!final_stats.empty()) {
    if (Status s = w_->add_part_metadata({kMetaStats, final_stats}); !s) return s;
  }
  return w_->close();
}

}  // namespace jointflow::recording
