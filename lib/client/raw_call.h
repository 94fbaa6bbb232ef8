// A call of any gRPC method with raw protobuf bytes, through the generic
// stub: for the standard services (grpc.health.v1, grpc.reflection) whose
// messages Debian compiles into libgrpc++ without shipping their headers.
#ifndef UAVTRACK_CLIENT_RAW_CALL_H_
#define UAVTRACK_CLIENT_RAW_CALL_H_

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/time/time.h"

namespace uavtrack::client {

// Calls `method` (a full path, "/grpc.health.v1.Health/Check") on
// `channel`: writes each of `requests` (serialized messages), half-closes,
// and appends every serialized response to `responses`. Works for unary and
// streaming methods alike (on the wire every call is a stream). Fails fast
// when the server cannot be reached (no wait-for-ready), and after `timeout`
// with DEADLINE_EXCEEDED.
grpc::Status CallRaw(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                     const std::vector<std::string>& requests, std::vector<std::string>* responses,
                     absl::Duration timeout = absl::Seconds(30));

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_RAW_CALL_H_
