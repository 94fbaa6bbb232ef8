#include "client/session_config_flags.h"

#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "lib/config/detector_config.h"
#include "lib/config/tracker_config.h"
#include "lib/core/status_macros.h"

ABSL_FLAG(std::string, preset, uavtrack::config::kDefaultPreset,
          "Detector preset of a session this program creates (SM SM_L3, or the paper's O A B C D S1 S4 MR A_s "
          "B_s C_s). Ignored with --detector_config.");
ABSL_FLAG(std::string, detector_config, "", "Detector config file (protobuf text or JSON) of a session created here.");
ABSL_FLAG(std::string, tracker_config, "", "Tracker config file (protobuf text or JSON). Empty: defaults.");
ABSL_FLAG(std::vector<std::string>, expected_sensors, {},
          "Sensor ids a session created here waits for from its first scan (several observers), comma-separated.");

namespace uavtrack::client {

absl::StatusOr<v1::SessionConfig> SessionConfigFromFlags() {
  v1::SessionConfig config;
  if (!absl::GetFlag(FLAGS_detector_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(*config.mutable_detector(),
                              config::LoadDetectorConfig(absl::GetFlag(FLAGS_detector_config)));
  } else {
    UAVTRACK_ASSIGN_OR_RETURN(*config.mutable_detector(), config::DetectorPreset(absl::GetFlag(FLAGS_preset)));
  }
  if (!absl::GetFlag(FLAGS_tracker_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(*config.mutable_tracker(),
                              config::LoadTrackerConfig(absl::GetFlag(FLAGS_tracker_config)));
  }
  for (const std::string& sensor : absl::GetFlag(FLAGS_expected_sensors)) config.add_expected_sensors(sensor);
  return config;
}

}  // namespace uavtrack::client
