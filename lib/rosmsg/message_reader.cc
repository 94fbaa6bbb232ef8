#include "lib/rosmsg/message_reader.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"

namespace uavtrack::rosmsg {
namespace {

// The field being walked, as a chain up to the root; turned into text only
// for an error.
struct WalkPath {
  const WalkPath* parent = nullptr;
  absl::string_view name;
  int64_t index = -1;  // element of an array, -1 for the field itself
};

std::string PathText(const WalkPath* path) {
  std::vector<const WalkPath*> chain;
  for (; path != nullptr; path = path->parent) chain.push_back(path);
  std::string text;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    if ((*it)->index >= 0) {
      absl::StrAppend(&text, "[", (*it)->index, "]");
    } else {
      absl::StrAppend(&text, text.empty() ? "" : ".", (*it)->name);
    }
  }
  return text.empty() ? "(message)" : text;
}

class MessageWalker {
 public:
  MessageWalker(const MessageSchema& schema, const MessageBytes& bytes)
      : schema_(schema), bytes_(bytes), cdr_(schema.encoding() == Encoding::kCdr) {}

  absl::Status WalkFields(int message, const WalkPath* path, MessageNode* out, size_t max_fields);

 private:
  absl::Status WalkField(const FieldSchema& field, const WalkPath* path, FieldNode* out);
  absl::Status WalkSingle(const FieldSchema& field, const WalkPath* path, FieldNode* out);
  absl::Status WalkArray(const FieldSchema& field, uint32_t count, const WalkPath* path, FieldNode* out);
  absl::Status WalkFixedMessages(const FieldSchema& field, uint32_t count, const WalkPath* path, FieldNode* out);
  absl::Status WalkString(const FieldSchema& field, const WalkPath* path, uint32_t* offset, uint32_t* length);
  absl::Status Align(uint32_t alignment, const WalkPath* path);
  absl::Status Skip(uint64_t bytes, const WalkPath* path, absl::string_view what);
  absl::StatusOr<uint32_t> ReadCount(const WalkPath* path, absl::string_view what);
  absl::Status Error(const WalkPath* path, absl::string_view what) const { return ErrorAt(path, what, pos_); }
  absl::Status ErrorAt(const WalkPath* path, absl::string_view what, size_t at) const;
  size_t remaining() const { return bytes_.body.size() - pos_; }

  const MessageSchema& schema_;
  const MessageBytes& bytes_;
  const bool cdr_;
  size_t pos_ = 0;
};

// Stride and extent of a fixed-size message's elements in CDR by start
// phase (offset mod 8), computed when first needed.
class PhaseStrides {
 public:
  PhaseStrides(const MessageSchema& schema, int message) : schema_(schema), message_(message) {}
  uint64_t stride(uint64_t phase) { return Get(phase).stride; }
  uint64_t extent(uint64_t phase) { return Get(phase).extent; }

