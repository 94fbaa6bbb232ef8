// The flags of a program that creates a session, defined once: the config
// the session gets (detector preset or file, tracker file, expected
// sensors). Only the programs that create sessions link this library (the
// ground station does not), so that only their --help lists these flags.
#ifndef UAVTRACK_CLIENT_SESSION_CONFIG_FLAGS_H_
#define UAVTRACK_CLIENT_SESSION_CONFIG_FLAGS_H_

#include "absl/status/statusor.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::client {

// --preset or --detector_config, --tracker_config, --expected_sensors: the
// config of a session the program creates. Errors name the file.
absl::StatusOr<v1::SessionConfig> SessionConfigFromFlags();

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_SESSION_CONFIG_FLAGS_H_
