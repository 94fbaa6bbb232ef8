#include "lib/viz/descriptor_set.h"

#include <set>

#include <google/protobuf/descriptor.pb.h>

namespace uavtrack::viz {
namespace {

void AddFileAfterItsImports(const google::protobuf::FileDescriptor& file, std::set<std::string>* added,
                            google::protobuf::FileDescriptorSet* set) {
  if (!added->insert(file.name()).second) return;
  for (int i = 0; i < file.dependency_count(); ++i) AddFileAfterItsImports(*file.dependency(i), added, set);
  file.CopyTo(set->add_file());
}

}  // namespace

std::string SerializedFileDescriptorSet(const google::protobuf::Descriptor& message) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> added;
  AddFileAfterItsImports(*message.file(), &added, &set);
  return set.SerializeAsString();
}

}  // namespace uavtrack::viz
