#include "angle_publisher.hpp"

#include "jointflow/svc/process.hpp"

namespace jointflow::svc {

AnglePublisher::AnglePublisher(DdsNode& node, bool frames, bool lockstep, int joints) : frames_(frames) {
  // A frame writer has one instance (no key), so the whole in-flight window is its own.
  const int window = lockstep ? flow_window_per_instance(frames ? 1 : joints) : 0;
  writer_ = node.writer(frames ? TopicId::AngleFrame : TopicId::Angle, window);
}

void AnglePublisher::publish(msg::JointAngle& a) {
  if (!frames_) {
    a.publish_ns(monotonic_ns());
    if (!write_flow_controlled(writer_, &a)) ++failures_;  // waits in lockstep
    return;
  }
  if (builder_.full()) flush();
  builder_.add(a);
}

void AnglePublisher::flush() {
  if (!frames_ || builder_.empty()) return;
  auto& f = builder_.seal(monotonic_ns());
  if (!write_flow_controlled(writer_, &f)) failures_ += f.angles().size();  // waits in lockstep
  builder_.clear();
}

}  // namespace jointflow::svc
