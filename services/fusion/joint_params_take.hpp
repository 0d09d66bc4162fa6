#pragma once
// The one take-loop of the fusion's two parameter readers: jointflow/params (live, LiveParams)
// and jointflow/boundary (lockstep, LockstepBoundaries) carry the same JointParameters, keyed by
// joint, and both hand each to the joints of this config it is for.
#include <cstddef>
#include <functional>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/publisher_watch.hpp"
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

// Takes every sample waiting on `reader`: skips those without data (disposals, unregistrations),
// tells `fitters` (may be null) each valid sample's writer, and calls `on_joint(k, m, info)` for every
// joint k of `cfg` (config order) whose id is m's joint_id. A sample for no configured joint is
// taken and dropped (another system's joint on the same domain).
void take_joint_params(dds::DataReader* reader, const LoadedConfig& cfg, PublisherWatch* fitters,
                       const std::function<void(std::size_t k, const msg::JointParameters& m, const dds::SampleInfo& info)>& on_joint);

}  // namespace jointflow::svc
