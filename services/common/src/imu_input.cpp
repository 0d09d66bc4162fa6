#include "jointflow/svc/imu_input.hpp"

#include <algorithm>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "jointflow/svc/process.hpp"
#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

namespace {
std::vector<std::string> sensor_ids(const LoadedConfig& cfg) {
  std::vector<std::string> ids;
  for (const auto& s : cfg.pb.sensor()) ids.push_back(s.id());
  return ids;
}
constexpr std::int32_t kBatch = 256;  // samples per take(): a few ms of frames, or of ImuSamples
}  // namespace

ImuInput::ImuInput(const LoadedConfig& cfg)
    : table_(sensor_ids(cfg)),
      routes_(table_.size()),
      counts_(table_.size()),
      decoder_(table_),
      publishers_("sensor", topic_name(TopicId::Imu), cfg.pb.dds().system_id()),
      frame_publishers_("gateway", topic_name(TopicId::ImuFrame), cfg.pb.dds().system_id()) {
  for (const auto& j : cfg.joints) {
    const std::size_t k = joints_.size();
    joints_.push_back({j, JointPairer(cfg.pair_tolerance_ns()), 0});
    // A joint whose two sides name one sensor gets it as proximal only, as before frames.
    if (const int p = table_.index(j.proximal); p >= 0) routes_[p].push_back({k, true});
    if (const int d = table_.index(j.distal); d >= 0 && j.distal != j.proximal) routes_[d].push_back({k, false});
  }
  decoded_.reserve(msg::IMU_FRAME_MAX_READINGS * 4);
}

ImuInput::~ImuInput() { close(); }

void ImuInput::close() {
  for (auto* r : {samples_r_, frames_r_})
    if (r) waitset_.detach_condition(r->get_statuscondition());
  samples_r_ = frames_r_ = nullptr;
}

bool ImuInput::open(DdsNode& node) {
  // live_bounded: live mode keeps a short history (dds.live_imu_depth), see DdsNode::reader.
  samples_r_ = node.reader(TopicId::Imu, /*live_bounded=*/true);
  frames_r_ = node.reader(TopicId::ImuFrame, /*live_bounded=*/true);
  if (!samples_r_ || !frames_r_) return false;
  for (auto* r : {samples_r_, frames_r_}) {
    r->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
    waitset_.attach_condition(r->get_statuscondition());
  }
  return true;
}

int ImuInput::wait_and_take(int timeout_ms) {
  dds::ConditionSeq active;
  waitset_.wait(active, {timeout_ms / 1000, static_cast<std::uint32_t>(timeout_ms % 1000) * 1'000'000u});
  frames_taken_ = samples_taken_ = 0;
  const int n = take_frames(frames_r_) + take(samples_r_);
  last_per_instance_ = std::max(frames_taken_, samples_taken_ / std::max<std::size_t>(1, table_.size()));
  return n;
}

int ImuInput::take(dds::DataReader* r) {
  dds::LoanableSequence<msg::ImuSample> data;
  dds::SampleInfoSeq infos;
  int n = 0;
  while (r->take(data, infos, kBatch) == ReturnCode_t::RETCODE_OK) {
    for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
      if (!infos[i].valid_data) continue;
      const msg::ImuSample& m = data[i];
      ++n;
      ++samples_taken_;
      publishers_.observe(m.sensor_id(), infos[i]);
      const int s = table_.index(m.sensor_id());
      if (s < 0) {
        handle_unknown(m.sensor_id());
        continue;
      }
      StampedReading rd;
      rd.seq = m.seq();
      rd.timestamp_ns = m.timestamp_ns();
      rd.time_s = m.time_s();
      rd.gyr = Vec3(m.gyro()[0], m.gyro()[1], m.gyro()[2]);
      rd.acc = Vec3(m.accel()[0], m.accel()[1], m.accel()[2]);
      rd.publish_ns = m.publish_ns();
      handle(static_cast<std::size_t>(s), rd, m.flags());
    }
    r->return_loan(data, infos);
  }
  return n;
}

