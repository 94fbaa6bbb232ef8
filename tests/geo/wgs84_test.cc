// lib/geo/wgs84.h: round trips everywhere (poles, antimeridian, deep below
// and far above the ellipsoid), the nearest point for points inside the
// evolute against a brute-force search, and agreement with PROJ (Debian's
// python3-pyproj) on a table of points written here.
#include "lib/geo/wgs84.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "lib/geo/local_enu.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::geo {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Longitudes compared on the circle: 180 and -180 are one meridian.
double LongitudeDifference(double a, double b) { return std::remainder(a - b, 360.0); }

std::vector<Geodetic> SurfaceAndSpacePoints() {
  std::vector<double> latitudes = {-90.0, -89.999999, -45.0, -1e-9, 0.0, 1e-9, 0.5, 33.3, 52.5, 89.999999, 90.0};
  for (double lat = -87.5; lat <= 87.5; lat += 12.5) latitudes.push_back(lat);
  std::vector<double> longitudes = {-180.0, -179.9999999, -90.0, 0.0, 1e-9, 13.4, 90.0, 179.9999999, 180.0};
  for (double lon = -165.0; lon <= 165.0; lon += 30.0) longitudes.push_back(lon);
  const std::vector<double> heights = {-5e6, -1e6, -1e4, -430.0, 0.0, 1e-3, 12.0, 8848.0, 1e5, 1e6, 3.6e7, 4e7};
  std::vector<Geodetic> points;
  for (double lat : latitudes) {
    for (double lon : longitudes) {
      for (double h : heights) points.push_back({lat, lon, h});
    }
  }
  return points;
}

TEST(Wgs84Test, SinCosDegreesIsExactAtRightAngles) {
  struct Case {
    double degrees, sine, cosine;
  };
  for (const Case& c : std::vector<Case>{{0, 0, 1},
                                         {90, 1, 0},
                                         {180, 0, -1},
                                         {270, -1, 0},
                                         {-90, -1, 0},
                                         {-180, 0, -1},
                                         {360, 0, 1},
                                         {450, 1, 0},
                                         {-720, 0, 1}}) {
    double s, co;
    SinCosDegrees(c.degrees, &s, &co);
    EXPECT_EQ(s, c.sine) << c.degrees;
    EXPECT_EQ(co, c.cosine) << c.degrees;
  }
  double s, co;
  SinCosDegrees(30.0, &s, &co);
  EXPECT_NEAR(s, 0.5, 1e-16);
  SinCosDegrees(-135.0, &s, &co);
  EXPECT_NEAR(s, -std::sqrt(0.5), 2e-16);
  EXPECT_NEAR(co, -std::sqrt(0.5), 2e-16);
}

