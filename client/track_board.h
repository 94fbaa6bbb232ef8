// What the ground station knows of each session: its latest tracks, when
// each was first seen (for its age), and every track row received, kept to
// draw as a map.
#ifndef UAVTRACK_CLIENT_TRACK_BOARD_H_
#define UAVTRACK_CLIENT_TRACK_BOARD_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lib/core/track_estimate.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::client {

class TrackBoard {
 public:
  // `keep_rows`: keep every track row received (rows()), for an output that
  // draws the whole history; a station without one keeps only the latest
  // frames, so its memory does not grow with the run.
  explicit TrackBoard(bool keep_rows = true) : keep_rows_(keep_rows) {}

  // Takes a frame of `session`; false (and nothing changes) for a frame not
  // later than the session's latest: a resubscription starts with the latest
  // frame again, and several sensors' frames of one instant share tracks.
  bool Update(const std::string& session, const v1::TrackFrame& frame);

  // A track of a session's latest frame with what the live table shows
  // beside it.
  struct LatestTrack {
    TrackEstimate estimate;
    double range_m = 0.0;  // from the sensor of the latest frame
    double age_s = 0.0;    // scan time since the track was first seen
  };
  // The tracks of `session`'s latest frame, in the frame's order; none for a
  // session without frames.
  std::vector<LatestTrack> Latest(const std::string& session) const;

  // Every track row of `session` received, in time order (the tools' track
  // CSV rows); none when the board keeps no rows.
  const std::vector<TrackEstimate>& rows(const std::string& session) const;
  std::vector<std::string> sessions() const;

  // One JSON object per track of a frame, one per line.
  static std::string JsonLines(const std::string& session, const v1::TrackFrame& frame);

 private:
  struct SessionState {
    int64_t latest_t_ns = 0;
    bool any = false;
    std::vector<TrackEstimate> latest;
    Eigen::Vector3d sensor_position = Eigen::Vector3d::Zero();  // of the latest frame
    std::map<int64_t, int64_t> first_seen_ns;                   // by track id
    std::vector<TrackEstimate> rows;
  };
  const bool keep_rows_;
  std::map<std::string, SessionState> sessions_;
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_TRACK_BOARD_H_
