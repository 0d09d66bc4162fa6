#include "joint_params_take.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace jointflow::svc {

void take_joint_params(dds::DataReader* reader, const LoadedConfig& cfg, PublisherWatch* fitters,
                       const std::function<void(std::size_t k, const msg::JointParameters& m, const dds::SampleInfo& info)>& on_joint) {
  msg::JointParameters m;
  dds::SampleInfo info;
  while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (fitters) fitters->observe(m.joint_id(), info);
    for (std::size_t k = 0; k < cfg.joints.size(); ++k)
      if (cfg.joints[k].id == m.joint_id()) on_joint(k, m, info);
  }
}

}  // namespace jointflow::svc
