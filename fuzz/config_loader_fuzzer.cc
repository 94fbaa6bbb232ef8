// Fuzzes the config loaders without files: what config::LoadDetectorConfig and
// config::LoadTrackerConfig do after reading one (config::ParseProto, then
// config::ResolveDetectorConfig / config::ValidateTrackerConfig), on the input as protobuf
// text format and as JSON, into both messages. A config that passes is then
// used the way a session uses it, and checked:
//   - the resolved detector config validates, and Detector::Create takes it;
//   - a valid tracker config gives finite IMM parameters and gates, and
//     Tracker::Create takes it;
//   - ToText of either (what `--show_config` prints and a user copies into a
//     file) parses back into the same message, which is again valid.
// Errors must be InvalidArgument (an unknown preset too). A broken
// property is __builtin_trap(): libFuzzer saves the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "absl/strings/string_view.h"
#include "lib/config/proto_file.h"
#include "lib/detect/detector.h"
#include "lib/config/detector_config.h"
#include "lib/track/imm_parameters.h"
#include "lib/track/tracker.h"
#include "lib/config/tracker_config.h"

namespace uavtrack::fuzz {
namespace {

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "config_loader_fuzzer: %s\n", what);
  __builtin_trap();
}

void Require(bool condition, const char* what) {
  if (!condition) Fail(what);
}

// Serialized bytes of two messages of the same type compare equal when
// every set field is equal: deterministic serialization orders map
// entries, and these messages have none.
bool SameMessage(const google::protobuf::Message& a, const google::protobuf::Message& b) {
  return a.SerializeAsString() == b.SerializeAsString();
}

void CheckDetector(absl::string_view text, config::ProtoFormat format) {
  v1::DetectorConfig overrides;
  const absl::Status parsed = config::ParseProto(text, format, &overrides);
  if (!parsed.ok()) {
    Require(parsed.code() == absl::StatusCode::kInvalidArgument, "detector: parse error not InvalidArgument");
    return;
  }
  const absl::StatusOr<v1::DetectorConfig> resolved = config::ResolveDetectorConfig(overrides);
  if (!resolved.ok()) {
    const absl::StatusCode code = resolved.status().code();
    Require(code == absl::StatusCode::kInvalidArgument, "detector: resolve error not InvalidArgument");
    return;
  }
  Require(config::ValidateDetectorConfig(*resolved).ok(), "detector: resolved config does not validate");
  Require(detect::Detector::Create(*resolved).ok(), "detector: Create refuses a resolved config");

  v1::DetectorConfig reread;
  Require(config::ParseProto(config::ToText(*resolved), config::ProtoFormat::kText, &reread).ok(),
          "detector: ToText does not parse back");
  Require(SameMessage(reread, *resolved), "detector: ToText round trip differs");
  // Resolving again is a no-op: the preset's fields are all set already.
  const absl::StatusOr<v1::DetectorConfig> again = config::ResolveDetectorConfig(reread);
  Require(again.ok() && SameMessage(*again, *resolved), "detector: resolving twice differs");
}

void CheckTracker(absl::string_view text, config::ProtoFormat format) {
  v1::TrackerConfig config;
  const absl::Status parsed = config::ParseProto(text, format, &config);
  if (!parsed.ok()) {
    Require(parsed.code() == absl::StatusCode::kInvalidArgument, "tracker: parse error not InvalidArgument");
    return;
  }
  const absl::Status valid = config::ValidateTrackerConfig(config);
  if (!valid.ok()) {
    Require(valid.code() == absl::StatusCode::kInvalidArgument, "tracker: validation error not InvalidArgument");
    return;
  }
  const filter::ImmParameters imm = track::ImmParametersFromConfig(config);
  Require(imm.transition.allFinite() && imm.measurement_noise.allFinite(), "tracker: IMM parameters not finite");
  Require(track::InitialModelProbabilities(config).allFinite(), "tracker: initial model probabilities");
  const double gate = config::ChiSquare3Quantile(config.gating().gate_probability());
  const double dormant_gate = config::ChiSquare3Quantile(config.gating().dormant_gate_probability());
  Require(std::isfinite(gate) && gate > 0 && std::isfinite(dormant_gate), "tracker: gate not finite");
  Require(track::Tracker::Create(config).ok(), "tracker: Create refuses a valid config");

  v1::TrackerConfig reread;
  Require(config::ParseProto(config::ToText(config), config::ProtoFormat::kText, &reread).ok(),
          "tracker: ToText does not parse back");
  Require(SameMessage(reread, config), "tracker: ToText round trip differs");
  Require(config::ValidateTrackerConfig(reread).ok(), "tracker: round trip no longer valid");
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using uavtrack::config::ProtoFormat;
  const absl::string_view text(reinterpret_cast<const char*>(data), size);
  // Both formats for both messages: a file's format is chosen by its name
  // or first character (DetectFormat), so any text may meet either parser.
  for (const ProtoFormat format : {ProtoFormat::kText, ProtoFormat::kJson}) {
    uavtrack::fuzz::CheckDetector(text, format);
    uavtrack::fuzz::CheckTracker(text, format);
  }
  uavtrack::config::DetectFormat("", text);
  // The association names tools take from flags.
  if (const auto method = uavtrack::config::ParseAssociationMethod(text); method.ok()) {
    uavtrack::fuzz::Require(uavtrack::config::AssociationMethodName(*method) == text, "association name round trip");
  }
  return 0;
}
