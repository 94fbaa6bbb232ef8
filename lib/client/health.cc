#include "lib/client/health.h"

#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/client/raw_call.h"
#include "lib/client/service_client.h"

namespace uavtrack::client {

absl::StatusOr<HealthStatus> HealthCheck(const std::shared_ptr<grpc::Channel>& channel,
                                         const std::string& service, absl::Duration timeout) {
  health::HealthCheckRequest request;
  request.set_service(service);
  std::vector<std::string> responses;
  const grpc::Status status =
      CallRaw(channel, "/grpc.health.v1.Health/Check", {request.SerializeAsString()}, &responses, timeout);
  if (!status.ok()) return FromGrpc(status, "grpc.health.v1.Health/Check");
  health::HealthCheckResponse response;
  if (responses.size() != 1 || !response.ParseFromString(responses[0])) {
    return absl::DataLossError(absl::StrCat("grpc.health.v1.Health/Check: expected one HealthCheckResponse, got ",
                                            responses.size(), " message(s) or an undecodable one"));
  }
  return response.status();
}

std::string HealthStatusName(HealthStatus status) {
  const std::string& name = health::HealthCheckResponse::ServingStatus_Name(status);
  return name.empty() ? absl::StrCat("status ", static_cast<int>(status)) : name;
}

}  // namespace uavtrack::client
