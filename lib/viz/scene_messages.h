// uavtrack's types as Foxglove's well-known messages (docs.foxglove.dev,
// "Message schemas"), what Foxglove Studio's 3D panel draws: a scan as a
// foxglove.PointCloud in its sensor's frame, the ego pose as a
// foxglove.FrameTransform from the world frame to that sensor, a scan's
// detections and the tracker's tracks as foxglove.SceneUpdate entities.
// Pure functions; run_recorder.h writes them to MCAP.
#ifndef UAVTRACK_VIZ_SCENE_MESSAGES_H_
#define UAVTRACK_VIZ_SCENE_MESSAGES_H_

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "foxglove/FrameTransform.pb.h"
#include "foxglove/PointCloud.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "google/protobuf/timestamp.pb.h"
#include "lib/core/perception_frame.h"
#include "lib/core/scan.h"
#include "lib/core/track_estimate.h"

namespace uavtrack::viz {

// The fixed frame G: tracks and detections are drawn in it.
inline constexpr char kWorldFrame[] = "world";

// A sensor's frame L: its id, or "sensor" for the unnamed sensor of a
// one-sensor log.
std::string SensorFrameId(const std::string& sensor_id);

// t_ns >= 0 as seconds and nanoseconds (google.protobuf.Timestamp).
google::protobuf::Timestamp TimestampOf(int64_t t_ns);

// x, y, z, intensity as float32 (16 bytes a point, little-endian) in the
// sensor's frame; non-finite points are left out (a Mid-360 sends NaN for
// no return).
foxglove::PointCloud PointCloudOf(const Scan& scan);

// The pose of the sensor frame in kWorldFrame (p_G = R p_L + t).
foxglove::FrameTransform SensorTransformOf(int64_t t_ns, const std::string& sensor_id, const Pose& pose);

// One entity per sensor ("detections" or "detections/<sensor id>") with a
// cube per detection at its global position, as large as its cluster's
// extent (at least 0.2 m), turned like the sensor: it replaces the
// sensor's previous detections, so an empty frame clears them.
foxglove::SceneUpdate DetectionSceneOf(const PerceptionFrame& frame);

// The 3-sigma ellipsoid of a position covariance: diameters along its
// principal axes and the rotation from the world axes to them.
struct Ellipsoid {
  Eigen::Vector3d diameters = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};
Ellipsoid ThreeSigmaEllipsoid(const Eigen::Matrix3d& covariance);

// "tentative", "confirmed", "dormant" colours: amber, green, grey.
foxglove::Color StatusColor(TrackStatus status);

// One track as an entity with id = its track id: the 3-sigma ellipsoid of
// its position (at least 0.1 m across so that it stays visible), an arrow
// for its velocity (one second's travel), the label "<id> <status>", and
// metadata: status, position, velocity, speed, hits, misses, time since
// update and, when known, the IMM model probabilities.
foxglove::SceneEntity TrackEntityOf(const TrackEstimate& track);

// The entities of `tracks` at t_ns and the deletion of every id in
// `ended` (tracks of the previous update that are gone).
foxglove::SceneUpdate TrackSceneOf(int64_t t_ns, const std::vector<TrackEstimate>& tracks,
                                   const std::set<int64_t>& ended);

}  // namespace uavtrack::viz

#endif  // UAVTRACK_VIZ_SCENE_MESSAGES_H_
