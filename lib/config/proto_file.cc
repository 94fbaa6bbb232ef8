#include "lib/config/proto_file.h"

#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"
#include "google/protobuf/util/json_util.h"
#include "lib/core/status_prefix.h"

namespace uavtrack::config {
namespace {

// Collects the text-format parser's complaints as "line:column: message".
class CollectingErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    // The parser counts from zero; editors count from one.
    errors_.push_back(absl::StrCat(line + 1, ":", column + 1, ": ", message));
  }
  void AddWarning(int line, int column, const std::string& message) override {
    AddError(line, column, message);
  }
  std::string Joined() const { return absl::StrJoin(errors_, "; "); }

 private:
  std::vector<std::string> errors_;
};

}  // namespace

ProtoFormat DetectFormat(absl::string_view path, absl::string_view text) {
  if (absl::EndsWithIgnoreCase(path, ".json")) return ProtoFormat::kJson;
  if (absl::StartsWith(absl::StripLeadingAsciiWhitespace(text), "{")) {
    return ProtoFormat::kJson;
  }
  return ProtoFormat::kText;
}

absl::Status ParseProto(absl::string_view text, ProtoFormat format,
                        google::protobuf::Message* message) {
  message->Clear();
  if (format == ProtoFormat::kJson) {
    google::protobuf::util::JsonParseOptions options;
    options.ignore_unknown_fields = false;
    const auto status = google::protobuf::util::JsonStringToMessage(
        std::string(text), message, options);
    if (!status.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("JSON: ", std::string(status.message())));
    }
    return absl::OkStatus();
  }
  google::protobuf::TextFormat::Parser parser;
  CollectingErrors errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(std::string(text), message)) {
    return absl::InvalidArgumentError(absl::StrCat("text format: ", errors.Joined()));
  }
  return absl::OkStatus();
}

absl::Status ReadProtoFile(const std::string& path,
                           google::protobuf::Message* message) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  return WithPrefix(path, ParseProto(text, DetectFormat(path, text), message));
}

std::string ToText(const google::protobuf::Message& message) {
  std::string out;
  google::protobuf::TextFormat::PrintToString(message, &out);
  return out;
}

}  // namespace uavtrack::config
