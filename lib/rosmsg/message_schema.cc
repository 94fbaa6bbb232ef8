#include "lib/rosmsg/message_schema.h"

#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/core/status_macros.h"
#include "lib/rosmsg/builtin_definitions.h"

namespace uavtrack::rosmsg {
namespace {

struct DefinitionLine {
  int number = 0;  // 1-based, in the whole definition text
  absl::string_view text;
};

// One type's part of the concatenated text.
struct DefinitionSection {
  std::string type;  // "pkg/Name"
  std::vector<DefinitionLine> lines;
};

struct PrimitiveName {
  absl::string_view name;
  FieldType type;
};

// ROS 1 "byte" is a deprecated int8 and "char" a uint8 (ROS wiki "msg");
// ROS 2 maps byte to octet and char to uint8 (ROS 2 design "ROS 2 IDL").
// Both are one byte; only the sign of a converted value differs.
constexpr PrimitiveName kPrimitiveNames[] = {
    {"bool", FieldType::kBool},       {"char", FieldType::kUint8},      {"int8", FieldType::kInt8},
    {"uint8", FieldType::kUint8},     {"int16", FieldType::kInt16},     {"uint16", FieldType::kUint16},
    {"int32", FieldType::kInt32},     {"uint32", FieldType::kUint32},   {"int64", FieldType::kInt64},
    {"uint64", FieldType::kUint64},   {"float32", FieldType::kFloat32}, {"float64", FieldType::kFloat64},
    {"string", FieldType::kString},   {"wstring", FieldType::kWstring}, {"time", FieldType::kTime},
    {"duration", FieldType::kDuration},
};

std::optional<FieldType> PrimitiveNamed(absl::string_view name, Encoding encoding) {
  if (name == "byte") return encoding == Encoding::kRos1 ? FieldType::kInt8 : FieldType::kUint8;
  for (const PrimitiveName& p : kPrimitiveNames) {
    if (p.name == name) return p.type;
  }
  return std::nullopt;
}

bool IsSeparatorLine(absl::string_view line) {
  return line.size() >= 3 && line.find_first_not_of('=') == absl::string_view::npos;
}

absl::string_view PackageOf(absl::string_view type) { return type.substr(0, type.find('/')); }

absl::StatusOr<std::vector<DefinitionSection>> SplitSections(absl::string_view root_type,
                                                             absl::string_view text) {
  std::vector<DefinitionSection> sections(1);
  sections[0].type = NormalizeTypeName(root_type);
  bool expect_msg_line = false;
  int number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++number;
    const absl::string_view stripped = absl::StripAsciiWhitespace(line);
    if (IsSeparatorLine(stripped)) {
      expect_msg_line = true;
      continue;
    }
    if (expect_msg_line) {
      if (stripped.empty()) continue;
      absl::string_view msg_line = stripped;
      if (!absl::ConsumePrefix(&msg_line, "MSG:")) {
        return absl::InvalidArgumentError(absl::StrCat(root_type, ": definition line ", number,
                                                       ": expected \"MSG: pkg/Type\" after a '=' line"));
      }
      sections.push_back({NormalizeTypeName(absl::StripAsciiWhitespace(msg_line)), {}});
      expect_msg_line = false;
      continue;
    }
    sections.back().lines.push_back({number, line});
  }
  return sections;
}

bool IsIdentifierChar(char c) { return absl::ascii_isalnum(c) || c == '_'; }

// A field's parts before its type is resolved against the schema.
struct FieldSpec {
  std::string name;
  std::string base;  // type without array or bound suffix
  FieldSchema schema;  // array and bound members filled
};

absl::Status ParseArraySuffix(absl::string_view* type, FieldSchema* field) {
  if (!absl::EndsWith(*type, "]")) return absl::OkStatus();
  const size_t open = type->rfind('[');
  if (open == absl::string_view::npos) return absl::InvalidArgumentError("']' without '['");
  absl::string_view inside = type->substr(open + 1, type->size() - open - 2);
  *type = type->substr(0, open);
  if (inside.empty()) {
    field->array = ArrayKind::kSequence;
  } else if (absl::ConsumePrefix(&inside, "<=")) {
    field->array = ArrayKind::kSequence;
    if (!absl::SimpleAtoi(inside, &field->sequence_bound)) return absl::InvalidArgumentError("bad sequence bound");
  } else {
    field->array = ArrayKind::kFixed;
    if (!absl::SimpleAtoi(inside, &field->fixed_length)) return absl::InvalidArgumentError("bad array length");
  }
  return absl::OkStatus();
}

// One line: nullopt for blank lines, comments and constants.
absl::StatusOr<std::optional<FieldSpec>> ParseFieldLine(absl::string_view line) {
  line = absl::StripAsciiWhitespace(line.substr(0, line.find('#')));
  if (line.empty()) return std::nullopt;
  const size_t space = line.find_first_of(" \t");
  if (space == absl::string_view::npos) return absl::InvalidArgumentError("a type without a field name");
  absl::string_view type = line.substr(0, space);
  const absl::string_view rest = absl::StripLeadingAsciiWhitespace(line.substr(space));
  size_t name_end = 0;
  while (name_end < rest.size() && IsIdentifierChar(rest[name_end])) ++name_end;
  if (name_end == 0 || !absl::ascii_isalpha(rest[0])) {
    return absl::InvalidArgumentError(absl::StrCat("bad field name in '", line, "'"));
  }
  // "T NAME=value" and "T NAME = value" are constants; "T name value" a
  // field with a ROS 2 default value, which decoding does not need.
  if (absl::StartsWith(absl::StripLeadingAsciiWhitespace(rest.substr(name_end)), "=")) return std::nullopt;
  FieldSpec spec;
  spec.name = std::string(rest.substr(0, name_end));
  UAVTRACK_RETURN_IF_ERROR(ParseArraySuffix(&type, &spec.schema));
  const size_t bound = type.find("<=");
  if (bound != absl::string_view::npos) {
    if (!absl::SimpleAtoi(type.substr(bound + 2), &spec.schema.string_bound)) {
      return absl::InvalidArgumentError("bad string bound");
    }
    type = type.substr(0, bound);
    if (type != "string" && type != "wstring") return absl::InvalidArgumentError("a bound on a non-string type");
  }
  if (type.empty()) return absl::InvalidArgumentError("an empty type");
  spec.base = std::string(type);
  return spec;
}

// Builds the schema: the root section, then every type it reaches, depth
// first. A type reached again while it is being built is a cycle, which no
// valid definition has (its messages would be infinitely large).
class SchemaBuilder {
 public:
  SchemaBuilder(absl::string_view root_type, Encoding encoding, std::vector<DefinitionSection> sections)
      : root_type_(root_type), encoding_(encoding), sections_(std::move(sections)) {}