 private:
  const FixedLayout& Get(uint64_t phase) {
    if (!known_[phase]) {
      layouts_[phase] = LayoutFixedMessage(schema_, message_, static_cast<uint32_t>(phase));
      known_[phase] = true;
    }
    return layouts_[phase];
  }
  const MessageSchema& schema_;
  int message_;
  FixedLayout layouts_[8];
  bool known_[8] = {};
};

// Where `count` (> 0) elements starting at `start` end. The start phases
// follow phase -> (phase + stride) mod 8, which enters a cycle within 8
// elements; whole cycles are skipped at once, so a 20k-point CustomPoint[]
// costs a few steps, not 20k. Saturates at UINT64_MAX.
uint64_t CdrArrayEnd(PhaseStrides* strides, uint64_t start, uint32_t count) {
  uint64_t at = start;
  uint32_t i = 0;
  for (; i + 1 < count && i < 8; ++i) at += strides->stride(at % 8);
  if (i + 1 < count) {
    uint64_t period = 0, period_bytes = 0, probe = at;
    do {
      const uint64_t step = strides->stride(probe % 8);
      probe += step, period_bytes += step, ++period;
    } while (probe % 8 != at % 8);
    const uint64_t cycles = (count - 1 - i) / period;
    uint64_t skipped = 0;
    if (__builtin_mul_overflow(cycles, period_bytes, &skipped) || __builtin_add_overflow(at, skipped, &at)) {
      return std::numeric_limits<uint64_t>::max();
    }
    i += static_cast<uint32_t>(cycles * period);
  }
  for (; i + 1 < count; ++i) at += strides->stride(at % 8);
  return at + strides->extent(at % 8);
}

// `at` is where the value in question starts (after its count or length).
absl::Status MessageWalker::ErrorAt(const WalkPath* path, absl::string_view what, size_t at) const {
  return absl::InvalidArgumentError(absl::StrCat(schema_.root().type, ": field ", PathText(path), ": ", what,
                                                 " at byte ", at + bytes_.header_size, " of ",
                                                 bytes_.body.size() + bytes_.header_size));
}

absl::Status MessageWalker::Align(uint32_t alignment, const WalkPath* path) {
  if (!cdr_ || alignment <= 1) return absl::OkStatus();
  const size_t padding = (alignment - pos_ % alignment) % alignment;
  return Skip(padding, path, "alignment padding runs past the end");
}

absl::Status MessageWalker::Skip(uint64_t bytes, const WalkPath* path, absl::string_view what) {
  if (bytes > remaining()) return Error(path, what);
  pos_ += static_cast<size_t>(bytes);
  return absl::OkStatus();
}

absl::StatusOr<uint32_t> MessageWalker::ReadCount(const WalkPath* path, absl::string_view what) {
  UAVTRACK_RETURN_IF_ERROR(Align(4, path));
  if (remaining() < 4) return Error(path, absl::StrCat("the ", what, " is cut off"));
  const uint32_t count = LoadScalar<uint32_t>(bytes_.body.data() + pos_, bytes_.big_endian);
  pos_ += 4;
  return count;
}

absl::Status MessageWalker::WalkString(const FieldSchema& field, const WalkPath* path, uint32_t* offset,
                                       uint32_t* length) {
  if (field.type == FieldType::kWstring) {
    return absl::UnimplementedError(absl::StrCat(schema_.root().type, ": field ", PathText(path),
                                                 ": wstring has no fixed wire form (implementation-defined)"));
  }
  UAVTRACK_ASSIGN_OR_RETURN(uint32_t size, ReadCount(path, "string length"));
  *offset = static_cast<uint32_t>(pos_);
  if (size > remaining()) {
    return Error(path, absl::StrCat("a string of ", size, " bytes runs past the end"));
  }
  *length = size;
  // CDR counts the terminating NUL; an empty CDR string may also be written
  // with length 0.
  if (cdr_ && size > 0) {
    if (bytes_.body[pos_ + size - 1] != 0) return Error(path, "a CDR string without its terminating NUL");
    *length = size - 1;
  }
  if (field.string_bound != 0 && *length > field.string_bound) {
    return Error(path, absl::StrCat("a string of ", *length, " bytes over its bound ", field.string_bound));
  }
  pos_ += size;
  return absl::OkStatus();
}

absl::Status MessageWalker::WalkSingle(const FieldSchema& field, const WalkPath* path, FieldNode* out) {
  if (field.type == FieldType::kMessage) {
    out->elements.resize(1);
    return WalkFields(field.message, path, &out->elements[0], std::numeric_limits<size_t>::max());
  }
  if (field.type == FieldType::kString || field.type == FieldType::kWstring) {
    return WalkString(field, path, &out->offset, &out->count);
  }
  UAVTRACK_RETURN_IF_ERROR(Align(PrimitiveAlignment(field.type), path));
  out->offset = static_cast<uint32_t>(pos_);
  return Skip(PrimitiveSize(field.type), path, "the value is cut off");
}

absl::Status MessageWalker::WalkFixedMessages(const FieldSchema& field, uint32_t count, const WalkPath* path,
                                              FieldNode* out) {
  if (count == 0) {
    out->offset = static_cast<uint32_t>(pos_);
    return absl::OkStatus();
  }
  UAVTRACK_RETURN_IF_ERROR(Align(FirstAlignment(schema_, field.message), path));
  out->offset = static_cast<uint32_t>(pos_);
  if (!cdr_) {
    const uint64_t size = uint64_t{schema_.message(field.message).ros1_size} * count;
    return Skip(size, path, absl::StrCat(count, " elements of ", size, " bytes run past the end"));
  }
  PhaseStrides strides(schema_, field.message);
  if (strides.extent(pos_ % 8) == 0) return absl::OkStatus();  // elements of no bytes, e.g. "uint8[0] none"
  if (count > remaining()) return Error(path, absl::StrCat(count, " elements cannot fit the bytes left"));
  const uint64_t end = CdrArrayEnd(&strides, pos_, count);
  if (end > bytes_.body.size()) return Error(path, absl::StrCat(count, " elements run past the end"));
  pos_ = static_cast<size_t>(end);
  return absl::OkStatus();
}

absl::Status MessageWalker::WalkArray(const FieldSchema& field, uint32_t count, const WalkPath* path,
                                      FieldNode* out) {
  out->count = count;
  if (field.type == FieldType::kMessage && schema_.message(field.message).fixed_size) {
    return WalkFixedMessages(field, count, path, out);
  }
  if (field.type != FieldType::kMessage && field.type != FieldType::kString && field.type != FieldType::kWstring) {
    if (count > 0) UAVTRACK_RETURN_IF_ERROR(Align(PrimitiveAlignment(field.type), path));
    out->offset = static_cast<uint32_t>(pos_);
    return Skip(uint64_t{PrimitiveSize(field.type)} * count, path,
                absl::StrCat(count, " elements run past the end"));
  }
  // Every string or variable-size message takes at least its 4-byte count,
  // so a count the bytes cannot hold is refused before anything is reserved.
  if (count > remaining() / 4) return Error(path, absl::StrCat(count, " elements cannot fit the bytes left"));
  out->offset = static_cast<uint32_t>(pos_);
  if (field.type == FieldType::kMessage) out->elements.resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    const WalkPath element{path, {}, i};
    if (field.type == FieldType::kMessage) {
      UAVTRACK_RETURN_IF_ERROR(WalkFields(field.message, &element, &out->elements[i],
                                          std::numeric_limits<size_t>::max()));
    } else {
      uint32_t offset = 0, length = 0;
      UAVTRACK_RETURN_IF_ERROR(WalkString(field, &element, &offset, &length));
    }
  }
  return absl::OkStatus();
}

