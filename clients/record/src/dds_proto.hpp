#pragma once
// DDS samples (idl/jointflow.idl) <-> recording messages (idl/recording.proto), field for field.
// Values are copied, never recomputed, so DDS -> Protobuf -> DDS is bit-identical; replay relies
// on it. Shared by jointflow-record and jointflow-replay.
#include "jointflowPubSubTypes.h"
#include "recording.pb.h"

namespace jointflow::record {

void to_proto(const msg::ImuSample& d, recording::ImuSample& p);
void to_proto(const msg::JointParameters& d, recording::JointParameters& p);
void to_proto(const msg::JointAngle& d, recording::JointAngle& p);
void to_proto(const msg::Progress& d, recording::Progress& p);
void to_proto(const msg::ZeroCommand& d, recording::ZeroCommand& p);
void to_proto(const msg::CommandResult& d, recording::CommandResult& p);

void from_proto(const recording::ImuSample& p, msg::ImuSample& d);
void from_proto(const recording::JointParameters& p, msg::JointParameters& d);
void from_proto(const recording::JointAngle& p, msg::JointAngle& d);
void from_proto(const recording::Progress& p, msg::Progress& d);
void from_proto(const recording::ZeroCommand& p, msg::ZeroCommand& d);
void from_proto(const recording::CommandResult& p, msg::CommandResult& d);

}  // namespace jointflow::record
