// A ROS message type's layout, parsed from its definition text, so that
// recordings are decoded from the definitions they store (a ROS 1 bag's
// connection header, an MCAP "ros1msg"/"ros2msg" schema) rather than from
// compiled-in structs: driver versions differ in field order and extra fields
// (livox CustomMsg), and no ROS installation is needed.
//
// The text is the concatenated .msg form: the type's own definition, then
// each dependency after a line of '=' and a line "MSG: pkg/Type" (ROS wiki
// "ROS/Technical Overview", connection header "message_definition"; rosbag2's
// MCAP "ros2msg" schemas use the same form). Handled: comments, constants
// (skipped), ROS 2 default values (skipped), bounded strings "string<=N" and
// sequences "T[<=N]", fixed arrays "T[N]", the builtin types, "Header"
// meaning std_msgs/Header, names relative to the containing package, and
// "pkg/msg/Type" spelled for "pkg/Type".
#ifndef UAVTRACK_ROSMSG_MESSAGE_SCHEMA_H_
#define UAVTRACK_ROSMSG_MESSAGE_SCHEMA_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavtrack::rosmsg {

// How a message's bytes are laid out: ROS 1 serialization (ROS wiki "roscpp
// serialization": little-endian, packed, uint32 lengths, strings without NUL)
// or ROS 2's CDR (ROS 2 design "ROS 2 IDL" on DDS-XTypes XCDR1: a 4-byte
// encapsulation header, primitives aligned to their size, strings with NUL).
enum class Encoding { kRos1, kCdr };

enum class FieldType : uint8_t {
  kBool, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64, kFloat32, kFloat64,
  kString, kWstring,
  kTime,      // ROS 1 time: uint32 secs, uint32 nsecs
  kDuration,  // ROS 1 duration: int32 secs, int32 nsecs
  kMessage,   // a nested message: FieldSchema::message names it
};

enum class ArrayKind : uint8_t { kNone, kFixed, kSequence };

struct FieldSchema {
  std::string name;
  FieldType type = FieldType::kUint8;
  int message = -1;  // index into MessageSchema::messages() when type == kMessage
  ArrayKind array = ArrayKind::kNone;
  uint32_t fixed_length = 0;   // elements of a fixed array "T[N]"
  uint32_t sequence_bound = 0;  // "T[<=N]"; 0 when unbounded
  uint32_t string_bound = 0;    // "string<=N"; 0 when unbounded
};

struct MessageDefinition {
  std::string type;  // "pkg/Name"
  std::vector<FieldSchema> fields;
  // No strings or sequences, also in nested messages: every instance has the
  // same wire size (ROS 1) or the same layout for a given start alignment (CDR).
  bool fixed_size = false;
  uint32_t ros1_size = 0;  // wire bytes in ROS 1 when fixed_size
};

// Bytes of one primitive on the wire (time and duration: 8); 0 for strings
// and messages.
uint32_t PrimitiveSize(FieldType type);
// CDR alignment of a primitive: its size, 4 for time and duration.
uint32_t PrimitiveAlignment(FieldType type);
bool IsNumeric(FieldType type);

class MessageSchema {
 public:
  // `type` as a file names it: "sensor_msgs/PointCloud2" or
  // "sensor_msgs/msg/PointCloud2". An empty `definition` means the built-in
  // definition of a known type (builtin_definitions.h); NotFound naming the
  // type for any other. InvalidArgument naming the type and the line for a
  // malformed definition; NotFound for a dependency the text lacks.
  static absl::StatusOr<MessageSchema> Parse(std::string_view type, std::string_view definition,
                                             Encoding encoding);

  // The type as given to Parse.
  const std::string& type() const { return type_; }
  Encoding encoding() const { return encoding_; }
  // messages()[0] is the root type; the others are its dependencies.
  const std::vector<MessageDefinition>& messages() const { return messages_; }
  const MessageDefinition& root() const { return messages_[0]; }
  const MessageDefinition& message(int index) const { return messages_[static_cast<size_t>(index)]; }
  // Index of the field `name` of `message`, -1 when it has none.
  int FieldIndex(int message, absl::string_view name) const;

 private:
  std::string type_;
  Encoding encoding_ = Encoding::kRos1;
  std::vector<MessageDefinition> messages_;
};

// "pkg/msg/Name" as "pkg/Name"; other names unchanged.
std::string NormalizeTypeName(absl::string_view type);

}  // namespace uavtrack::rosmsg

#endif  // UAVTRACK_ROSMSG_MESSAGE_SCHEMA_H_
