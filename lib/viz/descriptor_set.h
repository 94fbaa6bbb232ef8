// The schema data of a protobuf channel in MCAP: a serialized
// google.protobuf.FileDescriptorSet holding the message's .proto file and
// every file it imports, directly or not (MCAP's well-known encodings
// appendix, "protobuf" schema encoding), built at run time from the
// generated descriptors so that it always matches the code that encodes.
#ifndef UAVTRACK_VIZ_DESCRIPTOR_SET_H_
#define UAVTRACK_VIZ_DESCRIPTOR_SET_H_

#include <string>

#include <google/protobuf/descriptor.h>

namespace uavtrack::viz {

// Files in dependency order (each after the files it imports), each once.
std::string SerializedFileDescriptorSet(const google::protobuf::Descriptor& message);

}  // namespace uavtrack::viz

#endif  // UAVTRACK_VIZ_DESCRIPTOR_SET_H_