TEST(Wgs84Test, KnownPointsOfTheEllipsoid) {
  const double b = kWgs84SemiMajorAxis * (1.0 - kWgs84Flattening);
  EXPECT_EQ(GeodeticToEcef({0, 0, 0}), Eigen::Vector3d(kWgs84SemiMajorAxis, 0, 0));
  EXPECT_EQ(GeodeticToEcef({0, 90, 0}), Eigen::Vector3d(0, kWgs84SemiMajorAxis, 0));
  EXPECT_EQ(GeodeticToEcef({0, 180, 10}), Eigen::Vector3d(-kWgs84SemiMajorAxis - 10, 0, 0));
  EXPECT_NEAR((GeodeticToEcef({90, 0, 0}) - Eigen::Vector3d(0, 0, b)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((GeodeticToEcef({-90, 0, 100}) - Eigen::Vector3d(0, 0, -b - 100)).norm(), 0.0, 1e-9);
  const Geodetic pole = EcefToGeodetic(Eigen::Vector3d(0, 0, b + 5));
  EXPECT_EQ(pole.latitude_deg, 90.0);
  EXPECT_NEAR(pole.height_m, 5.0, 1e-9);
  const Geodetic equator = EcefToGeodetic(Eigen::Vector3d(0, -kWgs84SemiMajorAxis - 7, 0));
  EXPECT_EQ(equator.latitude_deg, 0.0);
  EXPECT_EQ(equator.longitude_deg, -90.0);
  EXPECT_NEAR(equator.height_m, 7.0, 1e-9);
}

TEST(Wgs84Test, GeodeticToEcefToGeodeticRoundTripsEverywhere) {
  double worst_angle = 0.0, worst_near_m = 0.0, worst_far_relative = 0.0;
  for (const Geodetic& g : SurfaceAndSpacePoints()) {
    const Geodetic back = EcefToGeodetic(GeodeticToEcef(g));
    const double angle = std::max(
        std::abs(back.latitude_deg - g.latitude_deg),
        std::abs(g.latitude_deg) == 90.0 ? 0.0 : std::abs(LongitudeDifference(back.longitude_deg, g.longitude_deg)));
    worst_angle = std::max(worst_angle, angle);
    const double height_error = std::abs(back.height_m - g.height_m);
    if (std::abs(g.height_m) <= 1e4) {
      worst_near_m = std::max(worst_near_m, height_error);
    } else {
      worst_far_relative = std::max(worst_far_relative, height_error / std::abs(g.height_m));
    }
    ASSERT_LT(angle, 1e-12) << g.latitude_deg << " " << g.longitude_deg << " " << g.height_m;
    // Metres near the surface; relative to the height far from it (a
    // double holds 4e7 m to 7e-9 m).
    ASSERT_LT(std::abs(back.height_m - g.height_m), 1e-8 * std::max(1.0, std::abs(g.height_m) / 1e4))
        << g.latitude_deg << " " << g.longitude_deg << " " << g.height_m;
  }
  std::printf("round trips: worst %.3g deg; height %.3g m within 10 km of the ellipsoid, %.3g of it beyond\n",
              worst_angle, worst_near_m, worst_far_relative);
}

TEST(Wgs84Test, EcefToGeodeticToEcefRoundTripsNearTheSurface) {
  for (const Geodetic& g : SurfaceAndSpacePoints()) {
    if (std::abs(g.height_m) > 1e5) continue;
    const Eigen::Vector3d ecef = GeodeticToEcef(g);
    EXPECT_LT((GeodeticToEcef(EcefToGeodetic(ecef)) - ecef).norm(), 1e-8) << g.latitude_deg << " " << g.longitude_deg;
  }
}

// The distance from (r, z) (r >= 0) to the meridian ellipse, by search over
// its parametric angle: dense steps, then golden sections around the best.
double DistanceToEllipse(double r, double z) {
  const double a = kWgs84SemiMajorAxis, b = a * (1.0 - kWgs84Flattening);
  auto distance = [&](double t) { return std::hypot(r - a * std::cos(t), z - b * std::sin(t)); };
  double best = -kPi / 2;
  for (int i = 0; i <= 20000; ++i) {
    const double t = -kPi / 2 + kPi * i / 20000;
    if (distance(t) < distance(best)) best = t;
  }
  double lo = best - kPi / 20000, hi = best + kPi / 20000;
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = hi - ratio * (hi - lo), m2 = lo + ratio * (hi - lo);
    if (distance(m1) < distance(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return distance((lo + hi) / 2);
}

// Within ~43 km of the centre several normals of the ellipse meet at a
// point: the conversion is to the nearest point of the ellipsoid, so its
// height is minus the distance to the ellipse, and the result maps back to
// the point. Includes the equatorial plane (z = 0, a branch of its own) and
// the centre.
TEST(Wgs84Test, InsideTheEvoluteTheNearestPointIsTaken) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 0},     {20000, 0, 0},  {0, 30000, 0},        {1000, 0, 1e-3},
                                         {0, 0, 30000}, {0, 0, -42000}, {-15000, 15000, -0.0}};
  for (int i = 0; i < 40; ++i) {
    const double angle = 0.37 * i, radius = 1000.0 * i, z = (i % 2 ? 1.0 : -1.0) * 900.0 * i;
    points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
  }
  for (const Eigen::Vector3d& p : points) {
    const Geodetic g = EcefToGeodetic(p);
    const double r = std::hypot(p.x(), p.y());
    EXPECT_NEAR(-g.height_m, DistanceToEllipse(r, std::abs(p.z())), 1e-6) << p.transpose();
    EXPECT_LT((GeodeticToEcef(g) - p).norm(), 1e-6) << p.transpose();
    if (p.z() != 0.0) {
      EXPECT_EQ(std::signbit(g.latitude_deg), std::signbit(p.z())) << p.transpose();
    }
  }
}

// One line a conversion for tests/fixtures/geo/pyproj_oracle.py.
struct OracleTable {
  std::ostringstream text;
  int lines = 0;
  void Add(const std::string& kind, std::initializer_list<double> values) {
    text << kind;
    for (double v : values) text << ' ' << std::setprecision(17) << v;
    text << '\n';
    ++lines;
  }
};

std::vector<std::vector<double>> RunOracle(const std::string& table) {
  const std::string dir = testing_util::MakeTempDir();
  std::ofstream(dir + "/in.txt") << table;
  const testing_util::CommandResult run = testing_util::RunCommand(
      "/usr/bin/python3 tests/fixtures/geo/pyproj_oracle.py " + dir + "/in.txt " + dir + "/out.txt");
  EXPECT_EQ(run.exit_code, 0) << "the reference needs Debian's python3-pyproj (scripts/setup): " << run.output;
  std::vector<std::vector<double>> rows;
  std::ifstream out(dir + "/out.txt");
  for (std::string line; std::getline(out, line);) {
    std::istringstream fields(line);
    std::vector<double> row(3);
    fields >> row[0] >> row[1] >> row[2];
    rows.push_back(row);
  }
  return rows;
}

// PROJ (cart, topocentric) agrees to 1e-9 degree and 1 mm within 10 km of
// the ellipsoid. Its inverse is Bowring's formula in one step, not iterated:
// at 100 km it is off by 8e-10 degree and 0.09 mm (latitude 45 S), where the
// round trips above show this conversion exact, so the comparison stops at
// 10 km.
TEST(Wgs84Test, AgreesWithProjThroughPyproj) {
  struct Expected {
    Eigen::Vector3d value;
    bool cartesian;
  };
  OracleTable table;
  std::vector<Expected> expected;
  for (const Geodetic& g : SurfaceAndSpacePoints()) {
    if (std::abs(g.height_m) > 1e4) continue;
    table.Add("fwd", {g.latitude_deg, g.longitude_deg, g.height_m});
    expected.push_back({GeodeticToEcef(g), true});
    const Eigen::Vector3d ecef = GeodeticToEcef(g);
    table.Add("inv", {ecef.x(), ecef.y(), ecef.z()});
    const Geodetic back = EcefToGeodetic(ecef);
    expected.push_back({Eigen::Vector3d(back.latitude_deg, back.longitude_deg, back.height_m), false});
  }
  const std::vector<Geodetic> origins = {
      {52.5, 13.4, 35.0}, {-33.9, 151.2, 0.0}, {89.9, -179.99, 2000.0}, {0.0, 180.0, -20.0}, {-89.99, 0.0, 10.0}};
  const std::vector<Eigen::Vector3d> offsets = {{0, 0, 0},          {10, -20, 5},          {-300, 250, 40},
                                                {5000, 5000, -100}, {-40000, 15000, 3000}, {0, 0, 150}};
  for (const Geodetic& o : origins) {
    for (const Eigen::Vector3d& e : offsets) {
      table.Add("enu", {o.latitude_deg, o.longitude_deg, o.height_m, e.x(), e.y(), e.z()});
      const Geodetic g = LocalEnuFrame(o).ToGeodetic(e);
      expected.push_back({Eigen::Vector3d(g.latitude_deg, g.longitude_deg, g.height_m), false});
    }
  }
  const std::vector<std::vector<double>> rows = RunOracle(table.text.str());
  ASSERT_EQ(rows.size(), expected.size());
  double worst_deg = 0.0, worst_m = 0.0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Expected& e = expected[i];
    if (e.cartesian) {
      worst_m = std::max(worst_m, (Eigen::Vector3d(rows[i][0], rows[i][1], rows[i][2]) - e.value).norm());
      continue;
    }
    const double lat = std::abs(rows[i][0] - e.value.x());
    const double lon =
        std::abs(e.value.x()) > 89.9999999 ? 0.0 : std::abs(LongitudeDifference(rows[i][1], e.value.y()));
    worst_deg = std::max({worst_deg, lat, lon});
    worst_m = std::max(worst_m, std::abs(rows[i][2] - e.value.z()));
  }
  EXPECT_LT(worst_deg, 1e-9);
  EXPECT_LT(worst_m, 1e-3);
  std::printf("pyproj: %zu conversions, worst %.3g deg, %.3g m\n", rows.size(), worst_deg, worst_m);
}

}  // namespace
}  // namespace uavtrack::geo