absl::Status MessageWalker::WalkField(const FieldSchema& field, const WalkPath* path, FieldNode* out) {
  if (field.array == ArrayKind::kNone) return WalkSingle(field, path, out);
  uint32_t count = field.fixed_length;
  if (field.array == ArrayKind::kSequence) {
    UAVTRACK_ASSIGN_OR_RETURN(count, ReadCount(path, "sequence count"));
    if (field.sequence_bound != 0 && count > field.sequence_bound) {
      return ErrorAt(path, absl::StrCat("a count of ", count, " over the bound ", field.sequence_bound), pos_ - 4);
    }
  }
  return WalkArray(field, count, path, out);
}

absl::Status MessageWalker::WalkFields(int message, const WalkPath* path, MessageNode* out, size_t max_fields) {
  const MessageDefinition& definition = schema_.message(message);
  out->message = message;
  const size_t fields = std::min(max_fields, definition.fields.size());
  out->fields.resize(fields);
  for (size_t i = 0; i < fields; ++i) {
    const WalkPath field_path{path, definition.fields[i].name};
    UAVTRACK_RETURN_IF_ERROR(WalkField(definition.fields[i], &field_path, &out->fields[i]));
  }
  return absl::OkStatus();
}

// Advances `pos` over one instance of a fixed-size message as CDR lays it
// out, recording each top-level field's start when `offsets` is given.
void AdvanceCdr(const MessageSchema& schema, int message, uint64_t* pos, std::vector<uint32_t>* offsets,
                uint64_t origin) {
  for (const FieldSchema& field : schema.message(message).fields) {
    const uint32_t count = field.array == ArrayKind::kFixed ? field.fixed_length : 1;
    if (field.type == FieldType::kMessage) {
      if (offsets != nullptr) offsets->push_back(static_cast<uint32_t>(*pos - origin));
      for (uint32_t i = 0; i < count; ++i) AdvanceCdr(schema, field.message, pos, nullptr, origin);
      continue;
    }
    const uint32_t alignment = PrimitiveAlignment(field.type);
    if (count > 0) *pos += (alignment - *pos % alignment) % alignment;
    if (offsets != nullptr) offsets->push_back(static_cast<uint32_t>(*pos - origin));
    *pos += uint64_t{PrimitiveSize(field.type)} * count;
  }
}

}  // namespace

