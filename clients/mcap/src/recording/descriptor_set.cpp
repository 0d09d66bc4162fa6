#include "jointflow/recording/descriptor_set.hpp"

#include <set>
#include <string>

#include <google/protobuf/descriptor.pb.h>

namespace jointflow::recording {

namespace {

// Post-order walk: a file is added after all of its dependencies, as readers that build a
// descriptor pool file by file expect.
void add_file(const google::protobuf::FileDescriptor* f, std::set<std::string>& seen,
              google::protobuf::FileDescriptorSet& out) {
  if (!seen.insert(f->name()).second) return;
  for (int i = 0; i < f->dependency_count(); ++i) add_file(f->dependency(i), seen, out);
  f->CopyTo(out.add_file());
}

}  // namespace

mcap::Bytes file_descriptor_set(const google::protobuf::Descriptor* d) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> seen;
  add_file(d->file(), seen, set);
  const std::string bytes = set.SerializeAsString();
  return mcap::Bytes(bytes.begin(), bytes.end());
}

mcap::Schema protobuf_schema(std::uint16_t id, const google::protobuf::Descriptor* d) {
  return mcap::Schema{id, d->full_name(), "protobuf", file_descriptor_set(d)};
}

}  // namespace jointflow::recording
