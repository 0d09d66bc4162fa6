// The recorder: DDS listeners turn each sample into its Protobuf form at once and queue it with
// its reception time and source timestamp; the main thread drains the queue into the MCAP writer
// and closes chunks on time even when the data stops, which is what bounds the loss on SIGKILL.
// Every sequence gap, DDS sample-lost event and queue drop is counted, logged, and written on the
// recorder's event channel, so a recording never hides a loss.
#include "recorder.hpp"

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/core/status/BaseStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <google/protobuf/message.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "dds_proto.hpp"
#include "jointflow/recording/conventions.hpp"
#include "jointflow/recording/recording_writer.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/angle_frame_codec.hpp"
#include "jointflow/svc/imu_frame_codec.hpp"
#include "jointflow/svc/sequence_gaps.hpp"

namespace jointflow::record {

namespace dds = eprosima::fastdds::dds;

namespace {

std::uint64_t realtime_ns() {
  return std::uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch()).count());
}

// One received sample, already encoded, waiting for the writer.
struct Item {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string payload;
  bool is_event = false;
  recording::RecorderEvent event;
};

class Queue {
 public:
  explicit Queue(std::size_t limit) : limit_(limit) {}
  bool push(Item&& it) {
    {
      std::lock_guard<std::mutex> l(m_);
      if (q_.size() >= limit_ && !it.is_event) {
        ++dropped_;
        return false;
      }
      q_.push_back(std::move(it));
    }
    cv_.notify_one();
    return true;
  }
  // Moves everything queued into `out`, waiting up to `wait` for the first item.
  void pop_all(std::deque<Item>& out, std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait_for(l, wait, [&] { return !q_.empty(); });
    out.swap(q_);
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> l(m_);
    return dropped_;
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<Item> q_;
  std::size_t limit_;
  std::uint64_t dropped_ = 0;
};

std::string qos_name(dds::ReliabilityQosPolicyKind k) {
  return k == dds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
}
std::string qos_name(dds::DurabilityQosPolicyKind k) {
  switch (k) {
    case dds::VOLATILE_DURABILITY_QOS: return "VOLATILE";
    case dds::TRANSIENT_LOCAL_DURABILITY_QOS: return "TRANSIENT_LOCAL";
    case dds::TRANSIENT_DURABILITY_QOS: return "TRANSIENT";
    default: return "PERSISTENT";
  }
}

mcap::KeyValues describe_qos(const dds::DataReaderQos& q) {
  mcap::KeyValues kv;
  kv["qos.reliability"] = qos_name(q.reliability().kind);
  kv["qos.durability"] = qos_name(q.durability().kind);
  kv["qos.history"] = q.history().kind == dds::KEEP_ALL_HISTORY_QOS
                          ? "KEEP_ALL"
                          : "KEEP_LAST " + std::to_string(q.history().depth);
  kv["qos.max_samples_per_instance"] = std::to_string(q.resource_limits().max_samples_per_instance);
  kv["qos.side"] = "recorder's DataReader (matched to the services' writers)";
  return kv;
}

// Per-topic listener: take, convert, queue; sequence accounting per key.
class TopicRecorder : public dds::DataReaderListener {
 public:
  // `table`: the config's sensors, for jointflow/imu_frame (whose readings are recorded one
  // ImuSample each on the jointflow/imu channel, the recording format before frames).
  TopicRecorder(svc::TopicId id, std::uint16_t channel, Queue& q, const svc::SensorTable* table = nullptr)
      : id_(id), channel_(channel), q_(q), table_(table) {
    if (table_) decoder_ = std::make_unique<svc::ImuFrameDecoder>(*table_);
  }

  void on_data_available(dds::DataReader* r) override { drain(r); }

