// Flags every client program shares, defined once: where the server is and
// how to reach it, and what config a session it creates gets.
#ifndef UAVTRACK_CLIENT_CLIENT_FLAGS_H_
#define UAVTRACK_CLIENT_CLIENT_FLAGS_H_

#include "absl/status/statusor.h"
#include "lib/client/service_client.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::client {

// --server, --tls_ca, --tls_cert, --tls_key, --tls_server_name; with a
// ticket that names the replica owning its session, that replica instead of
// --server (several replicas: docs/service.md).
ConnectionOptions ConnectionFromFlags(const SessionTicket* ticket = nullptr);

// --preset or --detector_config, --tracker_config, --expected_sensors: the
// config of a session the program creates. Errors name the file.
absl::StatusOr<v1::SessionConfig> SessionConfigFromFlags();

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_CLIENT_FLAGS_H_
