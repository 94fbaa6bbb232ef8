#include "lib/session/perception_session.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"

namespace uavtrack::session {

absl::StatusOr<std::unique_ptr<PerceptionSession>> PerceptionSession::Create(const v1::DetectorConfig& detector,
                                                                             const v1::TrackerConfig& tracker,
                                                                             const SessionOptions& options) {
  if (options.reorder_window_ns < 0 || options.reorder_window_ns > SessionOptions::kMaxReorderWindowNs) {
    return absl::InvalidArgumentError(absl::StrCat("reorder_window_ns = ", options.reorder_window_ns,
                                                   ": must be in [0, ", SessionOptions::kMaxReorderWindowNs, "]"));
  }
  for (size_t i = 0; i < options.expected_sensors.size(); ++i) {
    const std::string& id = options.expected_sensors[i];
    if (std::find(options.expected_sensors.begin(), options.expected_sensors.begin() + i, id) !=
        options.expected_sensors.begin() + i) {
      return absl::InvalidArgumentError(absl::StrCat("expected_sensors: \"", id, "\" is named twice"));
    }
  }
  if (static_cast<int>(options.expected_sensors.size()) > options.max_sensors_per_session) {
    return absl::InvalidArgumentError(absl::StrCat(options.expected_sensors.size(),
                                                   " expected_sensors: more than max_sensors_per_session = ",
                                                   options.max_sensors_per_session));
  }
  if (options.max_sensors_per_session < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_sensors_per_session = ", options.max_sensors_per_session, ": must be >= 1"));
  }
  if (options.max_held_points < 0) {
    return absl::InvalidArgumentError(absl::StrCat("max_held_points = ", options.max_held_points, ": must be >= 0"));
  }
  if (options.max_points_per_scan < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_points_per_scan = ", options.max_points_per_scan, ": must be >= 1"));
  }
  UAVTRACK_ASSIGN_OR_RETURN(v1::DetectorConfig resolved, config::ResolveDetectorConfig(detector));
  // A first detector proves the config usable before any scan arrives.
  UAVTRACK_RETURN_IF_ERROR(detect::Detector::Create(resolved).status());
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<track::Tracker> made, track::Tracker::Create(tracker));
  return std::unique_ptr<PerceptionSession>(
      new PerceptionSession(std::move(resolved), std::move(made), tracker, options));
}

absl::StatusOr<std::vector<PerceptionFrame>> PerceptionSession::Submit(Scan scan, const Pose& pose) {
  if (!failure_.ok()) return failure_;
  auto reject = [this](absl::Status status) {
    ++stats_.rejected_scans;
    if (absl::IsOutOfRange(status)) ++stats_.late_scans;
    return status;
  };
  // Checked only: the detector normalises the quaternion (core/pose.h).
  if (absl::Status valid = CheckPose(pose); !valid.ok()) return reject(valid);
  if (!scan.time_offset_ns.empty() && scan.time_offset_ns.size() != scan.points.size()) {
    return reject(absl::InvalidArgumentError(absl::StrCat("time_offset_ns has ", scan.time_offset_ns.size(),
                                                          " entries for ", scan.points.size(), " points")));
  }
  // The detector's own limit too: past the buffer, a scan must not fail.
  // The refusal names the limit that applies, so that the user knows which
  // to raise.
  const int64_t points_in_scan = static_cast<int64_t>(scan.points.size());
  if (points_in_scan > detector_config_.max_points() && detector_config_.max_points() <= options_.max_points_per_scan) {
    return reject(absl::ResourceExhaustedError(absl::StrCat("scan has ", points_in_scan,
                                                            " points, more than the session's detector.max_points = ",
                                                            detector_config_.max_points())));
  }
  if (points_in_scan > options_.max_points_per_scan) {
    return reject(absl::ResourceExhaustedError(absl::StrCat("scan has ", points_in_scan,
                                                            " points, more than the server's max_points_per_scan = ",
                                                            options_.max_points_per_scan)));
  }
  // The tracker refuses times whose differences overflow int64 ns.
  int64_t span_ns = 0;
  if (first_t_ns_ && __builtin_sub_overflow(scan.t_ns, *first_t_ns_, &span_ns)) {
    return reject(absl::InvalidArgumentError(absl::StrCat("t_ns = ", scan.t_ns, ": too far from the session's first scan (",
                                                          *first_t_ns_, ") for 64-bit nanosecond differences")));
  }
  const bool new_sensor = detectors_.find(scan.sensor_id) == detectors_.end();
  if (new_sensor && !options_.expected_sensors.empty() &&
      std::find(options_.expected_sensors.begin(), options_.expected_sensors.end(), scan.sensor_id) ==
          options_.expected_sensors.end()) {
    return reject(absl::InvalidArgumentError(absl::StrCat("sensor_id \"", scan.sensor_id,
                                                          "\" is not one of the session's expected_sensors")));
  }
  // With expected sensors every sensor is one of them, and Create checked
  // that they fit.
  if (new_sensor && static_cast<int>(detectors_.size()) >= options_.max_sensors_per_session) {
    return reject(absl::ResourceExhaustedError(absl::StrCat("sensor \"", scan.sensor_id, "\": the session already has ",
                                                            options_.max_sensors_per_session,
                                                            " sensors (max_sensors_per_session)")));
  }
  // The new sensor's detector is made first and kept only if the scan is
  // accepted: a rejected scan changes nothing.
  std::optional<detect::Detector> detector;
  if (new_sensor) {
    absl::StatusOr<detect::Detector> made = detect::Detector::Create(detector_config_);
    if (!made.ok()) return reject(absl::InternalError(made.status().message()));
    detector = *std::move(made);
  }
  const std::string sensor = scan.sensor_id;
  const int64_t points = static_cast<int64_t>(scan.points.size());
  const int64_t t_ns = scan.t_ns;
  if (absl::Status s = buffer_.Add(TimedScan{std::move(scan), pose}); !s.ok()) return reject(s);
  if (!first_t_ns_) first_t_ns_ = t_ns;
  if (detector) {
    detectors_.emplace(sensor, *std::move(detector));
    stats_.sensors = static_cast<int>(detectors_.size());
  }
  ++stats_.scans;
  stats_.points += points;
  SensorScans& clock = sensor_scans_[sensor];
  if (clock.scans++ == 0) clock.first_t_ns = t_ns;
  clock.last_t_ns = t_ns;
  return Process(buffer_.TakeReady());
}

