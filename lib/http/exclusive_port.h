// The HTTP listeners (the ground station's web map, the server's /metrics)
// run on Debian's cpp-httplib, whose default socket options add
// SO_REUSEPORT: a second program given an address in use would then bind
// it too and take part of its requests, instead of failing to listen.
#ifndef UAVTRACK_HTTP_EXCLUSIVE_PORT_H_
#define UAVTRACK_HTTP_EXCLUSIVE_PORT_H_

#include <httplib.h>

namespace uavtrack::http {

// Before binding `server`: SO_REUSEADDR only (a restart may rebind a port
// in TIME_WAIT), so an address another listener holds is refused.
inline void ListenExclusively(httplib::Server& server) {
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
}

}  // namespace uavtrack::http

#endif  // UAVTRACK_HTTP_EXCLUSIVE_PORT_H_
