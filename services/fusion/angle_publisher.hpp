#pragma once
// How jointflow-fusion puts its angles on DDS (config dds.angle_layout):
// - FRAMES (default): the angles of one pass over the joints are collected and written as one
//   AngleFrame on jointflow/angle_frame when the pass ends (flush()), or earlier when a frame is
//   full (ANGLE_FRAME_MAX_ANGLES);
// - PER_SAMPLE: one JointAngle per angle on jointflow/angle, written at once.
// Lockstep: the writer is flow-controlled (never overwrites what a reliable reader, a recorder,
// has not acknowledged), in either layout.
#include <cstdint>

#include "jointflow/svc/angle_frame_codec.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

class AnglePublisher {
 public:
  AnglePublisher(DdsNode& node, bool frames, bool lockstep, int joints);
  bool ok() const { return writer_ != nullptr; }
  bool frames() const { return frames_; }
  // Publishes `a` (per sample: now, with publish_ns set now; frames: with the frame).
  void publish(msg::JointAngle& a);
  // Writes the pending frame, if any (a no-op per sample).
  void flush();
  // Angles that could not be written (a failed frame counts each of its angles).
  std::uint64_t write_failures() const { return failures_; }

 private:
  bool frames_;
  dds::DataWriter* writer_ = nullptr;
  AngleFrameBuilder builder_;
  std::uint64_t failures_ = 0;
};

}  // namespace jointflow::svc
