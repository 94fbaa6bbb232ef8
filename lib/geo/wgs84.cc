#include "lib/geo/wgs84.h"

#include <algorithm>
#include <cmath>

namespace uavtrack::geo {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiansPerDegree = kPi / 180.0;
constexpr double kA = kWgs84SemiMajorAxis;
constexpr double kE2 = kWgs84EccentricitySquared;
constexpr double kE4 = kE2 * kE2;
constexpr double kOneMinusE2 = (1.0 - kWgs84Flattening) * (1.0 - kWgs84Flattening);  // b^2 / a^2

// Vermeille (2011) writes the point through p = (R / a)^2 and
// q = (1 - e^2) (Z / a)^2 (R the distance from the polar axis) and solves a
// cubic for u, from which k, and with it latitude and height, follow in
// closed form. `s` is Vermeille's s times r^3 (e^4 p q / 4), so that r = 0
// divides nothing.
double VermeilleU(double p, double q, double r) {
  const double s = kE4 * p * q / 4.0;
  const double r2 = r * r;
  const double r3 = r2 * r;
  const double discriminant = s * (2.0 * r3 + s);
  if (discriminant >= 0.0) {
    // One real root. t^3 is either s + r^3 +- sqrt(discriminant); the one of
    // larger magnitude is taken (no cancellation), which gives the same u.
    double t3 = s + r3;
    t3 += t3 < 0.0 ? -std::sqrt(discriminant) : std::sqrt(discriminant);
    const double t = std::cbrt(t3);
    return r + t + (t != 0.0 ? r2 / t : 0.0);
  }
  // Inside the evolute (only there is r < 0 with a negative discriminant):
  // three real roots u = r + 2 |r| cos((theta + 2 pi j) / 3) for the cube
  // roots of (s + r^3) + i sqrt(-discriminant), of modulus |r|^3. All three
  // give the same k; j = 1 is r (1 + 2 cos(phi / 3)) with phi = pi - theta,
  // a sum of two negative terms: no cancellation.
  const double phi = std::atan2(std::sqrt(-discriminant), -(s + r3));
  return r * (1.0 + 2.0 * std::cos(phi / 3.0));
}

// A point of the equatorial plane closer to the centre than a e^2 (Z = 0
// inside the evolute), where Vermeille's k is 0: the nearest points of the
// ellipse are off the equator, one north, one south (north is taken for
// z = +0, south for -0). At such a point (latitude lat) the normal meets the
// equatorial plane at R = N e^2 cos(lat), N = a / sqrt(1 - e^2 sin^2(lat)),
// at height -N (1 - e^2); solving for lat with c = R / (a e^2):
// tan(lat) = sqrt(1 - c^2) / (c sqrt(1 - e^2)).
Geodetic InsideEvoluteOnTheEquator(double distance_from_axis, double z, double longitude_deg) {
  const double c = distance_from_axis / (kA * kE2);
  const double latitude = std::copysign(std::atan2(std::sqrt(1.0 - c * c), c * std::sqrt(kOneMinusE2)), z);
  const double sine = std::sin(latitude);
  Geodetic out;
  out.latitude_deg = latitude / kRadiansPerDegree;
  out.longitude_deg = longitude_deg;
  out.height_m = -kA * kOneMinusE2 / std::sqrt(1.0 - kE2 * sine * sine);
  return out;
}

}  // namespace

void SinCosDegrees(double degrees, double* sine, double* cosine) {
  int quadrant = 0;
  const double reduced = std::remquo(degrees, 90.0, &quadrant) * kRadiansPerDegree;  // in [-pi/4, pi/4]
  const double s = std::sin(reduced);
  const double c = std::cos(reduced);
  switch (static_cast<unsigned>(quadrant) & 3u) {
    case 0:
      *sine = s;
      *cosine = c;
      break;
    case 1:
      *sine = c;
      *cosine = -s;
      break;
    case 2:
      *sine = -s;
      *cosine = -c;
      break;
    default:
      *sine = -c;
      *cosine = s;
      break;
  }
  *sine += 0.0;  // -0 to +0 (sin(180) is 0, not -0)
  *cosine += 0.0;
}

Eigen::Vector3d GeodeticToEcef(const Geodetic& geodetic) {
  double sin_lat, cos_lat, sin_lon, cos_lon;
  SinCosDegrees(geodetic.latitude_deg, &sin_lat, &cos_lat);
  SinCosDegrees(geodetic.longitude_deg, &sin_lon, &cos_lon);
  const double n = kA / std::sqrt(1.0 - kE2 * sin_lat * sin_lat);  // prime vertical radius of curvature
  const double across = (n + geodetic.height_m) * cos_lat;
  return Eigen::Vector3d(across * cos_lon, across * sin_lon, (n * kOneMinusE2 + geodetic.height_m) * sin_lat);
}

Geodetic EcefToGeodetic(const Eigen::Vector3d& ecef) {
  const double z = ecef.z();
  const double distance_from_axis = std::hypot(ecef.x(), ecef.y());
  const double longitude_deg = std::atan2(ecef.y(), ecef.x()) / kRadiansPerDegree;
  const double p = (distance_from_axis / kA) * (distance_from_axis / kA);
  const double q = kOneMinusE2 * (z / kA) * (z / kA);
  const double r = (p + q - kE4) / 6.0;
  if (q == 0.0 && r <= 0.0) return InsideEvoluteOnTheEquator(distance_from_axis, z, longitude_deg);

  const double u = VermeilleU(p, q, r);
  const double v = std::sqrt(u * u + kE4 * q);
  // u + v, without cancellation when u < 0: (v^2 - u^2) / (v - u).
  const double u_plus_v = u < 0.0 ? kE4 * q / (v - u) : u + v;
  const double w = std::max(0.0, kE2 * (u_plus_v - q) / (2.0 * v));
  // k = sqrt(u + v + w^2) - w, rationalised so that nothing cancels.
  const double k = u_plus_v / (std::sqrt(u_plus_v + w * w) + w);
  const double d = k * distance_from_axis / (k + kE2);
  Geodetic out;
  out.latitude_deg = std::atan2(z, d) / kRadiansPerDegree;
  out.longitude_deg = longitude_deg;
  out.height_m = (k + kE2 - 1.0) / k * std::hypot(d, z);
  return out;
}

}  // namespace uavtrack::geo
