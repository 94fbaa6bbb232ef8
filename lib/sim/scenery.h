// Building blocks of an outdoor scene around the observer: the ground, and the
// things the paper names as its false-positive sources (building edges,
// pedestrian groups) with the trees and poles between them. All stand on the
// ground plane z = 0.
#ifndef UAVTRACK_SIM_SCENERY_H_
#define UAVTRACK_SIM_SCENERY_H_

#include <vector>

#include <Eigen/Core>

#include "lib/sim/shapes.h"

namespace uavtrack::sim {

// Asphalt and dry grass.
inline constexpr double kGroundReflectivity = 0.25;

HorizontalPlane Ground();

// A block of `height` metres over the rectangle centre +- half_size, its
// sides along x and y. Concrete and glass facades.
Box Building(const Eigen::Vector2d& center, const Eigen::Vector2d& half_size,
             double height);

// A trunk of 0.2 m radius and `trunk_height` metres under a spherical crown
// of `crown_radius` metres; foliage is dark to a near-infrared LiDAR.
std::vector<Shape> Tree(const Eigen::Vector2d& base, double trunk_height,
                        double crown_radius);

// Tree's parts, for a tree whose crown is foliage of leaf clumps instead
// (foliage.h): its trunk, and where the centre of its crown goes.
Cylinder Trunk(const Eigen::Vector2d& base, double trunk_height);
Eigen::Vector3d CrownCenter(const Eigen::Vector2d& base, double trunk_height,
                            double crown_radius);

// A 0.1 m-radius lamp or utility pole.
Cylinder Pole(const Eigen::Vector2d& base, double height);

// A person as an upright cylinder: 0.25 m radius, 1.75 m tall.
Cylinder Pedestrian(const Eigen::Vector2d& position);

// A pedestrian pacing between two points at a constant walking speed.
struct Walk {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double speed_mps = 1.2;

  // Where the walker is t_s seconds after leaving `from`.
  Eigen::Vector2d PositionAt(double t_s) const;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENERY_H_
