#include "client/mcap_recording.h"

#include <utility>

#include "lib/wire/frame_codec.h"

namespace uavtrack::client {
namespace {

// A chunk per second of scan time at least: what a killed station loses.
constexpr uint64_t kChunkSpanNs = 1'000'000'000;

Pose PoseOfMessage(const v1::TrackFrame& frame) {
  Pose pose;
  if (!frame.has_sensor_pose()) return pose;
  const v1::Pose& p = frame.sensor_pose();
  pose.position = Eigen::Vector3d(p.x(), p.y(), p.z());
  const Eigen::Quaterniond q(p.qw(), p.qx(), p.qy(), p.qz());
  if (q.norm() > 0.0) pose.orientation = q;
  return pose;
}

}  // namespace

PerceptionFrame PerceptionFrameOf(const v1::TrackFrame& frame) {
  PerceptionFrame out;
  out.t_ns = frame.t_ns();
  out.sensor_id = frame.sensor_id();
  out.sensor_pose = PoseOfMessage(frame);
  for (const v1::DetectionMessage& d : frame.detections()) {
    Detection detection;
    detection.t_ns = d.t_ns();
    detection.sensor_id = d.sensor_id();
    detection.position_global = Eigen::Vector3d(d.position().x(), d.position().y(), d.position().z());
    detection.point_count = d.point_count();
    detection.range = d.range();
    out.detections.push_back(std::move(detection));
  }
  out.tracks = wire::DecodeTracks(frame);
  return out;
}

absl::Status McapRecordings::Record(const std::string& path, const std::string& session,
                                    const v1::TrackFrame& frame) {
  if (auto failed = failed_.find(path); failed != failed_.end()) return failed->second;
  auto recording = recordings_.find(path);
  absl::Status status = absl::OkStatus();
  if (recording == recordings_.end()) {
    mcap::WriterOptions options;
    options.chunk_span_ns = kChunkSpanNs;
    absl::StatusOr<std::unique_ptr<viz::RunRecorder>> opened = viz::RunRecorder::Open(path, options);
    status = opened.status();
    if (status.ok()) {
      recording = recordings_.emplace(path, Recording{*std::move(opened), session, frame.t_ns(), {}}).first;
    }
  }
  if (!status.ok()) {
    failed_.emplace(path, status);
    return status;
  }
  Recording& r = recording->second;
  if (session == r.session && frame.t_ns() < r.latest_t_ns) return absl::OkStatus();
  if (session != r.session || frame.t_ns() > r.latest_t_ns) {
    r.session = session;
    r.latest_t_ns = frame.t_ns();
    r.sensors_at_latest.clear();
  }
  if (!r.sensors_at_latest.insert(frame.sensor_id()).second) return absl::OkStatus();
  status = r.recorder->WriteFrame(PerceptionFrameOf(frame));
  if (!status.ok()) failed_.emplace(path, status);
  return status;
}

absl::Status McapRecordings::CloseAll() {
  absl::Status first = absl::OkStatus();
  for (const auto& [path, status] : failed_) {
    if (first.ok()) first = status;
  }
  for (auto& [path, recording] : recordings_) {
    absl::Status closed = recording.recorder->Close();
    if (first.ok()) first = closed;
  }
  recordings_.clear();
  return first;
}

}  // namespace uavtrack::client
