#include "lib/sim/flight_scenario.h"

#include <algorithm>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/mocap_data.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;

FlightOptions TestFlightOptions(uint64_t seed = 1) {
  FlightOptions options;
  options.seed = seed;
  options.mocap_path = MocapPath("holybro_track_1.csv");
  return options;
}

// The whole flight, made once per test process (it takes a few seconds).
const std::vector<SimFrame>& Flight() {
  static const std::vector<SimFrame>* const frames = [] {
    auto* out = new std::vector<SimFrame>;
    auto scenario = CreateFlightScenario(TestFlightOptions());
    EXPECT_TRUE(scenario.ok()) << scenario.status();
    if (!scenario.ok()) return out;
    for (int k = 0; k < scenario->num_scans(); ++k) {
      auto frame = scenario->Next();
      EXPECT_TRUE(frame.ok()) << frame.status();
      if (!frame.ok()) break;
      out->push_back(*std::move(frame));
    }
    return out;
  }();
  return *frames;
}

double TargetRange(const SimFrame& frame) {
  return (frame.truth[0].position - frame.sensor_pose.position).norm();
}

TEST(FlightScenarioTest, Has776ScansOfAHoveringInvertedSensor) {
  const std::vector<SimFrame>& flight = Flight();
  ASSERT_EQ(flight.size(), 776u);
  for (size_t k = 0; k < flight.size(); ++k) {
    const SimFrame& frame = flight[k];
    ASSERT_EQ(frame.scan.t_ns, kScenarioEpochNs + static_cast<int64_t>(k) * 100'000'000);
    ASSERT_EQ(frame.scan.sensor_id, "mid360-sim");
    ASSERT_EQ(frame.truth.size(), 1u);
    ASSERT_EQ(frame.returns_per_target.size(), 1u);
    EXPECT_EQ(frame.truth[0].target_id, kFlightTargetId);
    EXPECT_EQ(frame.truth[0].t_ns, frame.scan.t_ns);
    EXPECT_EQ(frame.scan.time_offset_ns.size(), frame.scan.points.size());
    // Ground, buildings and trees give most beams a return.
    EXPECT_GT(frame.scan.points.size(), 10000u);
    EXPECT_LT(frame.scan.points.size(), 20000u);

    EXPECT_NEAR(frame.sensor_pose.position.z(), 14.0, 0.5);
    EXPECT_LT(frame.sensor_pose.position.head<2>().norm(), 0.6);
    // The sensor's z axis points down, within the hover's tilt.
    EXPECT_LT((frame.sensor_pose.orientation * Eigen::Vector3d::UnitZ()).z(), -0.99);

    // The landing gear, next to the sensor, returns in every scan.
    int near_sensor = 0;
    for (const LidarPoint& p : frame.scan.points) {
      near_sensor += Eigen::Vector3f(p.x, p.y, p.z).norm() < 0.5f;
    }
    EXPECT_GT(near_sensor, 20);
  }
}

TEST(FlightScenarioTest, VisibleInAboutFourFifthsOfTheScansAt5To25m) {
  const std::vector<SimFrame>& flight = Flight();
  ASSERT_FALSE(flight.empty());
  int visible = 0;
  for (const SimFrame& frame : flight) {
    if (frame.truth[0].visible) {
      ++visible;
      EXPECT_GT(TargetRange(frame), 5.0);
      EXPECT_LT(TargetRange(frame), 25.0);
      continue;
    }
    // Hidden, the target is still in the field of view and range: the
    // building hides it, not the sensor's limits. At most a rotor tip peeks
    // out past the building's edge.
    const Eigen::Vector3d in_sensor = frame.sensor_pose.orientation.conjugate() *
                                      (frame.truth[0].position - frame.sensor_pose.position);
    EXPECT_TRUE(InMid360FieldOfView(in_sensor));
    EXPECT_LT(TargetRange(frame), kTruthMaxRangeM);
    EXPECT_LE(frame.returns_per_target[0], 2);
  }
  // Measured 629 of 776 (0.81). Visibility is geometry, not noise; a band
  // rather than the count because another compiler or libm can tip a
  // borderline scan.
  const double fraction = visible / static_cast<double>(flight.size());
  EXPECT_GT(fraction, 0.79);
  EXPECT_LT(fraction, 0.83);
}

