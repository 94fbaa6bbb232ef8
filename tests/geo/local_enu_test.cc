// lib/geo/local_enu.h: the ENU axes at known points, offsets that must keep
// latitude and longitude or height, the round trip ENU -> geodetic -> ENU,
// and vectors carried to another point's ENU frame. PROJ's topocentric
// conversion is checked against it in wgs84_test.cc.
#include "lib/geo/local_enu.h"

#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "gtest/gtest.h"

namespace uavtrack::geo {
namespace {

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance) {
  EXPECT_LE((actual - expected).norm(), tolerance) << actual.transpose() << " vs " << expected.transpose();
}

TEST(LocalEnuTest, AxesAtKnownPoints) {
  // (0 N, 0 E): east is +y, north +z, up +x of ECEF.
  const Eigen::Matrix3d at_origin = EnuToEcefRotation({0, 0, 0});
  ExpectNear(at_origin.col(0), {0, 1, 0}, 0);
  ExpectNear(at_origin.col(1), {0, 0, 1}, 0);
  ExpectNear(at_origin.col(2), {1, 0, 0}, 0);
  // The north pole (longitude 0): up is +z, north points along -x.
  const Eigen::Matrix3d at_pole = EnuToEcefRotation({90, 0, 0});
  ExpectNear(at_pole.col(2), {0, 0, 1}, 0);
  ExpectNear(at_pole.col(1), {-1, 0, 0}, 0);
  // The antimeridian on the equator: east is -y.
  ExpectNear(EnuToEcefRotation({0, 180, 0}).col(0), {0, -1, 0}, 0);
  for (const Geodetic& g : std::vector<Geodetic>{{52.5, 13.4, 0}, {-33.9, 151.2, 0}, {89.99, -179.9, 0}}) {
    const Eigen::Matrix3d r = EnuToEcefRotation(g);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15);  // right-handed: east x north = up
  }
}

TEST(LocalEnuTest, UpKeepsLatitudeAndLongitude) {
  for (const Geodetic& o : std::vector<Geodetic>{{52.5, 13.4, 35}, {-45, -70, -10}, {0, 180, 0}, {90, 0, 0}}) {
    const LocalEnuFrame frame(o);
    const Geodetic g = frame.ToGeodetic({0, 0, 250});
    EXPECT_NEAR(g.latitude_deg, o.latitude_deg, 1e-12);
    if (std::abs(o.latitude_deg) < 90) {
      EXPECT_NEAR(std::remainder(g.longitude_deg - o.longitude_deg, 360), 0, 1e-12);
    }
    EXPECT_NEAR(g.height_m, o.height_m + 250, 1e-8);
    const Geodetic origin = frame.ToGeodetic({0, 0, 0});
    EXPECT_NEAR(origin.latitude_deg, o.latitude_deg, 1e-12);
    EXPECT_NEAR(origin.height_m, o.height_m, 1e-8);
  }
}

// A point 1 km north on the same meridian, 1 km east on the same side of
// the pole, and a point across the antimeridian: east from 179.999 E is
// west longitude.
TEST(LocalEnuTest, OffsetsGoTheRightWay) {
  const LocalEnuFrame berlin({52.5, 13.4, 35});
  const Geodetic north = berlin.ToGeodetic({0, 1000, 0});
  EXPECT_GT(north.latitude_deg, 52.5);
  EXPECT_NEAR(north.longitude_deg, 13.4, 1e-12);
  // The tangent plane rises above the ellipsoid: by about d^2 / (2 R).
  EXPECT_NEAR(north.height_m - 35, 1000.0 * 1000.0 / (2 * 6.38e6), 2e-3);
  const Geodetic east = berlin.ToGeodetic({1000, 0, 0});
  EXPECT_GT(east.longitude_deg, 13.4);
  const Geodetic across = LocalEnuFrame({0, 179.999, 0}).ToGeodetic({500, 0, 0});
  EXPECT_LT(across.longitude_deg, -179.99);
  // One degree of latitude is about 111.2 km at 52.5 N (meridian radius of
  // curvature M = a (1 - e^2) / (1 - e^2 sin^2)^1.5).
  const double s = std::sin(52.5 * 3.14159265358979323846 / 180);
  const double m =
      kWgs84SemiMajorAxis * (1 - kWgs84EccentricitySquared) / std::pow(1 - kWgs84EccentricitySquared * s * s, 1.5);
  EXPECT_NEAR((north.latitude_deg - 52.5) * 3.14159265358979323846 / 180 * m, 1000.0, 0.01);
}

TEST(LocalEnuTest, GeodeticBackToEnuRoundTrips) {
  const LocalEnuFrame frame({-33.9, 151.2, 12});
  for (const Eigen::Vector3d& enu : std::vector<Eigen::Vector3d>{{0, 0, 0}, {12.5, -40, 3}, {-2e4, 3e4, 500}}) {
    const Eigen::Vector3d ecef = GeodeticToEcef(frame.ToGeodetic(enu));
    ExpectNear(EnuToEcefRotation(frame.origin()).transpose() * (ecef - GeodeticToEcef(frame.origin())), enu, 1e-8);
  }
}

TEST(LocalEnuTest, VectorsTurnWithTheFrame) {
  const LocalEnuFrame frame({10, 20, 0});
  const Eigen::Vector3d v(3, 4, -1);
  ExpectNear(frame.VectorAt(frame.origin(), v), v, 1e-14);
  // East at (0 N, 0 E) is ECEF +y, which is up at (0 N, 90 E).
  const LocalEnuFrame zero({0, 0, 0});
  ExpectNear(zero.VectorAt({0, 90, 0}, {1, 0, 0}), {0, 0, 1}, 1e-15);
  // Lengths are kept.
  EXPECT_NEAR(frame.VectorAt({-60, -100, 0}, v).norm(), v.norm(), 1e-14);
}

}  // namespace
}  // namespace uavtrack::geo
