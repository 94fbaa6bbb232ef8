#include "lib/viz/scene_messages.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace uavtrack::viz {
namespace {

constexpr double kMinimumDetectionSize = 0.2;   // m: a one-point cluster has no extent
constexpr double kMinimumEllipsoidSize = 0.1;   // m
constexpr double kSigmas = 3.0;
constexpr double kArrowHeadLength = 0.2;        // m
constexpr double kLabelHeight = 0.6;            // m above the track

foxglove::Color RgbaColor(double r, double g, double b, double a) {
  foxglove::Color color;
  color.set_r(r);
  color.set_g(g);
  color.set_b(b);
  color.set_a(a);
  return color;
}

void SetPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation, foxglove::Pose* pose) {
  pose->mutable_position()->set_x(position.x());
  pose->mutable_position()->set_y(position.y());
  pose->mutable_position()->set_z(position.z());
  pose->mutable_orientation()->set_x(orientation.x());
  pose->mutable_orientation()->set_y(orientation.y());
  pose->mutable_orientation()->set_z(orientation.z());
  pose->mutable_orientation()->set_w(orientation.w());
}

void SetVector(const Eigen::Vector3d& v, foxglove::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

void AppendFloat32(float value, std::string* out) {
  uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof(bits));
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
}

void AddMetadata(const std::string& key, const std::string& value, foxglove::SceneEntity* entity) {
  foxglove::KeyValuePair* pair = entity->add_metadata();
  pair->set_key(key);
  pair->set_value(value);
}

std::string VectorText(const Eigen::Vector3d& v) { return absl::StrFormat("%.3f %.3f %.3f", v.x(), v.y(), v.z()); }

void AddTrackMetadata(const TrackEstimate& track, foxglove::SceneEntity* entity) {
  AddMetadata("status", std::string(TrackStatusName(track.status)), entity);
  AddMetadata("position_m", VectorText(track.position), entity);
  AddMetadata("velocity_mps", VectorText(track.velocity), entity);
  AddMetadata("speed_mps", absl::StrFormat("%.3f", track.velocity.norm()), entity);
  AddMetadata("hits", absl::StrCat(track.hits), entity);
  AddMetadata("misses", absl::StrCat(track.misses), entity);
  AddMetadata("time_since_update_s", absl::StrFormat("%.3f", track.time_since_update_s), entity);
  const std::array<double, 3>& mu = track.model_probabilities;
  // Track frames on the wire carry no model probabilities (they arrive as
  // zeros): shown only when known.
  if (mu[0] + mu[1] + mu[2] > 0.0) {
    AddMetadata("model_probabilities", absl::StrFormat("hover %.3f cruise %.3f evasive %.3f", mu[0], mu[1], mu[2]),
                entity);
  }
}

// An arrow along the velocity, one second's travel long (ArrowPrimitive
// points along its pose's +x axis).
void AddVelocityArrow(const TrackEstimate& track, foxglove::SceneEntity* entity) {
  const double speed = track.velocity.norm();
  if (!(speed > 1e-3) || !std::isfinite(speed)) return;
  foxglove::ArrowPrimitive* arrow = entity->add_arrows();
  SetPose(track.position, Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), track.velocity),
          arrow->mutable_pose());
  arrow->set_head_length(std::min(kArrowHeadLength, speed));
  arrow->set_shaft_length(std::max(0.0, speed - arrow->head_length()));
  arrow->set_shaft_diameter(0.04);
  arrow->set_head_diameter(0.12);
  *arrow->mutable_color() = StatusColor(track.status);
}

}  // namespace

std::string SensorFrameId(const std::string& sensor_id) { return sensor_id.empty() ? "sensor" : sensor_id; }

google::protobuf::Timestamp TimestampOf(int64_t t_ns) {
  google::protobuf::Timestamp timestamp;
  timestamp.set_seconds(t_ns / 1000000000);
  timestamp.set_nanos(static_cast<int32_t>(t_ns % 1000000000));
  return timestamp;
}

foxglove::PointCloud PointCloudOf(const Scan& scan) {
  foxglove::PointCloud cloud;
  *cloud.mutable_timestamp() = TimestampOf(scan.t_ns);
  cloud.set_frame_id(SensorFrameId(scan.sensor_id));
  SetPose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), cloud.mutable_pose());
  cloud.set_point_stride(16);
  const char* names[] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    foxglove::PackedElementField* field = cloud.add_fields();
    field->set_name(names[i]);
    field->set_offset(4 * i);
    field->set_type(foxglove::PackedElementField::FLOAT32);
  }
  std::string* data = cloud.mutable_data();
  data->reserve(16 * scan.points.size());
  for (const LidarPoint& p : scan.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    for (float v : {p.x, p.y, p.z, p.intensity}) AppendFloat32(v, data);
  }
  return cloud;
}

