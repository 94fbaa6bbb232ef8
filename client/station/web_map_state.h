// What the web map knows of each followed session (sensor poses, the latest
// tracks, when and where each track was first seen, the last seconds of
// trail, the counters) and the JSON the page reads: the snapshot a browser
// gets when it connects and the events that follow it
// (docs/formats.md#web-map-snapshot-and-events). Not thread-safe: the web map
// output guards it.
#ifndef UAVTRACK_CLIENT_STATION_WEB_MAP_STATE_H_
#define UAVTRACK_CLIENT_STATION_WEB_MAP_STATE_H_

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "lib/core/track_estimate.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::client {

class WebMapState {
 public:
  // `trail`: how much scan time of each track's path is kept and drawn.
  explicit WebMapState(absl::Duration trail);

  // Every frame as it comes (every sensor's, several per instant): the
  // sensors' poses and the frames the server dropped for this station.
  void Receive(const std::string& session, const v1::TrackFrame& frame);
  // A frame later than the session's latest, arrived at wall time `now`;
  // returns its "frame" event.
  std::string Take(const std::string& session, const v1::TrackFrame& frame, absl::Time now);
  // Returns the "stats" event.
  std::string SetStats(const std::string& session, const v1::SessionStatsMessage& stats);
  // Returns the "ended" event.
  std::string End(const std::string& session);
  // The "heartbeat" event: each session's wall-clock seconds since its
  // latest frame at `now`.
  std::string Heartbeat(absl::Time now) const;
  // Everything above, for a browser that connects now.
  std::string Snapshot(absl::Time now) const;

  // Trail points kept per track at most, whatever the frame rate.
  static constexpr size_t kMaxTrailPoints = 4096;

 private:
  struct TrailPoint {
    int64_t t_ns;
    double x;
    double y;
  };
  struct TrackHistory {
    int64_t first_seen_ns = 0;
    double start_x = 0.0;
    double start_y = 0.0;
    std::deque<TrailPoint> trail;
  };
  struct Session {
    bool any_frame = false;
    int64_t t_ns = 0;
    absl::Time last_frame_wall;
    bool ended = false;
    std::map<std::string, v1::Pose> sensors;  // the latest pose by sensor id
    std::vector<TrackEstimate> tracks;        // of the latest frame
    std::map<int64_t, TrackHistory> history;  // by track id: live, or with a trail left
    std::optional<v1::SessionStatsMessage> stats;
    int64_t station_dropped = 0;  // sum of the frames' dropped_before
  };

  void Remember(Session& session) const;
  void AppendSession(std::string* out, const std::string& id, const Session& session, absl::Time now) const;
  void AppendFrameBody(std::string* out, const std::string& id, const Session& session) const;

  const absl::Duration trail_;
  std::map<std::string, Session> sessions_;
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_WEB_MAP_STATE_H_