  void drain(dds::DataReader* r) {
    std::lock_guard<std::mutex> l(take_m_);  // one taker at a time (listener and final drain)
    switch (id_) {
      case svc::TopicId::Imu: take_all<msg::ImuSample, recording::ImuSample>(r); break;
      case svc::TopicId::Params:
      case svc::TopicId::Boundary: take_all<msg::JointParameters, recording::JointParameters>(r); break;
      case svc::TopicId::Angle: take_all<msg::JointAngle, recording::JointAngle>(r); break;
      case svc::TopicId::Progress: take_all<msg::Progress, recording::Progress>(r); break;
      case svc::TopicId::ImuFrame: take_frames(r); break;
      case svc::TopicId::AngleFrame: take_angle_frames(r); break;
      case svc::TopicId::Command: take_all<msg::ZeroCommand, recording::ZeroCommand>(r); break;
      case svc::TopicId::CommandResult: take_all<msg::CommandResult, recording::CommandResult>(r); break;
    }
  }

  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& st) override {
    lost_ = std::uint64_t(st.total_count);
    spdlog::warn("{}: DDS reports {} sample(s) lost (total {})", svc::topic_name(id_), st.total_count_change,
                 st.total_count);
    event(recording::RecorderEvent::SAMPLE_LOST, "", 0, 0, std::uint64_t(st.total_count));
  }

  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& st) override {
    spdlog::info("{}: {} publisher(s)", svc::topic_name(id_), st.current_count);
    event(st.current_count_change > 0 ? recording::RecorderEvent::WRITER_MATCHED
                                      : recording::RecorderEvent::WRITER_UNMATCHED,
          "", 0, 0, std::uint64_t(st.current_count));
  }

  std::uint64_t received() const { return received_; }
  std::uint64_t missing() const { return gaps_.total_missing(); }
  std::uint64_t lost() const { return lost_; }

 private:
  template <typename Dds, typename Pb>
  void take_all(dds::DataReader* r) {
    Dds sample;
    dds::SampleInfo info;
    Pb pb;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // instance state changes carry no sample
      const std::uint64_t now = realtime_ns();
      to_proto(sample, pb);
      account(pb);
      enqueue(pb, info, now);
    }
  }

  // One message for the writer: stamped with the sample's (or its frame's) DDS identity and
  // source time, received now.
  void enqueue(const google::protobuf::Message& pb, const dds::SampleInfo& info, std::uint64_t now) {
    Item it;
    it.channel = channel_;
    // The publisher's own counter: the RTPS sequence number of the sample (low 32 bits).
    it.sequence = std::uint32_t(info.sample_identity.sequence_number().to64long());
    it.log_time = now;
    const std::int64_t src = info.source_timestamp.to_ns();
    it.publish_time = src > 0 ? std::uint64_t(src) : now;
    pb.SerializeToString(&it.payload);
    ++received_;
    q_.push(std::move(it));
  }

  // Each reading of each frame becomes one ImuSample message, stamped as its frame.
  void take_frames(dds::DataReader* r) {
    dds::LoanableSequence<msg::ImuFrame> data;
    dds::SampleInfoSeq infos;
    std::vector<svc::DecodedReading> readings;
    msg::ImuSample m;
    recording::ImuSample pb;
    while (r->take(data, infos, 64) == ReturnCode_t::RETCODE_OK) {
      const std::uint64_t now = realtime_ns();
      for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (!infos[i].valid_data) continue;
        readings.clear();
        const std::uint64_t rejected = decoder_->rejects().total();
        decoder_->decode(data[i], readings);
        if (decoder_->rejects().total() != rejected)
          spdlog::warn("jointflow/imu_frame: frame content rejected ({} so far: {})", decoder_->rejects().total(),
                       decoder_->rejects().describe());
        for (const auto& d : readings) {
          svc::to_sample(d, table_->id(d.sensor), data[i].publish_ns(), m);
          to_proto(m, pb);
          account(pb);
          enqueue(pb, infos[i], now);
        }
      }
      r->return_loan(data, infos);
    }
  }

  // Each angle of each frame becomes one JointAngle message (the recording format before frames),
  // stamped as its frame; the frames' own sequence is checked too (a lost frame is lost angles).
  void take_angle_frames(dds::DataReader* r) {
    dds::LoanableSequence<msg::AngleFrame> data;
    dds::SampleInfoSeq infos;
    msg::JointAngle m;
    recording::JointAngle pb;
    while (r->take(data, infos, 32) == ReturnCode_t::RETCODE_OK) {
      const std::uint64_t now = realtime_ns();
      for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (!infos[i].valid_data) continue;
        const auto& f = data[i];
        if (f.angles().size() > msg::ANGLE_FRAME_MAX_ANGLES) {
          spdlog::warn("jointflow/angle_frame: frame of {} angles rejected (at most {})", f.angles().size(),
                       msg::ANGLE_FRAME_MAX_ANGLES);
          continue;
        }
        check("frame", f.frame_seq());
        for (const auto& a : f.angles()) {
          svc::to_joint_angle(a, f.publish_ns(), m);
          to_proto(m, pb);
          account(pb);
          enqueue(pb, infos[i], now);
        }
      }
      r->return_loan(data, infos);
    }
  }

  void account(const recording::ImuSample& s) {
    if (s.flags() & 4u) return;  // end-of-stream marker: not a sample
    check(s.sensor_id(), s.seq());
  }
  void account(const recording::JointAngle& a) { check(a.joint_id(), a.index()); }
  void account(const recording::JointParameters& p) {
    // The end-of-stream boundary repeats the last boundary_index: it is a marker, not a boundary.
    if (id_ == svc::TopicId::Boundary && !p.end_of_stream()) check(p.joint_id() + "#" + std::to_string(p.session()), p.boundary_index());
  }
  void account(const recording::Progress&) {}
  void account(const recording::ZeroCommand&) {}    // sporadic, no sequence to check
  void account(const recording::CommandResult&) {}

  void check(const std::string& key, std::uint64_t seq) {
    const auto o = gaps_.observe(key, seq);
    if (o.kind == svc::SequenceGaps::Kind::Gap) {
      spdlog::warn("{} {}: sequence gap, expected {} got {} ({} missing)", svc::topic_name(id_), key, o.expected,
                   o.got, o.missing);
      event(recording::RecorderEvent::SEQUENCE_GAP, key, o.expected, o.got, o.missing);
    } else if (o.kind == svc::SequenceGaps::Kind::Repeat) {
      event(recording::RecorderEvent::SEQUENCE_REPEAT, key, o.expected, o.got, 0);
    }
  }

  void event(recording::RecorderEvent::Kind kind, const std::string& key, std::uint64_t expected,
             std::uint64_t got, std::uint64_t count) {
    Item it;
    it.is_event = true;
    it.log_time = realtime_ns();
    it.event.set_kind(kind);
    it.event.set_topic(svc::topic_name(id_));
    if (!key.empty()) it.event.set_key(key);
    it.event.set_expected_seq(expected);
    it.event.set_received_seq(got);
    it.event.set_count(count);
    it.event.set_time_ns(std::int64_t(it.log_time));
    q_.push(std::move(it));
  }

  svc::TopicId id_;
  std::uint16_t channel_;
  Queue& q_;
  const svc::SensorTable* table_;
  std::unique_ptr<svc::ImuFrameDecoder> decoder_;
  std::mutex take_m_;
  svc::SequenceGaps gaps_;  // per key (sensor, joint, joint#session)
  std::uint64_t received_ = 0, lost_ = 0;
};

