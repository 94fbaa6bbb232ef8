// SubscribeTracks on gRPC's callback API: the session's frames from now on
// (the latest one first), until the client leaves or the session ends
// (then CANCELLED with wire::kSessionEndedKey in the trailing metadata).
// No thread waits for the subscriber: the broadcaster's publishing thread
// starts a write when the stream is idle (FrameReady), and each write's
// completion starts the next.
#ifndef UAVTRACK_SERVER_SUBSCRIBER_STREAM_H_
#define UAVTRACK_SERVER_SUBSCRIBER_STREAM_H_

#include <grpcpp/grpcpp.h>

#include "server/service_core.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::server {

// Initial metadata (wire::kSubscribedKey) tells the client that it is
// subscribed: from then on it misses no frame. The reactor is freed when
// the call is done.
grpc::ServerWriteReactor<v1::TrackFrame>* StartSubscriberStream(ServiceCore& core, grpc::CallbackServerContext* context,
                                                                const v1::SessionRef& request);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SUBSCRIBER_STREAM_H_
