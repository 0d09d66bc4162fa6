#pragma once
// A jointflow recording being written: the MCAP split writer plus jointflow's conventions.
// It writes the header metadata (writer version, host, DDS domain, QoS per topic, units, the
// configuration), registers one channel per DDS topic with its Protobuf schema on first use, and
// the recorder's event channel. Used by jointflow-record and by the tests' recording generators.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message_lite.h>

#include "jointflow/mcap/split_writer.hpp"
#include "jointflow/status.hpp"

namespace jointflow::recording {

class RecorderEvent;

struct RecordingOptions {
  std::string path;
  mcap::WriterOptions writer;  // header is filled in by RecordingWriter
  mcap::SplitOptions split;
  // Free-form facts about the recording session: host, domain, command line... (recorder record).
  mcap::KeyValues session;
  std::string config_path;   // the services' configuration, if one was given
  std::string config_text;
  // Per topic: QoS as "qos.<policy>" -> value; copied into the channel metadata and jointflow.qos.
  std::map<std::string, mcap::KeyValues> qos;
};

class RecordingWriter {
 public:
  static Result<std::unique_ptr<RecordingWriter>> create(const RecordingOptions& opt);

  // The channel of a known DDS topic (conventions.hpp), registered on first call.
  Result<std::uint16_t> channel(const std::string& topic);
  // Encodes and writes one sample. log_time = reception time, publish_time = source timestamp (ns).
  Status write(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
               std::uint64_t publish_time, const google::protobuf::MessageLite& msg);
  // Recorder events (gaps, losses, matches) on the kTopicEvents channel.
  Status write_event(const RecorderEvent& e, std::uint64_t log_time);
  Status flush_if_due() { return w_->flush_if_due(); }
  // Writes `final_stats` as the jointflow.recorder.stats metadata record, then closes.
  Status close(const mcap::KeyValues& final_stats = {});

  const std::vector<std::string>& paths() const { return w_->paths(); }
  std::uint64_t message_count() const { return w_->message_count(); }
  mcap::SplitWriter& mcap() { return *w_; }

 private:
  explicit RecordingWriter(RecordingOptions opt) : opt_(std::move(opt)) {}
  Status register_topic(const std::string& topic, const google::protobuf::Descriptor* d,
                        mcap::KeyValues metadata, std::uint16_t& id);

  RecordingOptions opt_;
  std::unique_ptr<mcap::SplitWriter> w_;
  std::map<std::string, std::uint16_t> channels_;
  std::map<std::string, std::uint16_t> schemas_;  // by full message name
  std::uint16_t next_channel_ = 1;
  std::uint16_t next_schema_ = 1;
  std::uint32_t event_seq_ = 0;
  std::string buf_;
  bool closed_ = false;
};

}  // namespace jointflow::recording
