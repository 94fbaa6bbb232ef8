// Where the scenario families (scenario_family.h) may still put things: the
// ground plan of everything placed so far, each thing an upright prism over
// a rounded rectangle, so that a building is not put through a wall, a tree
// into the road or a pole into a target's path.
#ifndef UAVTRACK_SIM_FAMILY_LAYOUT_H_
#define UAVTRACK_SIM_FAMILY_LAYOUT_H_

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace uavtrack::sim {

// The rectangle centre +- half_size (axes turned by yaw_rad about z),
// widened by `radius` all round (a disc when half_size is zero), from
// bottom_z to top_z.
struct Footprint {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double radius = 0.0;
  double bottom_z = 0.0;
  double top_z = std::numeric_limits<double>::infinity();
};

// The horizontal distance between two footprints (0 when they overlap):
// exact for rounded rectangles, as the distance of their core rectangles
// less both radii.
double HorizontalDistance(const Footprint& a, const Footprint& b);

class SiteLayout {
 public:
  void Add(const Footprint& footprint) { placed_.push_back(footprint); }

  // Whether `candidate` keeps `clearance` metres horizontally from every
  // footprint placed whose height range comes within `clearance` of its own.
  bool IsFree(const Footprint& candidate, double clearance) const;

  int size() const { return static_cast<int>(placed_.size()); }

 private:
  std::vector<Footprint> placed_;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_FAMILY_LAYOUT_H_
