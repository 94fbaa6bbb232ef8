// The generic part of decoding: one walk over a message's bytes guided by its
// MessageSchema, checking every length and count against the bytes left and
// recording where each field's value lies, and typed access to the fields by
// name (MessageRef). The per-type decoders (decode.h) read what they need
// through it, so that field order and extra fields are the definition's
// business. Large arrays are not copied: a primitive array is a position and
// a count, and an array of fixed-size messages (livox CustomPoint[]) is read
// with a precomputed per-element layout (FixedLayout).
//
// Wire rules (ROS wiki "roscpp serialization"; ROS 2 design "ROS 2 IDL" and
// DDS-XTypes 1.3 section 7.4.1, XCDR1 as Fast-CDR writes it):
//   ROS 1: little-endian, no padding, strings and sequences prefixed by a
//     uint32 count, strings without NUL, time = uint32 secs + uint32 nsecs.
//   CDR: a 4-byte encapsulation header (0x00 0x01 little-endian, 0x00 0x00
//     big-endian); every primitive aligned to its size (8 bytes at most),
//     counted from the byte after the header; strings prefixed by a uint32
//     length that includes the NUL; sequences by a uint32 count; an empty
//     array has no padding; nested messages have no alignment of their own.
#ifndef UAVTRACK_ROSMSG_MESSAGE_READER_H_
#define UAVTRACK_ROSMSG_MESSAGE_READER_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/rosmsg/message_schema.h"

namespace uavtrack::rosmsg {

// A message's bytes after the CDR encapsulation header (all of them in ROS 1).
struct MessageBytes {
  absl::Span<const uint8_t> body;
  uint32_t header_size = 0;  // added to body offsets in error messages
  bool big_endian = false;
};

// Checks the CDR encapsulation header: Unimplemented for parameter-list and
// XCDR2 kinds, InvalidArgument for fewer than 4 bytes or an unknown kind.
absl::StatusOr<MessageBytes> OpenMessage(const MessageSchema& schema, absl::Span<const uint8_t> bytes);

struct MessageNode;

// Where one field's value lies in MessageBytes::body.
struct FieldNode {
  uint32_t offset = 0;  // the value (strings, arrays: after the count and the alignment)
  uint32_t count = 1;   // strings: bytes without NUL; arrays: elements
  // A nested message (one element), or the elements of an array of
  // variable-size messages. Arrays of fixed-size messages stay unexpanded.
  std::vector<MessageNode> elements;
};

struct MessageNode {
  int message = 0;  // index into MessageSchema::messages()
  std::vector<FieldNode> fields;  // one per field of the message, in order
};

// Walks the message, or only its first `max_root_fields` fields (the header
// of a stamped message). InvalidArgument naming the type, the field path and
// the byte offset for anything out of bounds or over a declared bound.
absl::StatusOr<MessageNode> WalkMessage(const MessageSchema& schema, const MessageBytes& bytes,
                                        size_t max_root_fields = std::numeric_limits<size_t>::max());

// One element of an array of fixed-size messages. In ROS 1 elements are
// packed; in CDR an element's padding depends on where it starts modulo 8,
// so the layout is computed per start phase.
struct FixedLayout {
  std::vector<uint32_t> field_offsets;  // each top-level field, from the element's start
  uint32_t stride = 0;  // to where the next element starts (its first primitive, aligned)
  uint32_t extent = 0;  // to the end of the element's last byte
};
FixedLayout LayoutFixedMessage(const MessageSchema& schema, int message, uint32_t start_phase);
// CDR alignment of a message's first primitive, where an element of an array
// of it starts (1 in ROS 1).
uint32_t FirstAlignment(const MessageSchema& schema, int message);

template <typename T>
T LoadScalar(const uint8_t* at, bool big_endian) {
  T value;
  if (!big_endian) {
    std::memcpy(&value, at, sizeof(T));
    return value;
  }
  uint8_t reversed[sizeof(T)];
  for (size_t i = 0; i < sizeof(T); ++i) reversed[i] = at[sizeof(T) - 1 - i];
  std::memcpy(&value, reversed, sizeof(T));
  return value;
}

// The numeric primitive at `at` as a double (bool as 0/1).
double LoadNumber(FieldType type, const uint8_t* at, bool big_endian);

struct PrimitiveArray {
  FieldType type = FieldType::kUint8;
  const uint8_t* data = nullptr;
  uint32_t count = 0;
};

struct FixedMessageArray {
  int message = 0;
  uint32_t offset = 0;  // body offset of the first element
  uint32_t count = 0;
};

// Typed access by field name to a walked message. Errors are
// InvalidArgument naming the root type and the field path: a missing field,
// a field of another kind than asked for.
class MessageRef {
 public:
  MessageRef(const MessageSchema& schema, const MessageBytes& bytes, const MessageNode& node, std::string path)
      : schema_(&schema), bytes_(&bytes), node_(&node), path_(std::move(path)) {}

  const MessageDefinition& definition() const { return schema_->message(node_->message); }
  bool Has(absl::string_view field) const;
  absl::StatusOr<MessageRef> Message(absl::string_view field) const;
  absl::StatusOr<double> Number(absl::string_view field) const;  // any numeric scalar
  absl::StatusOr<int64_t> Integer(absl::string_view field) const;  // integer or bool scalar
  absl::StatusOr<std::string> String(absl::string_view field) const;
  // A ROS 1 time, or a message with sec/secs and nanosec/nsec/nsecs (ROS 2
  // builtin_interfaces/Time), as nanoseconds.
  absl::StatusOr<int64_t> TimeNs(absl::string_view field) const;
  absl::StatusOr<PrimitiveArray> Array(absl::string_view field) const;
  absl::StatusOr<FixedMessageArray> FixedMessages(absl::string_view field) const;
  absl::StatusOr<std::vector<MessageRef>> Messages(absl::string_view field) const;
  const std::string& path() const { return path_; }

 private:
  absl::StatusOr<int> Find(absl::string_view field) const;
  absl::Status Wrong(absl::string_view field, absl::string_view expected) const;
  std::string FieldPath(absl::string_view field) const;

  const MessageSchema* schema_;
  const MessageBytes* bytes_;
  const MessageNode* node_;
  std::string path_;
};

}  // namespace uavtrack::rosmsg

#endif  // UAVTRACK_ROSMSG_MESSAGE_READER_H_
