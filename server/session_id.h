// Session ids that name the replica owning the session, so that any replica
// of a scaled-out service (several uavtrack_server processes behind one
// name, e.g. a Kubernetes StatefulSet) can tell a client where a session
// lives without asking the others: there is no shared state to keep
// consistent, and a replica that restarts simply owns nothing any more.
//
// An id is "<local>@<owner>": <local> is the replica's own name for the
// session ("s<n>-<8 hex digits>"), <owner> the advertised host:port of the
// replica that created it, e.g. "s1-7e628660@10.0.0.7:50051". An id without
// "@" (made by a registry that has no address, in tests) names no owner.
#ifndef UAVTRACK_SERVER_SESSION_ID_H_
#define UAVTRACK_SERVER_SESSION_ID_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace uavtrack::server {

// OK for an address a replica may advertise and a client can dial:
// "<host>:<port>", the host a DNS name, an IPv4 address or a bracketed IPv6
// address, the port 1..65535. Anything else is InvalidArgument saying why:
// a session id carries the address, so it must hold no "@", no space (the
// ticket file separates fields with one) and nothing that cannot go into
// gRPC metadata.
absl::Status ValidateReplicaAddress(absl::string_view address);

// "<local>@<owner>", or `local` alone for an empty owner.
std::string MakeSessionId(absl::string_view local, absl::string_view owner);

// The owner an id names; empty when it names none or the part after "@"
// is not a valid replica address (such an id can only be unknown: it is
// NOT_FOUND, never redirected).
std::string OwnerOfSessionId(absl::string_view id);

// What a server advertises when it is not told: the address it listens on
// with the port it really bound (so "127.0.0.1:0" becomes
// "127.0.0.1:<picked port>"). Empty when that is no valid replica address
// (a Unix socket, a host with an "@").
std::string DefaultAdvertiseAddress(absl::string_view listen_address, int bound_port);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SESSION_ID_H_
