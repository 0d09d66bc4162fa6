#pragma once
// The consumer side of the IMU topics for the fitter and the fusion: takes ImuFrames
// (jointflow/imu_frame, the default layout) and per-reading ImuSamples (jointflow/imu, gateway
// imu_layout PER_READING), many at once, and hands each reading to the pairer of every joint that
// uses its sensor (a shank sensor feeds both knee and ankle). Also reports lockstep progress on
// jointflow/progress.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/imu_frame_codec.hpp"
#include "jointflow/svc/pairing.hpp"
#include "jointflow/svc/publisher_watch.hpp"
#include "jointflow/svc/sequence_gaps.hpp"

namespace jointflow::svc {

// One joint as the IMU input serves it: its config and the pairer of its two sensors.
struct JointPairing {
  JointConfig config;  // the joint it pairs for
  JointPairer pairer;
  std::uint64_t invalid = 0;  // readings without valid gyro+accel, not used
};

// A sensor's newest sample (not an end marker) as it was taken from the reader.
struct HeardSample {
  std::int64_t taken_ns = 0;      // CLOCK_MONOTONIC when take() got it
  std::int64_t timestamp_ns = 0;  // its gateway timestamp
  double time_s = 0.0;            // its source time
};

class ImuInput {
 public:
  explicit ImuInput(const LoadedConfig& cfg);
  ~ImuInput();
  // Creates the readers of both layouts on `node`; false (logged) if one cannot be created.
  bool open(DdsNode& node);
  // Detaches the readers from the wait set. Must run before the DdsNode deletes the readers (the
  // destructor does it too, which is too late when the node is reset first: the fitter hung at
  // shutdown, touching a deleted reader's condition).
  void close();
  // Waits up to `timeout_ms` for data on either reader, then takes everything both hold; returns
  // how many readings were taken (markers included).
  int wait_and_take(int timeout_ms);
  // Takes every ImuSample / ImuFrame the reader holds now, in batches; returns readings taken.
  int take(dds::DataReader* r);
  int take_frames(dds::DataReader* r);
  // Of the last wait_and_take(): the most samples of one instance it took (frames: one instance
  // per gateway; per-reading samples: per sensor, estimated as the samples over the sensors).
  std::size_t last_take_per_instance() const { return last_per_instance_; }
  const FrameRejects& frame_rejects() const { return decoder_.rejects(); }
  std::vector<JointPairing>& joints() { return joints_; }
  // IMU samples never received of this joint's two sensors: sequence gaps, plus, once a sensor's
  // end-of-stream marker says how many samples its stream had (replays), the ones before the
  // first and after the last received (a lossy best-effort link loses those too).
  std::uint64_t missing(const JointPairing& j) const { return missing(j.config.proximal) + missing(j.config.distal); }
  // The sensor's newest sample, or nullptr if none was taken yet (SensorLiveness is fed by it).
  const HeardSample* heard(const std::string& sensor) const {
    const SensorCounts* c = counts(sensor);
    return c && c->heard_any ? &c->heard : nullptr;
  }

 private:
  // One reading of a configured sensor (index into table_), either layout.
  void handle(std::size_t sensor, const StampedReading& rd, std::uint16_t flags);
  void handle_unknown(const std::string& sensor_id);
  struct Route {  // a joint using a sensor, and as which side
    std::size_t joint;
    bool proximal;
  };
  std::vector<JointPairing> joints_;
  SensorTable table_;
  std::vector<std::vector<Route>> routes_;  // per sensor index
  ImuFrameDecoder decoder_;
  std::vector<DecodedReading> decoded_;  // reused per batch
  dds::DataReader* samples_r_ = nullptr;
  dds::DataReader* frames_r_ = nullptr;
  dds::WaitSet waitset_;
  std::uint64_t rejected_logged_ = 0;
  // What is counted of one configured sensor, by its table index: a reading costs no lookup by
  // name (three std::map<std::string> lookups per reading were a few per cent of the fusion).
  struct SensorCounts {
    SequenceCounter gaps;
    std::uint64_t received = 0;       // samples (not markers)
    std::uint64_t unseen_at_end = 0;  // see missing()
    bool ended = false;               // its end marker came
    bool heard_any = false;
    HeardSample heard;                // its newest sample
  };
  std::vector<SensorCounts> counts_;  // per table index
  const SensorCounts* counts(const std::string& sensor) const {
    const int i = table_.index(sensor);
    return i < 0 ? nullptr : &counts_[static_cast<std::size_t>(i)];
  }
  std::uint64_t missing(const std::string& sensor) const {
    const SensorCounts* c = counts(sensor);
    return c ? c->gaps.missing() + c->unseen_at_end : 0;
  }
  void count_unseen_at_end(SensorCounts& c, const std::string& sensor, std::uint64_t count);
  PublisherWatch publishers_;  // a second gateway publishing one of our sensor ids
  PublisherWatch frame_publishers_;  // a second gateway publishing frames
  std::uint64_t unknown_ = 0;
  std::size_t last_per_instance_ = 0;
  std::size_t frames_taken_ = 0, samples_taken_ = 0;  // by the current wait_and_take()
};

// Lockstep flow control: tells the gateway how far this consumer has got, per joint.
class ProgressReporter {
 public:
  ProgressReporter(dds::DataWriter* w, std::string consumer, unsigned every)
      : w_(w), consumer_(std::move(consumer)), every_(every ? every : 1) {}
  // Call after each processed sample (seq = proximal seq); publishes every `every` samples.
  void processed(const std::string& joint, std::uint64_t seq);
  void publish(const std::string& joint, std::uint64_t processed_seq, bool finished);

 private:
  dds::DataWriter* w_;
  std::string consumer_;
  unsigned every_;
  std::map<std::string, std::uint64_t> count_;  // per joint
};

}  // namespace jointflow::svc
