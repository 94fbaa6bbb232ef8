// The ego pose: where the sensor frame L sits in the global frame G.
#ifndef UAVTRACK_CORE_POSE_H_
#define UAVTRACK_CORE_POSE_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"

namespace uavtrack {

// p_G = orientation * p_L + position.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Eigen::Vector3d ToGlobal(const Eigen::Vector3d& p_sensor) const {
    return orientation * p_sensor + position;
  }
};

// How far a quaternion's norm may be from 1 and still count as a rotation.
// Loose enough for poses written with six decimals or sent as float32, tight
// enough to refuse a quaternion that was never normalised.
inline constexpr double kQuaternionNormTolerance = 1e-3;

// OK when every component is finite and the quaternion is unit within
// kQuaternionNormTolerance; InvalidArgument otherwise, saying which part is
// wrong. The pose itself is left as it is: readers, the wire and the session
// only check, so that a pose is normalised once, by whoever computes with it
// (the detector, the simulator), and every path from a recorded pose to a
// detection gives the same bits.
absl::Status CheckPose(const Pose& pose);

// CheckPose, then the pose with its quaternion normalised.
absl::StatusOr<Pose> ValidatePose(const Pose& pose);

// Pose between `a` (w = 0) and `b` (w = 1): linear in position, slerp in
// orientation.
Pose InterpolatePose(const Pose& a, const Pose& b, double w);

// Frame C in A from C in B and B in A: a transform chain (tf's parent ->
// child links, a sensor's extrinsic on a vehicle's pose) read left to right.
Pose ComposePoses(const Pose& b_in_a, const Pose& c_in_b);

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_POSE_H_
