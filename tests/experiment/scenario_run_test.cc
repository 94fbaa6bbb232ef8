#include "lib/experiment/scenario_run.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/experiment/paper_reference.h"
#include "lib/io/recorded_log.h"
#include "lib/sim/scenario_presets.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::experiment {
namespace {

using ::testing::HasSubstr;
using testing_util::StatusIs;

constexpr int kScans = 60;

sim::ScenarioSpec Spec(const std::string& name, int scans = kScans) {
  sim::PresetOptions preset;
  preset.mocap_dir = UAVTRACK_MOCAP_DIR;
  preset.num_scans = scans;
  auto spec = sim::MakeScenarioPreset(name, preset);
  EXPECT_TRUE(spec.ok()) << spec.status();
  return *spec;
}

ScenarioRunOptions Options(const std::string& log_dir) {
  ScenarioRunOptions options;
  options.log_dir = log_dir;
  options.seed = 4;
  options.detectors = *TableIIIDetectors();
  options.associations = {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA};
  return options;
}

// A short scenario through simulator, log, detector, tracker and metrics.
TEST(ScenarioRunTest, ShortScenarioRunsEndToEnd) {
  const std::string dir = testing_util::MakeTempDir() + "/sc2";
  ScenarioRunOptions options = Options(dir);
  std::vector<std::string> phases;
  options.progress = [&](const std::string& phase, size_t done, size_t total) {
    if (done == total) phases.push_back(phase);
  };
  auto run = RunScenario(Spec("sc2-crossings"), options);
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->name, "sc2-crossings");
  EXPECT_EQ(run->num_scans, kScans);
  EXPECT_THAT(phases, ::testing::Contains("simulate"));
  EXPECT_THAT(phases, ::testing::Contains("detect"));
  EXPECT_THAT(phases, ::testing::Contains("track"));
  ASSERT_EQ(run->truth.size(), 2u * kScans);
  EXPECT_THAT(run->detector_names, ::testing::ElementsAre("A_s", "B_s", "C_s"));
  ASSERT_EQ(run->detection.size(), 3u);
  ASSERT_EQ(run->tracking.size(), 6u);
  for (const eval::DetectorReplay& d : run->detection) {
    // Both targets, always visible 7-12 m away, are found in some scans.
    EXPECT_EQ(d.metrics.visible_targets, 2 * kScans);
    EXPECT_GT(d.metrics.tp, 10);
  }
  for (size_t i = 0; i < run->tracking.size(); ++i) {
    const TrackingRun& t = run->tracking[i];
    EXPECT_EQ(t.detector, run->detector_names[i / 2]);
    EXPECT_EQ(t.association, i % 2 == 0 ? v1::ASSOCIATION_HUNGARIAN : v1::ASSOCIATION_JPDA);
    EXPECT_EQ(t.mot.gt, 2 * kScans);
    EXPECT_EQ(t.mot.frames, kScans);
    // The tracker follows at least one target for a good part of 6 s.
    EXPECT_GT(t.mot.matches, kScans / 2) << t.detector << " " << config::AssociationMethodName(t.association);
    EXPECT_GT(t.mot.mota, 0.0);
    EXPECT_FALSE(t.replay.tracks.empty());
  }
  // What was scored is the log on disk.
  auto log = io::RecordedLog::Open(dir);
  ASSERT_TRUE(log.ok()) << log.status();
  EXPECT_EQ(log->size(), static_cast<size_t>(kScans));
  EXPECT_EQ(log->AllTruth().size(), run->truth.size());
  // The observer's ego pose of every scan, for the figures' sensor path.
  ASSERT_EQ(run->sensor_poses.size(), log->size());
  for (size_t i = 0; i < log->size(); ++i) {
    EXPECT_EQ(run->sensor_poses[i].t_ns, log->TimeNs(i));
    EXPECT_EQ(run->sensor_poses[i].pose.position, log->PoseAt(i).position);
  }
}

// The recorded log reads back as simulated: the same points bit for bit (PCD
// float32), the same times and truth, and the poses within rounding (the
// reader normalises the quaternion).
TEST(ScenarioRunTest, TheLogWrittenReadsBackIdentically) {
  const std::string dir = testing_util::MakeTempDir() + "/sc4";
  ScenarioRunOptions options = Options(dir);
  options.detectors.clear();
  options.associations.clear();
  constexpr int kShort = 8;
  ASSERT_TRUE(RunScenario(Spec("sc4-moderate", kShort), options).ok());
  auto log = io::RecordedLog::Open(dir);
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_EQ(log->size(), static_cast<size_t>(kShort));
  auto scenario = sim::Scenario::Create(Spec("sc4-moderate", kShort), options.seed);
  ASSERT_TRUE(scenario.ok());
  for (size_t k = 0; k < log->size(); ++k) {
    auto frame = scenario->Next();
    ASSERT_TRUE(frame.ok());
    auto scan = log->ReadScan(k);
    ASSERT_TRUE(scan.ok()) << scan.status();
    EXPECT_EQ(scan->t_ns, frame->scan.t_ns);
    ASSERT_EQ(scan->points.size(), frame->scan.points.size());
    for (size_t i = 0; i < scan->points.size(); ++i) {
      ASSERT_EQ(scan->points[i].x, frame->scan.points[i].x);
      ASSERT_EQ(scan->points[i].y, frame->scan.points[i].y);
      ASSERT_EQ(scan->points[i].z, frame->scan.points[i].z);
      ASSERT_EQ(scan->points[i].intensity, frame->scan.points[i].intensity);
    }
    EXPECT_EQ(scan->time_offset_ns, frame->scan.time_offset_ns);
    EXPECT_LT((log->PoseAt(k).position - frame->sensor_pose.position).norm(), 1e-8);
    EXPECT_LT(log->PoseAt(k).orientation.angularDistance(frame->sensor_pose.orientation), 1e-8);
    const auto truth = log->TruthAt(k);
    ASSERT_EQ(truth.size(), frame->truth.size());
    for (size_t t = 0; t < truth.size(); ++t) {
      EXPECT_EQ(truth[t].t_ns, frame->truth[t].t_ns);
      EXPECT_EQ(truth[t].target_id, frame->truth[t].target_id);
      EXPECT_EQ(truth[t].visible, frame->truth[t].visible);
      EXPECT_EQ(truth[t].position, frame->truth[t].position);
    }
  }
}

TEST(ScenarioRunTest, ErrorsNameTheScenario) {
  ScenarioRunOptions options = Options("");
  EXPECT_THAT(RunScenario(Spec("sc1-occlusion", 2), options),
              StatusIs(absl::StatusCode::kInvalidArgument, "sc1-occlusion: log_dir is empty"));
  sim::ScenarioSpec broken = Spec("sc1-occlusion", 2);
  broken.num_scans = 0;
  options.log_dir = testing_util::MakeTempDir() + "/x";
  EXPECT_THAT(RunScenario(broken, options), StatusIs(absl::StatusCode::kInvalidArgument, "sc1-occlusion"));
}

}  // namespace
}  // namespace uavtrack::experiment
