#include "lib/sim/scenario_presets.h"

#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/scenario_stats.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using ::testing::ElementsAre;
using testing_util::StatusIs;

PresetOptions TestPresetOptions(int num_scans = 0) {
  PresetOptions options;
  options.mocap_dir = UAVTRACK_SIM_MOCAP_DIR;
  options.num_scans = num_scans;
  return options;
}

TEST(ScenarioPresetsTest, NamesAndLengthsAreThePapers) {
  EXPECT_THAT(ScenarioPresetNames(),
              ElementsAre("flight", "sc1-occlusion", "sc2-crossings", "sc3-separated", "sc4-moderate"));
  EXPECT_THAT(TrackingScenarioNames(), ElementsAre("sc1-occlusion", "sc2-crossings", "sc3-separated", "sc4-moderate"));
  const std::vector<int> lengths = {776, 968, 1708, 832, 1305};
  for (size_t i = 0; i < lengths.size(); ++i) {
    auto spec = MakeScenarioPreset(ScenarioPresetNames()[i], TestPresetOptions());
    ASSERT_TRUE(spec.ok()) << spec.status();
    EXPECT_EQ(spec->name, ScenarioPresetNames()[i]);
    EXPECT_EQ(spec->num_scans, lengths[i]);
    EXPECT_FALSE(spec->description.empty());
    EXPECT_EQ(spec->targets.size(), i == 0 ? 1u : 2u);
    EXPECT_TRUE(spec->mount.inverted);  // the paper's mounting everywhere
    auto prefix = MakeScenarioPreset(ScenarioPresetNames()[i], TestPresetOptions(20));
    ASSERT_TRUE(prefix.ok());
    EXPECT_EQ(prefix->num_scans, 20);
  }
}

TEST(ScenarioPresetsTest, RejectsUnknownNamesAndBadLengths) {
  EXPECT_THAT(MakeScenarioPreset("sc5", TestPresetOptions()),
              StatusIs(absl::StatusCode::kNotFound, "known scenarios: flight, sc1-occlusion"));
  EXPECT_THAT(MakeScenarioPreset("flight", TestPresetOptions(-1)), StatusIs(absl::StatusCode::kInvalidArgument, "num_scans"));
  PresetOptions no_data = TestPresetOptions();
  no_data.mocap_dir = "/nonexistent";
  EXPECT_EQ(MakeScenarioPreset("sc3-separated", no_data).status().code(), absl::StatusCode::kNotFound);
}

// The truth of a whole preset, without rendering it: what each scenario
// promises about its geometry, checked at every scan.
struct Geometry {
  double min_separation = 1e9, max_separation = 0.0;
  double min_range = 1e9, max_range = 0.0;
  int below_3m = 0, scans = 0;
};

Geometry Measure(const std::string& name) {
  Geometry g;
  auto spec = MakeScenarioPreset(name, TestPresetOptions());
  EXPECT_TRUE(spec.ok()) << spec.status();
  if (!spec.ok()) return g;
  for (int k = 0; k < spec->num_scans; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d sensor = SensorPose(spec->observer(t), spec->mount).position;
    const Eigen::Vector3d a = spec->targets[0].path(t), b = spec->targets[1].path(t);
    const double d = (a - b).norm();
    g.min_separation = std::min(g.min_separation, d);
    g.max_separation = std::max(g.max_separation, d);
    g.below_3m += d < 3.0;
    for (const Eigen::Vector3d& p : {a, b}) {
      g.min_range = std::min(g.min_range, (p - sensor).norm());
      g.max_range = std::max(g.max_range, (p - sensor).norm());
    }
    ++g.scans;
  }
  return g;
}

TEST(ScenarioPresetsTest, CrossingsStayWithinThreeMetresAndSeparatedBeyondFive) {
  const Geometry crossings = Measure("sc2-crossings");
  EXPECT_EQ(crossings.below_3m, crossings.scans);  // sustained proximity below 3 m
  EXPECT_LT(crossings.min_separation, 1.0);        // ... with real crossings
  const Geometry separated = Measure("sc3-separated");
  EXPECT_GT(separated.min_separation, 5.0);
  const Geometry moderate = Measure("sc4-moderate");
  // Intermittent: sometimes close, mostly apart.
  EXPECT_LT(moderate.min_separation, 3.0);
  EXPECT_GT(moderate.scans - moderate.below_3m, moderate.scans * 3 / 4);
  for (const Geometry& g : {crossings, separated, moderate, Measure("sc1-occlusion")}) {
    EXPECT_GT(g.min_range, 5.0);
    EXPECT_LT(g.max_range, 17.0);
  }
}

// Rendering: a prefix of sc1-occlusion long enough for one pass behind the
// tower by each target shows a visibility gap of 3-5 s.
TEST(ScenarioPresetsTest, OcclusionGivesDetectionGapsOfThreeToFiveSeconds) {
  auto spec = MakeScenarioPreset("sc1-occlusion", TestPresetOptions(260));
  ASSERT_TRUE(spec.ok());
  auto scenario = Scenario::Create(*spec, 1);
  ASSERT_TRUE(scenario.ok());
  ScenarioStats stats;
  for (int k = 0; k < scenario->num_scans(); ++k) {
    auto frame = scenario->Next();
    ASSERT_TRUE(frame.ok()) << frame.status();
    stats.Add(*frame);
  }
  ASSERT_EQ(stats.targets().size(), 2u);
  for (const TargetStats& t : stats.targets()) {
    ASSERT_FALSE(t.gap_lengths_scans.empty()) << "target " << t.target_id;
    for (const int64_t gap : t.gap_lengths_scans) {
      EXPECT_GE(gap, 30) << "target " << t.target_id;
      EXPECT_LE(gap, 50) << "target " << t.target_id;
    }
    // Visible, a target at 8-14 m gives the sparse returns of the paper's
    // regime: a few per scan, never dozens.
    EXPECT_GT(t.mean_returns(), 0.5);
    EXPECT_LT(t.mean_returns(), 4.0);
  }
}

}  // namespace
}  // namespace uavtrack::sim
