// The ground station's --mcap: track frames, as they arrive, recorded for
// Foxglove Studio (lib/viz/run_recorder.h: detections, tracks and the
// sensor's pose; a track frame carries no points). Files are written as
// frames come, a chunk at least every second of scan time, so a station
// that is killed leaves a file readable up to its last second or so; one
// stopped by SIGINT/SIGTERM closes its files (CloseAll).
#ifndef UAVTRACK_CLIENT_MCAP_RECORDING_H_
#define UAVTRACK_CLIENT_MCAP_RECORDING_H_

#include <map>
#include <cstdint>
#include <memory>
#include <set>
#include <string>

#include "absl/status/status.h"
#include "lib/core/perception_frame.h"
#include "lib/viz/run_recorder.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::client {

// A frame from the wire as library types: its detections (global position,
// point count, range; the wire has no sensor-frame position or extent), its
// tracks (wire::DecodeTracks) and its sensor pose (identity when absent).
PerceptionFrame PerceptionFrameOf(const v1::TrackFrame& frame);

// Recordings by path; not thread-safe (the ground station holds its lock).
class McapRecordings {
 public:
  // Records `frame` of `session` into the file at `path`, created with its
  // first frame. Each sensor's frame of an instant is recorded once: a
  // frame earlier than the session's latest, or of a sensor already
  // recorded at the latest instant (a resubscription starts with the
  // latest frame again), is skipped; the frames of several sensors at one instant are all kept
  // (their detections and poses differ; their tracks are the same). After
  // an error on a path, that path records nothing more and the same error
  // comes back.
  absl::Status Record(const std::string& path, const std::string& session, const v1::TrackFrame& frame);
  // Closes every file; the first error, of a Record or a close.
  absl::Status CloseAll();

 private:
  struct Recording {
    std::unique_ptr<viz::RunRecorder> recorder;
    std::string session;  // of the latest frame: a replacing session starts afresh
    int64_t latest_t_ns = 0;
    std::set<std::string> sensors_at_latest;
  };
  std::map<std::string, Recording> recordings_;
  std::map<std::string, absl::Status> failed_;
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_MCAP_RECORDING_H_