foxglove::FrameTransform SensorTransformOf(int64_t t_ns, const std::string& sensor_id, const Pose& pose) {
  foxglove::FrameTransform transform;
  *transform.mutable_timestamp() = TimestampOf(t_ns);
  transform.set_parent_frame_id(kWorldFrame);
  transform.set_child_frame_id(SensorFrameId(sensor_id));
  SetVector(pose.position, transform.mutable_translation());
  // Poses come as recorded (lib/core/pose.h: unit within 1e-3); a drawn
  // transform is normalised.
  const Eigen::Quaterniond rotation = pose.orientation.normalized();
  transform.mutable_rotation()->set_x(rotation.x());
  transform.mutable_rotation()->set_y(rotation.y());
  transform.mutable_rotation()->set_z(rotation.z());
  transform.mutable_rotation()->set_w(rotation.w());
  return transform;
}

foxglove::SceneUpdate DetectionSceneOf(const PerceptionFrame& frame) {
  foxglove::SceneUpdate update;
  foxglove::SceneEntity* entity = update.add_entities();
  *entity->mutable_timestamp() = TimestampOf(frame.t_ns);
  entity->set_frame_id(kWorldFrame);
  entity->set_id(frame.sensor_id.empty() ? "detections" : "detections/" + frame.sensor_id);
  AddMetadata("detections", absl::StrCat(frame.detections.size()), entity);
  const Eigen::Quaterniond sensor_orientation = frame.sensor_pose.orientation.normalized();
  for (const Detection& d : frame.detections) {
    foxglove::CubePrimitive* cube = entity->add_cubes();
    SetPose(d.position_global, sensor_orientation, cube->mutable_pose());
    SetVector(d.extent.cwiseMax(kMinimumDetectionSize), cube->mutable_size());
    *cube->mutable_color() = RgbaColor(1.0, 0.2, 0.6, 0.8);
  }
  return update;
}

Ellipsoid ThreeSigmaEllipsoid(const Eigen::Matrix3d& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(0.5 * (covariance + covariance.transpose()));
  Ellipsoid ellipsoid;
  if (solver.info() != Eigen::Success) return ellipsoid;
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
  ellipsoid.orientation = Eigen::Quaterniond(axes).normalized();
  ellipsoid.diameters = 2.0 * kSigmas * solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return ellipsoid;
}

foxglove::Color StatusColor(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTentative:
      return RgbaColor(1.0, 0.75, 0.1, 1.0);
    case TrackStatus::kConfirmed:
      return RgbaColor(0.1, 0.85, 0.3, 1.0);
    case TrackStatus::kDormant:
      return RgbaColor(0.6, 0.6, 0.6, 1.0);
  }
  return RgbaColor(1.0, 1.0, 1.0, 1.0);
}

foxglove::SceneEntity TrackEntityOf(const TrackEstimate& track) {
  foxglove::SceneEntity entity;
  *entity.mutable_timestamp() = TimestampOf(track.t_ns);
  entity.set_frame_id(kWorldFrame);
  entity.set_id(absl::StrCat(track.track_id));
  const Ellipsoid ellipsoid = ThreeSigmaEllipsoid(track.covariance.topLeftCorner<3, 3>());
  foxglove::SpherePrimitive* sphere = entity.add_spheres();
  SetPose(track.position, ellipsoid.orientation, sphere->mutable_pose());
  SetVector(ellipsoid.diameters.cwiseMax(kMinimumEllipsoidSize), sphere->mutable_size());
  *sphere->mutable_color() = StatusColor(track.status);
  sphere->mutable_color()->set_a(0.35);
  AddVelocityArrow(track, &entity);
  foxglove::TextPrimitive* label = entity.add_texts();
  SetPose(track.position + Eigen::Vector3d(0.0, 0.0, kLabelHeight), Eigen::Quaterniond::Identity(),
          label->mutable_pose());
  label->set_billboard(true);
  label->set_scale_invariant(true);  // font_size in pixels
  label->set_font_size(14.0);
  *label->mutable_color() = StatusColor(track.status);
  label->set_text(absl::StrCat(track.track_id, " ", TrackStatusName(track.status)));
  AddTrackMetadata(track, &entity);
  return entity;
}

foxglove::SceneUpdate TrackSceneOf(int64_t t_ns, const std::vector<TrackEstimate>& tracks,
                                   const std::set<int64_t>& ended) {
  foxglove::SceneUpdate update;
  for (int64_t id : ended) {
    foxglove::SceneEntityDeletion* deletion = update.add_deletions();
    *deletion->mutable_timestamp() = TimestampOf(t_ns);
    deletion->set_type(foxglove::SceneEntityDeletion::MATCHING_ID);
    deletion->set_id(absl::StrCat(id));
  }
  for (const TrackEstimate& track : tracks) *update.add_entities() = TrackEntityOf(track);
  return update;
}

}  // namespace uavtrack::viz
