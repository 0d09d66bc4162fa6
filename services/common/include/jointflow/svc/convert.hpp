#pragma once
// Core structs <-> DDS messages. Doubles are copied, never recomputed, so a ParamsUpdate rebuilt
// from a JointParameters sample is bit-identical to the fitter's.
#include <string>

#include "jointflow/fusion.hpp"
#include "jointflow/params_update.hpp"
#include "jointflowPubSubTypes.h"

namespace jointflow::svc {

void to_msg(const ParamsUpdate& u, msg::JointParameters& m);  // joint_id/session/first_seq: caller
ParamsUpdate from_msg(const msg::JointParameters& m);
void to_msg(const AngleOutput& a, msg::JointAngle& m);         // joint_id/seq/stamps: caller

}  // namespace jointflow::svc
