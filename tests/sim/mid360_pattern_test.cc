#include "lib/sim/mid360_pattern.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gtest/gtest.h"

namespace uavtrack::sim {
namespace {

double AzimuthDeg(const Eigen::Vector3d& d) {
  return std::atan2(d.y(), d.x()) * 180.0 / M_PI + 180.0;  // [0, 360]
}
double ElevationDeg(const Eigen::Vector3d& d) { return std::asin(d.z()) * 180.0 / M_PI; }

// Fraction of the field of view's azimuth x elevation cells, `cell_deg` on a
// side, that `frames` consecutive frames hit at least once.
double Coverage(int frames, double cell_deg) {
  const int columns = static_cast<int>(std::round(360.0 / cell_deg));
  const int rows =
      static_cast<int>(std::round((kMid360MaxElevationDeg - kMid360MinElevationDeg) / cell_deg));
  std::vector<char> hit(columns * rows, 0);
  Mid360Pattern pattern;
  for (int f = 0; f < frames; ++f) {
    for (const PatternDirection& shot : pattern.NextFrame()) {
      const int column =
          std::min(columns - 1, static_cast<int>(AzimuthDeg(shot.direction) / cell_deg));
      const int row = std::min(
          rows - 1,
          static_cast<int>((ElevationDeg(shot.direction) - kMid360MinElevationDeg) / cell_deg));
      hit[column * rows + row] = 1;
    }
  }
  return std::count(hit.begin(), hit.end(), 1) / static_cast<double>(hit.size());
}

TEST(Mid360PatternTest, TwentyThousandShotsFiveMicrosecondsApart) {
  Mid360Pattern pattern;
  const std::vector<PatternDirection> frame = pattern.NextFrame();
  ASSERT_EQ(frame.size(), 20000u);
  for (size_t i = 0; i < frame.size(); ++i) {
    ASSERT_EQ(frame[i].time_offset_ns, 5000u * i);
  }
  EXPECT_LT(frame.back().time_offset_ns, kMid360FramePeriodNs);
  // The second frame restarts its offsets at its own beginning.
  EXPECT_EQ(pattern.NextFrame().front().time_offset_ns, 0u);
}

TEST(Mid360PatternTest, DirectionsFillTheFieldOfView) {
  Mid360Pattern pattern;
  std::vector<int> per_azimuth_degree(360, 0);
  std::vector<int> per_elevation_band(10, 0);  // 5.9 degrees each
  double lowest = 90;
  double highest = -90;
  for (const PatternDirection& shot : pattern.NextFrame()) {
    ASSERT_NEAR(shot.direction.norm(), 1.0, 1e-12);
    const double elevation = ElevationDeg(shot.direction);
    ASSERT_GE(elevation, kMid360MinElevationDeg - 1e-9);
    ASSERT_LE(elevation, kMid360MaxElevationDeg + 1e-9);
    lowest = std::min(lowest, elevation);
    highest = std::max(highest, elevation);
    ++per_azimuth_degree[std::min(359, static_cast<int>(AzimuthDeg(shot.direction)))];
    ++per_elevation_band[std::min(9, static_cast<int>((elevation + 7.0) / 5.9))];
  }
  EXPECT_LT(lowest, -6.9);
  EXPECT_GT(highest, 51.9);
  // Every degree of azimuth, about 20000 / 360 = 56 each; every elevation
  // band about 2000.
  for (int count : per_azimuth_degree) {
    EXPECT_GT(count, 40);
    EXPECT_LT(count, 72);
  }
  for (int count : per_elevation_band) {
    EXPECT_GT(count, 1800);
    EXPECT_LT(count, 2200);
  }
}

TEST(Mid360PatternTest, OneFrameHitsMostSquareDegreesAndAFewFramesAllOfThem) {
  // 20,000 directions for 21,240 cells: measured 72 % in one frame, 96 % in
  // two, and every cell in five, where coverage at this size stops growing.
  const double one = Coverage(1, 1.0);
  const double two = Coverage(2, 1.0);
  EXPECT_GT(one, 0.68);
  EXPECT_LT(one, 0.76);
  EXPECT_GT(two, 0.94);
  EXPECT_LT(two, 0.98);
  EXPECT_EQ(Coverage(5, 1.0), 1.0);
}

TEST(Mid360PatternTest, CoverageKeepsGrowingWithIntegrationTime) {
  // At a quarter degree (339,840 cells) a frame's 20,000 directions hit
  // 5.8 % of the cells, nearly one cell each (at most 5.9 %). A repeating
  // pattern would stay there; this one keeps filling in: measured 27 % in 5
  // frames, 50 % in 10, 70 % in 20 and 82 % in 40.
  const double one = Coverage(1, 0.25);
  const double five = Coverage(5, 0.25);
  const double ten = Coverage(10, 0.25);
  const double twenty = Coverage(20, 0.25);
  const double forty = Coverage(40, 0.25);
  EXPECT_GT(one, 0.055);
  EXPECT_LE(one, 20000.0 / 339840.0);
  EXPECT_GT(five, 0.25);
  EXPECT_LT(five, 0.30);
  EXPECT_GT(ten, 0.47);
  EXPECT_LT(ten, 0.53);
  EXPECT_GT(twenty, 0.67);
  EXPECT_LT(twenty, 0.73);
  EXPECT_GT(forty, 0.80);
  EXPECT_LT(forty, 0.85);
}

TEST(Mid360PatternTest, ThePatternContinuesAcrossFramesAndDoesNotRepeat) {
  Mid360Pattern a;
  Mid360Pattern b;
  const std::vector<PatternDirection> first = a.NextFrame();
  const std::vector<PatternDirection> second = a.NextFrame();
  b.NextFrame();
  const std::vector<PatternDirection> second_again = b.NextFrame();
  int same_as_first = 0;
  for (size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(second[i].direction, second_again[i].direction);
    same_as_first += (second[i].direction - first[i].direction).norm() < 1e-3;
  }
  EXPECT_LT(same_as_first, 200);
}

TEST(Mid360PatternTest, FieldOfViewIsTheElevationBandAtAnyAzimuth) {
  for (const double azimuth : {0.0, 1.0, 2.5, -2.0}) {
    auto at = [&](double elevation_deg) {
      const double e = elevation_deg * M_PI / 180.0;
      return Eigen::Vector3d(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth),
                             std::sin(e));
    };
    EXPECT_TRUE(InMid360FieldOfView(at(-6.9)));
    EXPECT_TRUE(InMid360FieldOfView(at(51.9)));
    EXPECT_FALSE(InMid360FieldOfView(at(-7.1)));
    EXPECT_FALSE(InMid360FieldOfView(at(52.1)));
    EXPECT_FALSE(InMid360FieldOfView(at(-90)));
  }
}

}  // namespace
}  // namespace uavtrack::sim
