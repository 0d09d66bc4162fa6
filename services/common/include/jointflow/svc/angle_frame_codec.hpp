#pragma once
// Packing of the fusion's angles into AngleFrames (idl/jointflow.idl, topic jointflow/angle_frame)
// and unpacking them into the JointAngle every consumer already handles. No DDS here beyond the
// generated types: unit-tested without a participant.
#include <cstdint>

#include "jointflow.h"

namespace jointflow::svc {

// JointAngle <-> one AngleSample of a frame. The frame's publish_ns is every angle's publish_ns.
// Precondition of to_angle_sample: ids within ANGLE_ID_MAX (the config loader checks joint and
// sensor ids, so a fusion never holds a longer one).
void to_angle_sample(const msg::JointAngle& a, msg::AngleSample& s);
void to_joint_angle(const msg::AngleSample& s, std::int64_t frame_publish_ns, msg::JointAngle& a);

// Collects the angles of one fusion pass into a frame of at most ANGLE_FRAME_MAX_ANGLES.
class AngleFrameBuilder {
 public:
  bool full() const { return frame_.angles().size() >= msg::ANGLE_FRAME_MAX_ANGLES; }
  bool empty() const { return frame_.angles().empty(); }
  std::size_t pending() const { return frame_.angles().size(); }
  void add(const msg::JointAngle& a);  // precondition: !full()
  // The pending frame, stamped with the next frame_seq and `publish_ns`; the caller writes it,
  // then calls clear().
  msg::AngleFrame& seal(std::int64_t publish_ns);
  void clear() { frame_.angles().clear(); }

 private:
  msg::AngleFrame frame_;
  std::uint64_t next_seq_ = 0;
};

}  // namespace jointflow::svc
