// The ground station's --http: a live web map of every followed session,
// served by cpp-httplib on threads of its own: the page (client/web/,
// embedded), a JSON snapshot at /api/snapshot and Server-Sent Events at
// /api/events (docs/formats.md#web-map-snapshot-and-events). The station's
// calls only update the map's state and queue events for each browser; a
// browser too slow to keep up loses events and is sent a fresh snapshot
// (web_map_queue.h), so no browser ever holds the station up.
#ifndef UAVTRACK_CLIENT_STATION_WEB_MAP_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_WEB_MAP_OUTPUT_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "client/station/frame_sink.h"

namespace uavtrack::client {

struct WebMapOptions {
  std::string address = "127.0.0.1:8080";    // HOST:PORT; port 0: any free one
  std::string token;                         // empty: none (loopback only)
  absl::Duration trail = absl::Seconds(30);  // of scan time, per track
  size_t queue_events = 256;                 // per browser, before it is resynchronised
  int max_streams = 8;                       // event streams open at once; more get 503
};

// Listens at once and sets `*url` to the page's address,
// "http://HOST:PORT/" (the port the one bound), for the station to announce.
// Errors: a bad address or token, a non-loopback address without a token
// (web_map_access.h), a port in use.
absl::StatusOr<std::unique_ptr<FrameSink>> MakeWebMapOutput(const WebMapOptions& options, std::string* url);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_WEB_MAP_OUTPUT_H_
