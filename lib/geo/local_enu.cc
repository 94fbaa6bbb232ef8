#include "lib/geo/local_enu.h"

namespace uavtrack::geo {

Eigen::Matrix3d EnuToEcefRotation(const Geodetic& at) {
  double sin_lat, cos_lat, sin_lon, cos_lon;
  SinCosDegrees(at.latitude_deg, &sin_lat, &cos_lat);
  SinCosDegrees(at.longitude_deg, &sin_lon, &cos_lon);
  Eigen::Matrix3d rotation;
  rotation.col(0) << -sin_lon, cos_lon, 0.0;                           // east
  rotation.col(1) << -sin_lat * cos_lon, -sin_lat * sin_lon, cos_lat;  // north
  rotation.col(2) << cos_lat * cos_lon, cos_lat * sin_lon, sin_lat;    // up
  return rotation;
}

LocalEnuFrame::LocalEnuFrame(const Geodetic& origin)
    : origin_(origin), origin_ecef_(GeodeticToEcef(origin)), enu_to_ecef_(EnuToEcefRotation(origin)) {}

Eigen::Vector3d LocalEnuFrame::ToEcef(const Eigen::Vector3d& enu) const { return origin_ecef_ + enu_to_ecef_ * enu; }

Geodetic LocalEnuFrame::ToGeodetic(const Eigen::Vector3d& enu) const { return EcefToGeodetic(ToEcef(enu)); }

Eigen::Vector3d LocalEnuFrame::VectorAt(const Geodetic& at, const Eigen::Vector3d& enu_vector) const {
  return EnuToEcefRotation(at).transpose() * (enu_to_ecef_ * enu_vector);
}

}  // namespace uavtrack::geo
