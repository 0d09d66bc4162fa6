#include "dds_feed.hpp"

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <mutex>

#include "dds_proto.hpp"
#include "jointflow/svc/angle_frame_codec.hpp"
#include "jointflow/recording/conventions.hpp"
#include "jointflow/recording/descriptor_set.hpp"

namespace jointflow::foxglove {

namespace dds = eprosima::fastdds::dds;

std::vector<svc::TopicId> bridged_topics() {
  // What jointflow-record records by default: IMU samples, parameters, boundaries, angles.
  return {svc::TopicId::Imu, svc::TopicId::Params, svc::TopicId::Boundary, svc::TopicId::Angle};
}

std::vector<Channel> bridged_channels() {
  std::vector<Channel> out;
  std::uint32_t id = 1;
  for (svc::TopicId t : bridged_topics()) {
    const recording::TopicSpec* spec = recording::find_topic(svc::topic_name(t));
    Channel c;
    c.id = id++;
    c.topic = spec->topic;
    c.schema_name = spec->descriptor->full_name();
    const mcap::Bytes fds = recording::file_descriptor_set(spec->descriptor);
    c.descriptor_set.assign(fds.begin(), fds.end());
    out.push_back(std::move(c));
  }
  return out;
}

namespace {
// The message's time in Foxglove: the publisher's source timestamp (the recordings'
// publish_time), else the reception time.
std::int64_t message_time(const dds::SampleInfo& info) {
  const std::int64_t ts = info.source_timestamp.to_ns();
  if (ts > 0) return ts;
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

class DdsFeed::Listener : public dds::DataReaderListener {
 public:
  Listener(svc::TopicId id, std::uint32_t channel, BridgeServer& server, const svc::SensorTable* table = nullptr)
      : id_(id), channel_(channel), server_(server), table_(table) {
    if (table_) decoder_ = std::make_unique<svc::ImuFrameDecoder>(*table_);
  }
  void on_data_available(dds::DataReader* r) override { drain(r); }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& st) override {
    spdlog::info("{}: {} publisher(s)", svc::topic_name(id_), st.current_count);
  }
  void drain(dds::DataReader* r) {
    std::lock_guard<std::mutex> l(m_);
    switch (id_) {
      case svc::TopicId::Imu: take_all<msg::ImuSample, recording::ImuSample>(r); break;
      case svc::TopicId::Params:
      case svc::TopicId::Boundary: take_all<msg::JointParameters, recording::JointParameters>(r); break;
      case svc::TopicId::Angle: take_all<msg::JointAngle, recording::JointAngle>(r); break;
      case svc::TopicId::Progress:
      case svc::TopicId::Command:
      case svc::TopicId::CommandResult: break;
      case svc::TopicId::ImuFrame: take_frames(r); break;
      case svc::TopicId::AngleFrame: take_angle_frames(r); break;
    }
  }
  std::atomic<std::uint64_t> received{0};

 private:
  template <typename Dds, typename Pb>
  void take_all(dds::DataReader* r) {
    Dds sample;
    dds::SampleInfo info;
    Pb pb;
    std::string payload;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      record::to_proto(sample, pb);
      pb.SerializeToString(&payload);
      const std::int64_t ts = message_time(info);
      server_.publish(channel_, std::uint64_t(ts), payload);
      ++received;
    }
  }
  void take_frames(dds::DataReader* r) {
    dds::LoanableSequence<msg::ImuFrame> data;
    dds::SampleInfoSeq infos;
    std::vector<svc::DecodedReading> readings;
    msg::ImuSample m;
    recording::ImuSample pb;
    std::string payload;
    while (r->take(data, infos, 64) == ReturnCode_t::RETCODE_OK) {
      for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (!infos[i].valid_data) continue;
        readings.clear();
        decoder_->decode(data[i], readings);
        const std::int64_t ts = message_time(infos[i]);
        for (const auto& d : readings) {
          svc::to_sample(d, table_->id(d.sensor), data[i].publish_ns(), m);
          record::to_proto(m, pb);
          pb.SerializeToString(&payload);
          server_.publish(channel_, std::uint64_t(ts), payload);
          ++received;
        }
      }
      r->return_loan(data, infos);
    }
    if (decoder_->rejects().total() > rejected_logged_) {
      spdlog::warn("jointflow/imu_frame: frame content rejected: {}", decoder_->rejects().describe());
      rejected_logged_ = decoder_->rejects().total();
    }
  }
  // Each angle of each frame becomes one JointAngle message on the jointflow/angle channel.
  void take_angle_frames(dds::DataReader* r) {
    dds::LoanableSequence<msg::AngleFrame> data;
    dds::SampleInfoSeq infos;
    msg::JointAngle m;
    recording::JointAngle pb;
    std::string payload;
    while (r->take(data, infos, 32) == ReturnCode_t::RETCODE_OK) {
      for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
        if (!infos[i].valid_data || data[i].angles().size() > msg::ANGLE_FRAME_MAX_ANGLES) continue;
        const std::int64_t ts = message_time(infos[i]);
        for (const auto& a : data[i].angles()) {
          svc::to_joint_angle(a, data[i].publish_ns(), m);
          record::to_proto(m, pb);
          pb.SerializeToString(&payload);
          server_.publish(channel_, std::uint64_t(ts), payload);
          ++received;
        }
      }
      r->return_loan(data, infos);
    }
  }
  svc::TopicId id_;
  std::uint32_t channel_;
  BridgeServer& server_;
  const svc::SensorTable* table_;
  std::unique_ptr<svc::ImuFrameDecoder> decoder_;
  std::uint64_t rejected_logged_ = 0;
  std::mutex m_;
};

DdsFeed::DdsFeed(svc::DdsNode& node, BridgeServer& server, const std::vector<std::string>& sensor_ids)
    : table_(std::make_unique<svc::SensorTable>(sensor_ids)) {
  std::uint32_t channel = 1;
  std::vector<std::pair<svc::TopicId, std::uint32_t>> subs;  // topic, channel
  for (svc::TopicId t : bridged_topics()) {
    if (t == svc::TopicId::Imu) subs.emplace_back(svc::TopicId::ImuFrame, channel);  // same channel
    if (t == svc::TopicId::Angle) subs.emplace_back(svc::TopicId::AngleFrame, channel);
    subs.emplace_back(t, channel++);
  }
  for (auto [t, ch] : subs) {
    dds::DataReader* r = node.reader(t);
    if (!r) {
      ok_ = false;
      return;
    }
    auto l = std::make_unique<Listener>(t, ch, server, t == svc::TopicId::ImuFrame ? table_.get() : nullptr);
    dds::StatusMask mask = dds::StatusMask::data_available();
    mask << dds::StatusMask::subscription_matched();
    r->set_listener(l.get(), mask);
    l->drain(r);
    readers_.emplace_back(r, std::move(l));
  }
}

DdsFeed::~DdsFeed() {
  for (auto& [r, l] : readers_) r->set_listener(nullptr);
}

std::uint64_t DdsFeed::received() const {
  std::uint64_t n = 0;
  for (auto& [r, l] : readers_) n += l->received;
  return n;
}

}  // namespace jointflow::foxglove
