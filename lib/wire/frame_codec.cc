#include "lib/wire/frame_codec.h"

#include "lib/wire/scan_codec.h"

namespace uavtrack::wire {
namespace {

void Set(v1::Vector3* out, const Eigen::Vector3d& v) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

Eigen::Vector3d Get(const v1::Vector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

v1::TrackStatusMessage StatusOf(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTentative: return v1::TRACK_STATUS_TENTATIVE;
    case TrackStatus::kConfirmed: return v1::TRACK_STATUS_CONFIRMED;
    case TrackStatus::kDormant: return v1::TRACK_STATUS_DORMANT;
  }
  return v1::TRACK_STATUS_UNSPECIFIED;
}

TrackStatus StatusOf(v1::TrackStatusMessage status) {
  switch (status) {
    case v1::TRACK_STATUS_CONFIRMED: return TrackStatus::kConfirmed;
    case v1::TRACK_STATUS_DORMANT: return TrackStatus::kDormant;
    default: return TrackStatus::kTentative;
  }
}

}  // namespace

v1::TrackFrame EncodeFrame(const PerceptionFrame& frame) {
  v1::TrackFrame out;
  out.set_t_ns(frame.t_ns);
  out.set_sensor_id(frame.sensor_id);
  EncodePose(frame.sensor_pose, out.mutable_sensor_pose());
  for (const Detection& d : frame.detections) {
    v1::DetectionMessage* m = out.add_detections();
    m->set_t_ns(d.t_ns);
    m->set_sensor_id(d.sensor_id);
    Set(m->mutable_position(), d.position_global);
    m->set_point_count(d.point_count);
    m->set_range(d.range);
  }
  for (const TrackEstimate& t : frame.tracks) {
    v1::TrackMessage* m = out.add_tracks();
    m->set_track_id(t.track_id);
    m->set_status(StatusOf(t.status));
    Set(m->mutable_position(), t.position);
    Set(m->mutable_velocity(), t.velocity);
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) m->add_covariance(t.covariance(r, c));
    }
  }
  return out;
}

std::vector<TrackEstimate> DecodeTracks(const v1::TrackFrame& frame) {
  std::vector<TrackEstimate> tracks;
  for (const v1::TrackMessage& m : frame.tracks()) {
    TrackEstimate t;
    t.track_id = m.track_id();
    t.status = StatusOf(m.status());
    t.t_ns = frame.t_ns();
    t.position = Get(m.position());
    t.velocity = Get(m.velocity());
    if (m.covariance_size() == 36) {
      for (int i = 0; i < 36; ++i) t.covariance(i / 6, i % 6) = m.covariance(i);
    }
    tracks.push_back(t);
  }
  return tracks;
}

}  // namespace uavtrack::wire
