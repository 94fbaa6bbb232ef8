#include "lib/experiment/family_run.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "lib/config/detector_config.h"
#include "lib/sim/scenario_family.h"
#include "lib/sim/target_path.h"

namespace uavtrack::experiment {
namespace {

// A target of an urban draw (tuning seed 3) that stops for 60 s half a
// minute in, among the draw's buildings, pedestrians and cars, seen by the
// default detector and tracked with both associations: one confirmed track,
// one identity, through the whole hover.
TEST(FamilyRunTest, ATargetHoveringForSixtySecondsKeepsOneTrackThroughout) {
  sim::FamilyOptions family;
  family.mocap_dir = UAVTRACK_MOCAP_DIR;
  family.num_scans = 1000;
  absl::StatusOr<sim::FamilyScenario> drawn = sim::DrawFamilyScenario("urban", 3, family);
  ASSERT_TRUE(drawn.ok()) << drawn.status();
  sim::ScenarioSpec spec = std::move(drawn->spec);
  ASSERT_FALSE(spec.targets.empty());
  spec.targets.resize(1);
  spec.targets[0].path = sim::WithHover(spec.targets[0].path, 30.0, 60.0);

  FamilyRunOptions options;
  options.noise_seed = 3;
  options.detectors = {{"SM", config::DetectorPreset(config::kDefaultPreset).value()}};
  options.associations = {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA};
  const HoverInterval hover{spec.targets[0].id, 30.0, 60.0};
  options.hovers = {hover};
  absl::StatusOr<FamilyRun> run = RunFamilyScenario(std::move(spec), options);
  ASSERT_TRUE(run.ok()) << run.status();
  ASSERT_EQ(run->tracking.size(), 2u);
  for (const FamilyTracking& tracking : run->tracking) {
    ASSERT_EQ(tracking.hovers.size(), 1u);
    EXPECT_EQ(tracking.hovers[0].track_ids, 1) << v1::AssociationMethod_Name(tracking.association);
    EXPECT_GE(tracking.hovers[0].covered, 0.95) << v1::AssociationMethod_Name(tracking.association);
  }
}

// ScoreHover on hand-made rows, 10 scans of 100 ms from t = 0, target 1
// hovering at the origin over scans 2-9 (the interval 0.15-1.05 s).
std::vector<TargetTruth> HoverTruth(bool with_passer) {
  std::vector<TargetTruth> truth;
  for (int k = 0; k < 10; ++k) {
    truth.push_back({k * 100'000'000LL, 1, Eigen::Vector3d::Zero(), true});
    // Target 2 flies past along x, 0.5 m beside the hover at scan 5.
    if (with_passer) truth.push_back({k * 100'000'000LL, 2, Eigen::Vector3d(k - 5.0, 0.5, 0.0), true});
  }
  return truth;
}

std::vector<TrackEstimate> TrackOn(const std::vector<TargetTruth>& truth, int64_t target, int64_t track, int from,
                                   int to) {
  std::vector<TrackEstimate> rows;
  for (const TargetTruth& t : truth) {
    const int scan = static_cast<int>(t.t_ns / 100'000'000LL);
    if (t.target_id != target || scan < from || scan > to) continue;
    TrackEstimate e;
    e.t_ns = t.t_ns;
    e.track_id = track;
    e.position = t.position + Eigen::Vector3d(0.1, 0.0, 0.0);
    e.status = TrackStatus::kConfirmed;
    rows.push_back(e);
  }
  return rows;
}

HoverOutcome Score(const std::vector<TargetTruth>& truth, const std::vector<TrackEstimate>& tracks) {
  std::vector<eval::MotCorrespondence> pairs;
  EXPECT_TRUE(eval::EvaluateMot(truth, tracks, {}, &pairs).ok());
  return ScoreHover(HoverInterval{1, 0.15, 0.9}, 0, truth, pairs);
}

TEST(FamilyRunTest, AnotherTargetsTrackPassingByIsNotTheHoversIdentity) {
  // Track 11 on the hover throughout, track 12 on target 2 (0.1 m ahead of
  // it in x), which passes the hover: track 12 is within 2 m of the hover
  // in scans 3-6 (1.96, 1.03, 0.51 and 1.21 m from it). The hover keeps one
  // identity.
  const std::vector<TargetTruth> truth = HoverTruth(/*with_passer=*/true);
  std::vector<TrackEstimate> tracks = TrackOn(truth, 1, 11, 0, 9);
  for (const TrackEstimate& e : TrackOn(truth, 2, 12, 0, 9)) tracks.push_back(e);
  const HoverOutcome held = Score(truth, tracks);
  EXPECT_EQ(held.track_ids, 1);
  EXPECT_DOUBLE_EQ(held.covered, 1.0);
}

TEST(FamilyRunTest, AHoverLostForAWhileOrTakenOverByANewTrackIsNotHeld) {
  const std::vector<TargetTruth> truth = HoverTruth(/*with_passer=*/false);
  // Track 11 over scans 0-5, then nothing: 4 of the hover's 8 scans covered.
  const HoverOutcome lost = Score(truth, TrackOn(truth, 1, 11, 0, 5));
  EXPECT_EQ(lost.track_ids, 1);
  EXPECT_DOUBLE_EQ(lost.covered, 0.5);
  // Track 11 over scans 0-5, track 13 from scan 6 on: covered, two ids.
  std::vector<TrackEstimate> handed = TrackOn(truth, 1, 11, 0, 5);
  for (const TrackEstimate& e : TrackOn(truth, 1, 13, 6, 9)) handed.push_back(e);
  const HoverOutcome switched = Score(truth, handed);
  EXPECT_EQ(switched.track_ids, 2);
  EXPECT_DOUBLE_EQ(switched.covered, 1.0);
}

// Mast tuning seed 13: targets against the sky that loiter, as the recorded
// flights do. Over a 2 s coactive window their trails were taken for
// structure and learned into the background; over the default 0.3 s they
// stay foreground. 60 s, detection only.
TEST(FamilyRunTest, LoiteringTargetsAreNotLearnedIntoTheBackground) {
  sim::FamilyOptions family;
  family.mocap_dir = UAVTRACK_MOCAP_DIR;
  family.num_scans = 600;
  absl::StatusOr<sim::ScenarioSpec> spec = sim::MakeFamilyScenario("mast", 13, family);
  ASSERT_TRUE(spec.ok()) << spec.status();
  v1::DetectorConfig two_s = config::DetectorPreset(config::kDefaultPreset).value();
  two_s.mutable_static_map()->set_coactive_s(2.0);

  FamilyRunOptions options;
  options.noise_seed = 13;
  options.detectors = {{"SM", config::DetectorPreset(config::kDefaultPreset).value()}, {"SM, 2 s", two_s}};
  absl::StatusOr<FamilyRun> run = RunFamilyScenario(*std::move(spec), options);
  ASSERT_TRUE(run.ok()) << run.status();
  ASSERT_EQ(run->detection.size(), 2u);
  // Measured: 0.901 and 0.358 of the target-scans with a return.
  EXPECT_GE(run->detection[0].recall_of_ceiling(), 0.85);
  EXPECT_LE(run->detection[1].recall_of_ceiling(), 0.5);
}

}  // namespace
}  // namespace uavtrack::experiment