absl::StatusOr<MessageBytes> OpenMessage(const MessageSchema& schema, absl::Span<const uint8_t> bytes) {
  MessageBytes out;
  out.body = bytes;
  if (schema.encoding() == Encoding::kRos1) return out;
  if (bytes.size() < 4) {
    return absl::InvalidArgumentError(absl::StrCat(schema.root().type, ": ", bytes.size(),
                                                   " bytes hold no 4-byte CDR encapsulation header"));
  }
  // Encapsulation identifiers: DDS-XTypes 1.3 table 60 (0x0000 CDR_BE,
  // 0x0001 CDR_LE, 0x0002/3 PL_CDR, 0x0006-0x000b XCDR2 kinds).
  const uint16_t kind = static_cast<uint16_t>(bytes[0] << 8 | bytes[1]);
  if (kind > 1) {
    const bool known = kind == 2 || kind == 3 || (kind >= 6 && kind <= 11);
    const std::string what = absl::StrCat(schema.root().type, ": CDR encapsulation kind 0x", absl::Hex(kind, absl::kZeroPad4));
    return known ? absl::UnimplementedError(absl::StrCat(what, " is not plain XCDR1 (CDR_LE / CDR_BE)"))
                 : absl::InvalidArgumentError(absl::StrCat(what, " is unknown"));
  }
  out.big_endian = kind == 0;
  out.body = bytes.subspan(4);
  out.header_size = 4;
  return out;
}

absl::StatusOr<MessageNode> WalkMessage(const MessageSchema& schema, const MessageBytes& bytes,
                                        size_t max_root_fields) {
  MessageNode root;
  MessageWalker walker(schema, bytes);
  UAVTRACK_RETURN_IF_ERROR(walker.WalkFields(0, nullptr, &root, max_root_fields));
  return root;
}

uint32_t FirstAlignment(const MessageSchema& schema, int message) {
  if (schema.encoding() == Encoding::kRos1) return 1;
  for (const FieldSchema& field : schema.message(message).fields) {
    if (field.array == ArrayKind::kFixed && field.fixed_length == 0) continue;
    if (field.type == FieldType::kMessage) return FirstAlignment(schema, field.message);
    return PrimitiveAlignment(field.type);
  }
  return 1;
}

FixedLayout LayoutFixedMessage(const MessageSchema& schema, int message, uint32_t start_phase) {
  FixedLayout layout;
  if (schema.encoding() == Encoding::kRos1) {
    uint32_t at = 0;
    for (const FieldSchema& field : schema.message(message).fields) {
      layout.field_offsets.push_back(at);
      const uint32_t count = field.array == ArrayKind::kFixed ? field.fixed_length : 1;
      const uint32_t size =
          field.type == FieldType::kMessage ? schema.message(field.message).ros1_size : PrimitiveSize(field.type);
      at += size * count;
    }
    layout.stride = layout.extent = at;
    return layout;
  }
  uint64_t pos = start_phase;
  AdvanceCdr(schema, message, &pos, &layout.field_offsets, start_phase);
  layout.extent = static_cast<uint32_t>(pos - start_phase);
  const uint32_t next = FirstAlignment(schema, message);
  pos += (next - pos % next) % next;
  layout.stride = static_cast<uint32_t>(pos - start_phase);
  return layout;
}