int ImuInput::take_frames(dds::DataReader* r) {
  dds::LoanableSequence<msg::ImuFrame> data;
  dds::SampleInfoSeq infos;
  int n = 0;
  while (r->take(data, infos, kBatch) == ReturnCode_t::RETCODE_OK) {
    decoded_.clear();
    for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
      if (!infos[i].valid_data) continue;
      frame_publishers_.observe("frames", infos[i]);
      ++frames_taken_;
      decoder_.decode(data[i], decoded_);
    }
    r->return_loan(data, infos);
    for (const auto& d : decoded_) handle(d.sensor, d.r, d.flags);
    n += static_cast<int>(decoded_.size());
  }
  if (decoder_.rejects().total() > rejected_logged_) {
    if (rejected_logged_ == 0)
      spdlog::warn("ImuFrame content rejected: {} (foreign_table: the gateway's config lists other sensors or "
                   "another order; further rejections are counted in the end-of-stream summary)",
                   decoder_.rejects().describe());
    rejected_logged_ = decoder_.rejects().total();
  }
  return n;
}

void ImuInput::handle_unknown(const std::string& sensor_id) {
  if (unknown_++ == 0) spdlog::warn("ignoring ImuSamples of sensor '{}' (no joint uses it)", sensor_id);
}

void ImuInput::handle(std::size_t sensor, const StampedReading& rd, std::uint16_t flags) {
  const std::string& id = table_.id(sensor);
  SensorCounts& c = counts_[sensor];
  const bool eos = flags & msg::IMU_END_OF_STREAM;
  const bool valid = (flags & msg::IMU_GYRO_VALID) && (flags & msg::IMU_ACCEL_VALID);
  // The end-of-stream marker carries the count of samples (replays) or 0 (UDP): not a sample.
  if (eos) {
    count_unseen_at_end(c, id, rd.seq);
  } else {
    ++c.received;
    c.heard = {monotonic_ns(), rd.timestamp_ns, rd.time_s};  // SensorLiveness is fed by it
    c.heard_any = true;
    const auto o = c.gaps.observe(rd.seq);
    if (o.kind == SequenceCounter::Kind::Gap && c.gaps.missing() == o.missing)
      spdlog::warn("sensor {}: {} IMU sample(s) never received (seq {} to {}); further gaps are counted "
                   "in the end-of-stream summary", id, o.missing, o.expected, o.got - 1);
  }
  if (routes_[sensor].empty()) {
    handle_unknown(id);
    return;
  }
  for (const auto& route : routes_[sensor]) {
    auto& j = joints_[route.joint];
    if (eos) {
      if (route.proximal) j.pairer.end_proximal();
      else j.pairer.end_distal();
      // The old per-reading code ended both sides of a joint whose sides name one sensor.
      if (j.config.proximal == j.config.distal) j.pairer.end_distal();
    } else if (!valid) {
      ++j.invalid;
    } else if (route.proximal) {
      j.pairer.add_proximal(rd);
    } else {
      j.pairer.add_distal(rd);
    }
  }
}

void ImuInput::count_unseen_at_end(SensorCounts& c, const std::string& sensor, std::uint64_t count) {
  // count = 0: the source does not know (UDP). Several copies of the marker: count once.
  if (count == 0 || c.ended) return;
  c.ended = true;
  const std::uint64_t known = c.received + c.gaps.missing();
  if (count > known) {
    c.unseen_at_end = count - known;
    spdlog::warn("sensor {}: {} IMU sample(s) before the first or after the last one received never arrived "
                 "(the stream had {})", sensor, count - known, count);
  }
}

void ProgressReporter::processed(const std::string& joint, std::uint64_t seq) {
  if (!w_) return;  // live: no progress topic, and no lookup per sample
  if (++count_[joint] % every_ == 0) publish(joint, seq + 1, false);
}

void ProgressReporter::publish(const std::string& joint, std::uint64_t processed_seq, bool finished) {
  if (!w_) return;
  msg::Progress p;
  p.consumer(consumer_);
  p.joint_id(joint);
  p.processed_seq(processed_seq);
  p.finished(finished);
  w_->write(&p);
}

}  // namespace jointflow::svc