// The topics to record (--topic, --topic-regex, else those recorded by default), or why none.
Result<std::vector<svc::TopicId>> select_topics(const RecordOptions& opt) {
  std::vector<svc::TopicId> out;
  const svc::TopicId all[] = {svc::TopicId::Imu,      svc::TopicId::Params,  svc::TopicId::Boundary,
                              svc::TopicId::Angle,    svc::TopicId::Progress, svc::TopicId::Command,
                              svc::TopicId::CommandResult};
  std::regex re;
  try {
    if (!opt.topic_regex.empty()) re = std::regex(opt.topic_regex);
  } catch (const std::regex_error& e) {
    return Status::invalid("--topic-regex: " + std::string(e.what()));
  }
  for (const auto& t : opt.topics) {
    bool known = false;
    for (auto id : all) known = known || t == svc::topic_name(id);
    if (!known) return Status::invalid("--topic: unknown topic '" + t + "'");
  }
  for (auto id : all) {
    const std::string name = svc::topic_name(id);
    bool chosen = opt.topics.empty() ? recording::find_topic(name)->recorded_by_default
                                     : std::find(opt.topics.begin(), opt.topics.end(), name) != opt.topics.end();
    if (chosen && !opt.topic_regex.empty()) chosen = std::regex_match(name, re);
    if (chosen) out.push_back(id);
  }
  if (out.empty()) return Status::invalid("no topic selected");
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

int run_record(const RecordOptions& opt) {
  auto cfg = svc::load_config(opt.common.config);
  if (!cfg) {
    spdlog::error("{}", cfg.status().message());
    return 2;
  }
  const auto chosen = select_topics(opt);
  if (!chosen) {
    spdlog::error("{}", chosen.status().message());
    return 2;
  }
  const std::vector<svc::TopicId>& topics = *chosen;
  // Declared before the participant so that they outlive it: Fast DDS may still be inside a
  // listener callback while the participant is being deleted.
  Queue queue(opt.queue_limit);
  std::vector<std::unique_ptr<TopicRecorder>> listeners;
  auto node = svc::DdsNode::create(*cfg, opt.common.domain, "jointflow-record");
  if (!node) {
    spdlog::error("{}", node.status().message());
    return 1;
  }

  // Readers first: their QoS goes into the header metadata. jointflow/imu stands for both IMU
  // layouts: frames are unpacked into the jointflow/imu channel (one ImuSample per reading), so a
  // recording looks the same whatever gateway.imu_layout was.
  std::vector<std::pair<svc::TopicId, dds::DataReader*>> readers;
  recording::RecordingOptions ropt;
  std::vector<svc::TopicId> subscribed = topics;
  if (std::find(topics.begin(), topics.end(), svc::TopicId::Imu) != topics.end())
    subscribed.push_back(svc::TopicId::ImuFrame);
  // The same for jointflow/angle: AngleFrames are unpacked into its channel.
  if (std::find(topics.begin(), topics.end(), svc::TopicId::Angle) != topics.end())
    subscribed.push_back(svc::TopicId::AngleFrame);
  std::vector<std::string> sensor_ids;
  for (const auto& s : cfg->pb.sensor()) sensor_ids.push_back(s.id());
  const svc::SensorTable table(sensor_ids);
  for (auto id : subscribed) {
    dds::DataReader* r = (*node)->reader(id);
    if (!r) return 1;
    readers.emplace_back(id, r);
    if (id != svc::TopicId::ImuFrame && id != svc::TopicId::AngleFrame)
      ropt.qos[svc::topic_name(id)] = describe_qos(r->get_qos());
  }
  ropt.path = opt.output;
  ropt.writer.chunk_size = opt.chunk_size;
  ropt.writer.chunk_max_age = std::chrono::nanoseconds(std::int64_t(opt.chunk_max_age_s * 1e9));
  ropt.writer.sync_chunks = opt.fsync;
  ropt.split.max_bytes = opt.split_bytes;
  ropt.split.max_duration_ns = std::uint64_t(opt.split_seconds * 1e9);
  ropt.session = {{"dds_domain", std::to_string((*node)->domain())},
                  {"dds_profiles_file", cfg->profiles_file},
                  {"start_time_ns", std::to_string(realtime_ns())},
                  {"command_line", opt.command_line}};
  std::string topic_list;
  for (auto id : topics) topic_list += std::string(topic_list.empty() ? "" : ",") + svc::topic_name(id);
  ropt.session["topics"] = topic_list;
  ropt.config_path = cfg->path;
  ropt.config_text = read_text(cfg->path);
  auto rec = recording::RecordingWriter::create(ropt);
  if (!rec) {
    spdlog::error("{}", rec.status().message());
    return 1;
  }
  recording::RecordingWriter& w = **rec;

  for (auto [id, r] : readers) {
    const bool frames = id == svc::TopicId::ImuFrame;
    const svc::TopicId channel_topic = frames ? svc::TopicId::Imu : id == svc::TopicId::AngleFrame ? svc::TopicId::Angle : id;
    auto ch = w.channel(svc::topic_name(channel_topic));
    if (!ch) {
      spdlog::error("{}", ch.status().message());
      return 1;
    }
    listeners.push_back(std::make_unique<TopicRecorder>(id, *ch, queue, frames ? &table : nullptr));
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::sample_lost() << dds::StatusMask::subscription_matched();
    r->set_listener(listeners.back().get(), mask);
    listeners.back()->drain(r);  // anything that arrived before the listener was attached
  }
  spdlog::info("recording {} to {} (domain {}, chunks closed every {:.2f} s)", topic_list, opt.output,
               (*node)->domain(), opt.chunk_max_age_s);

  const auto start = std::chrono::steady_clock::now();
  std::deque<Item> batch;
  Status failure;
  auto write_batch = [&] {
    for (auto& it : batch) {
      Status s = it.is_event
                     ? w.write_event(it.event, it.log_time)
                     : w.mcap().write(it.channel, it.sequence, it.log_time, it.publish_time,
                                      reinterpret_cast<const std::uint8_t*>(it.payload.data()), it.payload.size());
      if (!s && failure) failure = s;
    }
    batch.clear();
  };
  std::uint64_t reported_drops = 0;
  while (!svc::shutdown_requested() && failure) {
    if (opt.duration_s > 0 &&
        std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(opt.duration_s))
      break;
    queue.pop_all(batch, std::chrono::milliseconds(50));
    write_batch();
    if (Status s = w.flush_if_due(); !s && failure) failure = s;
    if (const auto d = queue.dropped(); d != reported_drops) {
      recording::RecorderEvent e;
      e.set_kind(recording::RecorderEvent::QUEUE_OVERFLOW);
      e.set_count(d);
      e.set_time_ns(std::int64_t(realtime_ns()));
      (void)w.write_event(e, realtime_ns());
      spdlog::warn("recorder queue full: {} sample(s) dropped so far", d);
      reported_drops = d;
    }
  }

  // Stop the listeners, take what is left, and close the file with the session's counts.
  for (auto [id, r] : readers) r->set_listener(nullptr);
  for (std::size_t i = 0; i < readers.size(); ++i) listeners[i]->drain(readers[i].second);
  queue.pop_all(batch, std::chrono::milliseconds(0));
  write_batch();

  mcap::KeyValues stats;
  std::uint64_t total_missing = 0, total_lost = 0;
  for (std::size_t i = 0; i < readers.size(); ++i) {
    const std::string t = svc::topic_name(readers[i].first);
    stats[t + " received"] = std::to_string(listeners[i]->received());
    stats[t + " sequence_missing"] = std::to_string(listeners[i]->missing());
    stats[t + " dds_sample_lost"] = std::to_string(listeners[i]->lost());
    total_missing += listeners[i]->missing();
    total_lost += listeners[i]->lost();
    spdlog::info("{}: {} received, {} missing (sequence gaps), {} lost (DDS)", t, listeners[i]->received(),
                 listeners[i]->missing(), listeners[i]->lost());
  }
  stats["queue_dropped"] = std::to_string(queue.dropped());
  stats["end_time_ns"] = std::to_string(realtime_ns());
  if (Status s = w.close(stats); !s && failure) failure = s;
  if (!failure) {
    spdlog::error("{}", failure.message());
    return 1;
  }
  for (const auto& p : w.paths()) spdlog::info("wrote {}", p);
  node->reset();  // delete the participant while the listeners still exist
  if (total_missing || total_lost || queue.dropped())
    spdlog::warn("the recording is incomplete: {} missing, {} lost, {} dropped", total_missing, total_lost,
                 queue.dropped());
  return 0;
}

}  // namespace jointflow::record