double LoadNumber(FieldType type, const uint8_t* at, bool big_endian) {
  switch (type) {
    case FieldType::kBool: return *at != 0 ? 1.0 : 0.0;
    case FieldType::kInt8: return static_cast<int8_t>(*at);
    case FieldType::kUint8: return *at;
    case FieldType::kInt16: return LoadScalar<int16_t>(at, big_endian);
    case FieldType::kUint16: return LoadScalar<uint16_t>(at, big_endian);
    case FieldType::kInt32: return LoadScalar<int32_t>(at, big_endian);
    case FieldType::kUint32: return LoadScalar<uint32_t>(at, big_endian);
    case FieldType::kInt64: return static_cast<double>(LoadScalar<int64_t>(at, big_endian));
    case FieldType::kUint64: return static_cast<double>(LoadScalar<uint64_t>(at, big_endian));
    case FieldType::kFloat32: return LoadScalar<float>(at, big_endian);
    case FieldType::kFloat64: return LoadScalar<double>(at, big_endian);
    default: return 0.0;
  }
}


absl::StatusOr<int> MessageRef::Find(absl::string_view field) const {
  const int index = schema_->FieldIndex(node_->message, field);
  if (index < 0 || static_cast<size_t>(index) >= node_->fields.size()) {
    return absl::InvalidArgumentError(absl::StrCat(schema_->root().type, ": ", definition().type,
                                                   " has no field ", FieldPath(field)));
  }
  return index;
}

bool MessageRef::Has(absl::string_view field) const { return Find(field).ok(); }

std::string MessageRef::FieldPath(absl::string_view field) const {
  return path_.empty() ? std::string(field) : absl::StrCat(path_, ".", field);
}

absl::Status MessageRef::Wrong(absl::string_view field, absl::string_view expected) const {
  return absl::InvalidArgumentError(
      absl::StrCat(schema_->root().type, ": field ", FieldPath(field), " is not ", expected));
}

absl::StatusOr<MessageRef> MessageRef::Message(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (schema.type != FieldType::kMessage || schema.array != ArrayKind::kNone) return Wrong(field, "a message");
  return MessageRef(*schema_, *bytes_, node_->fields[static_cast<size_t>(index)].elements[0], FieldPath(field));
}

absl::StatusOr<double> MessageRef::Number(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (!IsNumeric(schema.type) || schema.array != ArrayKind::kNone) return Wrong(field, "a number");
  const uint8_t* at = bytes_->body.data() + node_->fields[static_cast<size_t>(index)].offset;
  return LoadNumber(schema.type, at, bytes_->big_endian);
}

absl::StatusOr<int64_t> MessageRef::Integer(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  const bool integer = IsNumeric(schema.type) && schema.type != FieldType::kFloat32 &&
                       schema.type != FieldType::kFloat64;
  if (!integer || schema.array != ArrayKind::kNone) return Wrong(field, "an integer");
  const uint8_t* at = bytes_->body.data() + node_->fields[static_cast<size_t>(index)].offset;
  if (schema.type == FieldType::kInt64) return LoadScalar<int64_t>(at, bytes_->big_endian);
  if (schema.type == FieldType::kUint64) {
    const uint64_t value = LoadScalar<uint64_t>(at, bytes_->big_endian);
    if (value > uint64_t{std::numeric_limits<int64_t>::max()}) {
      return absl::InvalidArgumentError(absl::StrCat(schema_->root().type, ": field ", FieldPath(field), " = ",
                                                     value, " is beyond int64"));
    }
    return static_cast<int64_t>(value);
  }
  return static_cast<int64_t>(LoadNumber(schema.type, at, bytes_->big_endian));
}