TEST(FlightScenarioTest, AVisibleTargetGivesOnlyOneOrTwoReturnsPerScan) {
  int visible = 0;
  int returns = 0;
  int at_most_two = 0;
  int none = 0;
  for (const SimFrame& frame : Flight()) {
    if (!frame.truth[0].visible) continue;
    ++visible;
    const int n = frame.returns_per_target[0];
    returns += n;
    at_most_two += n <= 2;
    none += n == 0;
  }
  ASSERT_GT(visible, 0);
  // Measured 1.08 (0, 1, 2, 3 returns in 152, 297, 157, 23 scans), in a band
  // for the same reason.
  const double mean = returns / static_cast<double>(visible);
  EXPECT_GT(mean, 0.9);
  EXPECT_LT(mean, 1.3);
  EXPECT_GT(at_most_two, 0.8 * visible);
  // The pattern sometimes misses the target altogether.
  EXPECT_GT(none, 0.05 * visible);
}

TEST(FlightScenarioTest, TheTargetFliesTheRecordedMotion) {
  const std::vector<SimFrame>& flight = Flight();
  ASSERT_EQ(flight.size(), 776u);
  const auto recorded = MocapTrack::Load(TestFlightOptions().mocap_path);
  ASSERT_TRUE(recorded.ok());
  const int64_t start = recorded->start_ns();
  const int64_t duration = recorded->end_ns() - start;
  // Displacements from the first scan equal the recording's; past its end
  // (68.9 s) the recording runs backwards.
  for (int k : {1, 100, 400, 689}) {
    const Eigen::Vector3d moved = flight[k].truth[0].position - flight[0].truth[0].position;
    const Eigen::Vector3d recorded_move =
        *recorded->PositionAt(start + k * 100'000'000LL) - *recorded->PositionAt(start);
    EXPECT_LT((moved - recorded_move).norm(), 1e-9) << k;
  }
  const int64_t at_775 = start + 2 * duration - 775 * 100'000'000LL;
  const Eigen::Vector3d moved = flight[775].truth[0].position - flight[0].truth[0].position;
  EXPECT_LT((moved - (*recorded->PositionAt(at_775) - *recorded->PositionAt(start))).norm(), 1e-9);
}

TEST(FlightScenarioTest, SameSeedSameScansOtherSeedOtherNoise) {
  auto a = CreateFlightScenario(TestFlightOptions(1));
  auto b = CreateFlightScenario(TestFlightOptions(1));
  auto c = CreateFlightScenario(TestFlightOptions(2));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  for (int k = 0; k < 3; ++k) {
    const SimFrame fa = *a->Next();
    const SimFrame fb = *b->Next();
    const SimFrame fc = *c->Next();
    ASSERT_EQ(fa.scan.points.size(), fb.scan.points.size());
    ASSERT_EQ(fa.scan.points.size(), fc.scan.points.size());
    int differ = 0;
    for (size_t i = 0; i < fa.scan.points.size(); ++i) {
      ASSERT_EQ(fa.scan.points[i].x, fb.scan.points[i].x);
      ASSERT_EQ(fa.scan.points[i].z, fb.scan.points[i].z);
      differ += fa.scan.points[i].x != fc.scan.points[i].x;
    }
    // Every return has its own noise draw.
    EXPECT_GT(differ, static_cast<int>(fa.scan.points.size()) * 9 / 10);
    EXPECT_EQ(fa.truth[0].position, fc.truth[0].position);
  }
}

TEST(FlightScenarioTest, StopsAfterItsScans) {
  FlightOptions options = TestFlightOptions();
  options.num_scans = 2;
  auto scenario = CreateFlightScenario(options);
  ASSERT_TRUE(scenario.ok());
  EXPECT_TRUE(scenario->Next().ok());
  EXPECT_TRUE(scenario->Next().ok());
  EXPECT_EQ(scenario->Next().status().code(), absl::StatusCode::kOutOfRange);
}

TEST(FlightScenarioTest, RejectsBadOptions) {
  FlightOptions none = TestFlightOptions();
  none.num_scans = 0;
  EXPECT_THAT(CreateFlightScenario(none).status().message(), HasSubstr("num_scans = 0"));
  FlightOptions no_path = TestFlightOptions();
  no_path.mocap_path.clear();
  EXPECT_THAT(CreateFlightScenario(no_path).status().message(), HasSubstr("mocap_path"));
  FlightOptions missing = TestFlightOptions();
  missing.mocap_path = "/nonexistent/track.csv";
  EXPECT_EQ(CreateFlightScenario(missing).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace uavtrack::sim
