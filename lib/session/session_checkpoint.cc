// PerceptionSession::Checkpoint and Restore, the re-order buffer's state,
// and the checkpoint's bytes.
#include "lib/session/session_checkpoint.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream_impl_lite.h"
#include "lib/core/state_fields.h"
#include "lib/core/status_macros.h"
#include "lib/session/perception_session.h"
#include "lib/session/reorder_buffer.h"

namespace uavtrack::session {
namespace {

void SaveHeldScan(const TimedScan& held, v1::HeldScanState* out) {
  out->set_t_ns(held.scan.t_ns);
  out->set_sensor_id(held.scan.sensor_id);
  for (const LidarPoint& p : held.scan.points) {
    for (float v : {p.x, p.y, p.z, p.intensity}) out->add_xyzi(v);
  }
  out->mutable_time_offset_ns()->Add(held.scan.time_offset_ns.begin(), held.scan.time_offset_ns.end());
  AppendCoefficients(held.pose.position, out->mutable_position());
  for (double v :
       {held.pose.orientation.w(), held.pose.orientation.x(), held.pose.orientation.y(), held.pose.orientation.z()}) {
    out->add_orientation(v);
  }
}

absl::StatusOr<TimedScan> RestoreHeldScan(const v1::HeldScanState& in) {
  const std::string where = absl::StrCat("held scan of sensor \"", in.sensor_id(), "\" at t_ns ", in.t_ns());
  if (in.xyzi_size() % 4 != 0) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": ", in.xyzi_size(), " point values, not a multiple of 4"));
  }
  const int points = in.xyzi_size() / 4;
  if (in.time_offset_ns_size() != 0 && in.time_offset_ns_size() != points) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ": ", in.time_offset_ns_size(), " time offsets for ", points, " points"));
  }
  if (in.orientation_size() != 4) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": orientation has ", in.orientation_size(), " values"));
  }
  TimedScan held;
  held.scan.t_ns = in.t_ns();
  held.scan.sensor_id = in.sensor_id();
  held.scan.points.resize(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i) {
    held.scan.points[i] = {in.xyzi(4 * i), in.xyzi(4 * i + 1), in.xyzi(4 * i + 2), in.xyzi(4 * i + 3)};
  }
  held.scan.time_offset_ns.assign(in.time_offset_ns().begin(), in.time_offset_ns().end());
  UAVTRACK_RETURN_IF_ERROR(ReadCoefficients(in.position(), "held scan position", &held.pose.position));
  held.pose.orientation =
      Eigen::Quaterniond(in.orientation(0), in.orientation(1), in.orientation(2), in.orientation(3));
  return held;
}

void SaveOptions(const SessionOptions& options, v1::SessionOptionsState* out) {
  out->set_reorder_window_ns(options.reorder_window_ns);
  for (const std::string& sensor : options.expected_sensors) out->add_expected_sensors(sensor);
  out->set_max_held_points(options.max_held_points);
  out->set_max_sensors_per_session(options.max_sensors_per_session);
  out->set_max_points_per_scan(options.max_points_per_scan);
}

SessionOptions RestoreOptions(const v1::SessionOptionsState& in) {
  SessionOptions options;
  options.reorder_window_ns = in.reorder_window_ns();
  options.expected_sensors.assign(in.expected_sensors().begin(), in.expected_sensors().end());
  options.max_held_points = in.max_held_points();
  options.max_sensors_per_session = in.max_sensors_per_session();
  options.max_points_per_scan = in.max_points_per_scan();
  return options;
}

void SaveStats(const SessionStats& s, v1::SessionStatsState* out) {
  out->set_scans(s.scans);
  out->set_points(s.points);
  out->set_detections(s.detections);
  out->set_frames(s.frames);
  out->set_tracker_steps(s.tracker_steps);
  out->set_rejected_scans(s.rejected_scans);
  out->set_late_scans(s.late_scans);
  out->set_detections_not_tracked(s.detections_not_tracked);
}

SessionStats RestoreStats(const v1::SessionStatsState& in, int sensors) {
  SessionStats s;
  s.scans = in.scans();
  s.points = in.points();
  s.detections = in.detections();
  s.frames = in.frames();
  s.tracker_steps = in.tracker_steps();
  s.rejected_scans = in.rejected_scans();
  s.late_scans = in.late_scans();
  s.detections_not_tracked = in.detections_not_tracked();
  s.sensors = sensors;
  return s;
}

}  // namespace

void ReorderBuffer::SaveState(v1::ReorderBufferState* state) const {
  for (const auto& [sensor, latest] : latest_by_sensor_) {
    v1::SensorLatestState* s = state->add_sensors();
    s->set_sensor_id(sensor);
    if (latest) s->set_latest_t_ns(*latest);
  }
  if (newest_) state->set_newest_t_ns(*newest_);
  if (last_released_) state->set_last_released_t_ns(*last_released_);
  for (const auto& [key, held] : held_) SaveHeldScan(held, state->add_held());
}

