#pragma once
// MCAP "protobuf" schemas: a serialized google.protobuf.FileDescriptorSet holding the message's
// .proto file and every file it depends on, dependencies first, built at run time from the
// descriptors compiled into the program (so the schema always matches the encoder).
#include <cstdint>

#include <google/protobuf/descriptor.h>

#include "jointflow/mcap/records.hpp"

namespace jointflow::recording {

mcap::Bytes file_descriptor_set(const google::protobuf::Descriptor* d);
// Schema record: name = full message name, encoding "protobuf", data = the descriptor set.
mcap::Schema protobuf_schema(std::uint16_t id, const google::protobuf::Descriptor* d);

}  // namespace jointflow::recording
