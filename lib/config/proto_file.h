// Reading configuration messages from files a person writes: protobuf text
// format or JSON. The same messages travel over gRPC, so a config that works
// from a file works in a CreateSession call.
#ifndef UAVTRACK_CONFIG_PROTO_FILE_H_
#define UAVTRACK_CONFIG_PROTO_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"

namespace uavtrack::config {

enum class ProtoFormat { kText, kJson };

// JSON when the file name ends in ".json" or the text starts with '{';
// protobuf text format otherwise.
ProtoFormat DetectFormat(absl::string_view path, absl::string_view text);

// Parses `text` into `message` (cleared first). Unknown fields are errors, and
// the message names the field and, for text format, the line and column.
absl::Status ParseProto(absl::string_view text, ProtoFormat format,
                        google::protobuf::Message* message);

// Reads and parses a file; errors are prefixed with the path.
absl::Status ReadProtoFile(const std::string& path,
                           google::protobuf::Message* message);

// The message as protobuf text format, every set field included: what a user
// would write to reproduce it.
std::string ToText(const google::protobuf::Message& message);

}  // namespace uavtrack::config

#endif  // UAVTRACK_CONFIG_PROTO_FILE_H_
