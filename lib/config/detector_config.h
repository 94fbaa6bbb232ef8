// The detector's configuration: named presets (the paper's Tables I and II),
// validation, and loading from files. The message itself is defined in
// proto/uavtrack/v1/detector_config.proto, where each default is explained.
#ifndef UAVTRACK_CONFIG_DETECTOR_CONFIG_H_
#define UAVTRACK_CONFIG_DETECTOR_CONFIG_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::config {

using ::uavtrack::v1::DetectorConfig;

// The preset the tools, the clients and the demo use when none is named:
// the best of the sparse-regime presets on the scenario families' report
// seeds (docs/static_scene_model.md).
inline constexpr char kDefaultPreset[] = "SM";

// Names in table order: O A B C D S1 S4 MR (Table I, real flight), A_s B_s
// C_s (Table II, simulation), then ours for the sparse regime: SM and SM_L3
// (single returns against a learned static-scene model).
const std::vector<std::string>& DetectorPresetNames();

// The preset with the paper's eps0, minPts, voxel size, r_ref = 10 m and
// Layer-3 flag; the values the paper leaves open keep the proto defaults.
// SM and SM_L3 are described in detector_config.cc. InvalidArgument for
// an unknown name, listing the known ones (NotFound is the service's "no
// such session").
absl::StatusOr<DetectorConfig> DetectorPreset(absl::string_view name);

// OK when every field is in range; otherwise InvalidArgument naming the first
// offending field, e.g. "clustering.voxel_size = 0: must be >= 0.001".
absl::Status ValidateDetectorConfig(const DetectorConfig& config);

// The effective configuration: the preset named by `overrides.preset` (or the
// defaults when none is named) with every field set in `overrides` on top,
// validated.
absl::StatusOr<DetectorConfig> ResolveDetectorConfig(const DetectorConfig& overrides);

// ResolveDetectorConfig of a protobuf text or JSON file; errors name the file.
absl::StatusOr<DetectorConfig> LoadDetectorConfig(const std::string& path);

}  // namespace uavtrack::config

#endif  // UAVTRACK_CONFIG_DETECTOR_CONFIG_H_
