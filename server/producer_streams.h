// The producer calls of the PerceptionService on gRPC's callback API:
// Process (scans in, their frames back) and PublishScans (scans in, frames
// to the subscribers). No thread waits for a stream: a scan read is
// processed on the service's workers, through its session's queue of
// passes (server/worker_pool.h), and the next is read once it is done, so a
// stream's scans are processed one at a time, in order, and a producer the
// server cannot keep up with waits in its own Write (HTTP/2 flow control).
#ifndef UAVTRACK_SERVER_PRODUCER_STREAMS_H_
#define UAVTRACK_SERVER_PRODUCER_STREAMS_H_

#include <grpcpp/grpcpp.h>

#include "server/service_core.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::server {

// The first message names the session; each later one is a scan, answered
// with the frames that became ready. A bad scan ends the stream with its
// status; the session keeps everything before it. A half-close flushes the
// session's held scans, their frames back on this stream. The reactor
// deletes itself when the call is done.
grpc::ServerBidiReactor<v1::ProcessRequest, v1::TrackFrame>* StartProcessStream(ServiceCore& core,
                                                                                grpc::CallbackServerContext* context);

// Like Process, without frames back: they go to the subscribers. A
// refusal's message says how many scans of the stream were accepted before
// it (a client-streaming call sends no response with an error).
grpc::ServerReadReactor<v1::ProcessRequest>* StartPublishStream(ServiceCore& core, grpc::CallbackServerContext* context,
                                                                v1::PublishScansResponse* response);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_PRODUCER_STREAMS_H_