  absl::StatusOr<std::vector<MessageDefinition>> Build() {
    UAVTRACK_RETURN_IF_ERROR(BuildMessage(sections_[0]).status());
    return std::move(messages_);
  }

 private:
  absl::StatusOr<int> BuildMessage(const DefinitionSection& section);
  absl::StatusOr<int> Resolve(const std::string& type, const std::string& path);
  absl::Status ResolveFieldType(const FieldSpec& spec, absl::string_view package, FieldSchema* field);
  absl::Status ComputeFixedSize(MessageDefinition* message) const;

  std::string root_type_;
  Encoding encoding_;
  std::vector<DefinitionSection> sections_;
  std::vector<MessageDefinition> messages_;
  std::map<std::string, int, std::less<>> index_of_;  // built or being built
  std::map<std::string, bool, std::less<>> building_;
};

absl::StatusOr<int> SchemaBuilder::Resolve(const std::string& type, const std::string& path) {
  const auto known = index_of_.find(type);
  if (known != index_of_.end()) {
    if (building_[type]) {
      return absl::InvalidArgumentError(absl::StrCat(root_type_, ": type ", type, " contains itself (field ", path, ")"));
    }
    return known->second;
  }
  for (const DefinitionSection& section : sections_) {
    if (section.type == type) return BuildMessage(section);
  }
  // rosbag2 and ROS 2 tools treat builtin_interfaces/Time and Duration as
  // primitives of the IDL and do not always list them as dependencies.
  const absl::string_view builtin = absl::StartsWith(type, "builtin_interfaces/") && encoding_ == Encoding::kCdr
                                       ? BuiltinOwnDefinition(type, encoding_)
                                       : absl::string_view();
  if (builtin.empty()) {
    return absl::NotFoundError(
        absl::StrCat(root_type_, ": the definition lacks the dependency ", type, " (field ", path, ")"));
  }
  DefinitionSection fallback{type, {}};
  for (absl::string_view line : absl::StrSplit(builtin, '\n')) fallback.lines.push_back({0, line});
  return BuildMessage(fallback);
}

absl::Status SchemaBuilder::ResolveFieldType(const FieldSpec& spec, absl::string_view package, FieldSchema* field) {
  if (const std::optional<FieldType> primitive = PrimitiveNamed(spec.base, encoding_)) {
    field->type = *primitive;
    return absl::OkStatus();
  }
  if (field->string_bound != 0) return absl::InvalidArgumentError("a bound on a non-string type");
  std::string type;
  if (spec.base == "Header") type = "std_msgs/Header";
  else if (spec.base.find('/') != std::string::npos) type = NormalizeTypeName(spec.base);
  else type = absl::StrCat(package, "/", spec.base);
  field->type = FieldType::kMessage;
  UAVTRACK_ASSIGN_OR_RETURN(field->message, Resolve(type, spec.name));
  return absl::OkStatus();
}

absl::StatusOr<int> SchemaBuilder::BuildMessage(const DefinitionSection& section) {
  const int index = static_cast<int>(messages_.size());
  messages_.emplace_back();
  index_of_[section.type] = index;
  building_[section.type] = true;
  MessageDefinition message;
  message.type = section.type;
  for (const DefinitionLine& line : section.lines) {
    auto error = [&](const absl::Status& status) {
      return absl::Status(status.code(), absl::StrCat(root_type_, ": ", section.type, " definition line ",
                                                      line.number, ": ", status.message()));
    };
    absl::StatusOr<std::optional<FieldSpec>> spec = ParseFieldLine(line.text);
    if (!spec.ok()) return error(spec.status());
    if (!spec->has_value()) continue;
    FieldSchema field = (*spec)->schema;
    field.name = (*spec)->name;
    const absl::Status resolved = ResolveFieldType(**spec, PackageOf(section.type), &field);
    if (!resolved.ok()) return resolved.code() == absl::StatusCode::kNotFound ? resolved : error(resolved);
    message.fields.push_back(std::move(field));
  }
  // ROS 2 gives an empty message one uint8 member (ROS 2 design "Legacy
  // interface definition": IDL structures cannot be empty).
  if (message.fields.empty() && encoding_ == Encoding::kCdr) {
    message.fields.push_back({"structure_needs_at_least_one_member", FieldType::kUint8});
  }
  UAVTRACK_RETURN_IF_ERROR(ComputeFixedSize(&message));
  building_[section.type] = false;
  messages_[static_cast<size_t>(index)] = std::move(message);
  return index;
}

absl::Status SchemaBuilder::ComputeFixedSize(MessageDefinition* message) const {
  uint64_t size = 0;
  message->fixed_size = true;
  for (const FieldSchema& field : message->fields) {
    if (field.array == ArrayKind::kSequence || field.type == FieldType::kString ||
        field.type == FieldType::kWstring) {
      message->fixed_size = false;
      return absl::OkStatus();
    }
    uint64_t element = PrimitiveSize(field.type);
    if (field.type == FieldType::kMessage) {
      const MessageDefinition& nested = messages_[static_cast<size_t>(field.message)];
      if (!nested.fixed_size) {
        message->fixed_size = false;
        return absl::OkStatus();
      }
      element = nested.ros1_size;
    }
    size += element * (field.array == ArrayKind::kFixed ? field.fixed_length : 1);
    if (size > std::numeric_limits<uint32_t>::max()) {
      return absl::InvalidArgumentError(absl::StrCat(root_type_, ": ", message->type, " is larger than 4 GiB"));
    }
  }
  message->ros1_size = static_cast<uint32_t>(size);
  return absl::OkStatus();
}

}  // namespace

