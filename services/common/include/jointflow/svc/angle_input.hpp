#pragma once
// The consumer side of the angle topics, for the monitor, the web view and the benchmark: takes
// AngleFrames (jointflow/angle_frame, the default dds.angle_layout) and per-sample JointAngles
// (jointflow/angle: layout PER_SAMPLE, and jointflow-replay), and hands every angle to the caller
// as a JointAngle, so a consumer does not care which layout the fusion uses.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <cstdint>
#include <functional>

#include "jointflow/svc/dds.hpp"
#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

class AngleInput {
 public:
  AngleInput() = default;
  AngleInput(const AngleInput&) = delete;
  AngleInput& operator=(const AngleInput&) = delete;
  ~AngleInput() { close(); }
  // Creates the readers of both layouts on `node`; false (logged) if one cannot be created.
  bool open(DdsNode& node);
  // Detaches the readers from the wait set; must run before the DdsNode deletes the readers.
  void close();
  // Waits up to `timeout_ms` for data on either reader (returns at once if some is there).
  void wait(int timeout_ms);
  // Takes every angle both readers hold now (per-sample ones first, then the frames' in order),
  // calls `fn` for each; returns how many.
  int take(const std::function<void(const msg::JointAngle&)>& fn);
  // Frames never received (frame_seq gaps; a restarted fusion starts again from 0) and frames
  // rejected for holding more angles than the type's bound (not written by a fusion).
  std::uint64_t frames_missing() const { return frames_missing_; }
  std::uint64_t frames_oversize() const { return frames_oversize_; }
  dds::DataReader* per_sample_reader() { return per_sample_; }
  dds::DataReader* frame_reader() { return frames_; }

 private:
  dds::DataReader* per_sample_ = nullptr;
  dds::DataReader* frames_ = nullptr;
  dds::WaitSet waitset_;
  msg::JointAngle angle_;
  bool have_seq_ = false;
  std::uint64_t next_frame_seq_ = 0;
  std::uint64_t frames_missing_ = 0;
  std::uint64_t frames_oversize_ = 0;
};

}  // namespace jointflow::svc
