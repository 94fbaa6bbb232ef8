// WGS 84 geodesy, exact to double precision: geodetic coordinates (latitude,
// longitude, height above the ellipsoid) to Earth-centred Earth-fixed (ECEF)
// Cartesian coordinates and back. The ellipsoid is WGS 84's defining
// parameters (NGA.STND.0036, "Department of Defense World Geodetic System
// 1984", section 3): a = 6378137 m, 1/f = 298.257223563.
//
// Geodetic -> ECEF is the closed form through the prime vertical radius of
// curvature N. ECEF -> geodetic is H. Vermeille's closed form, "An
// analytical method to transform geocentric into geodetic coordinates",
// Journal of Geodesy 85 (2011) 105-117: no iteration, exact everywhere,
// including the points within about 43 km of the Earth's centre that lie
// inside the evolute of the meridian ellipse (where several normals of the
// ellipse meet), for which it gives the nearest point of the ellipsoid.
// Geodetic -> ECEF -> geodetic gives the angles back within 3e-14 degree
// and the height within 3e-9 m (|h| <= 10 km) or 2e-14 of itself (from
// -5,000 km to 40,000 km); PROJ (pyproj) agrees within 1e-11 degree and
// 1e-6 m up to 10 km from the ellipsoid (tests/geo/wgs84_test.cc).
#ifndef UAVTRACK_GEO_WGS84_H_
#define UAVTRACK_GEO_WGS84_H_

#include <Eigen/Core>

namespace uavtrack::geo {

inline constexpr double kWgs84SemiMajorAxis = 6378137.0;                                          // a, m
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;                                   // f
inline constexpr double kWgs84EccentricitySquared = kWgs84Flattening * (2.0 - kWgs84Flattening);  // e^2

// Latitude and longitude in degrees (north, east positive), height in metres
// above the WGS 84 ellipsoid (not above mean sea level: the geoid lies tens
// of metres above or below it).
struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;
};

// sin and cos of an angle in degrees, exact at multiples of 90 degrees (the
// poles and the antimeridian): the angle is reduced to [-45, 45] degrees
// before it is turned into radians.
void SinCosDegrees(double degrees, double* sine, double* cosine);

// ECEF metres: x towards (0 N, 0 E), y towards (0 N, 90 E), z towards the
// north pole.
Eigen::Vector3d GeodeticToEcef(const Geodetic& geodetic);

// The inverse: latitude in [-90, 90], longitude in [-180, 180] (0 on the
// polar axis), height signed (negative below the ellipsoid).
Geodetic EcefToGeodetic(const Eigen::Vector3d& ecef);

}  // namespace uavtrack::geo

#endif  // UAVTRACK_GEO_WGS84_H_
