// A validated UAV measurement: what the detector hands to the tracker.
#ifndef UAVTRACK_CORE_DETECTION_H_
#define UAVTRACK_CORE_DETECTION_H_

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace uavtrack {

struct Detection {
  int64_t t_ns = 0;
  std::string sensor_id;
  // Cluster centroid (median for 3+ points, else mean) in the sensor frame L.
  Eigen::Vector3d position_sensor = Eigen::Vector3d::Zero();
  // The same point in the global frame G, through the ego pose at t_ns.
  Eigen::Vector3d position_global = Eigen::Vector3d::Zero();
  // Points in the cluster after voxel down-sampling.
  int point_count = 0;
  // Axis-aligned extent of the cluster in L (max - min per axis).
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  // Distance of the centroid from the sensor.
  double range = 0.0;
};

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_DETECTION_H_
