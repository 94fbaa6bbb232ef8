// The standard gRPC health check (grpc.health.v1.Health/Check) of a server:
// what uavtrack_health_check, container health checks and the tests ask.
#ifndef UAVTRACK_CLIENT_HEALTH_H_
#define UAVTRACK_CLIENT_HEALTH_H_

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "lib/client/health.pb.h"  // generated from lib/client/health.proto

namespace uavtrack::client {

using HealthStatus = health::HealthCheckResponse::ServingStatus;

// The serving status of `service` ("" is the server as a whole). An error
// when the call fails, with gRPC's code: NOT_FOUND for a service the server
// does not know, UNAVAILABLE when nothing answers, DEADLINE_EXCEEDED after
// `timeout`; DATA_LOSS for a reply that is not one HealthCheckResponse.
absl::StatusOr<HealthStatus> HealthCheck(const std::shared_ptr<grpc::Channel>& channel,
                                         const std::string& service, absl::Duration timeout = absl::Seconds(5));

// "SERVING", "NOT_SERVING", ...
std::string HealthStatusName(HealthStatus status);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_HEALTH_H_
