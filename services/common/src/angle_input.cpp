#include "jointflow/svc/angle_input.hpp"

#include <spdlog/spdlog.h>

#include "jointflow/svc/angle_frame_codec.hpp"

namespace jointflow::svc {

bool AngleInput::open(DdsNode& node) {
  per_sample_ = node.reader(TopicId::Angle);
  frames_ = node.reader(TopicId::AngleFrame);
  if (!per_sample_ || !frames_) return false;
  for (auto* r : {per_sample_, frames_}) {
    r->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
    waitset_.attach_condition(r->get_statuscondition());
  }
  return true;
}

void AngleInput::close() {
  for (auto* r : {per_sample_, frames_})
    if (r) waitset_.detach_condition(r->get_statuscondition());
  per_sample_ = frames_ = nullptr;
}

void AngleInput::wait(int timeout_ms) {
  dds::ConditionSeq active;
  waitset_.wait(active, {timeout_ms / 1000, static_cast<std::uint32_t>(timeout_ms % 1000) * 1'000'000u});
}

int AngleInput::take(const std::function<void(const msg::JointAngle&)>& fn) {
  int n = 0;
  dds::SampleInfo info;
  if (per_sample_)
    while (per_sample_->take_next_sample(&angle_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // instance state changes carry no sample
      fn(angle_);
      ++n;
    }
  if (!frames_) return n;
  dds::LoanableSequence<msg::AngleFrame> data;
  dds::SampleInfoSeq infos;
  while (frames_->take(data, infos, 32) == ReturnCode_t::RETCODE_OK) {
    for (dds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
      if (!infos[i].valid_data) continue;
      const msg::AngleFrame& f = data[i];
      if (f.angles().size() > msg::ANGLE_FRAME_MAX_ANGLES) {
        if (frames_oversize_++ == 0)
          spdlog::warn("jointflow/angle_frame: frame of {} angles rejected (at most {})", f.angles().size(),
                       msg::ANGLE_FRAME_MAX_ANGLES);
        continue;
      }
      if (have_seq_ && f.frame_seq() > next_frame_seq_) frames_missing_ += f.frame_seq() - next_frame_seq_;
      have_seq_ = true;
      next_frame_seq_ = f.frame_seq() + 1;  // a lower one: a restarted fusion, the new baseline
      for (const auto& s : f.angles()) {
        to_joint_angle(s, f.publish_ns(), angle_);
        fn(angle_);
        ++n;
      }
    }
    frames_->return_loan(data, infos);
  }
  return n;
}

}  // namespace jointflow::svc