uint32_t PrimitiveSize(FieldType type) {
  switch (type) {
    case FieldType::kBool: case FieldType::kInt8: case FieldType::kUint8: return 1;
    case FieldType::kInt16: case FieldType::kUint16: return 2;
    case FieldType::kInt32: case FieldType::kUint32: case FieldType::kFloat32: return 4;
    case FieldType::kInt64: case FieldType::kUint64: case FieldType::kFloat64: return 8;
    case FieldType::kTime: case FieldType::kDuration: return 8;
    case FieldType::kString: case FieldType::kWstring: case FieldType::kMessage: return 0;
  }
  return 0;
}

uint32_t PrimitiveAlignment(FieldType type) {
  if (type == FieldType::kTime || type == FieldType::kDuration) return 4;
  return PrimitiveSize(type);
}

bool IsNumeric(FieldType type) { return PrimitiveSize(type) != 0 && type != FieldType::kTime && type != FieldType::kDuration; }

std::string NormalizeTypeName(absl::string_view type) {
  const size_t slash = type.find("/msg/");
  if (slash == absl::string_view::npos) return std::string(type);
  return absl::StrCat(type.substr(0, slash), "/", type.substr(slash + 5));
}

absl::StatusOr<MessageSchema> MessageSchema::Parse(std::string_view type_name, std::string_view definition_text,
                                                   Encoding encoding) {
  const absl::string_view type(type_name.data(), type_name.size());
  absl::string_view definition(definition_text.data(), definition_text.size());
  std::optional<std::string> builtin;
  if (absl::StripAsciiWhitespace(definition).empty()) {
    builtin = BuiltinDefinition(type, encoding);
    if (!builtin) {
      return absl::NotFoundError(absl::StrCat("no definition of message type ", type,
                                              " is given and none is built in"));
    }
    definition = *builtin;
  }
  const std::string root = NormalizeTypeName(type);
  if (root.find('/') == std::string::npos || root.front() == '/' || root.back() == '/') {
    return absl::InvalidArgumentError(absl::StrCat("message type '", type, "' is not \"pkg/Name\""));
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<DefinitionSection> sections, SplitSections(type, definition));
  SchemaBuilder builder(type, encoding, std::move(sections));
  MessageSchema schema;
  UAVTRACK_ASSIGN_OR_RETURN(schema.messages_, builder.Build());
  schema.type_ = std::string(type);
  schema.encoding_ = encoding;
  return schema;
}

int MessageSchema::FieldIndex(int message, absl::string_view name) const {
  const std::vector<FieldSchema>& fields = this->message(message).fields;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace uavtrack::rosmsg
