// The call metadata of the perception service (proto/uavtrack/v1/
// perception_service.proto says where each appears), named once for the
// server and every client: what a client decides from these it must not
// have to parse out of a status message.
#ifndef UAVTRACK_WIRE_SERVICE_METADATA_H_
#define UAVTRACK_WIRE_SERVICE_METADATA_H_

namespace uavtrack::wire {

// Request metadata carrying a session's token: "authorization: Bearer <token>".
inline constexpr char kAuthorizationKey[] = "authorization";
inline constexpr char kBearerPrefix[] = "Bearer ";

// Initial metadata of a SubscribeTracks stream once the subscriber is in:
// from then on it misses no frame.
inline constexpr char kSubscribedKey[] = "uavtrack-subscribed";

// Trailing metadata of a call refused with FAILED_PRECONDITION because
// another replica owns its session: that replica's host:port.
inline constexpr char kOwnerKey[] = "uavtrack-owner";

// Trailing metadata of a stream ended (CANCELLED) because its session
// ended: kSessionClosed or kSessionExpired. A CANCELLED call without it was
// cut by gRPC (a client that left, a server past its shutdown grace), and
// the session may still be there.
inline constexpr char kSessionEndedKey[] = "uavtrack-session-ended";
inline constexpr char kSessionClosed[] = "closed";
inline constexpr char kSessionExpired[] = "expired";

}  // namespace uavtrack::wire

#endif  // UAVTRACK_WIRE_SERVICE_METADATA_H_
