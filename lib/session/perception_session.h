// One perception session: what the service hosts per client group. It takes
// scans with their ego poses from one or more sensors (observer UAVs
// tracking in one global frame), runs one detector per sensor and one
// tracker for the session, and returns, per scan, that scan's detections and
// the tracks after it. No network here: the gRPC service only translates
// between protobuf and these types, so the service's tracks equal a direct
// library run on the same log by construction.
#ifndef UAVTRACK_SESSION_PERCEPTION_SESSION_H_
#define UAVTRACK_SESSION_PERCEPTION_SESSION_H_

#include <cstdint>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/detection.h"
#include "lib/core/perception_frame.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/core/track_estimate.h"
#include "lib/detect/detector.h"
#include "lib/config/detector_config.h"
#include "lib/session/reorder_buffer.h"
#include "lib/track/tracker.h"
#include "lib/config/tracker_config.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::session {

struct SessionOptions {
  // How long (ns of scan time) a scan waits for a slower sensor's earlier
  // scans before it is processed without them: two Mid-360 frames. With
  // one sensor, scans are processed as they come. 0 waits for nothing, so
  // scans of several sensors at one instant are then processed one by one
  // and all but the first are late.
  int64_t reorder_window_ns = 200'000'000;
  // The longest window: a scan held longer than this for a silent sensor
  // would stall every other sensor's tracks by as much. 50 Mid-360 frames,
  // as many as max_held_points holds by default.
  static constexpr int64_t kMaxReorderWindowNs = 5'000'000'000;
  // The sensors the session waits for from its first scan (several
  // observers starting together), each named once. Empty: sensors join with
  // their first scan, which is late if scans after it were already
  // processed. Not empty: these are the session's sensors, and a scan from
  // any other id is refused (a typo must not add a detector that every
  // other sensor then waits for).
  std::vector<std::string> expected_sensors;
  // Points held for re-ordering at most: past it the oldest scans are
  // processed without waiting (a silent sensor's later scans are then
  // late). 50 Mid-360 frames; 16 sensors with a 200 ms window hold 32.
  int64_t max_held_points = 1'000'000;
  // Detectors are made per sensor id; a session accepts at most this many.
  int max_sensors_per_session = 16;
  // Scans with more points are rejected (ResourceExhausted): one Mid-360
  // frame has 20,000; ten times that is not a Mid-360.
  int64_t max_points_per_scan = 200'000;
};


struct SessionStats {
  int64_t scans = 0;            // accepted
  int64_t points = 0;           // in accepted scans
  int64_t detections = 0;
  int64_t frames = 0;           // processed scans
  int64_t tracker_steps = 0;
  int64_t rejected_scans = 0;   // any error
  int64_t late_scans = 0;       // of those, late for the re-order window
  // Detections beyond the tracker's max_detections_per_step in one step
  // (several sensors' at one instant): reported in their frames, not
  // tracked.
  int64_t detections_not_tracked = 0;
  int sensors = 0;
};

// The accepted scans of one sensor.
struct SensorScans {
  int64_t scans = 0;
  int64_t first_t_ns = 0;
  int64_t last_t_ns = 0;
};

class PerceptionSession {
 public:
  // The configs are resolved and validated (their errors, InvalidArgument
  // naming the field); InvalidArgument for negative or zero options, a
  // reorder window over kMaxReorderWindowNs, more expected sensors than
  // max_sensors_per_session or one named twice.
  static absl::StatusOr<std::unique_ptr<PerceptionSession>> Create(const v1::DetectorConfig& detector,
                                                                   const v1::TrackerConfig& tracker,
                                                                   const SessionOptions& options = {});

  // Accepts one scan (scan.sensor_id names the sensor, empty is a name too)
  // and returns the frames that became ready, in timestamp order: with one
  // sensor, this scan's. These errors leave the session as it was:
  // InvalidArgument for a pose CheckPose rejects, time offsets not
  // matching the points, a scan not later than its sensor's previous, a
  // time too far from the first scan for int64 differences, or a sensor id
  // not among expected_sensors when those are given; OutOfRange for a
  // scan later than the re-order window allows; ResourceExhausted past
  // max_sensors_per_session (without expected sensors) or the
  // points limit (the detector's max_points or max_points_per_scan,
  // whichever is lower, named in the message). Internal
  // when the detector or tracker fails on an accepted scan, which the checks
  // above are there to prevent: the session is then failed, and every later
  // call returns that error (close it).
  absl::StatusOr<std::vector<PerceptionFrame>> Submit(Scan scan, const Pose& pose);

  // Processes every held scan (end of a stream, closing the session).
  absl::StatusOr<std::vector<PerceptionFrame>> Flush();

  const SessionStats& stats() const { return stats_; }
  // Per sensor id, its accepted scans.
  const std::map<std::string, SensorScans>& sensor_scans() const { return sensor_scans_; }
  const v1::DetectorConfig& detector_config() const { return detector_config_; }
  const v1::TrackerConfig& tracker_config() const { return tracker_config_; }
  const SessionOptions& options() const { return options_; }

  // The session's whole state: its configs and options, the tracker, every
  // sensor's detector, the re-order buffer (its held scans too), the
  // counters (session_checkpoint.h has the format's version and the bytes).
  // A session restored from it gives, for the same later scans, the same
  // frames bit for bit as this one.
  v1::SessionState Checkpoint() const;
  // A session from a Checkpoint: InvalidArgument for another format_version
  // or a state that does not fit its own configs (naming the field), the
  // configs' own errors as Create's.
  static absl::StatusOr<std::unique_ptr<PerceptionSession>> Restore(const v1::SessionState& state);

 private:
  PerceptionSession(v1::DetectorConfig detector, std::unique_ptr<track::Tracker> tracker,
                    v1::TrackerConfig tracker_config, const SessionOptions& options)
      : detector_config_(std::move(detector)),
        tracker_config_(std::move(tracker_config)),
        options_(options),
        tracker_(std::move(tracker)),
        buffer_(options.reorder_window_ns, options.expected_sensors, options.max_held_points) {}

  // Detects and tracks released scans, one tracker step per distinct time.
  absl::StatusOr<std::vector<PerceptionFrame>> Process(std::vector<TimedScan> scans);
  // Marks the session failed with `what`, and returns the error.
  absl::Status Fail(const std::string& what);

  v1::DetectorConfig detector_config_;
  v1::TrackerConfig tracker_config_;
  SessionOptions options_;
  std::unique_ptr<track::Tracker> tracker_;
  std::map<std::string, detect::Detector> detectors_;
  ReorderBuffer buffer_;
  SessionStats stats_;
  std::map<std::string, SensorScans> sensor_scans_;
  std::optional<int64_t> first_t_ns_;  // of the first accepted scan
  absl::Status failure_;               // OK until the session failed
};

}  // namespace uavtrack::session

#endif  // UAVTRACK_SESSION_PERCEPTION_SESSION_H_
