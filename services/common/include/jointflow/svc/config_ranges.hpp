#pragma once
// Range checks of every scalar field of a parsed config (idl/config.proto documents each range
// next to its field). One table row per field: a new field gets a row here (or, for estimator
// parameters, in the core's fitter/fusion/zero tables), and config_ranges_test fails for a
// numeric or enum field without one.
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <string>
#include <vector>

#include "jointflow/param_range.hpp"
#include "jointflow/status.hpp"

namespace jointflow::svc {

// The range table of a config message's numeric fields (by message name, e.g. "LockstepConfig"),
// or nullptr if it has none. FitterConfig, FusionConfig and ZeroReferenceConfig return the core's.
const std::vector<ParamRange>* config_ranges(const std::string& message_name);

// Walks every field set in `m` (recursively) and returns the first one outside its range, as
// "<file>:<line>:<col>: <path>.<field> ...": numbers against config_ranges(), enums against their
// defined values (the text parser accepts any number for an enum), ids (Sensor.id, Joint.id) as
// 1-64 characters of [A-Za-z0-9_.-], every other string up to 4096 bytes.
Status check_config_ranges(const google::protobuf::Message& m,
                           const google::protobuf::TextFormat::ParseInfoTree* tree,
                           const std::string& file);

}  // namespace jointflow::svc