absl::Status ReorderBuffer::RestoreState(const v1::ReorderBufferState& state) {
  std::map<std::string, std::optional<int64_t>> latest_by_sensor;
  for (const v1::SensorLatestState& s : state.sensors()) {
    latest_by_sensor[s.sensor_id()] = s.has_latest_t_ns() ? std::optional<int64_t>(s.latest_t_ns()) : std::nullopt;
  }
  std::map<std::tuple<int64_t, std::string>, TimedScan> held;
  int64_t held_points = 0;
  for (const v1::HeldScanState& h : state.held()) {
    UAVTRACK_ASSIGN_OR_RETURN(TimedScan scan, RestoreHeldScan(h));
    held_points += static_cast<int64_t>(scan.scan.points.size());
    if (!held.emplace(std::make_tuple(h.t_ns(), h.sensor_id()), std::move(scan)).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("held scan of sensor \"", h.sensor_id(), "\" at t_ns ", h.t_ns(), " is stored twice"));
    }
  }
  latest_by_sensor_ = std::move(latest_by_sensor);
  newest_ = state.has_newest_t_ns() ? std::optional<int64_t>(state.newest_t_ns()) : std::nullopt;
  last_released_ = state.has_last_released_t_ns() ? std::optional<int64_t>(state.last_released_t_ns()) : std::nullopt;
  held_ = std::move(held);
  held_points_ = held_points;
  return absl::OkStatus();
}

v1::SessionState PerceptionSession::Checkpoint() const {
  v1::SessionState state;
  state.set_format_version(kSessionStateFormatVersion);
  *state.mutable_detector_config() = detector_config_;
  *state.mutable_tracker_config() = tracker_config_;
  SaveOptions(options_, state.mutable_options());
  tracker_->SaveState(state.mutable_tracker());
  for (const auto& [sensor, detector] : detectors_) {
    v1::SensorDetectorState* s = state.add_sensors();
    s->set_sensor_id(sensor);
    detector.SaveState(s->mutable_detector());
  }
  buffer_.SaveState(state.mutable_buffer());
  SaveStats(stats_, state.mutable_stats());
  if (first_t_ns_) state.set_first_t_ns(*first_t_ns_);
  if (!failure_.ok()) state.set_failure(std::string(failure_.message()));
  for (const auto& [sensor, clock] : sensor_scans_) {
    v1::SensorScansState* s = state.add_sensor_scans();
    s->set_sensor_id(sensor);
    s->set_scans(clock.scans);
    s->set_first_t_ns(clock.first_t_ns);
    s->set_last_t_ns(clock.last_t_ns);
  }
  return state;
}

absl::StatusOr<std::unique_ptr<PerceptionSession>> PerceptionSession::Restore(const v1::SessionState& state) {
  if (state.format_version() != kSessionStateFormatVersion) {
    return absl::InvalidArgumentError(absl::StrCat("session state has format_version ", state.format_version(),
                                                   "; this build reads ", kSessionStateFormatVersion));
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<PerceptionSession> session,
                            Create(state.detector_config(), state.tracker_config(), RestoreOptions(state.options())));
  UAVTRACK_RETURN_IF_ERROR(session->tracker_->RestoreState(state.tracker()));
  if (state.sensors_size() > session->options_.max_sensors_per_session) {
    return absl::InvalidArgumentError(
        absl::StrCat("session state has ", state.sensors_size(), " sensors, more than its max_sensors_per_session"));
  }
  for (const v1::SensorDetectorState& s : state.sensors()) {
    UAVTRACK_ASSIGN_OR_RETURN(detect::Detector detector, detect::Detector::Create(session->detector_config_));
    if (absl::Status restored = detector.RestoreState(s.detector()); !restored.ok()) {
      return absl::Status(restored.code(), absl::StrCat("sensor \"", s.sensor_id(), "\": ", restored.message()));
    }
    if (!session->detectors_.emplace(s.sensor_id(), std::move(detector)).second) {
      return absl::InvalidArgumentError(absl::StrCat("session state has sensor \"", s.sensor_id(), "\" twice"));
    }
  }
  UAVTRACK_RETURN_IF_ERROR(session->buffer_.RestoreState(state.buffer()));
  session->stats_ = RestoreStats(state.stats(), static_cast<int>(session->detectors_.size()));
  if (state.has_first_t_ns()) session->first_t_ns_ = state.first_t_ns();
  if (!state.failure().empty()) session->failure_ = absl::InternalError(state.failure());
  for (const v1::SensorScansState& s : state.sensor_scans()) {
    session->sensor_scans_[s.sensor_id()] = SensorScans{s.scans(), s.first_t_ns(), s.last_t_ns()};
  }
  return session;
}

std::string SerializeSessionState(const v1::SessionState& state) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    state.SerializeToCodedStream(&coded);
  }
  return bytes;
}

absl::StatusOr<v1::SessionState> ParseSessionState(absl::string_view bytes) {
  v1::SessionState state;
  if (!state.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return absl::InvalidArgumentError(absl::StrCat("not a session state (", bytes.size(), " bytes)"));
  }
  if (state.format_version() != kSessionStateFormatVersion) {
    return absl::InvalidArgumentError(absl::StrCat("session state has format_version ", state.format_version(),
                                                   "; this build reads ", kSessionStateFormatVersion));
  }
  return state;
}

int64_t ScansInGap(const SensorScans& before, int64_t next_t_ns) {
  if (before.scans < 2 || next_t_ns <= before.last_t_ns || before.last_t_ns <= before.first_t_ns) return 0;
  const double period =
      static_cast<double>(before.last_t_ns - before.first_t_ns) / static_cast<double>(before.scans - 1);
  const double periods = static_cast<double>(next_t_ns - before.last_t_ns) / period;
  return std::max<int64_t>(0, std::llround(periods) - 1);
}

}  // namespace uavtrack::session
