#include "lib/sim/target_path.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/mocap_data.h"
#include "tests/testing/eigen_expect.h"

namespace uavtrack::sim {
namespace {

using testing_util::ExpectVectorNear;

TEST(TargetPathTest, FixedPathStaysPut) {
  const TargetPath path = FixedPath({1, 2, 3});
  ExpectVectorNear(path(0.0), {1, 2, 3});
  ExpectVectorNear(path(1e4), {1, 2, 3});
}

TEST(TargetPathTest, PatrolGoesOutAndBackSlowingToTurn) {
  // 10 m at a mean 2 m/s: a 10 s round trip.
  const TargetPath path = PatrolPath({0, 0, 5}, {10, 0, 5}, 2.0);
  ExpectVectorNear(path(0.0), {0, 0, 5});
  ExpectVectorNear(path(2.5), {5, 0, 5});
  ExpectVectorNear(path(5.0), {10, 0, 5});
  ExpectVectorNear(path(7.5), {5, 0, 5});
  ExpectVectorNear(path(10.0), {0, 0, 5}, 1e-12);
  ExpectVectorNear(path(12.5), {5, 0, 5}, 1e-12);
  auto speed = [&](double t) { return (path(t + 1e-4) - path(t - 1e-4)).norm() / 2e-4; };
  // Peak speed mid-segment, pi / 2 times the mean; at rest at the ends.
  EXPECT_NEAR(speed(2.5), M_PI, 1e-6);
  EXPECT_NEAR(speed(7.5), M_PI, 1e-6);
  EXPECT_LT(speed(5.0), 1e-3);
  // The largest acceleration, at the ends: (pi^2 / 2) v^2 / L = 1.97 m/s^2.
  const double h = 1e-3;
  const double end_accel = (path(5.0 + h) - 2.0 * path(5.0) + path(5.0 - h)).norm() / (h * h);
  EXPECT_NEAR(end_accel, M_PI * M_PI / 2.0 * 4.0 / 10.0, 1e-3);
  // Mean speed over a round trip.
  double length = 0.0;
  for (double t = 0.0; t < 10.0; t += 0.001) length += (path(t + 0.001) - path(t)).norm();
  EXPECT_NEAR(length / 10.0, 2.0, 1e-6);
}

TEST(TargetPathTest, PatrolStartsPartWayHeadingToTheFarEnd) {
  const TargetPath path = PatrolPath({0, 0, 0}, {0, 10, 0}, 1.0, 0.3);
  ExpectVectorNear(path(0.0), {0, 3, 0}, 1e-12);
  EXPECT_GT(path(0.5).y(), 3.0);  // heading towards `to`
  const TargetPath at_far_end = PatrolPath({0, 0, 0}, {0, 10, 0}, 1.0, 1.0);
  ExpectVectorNear(at_far_end(0.0), {0, 10, 0}, 1e-12);
}

TEST(TargetPathTest, CircleHasItsRadiusPeriodAndDirection) {
  const Eigen::Vector3d centre(1, -2, 8);
  const TargetPath ccw = CirclePath(centre, 4.0, 20.0);
  const TargetPath cw = CirclePath(centre, 4.0, -20.0, M_PI / 2);
  ExpectVectorNear(ccw(0.0), centre + Eigen::Vector3d(4, 0, 0));
  ExpectVectorNear(ccw(5.0), centre + Eigen::Vector3d(0, 4, 0));  // a quarter turn counter-clockwise
  ExpectVectorNear(ccw(20.0), ccw(0.0), 1e-9);
  ExpectVectorNear(cw(0.0), centre + Eigen::Vector3d(0, 4, 0));
  ExpectVectorNear(cw(5.0), centre + Eigen::Vector3d(4, 0, 0), 1e-9);  // clockwise
  for (double t = 0.0; t < 40.0; t += 1.3) {
    EXPECT_NEAR((ccw(t) - centre).norm(), 4.0, 1e-12);
    EXPECT_EQ(ccw(t).z(), 8.0);
  }
}

TEST(TargetPathTest, FigureEightCrossesItsCentreTwicePerPeriod) {
  const Eigen::Vector3d centre(0, 9, 8);
  const TargetPath path = FigureEightPath(centre, 9.0, 6.0, 40.0);
  ExpectVectorNear(path(0.0), centre);
  ExpectVectorNear(path(20.0), centre, 1e-9);
  ExpectVectorNear(path(10.0), centre + Eigen::Vector3d(9, 0, 0), 1e-9);   // far end of one lobe
  ExpectVectorNear(path(30.0), centre + Eigen::Vector3d(-9, 0, 0), 1e-9);  // of the other
  // Gerono: y = (b / 2) sin(2 w t), widest at an eighth of the period.
  EXPECT_NEAR(path(5.0).y() - centre.y(), 3.0, 1e-9);
  double widest = 0.0;
  for (double t = 0.0; t < 40.0; t += 0.01) widest = std::max(widest, std::abs(path(t).y() - centre.y()));
  EXPECT_NEAR(widest, 3.0, 1e-6);
}

TEST(TargetPathTest, OppositeOscillationsAroundOnePathCrossEveryHalfPeriod) {
  const TargetPath line = PatrolPath({-9, 7, 8}, {9, 7, 8}, 1.5);
  const Eigen::Vector3d weave(0, 1.3, 0);
  const TargetPath a = Sum(line, Oscillation(weave, 12.0));
  const TargetPath b = Sum(line, Oscillation(-weave, 12.0));
  EXPECT_NEAR((a(0.0) - b(0.0)).norm(), 2.6, 1e-12);  // widest apart at t = 0
  EXPECT_NEAR((a(3.0) - b(3.0)).norm(), 0.0, 1e-12);  // meet at a quarter period
  EXPECT_NEAR((a(6.0) - b(6.0)).norm(), 2.6, 1e-12);
  EXPECT_LT(a(6.0).y(), b(6.0).y());                  // ... on swapped sides
  EXPECT_NEAR((a(9.0) - b(9.0)).norm(), 0.0, 1e-12);
  ExpectVectorNear(a(4.0) + b(4.0), 2.0 * line(4.0));       // symmetric about the line
}

TEST(TargetPathTest, RecordedPathReplaysTheFlightDisplacedAndShifted) {
  auto track = MocapTrack::Load(MocapPath("holybro_track_1.csv"));
  ASSERT_TRUE(track.ok()) << track.status();
  const Eigen::Vector3d offset(5.6, -8.5, 6.5);
  const TargetPath path = RecordedPath(*track, offset, 12.0);
  for (const double t : {0.0, 0.1, 7.35, 40.0}) {
    const int64_t at = track->start_ns() + static_cast<int64_t>(std::llround((t + 12.0) * 1e9));
    ExpectVectorNear(path(t), *track->PositionAt(at) + offset, 1e-9);
  }
  // Past the recording's end it plays backwards, continuously.
  const double end_s = (track->end_ns() - track->start_ns()) * 1e-9 - 12.0;
  EXPECT_LT((path(end_s + 0.01) - path(end_s - 0.01)).norm(), 0.05);
  ExpectVectorNear(path(end_s + 3.0), path(end_s - 3.0), 1e-6);
}

TEST(TargetPathTest, TurnedRotatesAboutZThenMoves) {
  const TargetPath path = Turned(FixedPath({1, 0, 2}), M_PI / 2, {10, 20, 30});
  ExpectVectorNear(path(0.0), {10, 21, 32});
  const TargetPath circle = Turned(CirclePath({0, 0, 0}, 2.0, 10.0), 0.3, {5, 5, 5});
  for (const double t : {0.0, 1.7, 6.2}) EXPECT_NEAR((circle(t) - Eigen::Vector3d(5, 5, 5)).norm(), 2.0, 1e-12);
}

TEST(TargetPathTest, AHoverPausesThePathSmoothlyAndResumesWhereItStopped) {
  const TargetPath line = PatrolPath({0, 0, 5}, {40, 0, 5}, 2.0);  // 40 s out, 40 s back
  HoverJitter jitter;
  jitter.amplitude_m = Eigen::Vector3d(0.03, 0.04, 0.02);
  const TargetPath path = WithHover(line, 10.0, 20.0, jitter);
  // Before the slow-down it is the path; after the speed-up, the path
  // 20 + kHoverRampS seconds late.
  ExpectVectorNear(path(5.0), line(5.0));
  ExpectVectorNear(path(10.0 - kHoverRampS), line(10.0 - kHoverRampS));
  ExpectVectorNear(path(32.0 + 0.5), line(32.0 + 0.5 - 20.0 - kHoverRampS), 1e-12);
  ExpectVectorNear(path(70.0), line(70.0 - 22.0), 1e-12);
  // During the hover: within the jitter of the point where the clock stopped.
  const Eigen::Vector3d point = line(10.0 - kHoverRampS / 2);
  double largest = 0.0;
  for (double t = 10.0; t <= 30.0; t += 0.05) {
    const Eigen::Vector3d off = path(t) - point;
    EXPECT_LE(std::abs(off.x()), 0.03 + 1e-12);
    EXPECT_LE(std::abs(off.y()), 0.04 + 1e-12);
    EXPECT_LE(std::abs(off.z()), 0.02 + 1e-12);
    largest = std::max(largest, off.norm());
  }
  EXPECT_GT(largest, 0.02);  // it does jitter
  ExpectVectorNear(path(10.0), point);
  ExpectVectorNear(path(30.0), point, 1e-12);
  // Position and velocity continuous everywhere: no step between 10 ms
  // samples beyond what the path's own speed (at most pi / 2 * 2 m/s) and
  // the jitter give, and no jump in speed.
  double previous_speed = 0.0;
  for (double t = 0.01; t < 40.0; t += 0.01) {
    const double speed = (path(t) - path(t - 0.01)).norm() / 0.01;
    EXPECT_LE(speed, M_PI + 0.2) << "t " << t;
    if (t > 0.02) {
      EXPECT_LE(std::abs(speed - previous_speed), 0.15) << "t " << t;
    }
    previous_speed = speed;
  }
}

}  // namespace
}  // namespace uavtrack::sim
