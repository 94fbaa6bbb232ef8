#include "lib/experiment/family_run.h"

#include <string>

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
