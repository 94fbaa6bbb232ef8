// A local east-north-up (ENU) frame at a geodetic origin, and positions in
// it as WGS 84 coordinates, exactly: an ENU offset is rotated into ECEF,
// added to the origin's ECEF position and converted back (lib/geo/wgs84.h),
// so there is no flat-Earth or small-offset approximation at any distance.
//
// uavtrack's global frame G (docs/formats.md) is only said to have z up; a
// program that places G on the Earth (the ground station's --origin) takes
// G to be this frame at its origin: x east, y north, z up, metres, the
// convention of ROS REP 103 ("Standard Units of Measure and Coordinate
// Conventions") for local geographic frames.
#ifndef UAVTRACK_GEO_LOCAL_ENU_H_
#define UAVTRACK_GEO_LOCAL_ENU_H_

#include <Eigen/Core>

#include "lib/geo/wgs84.h"

namespace uavtrack::geo {

// The columns are the east, north and up unit vectors at `at` in ECEF: the
// matrix turns ENU components at that point into ECEF components, and its
// transpose turns ECEF components into ENU ones.
Eigen::Matrix3d EnuToEcefRotation(const Geodetic& at);

class LocalEnuFrame {
 public:
  explicit LocalEnuFrame(const Geodetic& origin);

  const Geodetic& origin() const { return origin_; }
  Eigen::Vector3d ToEcef(const Eigen::Vector3d& enu) const;
  Geodetic ToGeodetic(const Eigen::Vector3d& enu) const;

  // A vector of this frame (a velocity) in the ENU frame at `at`: the
  // directions east, north and up turn as one moves over the ellipsoid.
  Eigen::Vector3d VectorAt(const Geodetic& at, const Eigen::Vector3d& enu_vector) const;

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d enu_to_ecef_;
};

}  // namespace uavtrack::geo

#endif  // UAVTRACK_GEO_LOCAL_ENU_H_