absl::StatusOr<std::vector<PerceptionFrame>> PerceptionSession::Flush() {
  if (!failure_.ok()) return failure_;
  return Process(buffer_.TakeAll());
}

absl::Status PerceptionSession::Fail(const std::string& what) {
  failure_ = absl::InternalError(absl::StrCat("session failed: ", what, "; close it"));
  return failure_;
}

absl::StatusOr<std::vector<PerceptionFrame>> PerceptionSession::Process(std::vector<TimedScan> scans) {
  std::vector<PerceptionFrame> frames;
  for (size_t begin = 0; begin < scans.size();) {
    // The scans of one instant (several sensors) make one tracker step.
    size_t end = begin;
    std::vector<Detection> step_detections;
    while (end < scans.size() && scans[end].scan.t_ns == scans[begin].scan.t_ns) {
      const TimedScan& timed = scans[end];
      absl::StatusOr<detect::DetectorOutput> out = detectors_.at(timed.scan.sensor_id).Process(timed.scan, timed.pose);
      if (!out.ok()) {
        return Fail(absl::StrCat("detector of sensor \"", timed.scan.sensor_id, "\" at t_ns ", timed.scan.t_ns,
                                 ": ", out.status().message()));
      }
      PerceptionFrame frame;
      frame.t_ns = timed.scan.t_ns;
      frame.sensor_id = timed.scan.sensor_id;
      frame.sensor_pose = timed.pose;
      frame.detections = std::move(out->detections);
      step_detections.insert(step_detections.end(), frame.detections.begin(), frame.detections.end());
      stats_.detections += static_cast<int64_t>(frame.detections.size());
      frames.push_back(std::move(frame));
      ++end;
    }
    // The tracker refuses more than its limit in one step; a session must
    // not fail on an accepted scan, so it takes the first ones (in sensor
    // order) and counts the rest.
    const size_t max_detections = static_cast<size_t>(tracker_config_.max_detections_per_step());
    if (step_detections.size() > max_detections) {
      stats_.detections_not_tracked += static_cast<int64_t>(step_detections.size() - max_detections);
      step_detections.resize(max_detections);
    }
    absl::StatusOr<std::vector<TrackEstimate>> tracks = tracker_->Step(scans[begin].scan.t_ns, step_detections);
    if (!tracks.ok()) {
      return Fail(absl::StrCat("tracker at t_ns ", scans[begin].scan.t_ns, ": ", tracks.status().message()));
    }
    ++stats_.tracker_steps;
    for (size_t k = frames.size() - (end - begin); k < frames.size(); ++k) frames[k].tracks = *tracks;
    stats_.frames += static_cast<int64_t>(end - begin);
    begin = end;
  }
  return frames;
}

}  // namespace uavtrack::session
