// The connection flags every client program shares, defined once: where the
// server is and how to reach it (--server and TLS). A program links this
// library alone when it creates no session, so that its --help lists no
// session-config flag (client/session_config_flags.h has those).
#ifndef UAVTRACK_CLIENT_CONNECTION_FLAGS_H_
#define UAVTRACK_CLIENT_CONNECTION_FLAGS_H_

#include "lib/client/service_client.h"

namespace uavtrack::client {

// --server, --tls_ca, --tls_cert, --tls_key, --tls_server_name; with a
// ticket that names the replica owning its session, that replica instead of
// --server (several replicas: docs/service.md).
ConnectionOptions ConnectionFromFlags(const SessionTicket* ticket = nullptr);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_CONNECTION_FLAGS_H_