absl::StatusOr<std::string> MessageRef::String(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (schema.type != FieldType::kString || schema.array != ArrayKind::kNone) return Wrong(field, "a string");
  const FieldNode& node = node_->fields[static_cast<size_t>(index)];
  return std::string(reinterpret_cast<const char*>(bytes_->body.data() + node.offset), node.count);
}

absl::StatusOr<int64_t> MessageRef::TimeNs(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (schema.array != ArrayKind::kNone) return Wrong(field, "a time");
  if (schema.type == FieldType::kTime || schema.type == FieldType::kDuration) {
    const uint8_t* at = bytes_->body.data() + node_->fields[static_cast<size_t>(index)].offset;
    // ROS 1 time has uint32 secs; as a CDR primitive (Foxglove's writers)
    // it is builtin_interfaces/Time's int32 sec.
    const bool signed_sec = schema.type == FieldType::kDuration || schema_->encoding() == Encoding::kCdr;
    const bool is_signed = schema.type == FieldType::kDuration;
    const int64_t sec = signed_sec ? LoadScalar<int32_t>(at, bytes_->big_endian)
                                  : int64_t{LoadScalar<uint32_t>(at, bytes_->big_endian)};
    const int64_t nsec = is_signed ? LoadScalar<int32_t>(at + 4, bytes_->big_endian)
                                   : int64_t{LoadScalar<uint32_t>(at + 4, bytes_->big_endian)};
    return sec * 1'000'000'000 + nsec;
  }
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef time, Message(field));
  const absl::string_view sec_name = time.Has("sec") ? "sec" : "secs";
  const absl::string_view nsec_name = time.Has("nanosec") ? "nanosec" : time.Has("nsec") ? "nsec" : "nsecs";
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t sec, time.Integer(sec_name));
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t nsec, time.Integer(nsec_name));
  if (sec > int64_t{1} << 33 || sec < -(int64_t{1} << 33)) return Wrong(field, "a time within int64 nanoseconds");
  return sec * 1'000'000'000 + nsec;
}

absl::StatusOr<PrimitiveArray> MessageRef::Array(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (schema.array == ArrayKind::kNone || PrimitiveSize(schema.type) == 0) return Wrong(field, "a numeric array");
  const FieldNode& node = node_->fields[static_cast<size_t>(index)];
  return PrimitiveArray{schema.type, bytes_->body.data() + node.offset, node.count};
}

absl::StatusOr<FixedMessageArray> MessageRef::FixedMessages(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (schema.array == ArrayKind::kNone || schema.type != FieldType::kMessage ||
      !schema_->message(schema.message).fixed_size) {
    return Wrong(field, "an array of fixed-size messages");
  }
  const FieldNode& node = node_->fields[static_cast<size_t>(index)];
  return FixedMessageArray{schema.message, node.offset, node.count};
}

absl::StatusOr<std::vector<MessageRef>> MessageRef::Messages(absl::string_view field) const {
  UAVTRACK_ASSIGN_OR_RETURN(const int index, Find(field));
  const FieldSchema& schema = definition().fields[static_cast<size_t>(index)];
  if (schema.array == ArrayKind::kNone || schema.type != FieldType::kMessage ||
      schema_->message(schema.message).fixed_size) {
    return Wrong(field, "an array of variable-size messages");
  }
  const FieldNode& node = node_->fields[static_cast<size_t>(index)];
  std::vector<MessageRef> out;
  out.reserve(node.elements.size());
  for (size_t i = 0; i < node.elements.size(); ++i) {
    out.emplace_back(*schema_, *bytes_, node.elements[i], absl::StrCat(FieldPath(field), "[", i, "]"));
  }
  return out;
}

}  // namespace uavtrack::rosmsg
