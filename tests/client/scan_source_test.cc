#include "client/scan_source.h"

#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/core/trajectory.h"
#include "lib/io/pcd_file.h"
#include "lib/io/tum_file.h"
#include "lib/livox/capture_log.h"
#include "lib/sim/scenario_log.h"
#include "lib/sim/scenario_presets.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::client {
namespace {

using testing_util::StatusIs;

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/uavtrack_scan_source_" + name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<sim::SimFrame> Frames(int n) {
  sim::PresetOptions preset;
  preset.num_scans = n;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  std::vector<sim::SimFrame> frames;
  for (int k = 0; k < n; ++k) frames.push_back(*scenario->Next());
  return frames;
}

TEST(ScanSourceTest, ARecordedLogGivesItsScansAndPoses) {
  const std::string dir = FreshDir("log");
  sim::PresetOptions preset;
  preset.num_scans = 4;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());
  absl::StatusOr<std::unique_ptr<ScanSource>> source = OpenRecordedLog(dir + "/log");
  ASSERT_TRUE(source.ok()) << source.status();
  ASSERT_EQ((*source)->size(), 4u);
  const std::vector<sim::SimFrame> frames = Frames(4);
  for (size_t i = 0; i < 4; ++i) {
    absl::StatusOr<PosedScan> scan = (*source)->Read(i);
    ASSERT_TRUE(scan.ok());
    EXPECT_EQ(scan->scan.t_ns, frames[i].scan.t_ns);
    EXPECT_EQ((*source)->TimeNs(i), frames[i].scan.t_ns);
    EXPECT_EQ(scan->scan.points.size(), frames[i].scan.points.size());
  }
}

// PCD files named by their time, in either naming, beside a TUM file: the
// scans in time order, each with the pose interpolated at its time.
TEST(ScanSourceTest, APcdDirectoryWithTumPosesGivesScansInTimeOrderWithInterpolatedPoses) {
  const std::string dir = FreshDir("pcd");
  const std::vector<sim::SimFrame> frames = Frames(3);
  std::vector<StampedPose> poses;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int64_t t = frames[i].scan.t_ns;
    // Nanoseconds for the first two, seconds.fraction for the last.
    const std::string name = i < 2 ? std::to_string(t) : std::to_string(t / 1'000'000'000) + "." +
                                                             absl::StrFormat("%09d", t % 1'000'000'000);
    ASSERT_TRUE(io::WritePcdFile(dir + "/" + name + ".pcd", frames[i].scan).ok());
    poses.push_back({t, frames[i].sensor_pose});
  }
  ASSERT_TRUE(io::WriteTumFile(dir + "/poses.tum", poses).ok());
  absl::StatusOr<std::unique_ptr<ScanSource>> source = OpenPcdDirectory(dir, dir + "/poses.tum");
  ASSERT_TRUE(source.ok()) << source.status();
  ASSERT_EQ((*source)->size(), 3u);
  const Trajectory trajectory = *Trajectory::Create(*io::ReadTumFile(dir + "/poses.tum"));
  for (size_t i = 0; i < 3; ++i) {
    absl::StatusOr<PosedScan> scan = (*source)->Read(i);
    ASSERT_TRUE(scan.ok()) << scan.status();
    EXPECT_EQ(scan->scan.t_ns, frames[i].scan.t_ns);
    ASSERT_EQ(scan->scan.points.size(), frames[i].scan.points.size());
    EXPECT_EQ(scan->scan.points[0].x, frames[i].scan.points[0].x);
    const Pose expected = *trajectory.At(frames[i].scan.t_ns);
    EXPECT_EQ(scan->pose.position, expected.position);
    EXPECT_NEAR(scan->pose.position.x(), frames[i].sensor_pose.position.x(), 1e-6);
  }
}

// A static sensor: every scan gets the one pose given, and no pose file is
// needed.
TEST(ScanSourceTest, APcdDirectoryWithAFixedPoseGivesThatPoseToEveryScan) {
  const std::string dir = FreshDir("fixed");
  const std::vector<sim::SimFrame> frames = Frames(3);
  for (const sim::SimFrame& frame : {frames[2], frames[0], frames[1]}) {
    ASSERT_TRUE(io::WritePcdFile(dir + "/" + std::to_string(frame.scan.t_ns) + ".pcd", frame.scan).ok());
  }
  const Pose mast = *io::ParseTumPose("1 2 12 0 0 0.7071067811865476 0.7071067811865476");
  absl::StatusOr<std::unique_ptr<ScanSource>> source = OpenPcdDirectory(dir, mast);
  ASSERT_TRUE(source.ok()) << source.status();
  ASSERT_EQ((*source)->size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    absl::StatusOr<PosedScan> scan = (*source)->Read(i);
    ASSERT_TRUE(scan.ok()) << scan.status();
    EXPECT_EQ(scan->scan.t_ns, frames[i].scan.t_ns);
    EXPECT_EQ(scan->pose.position, mast.position);
    EXPECT_EQ(scan->pose.orientation.coeffs(), mast.orientation.coeffs());
  }
  Pose not_unit = mast;
  not_unit.orientation.coeffs() *= 2.0;
  EXPECT_THAT(OpenPcdDirectory(dir, not_unit).status(), StatusIs(absl::StatusCode::kInvalidArgument, "unit"));
}

// --log of the replay takes a Mid-360 recording as the tools do: the
// frames of the capture with the pose given; a log directory with a pose
// flag is refused (it has its own).
TEST(ScanSourceTest, ARecordingGivesItsFramesWithTheGivenPose) {
  input::LogOptions options;
  options.fixed_pose = *io::ParseTumPose("1 2 12 0 0 0 1");
  absl::StatusOr<std::unique_ptr<ScanSource>> source = OpenLog("tests/livox/fixtures/stream.pcap", options);
  ASSERT_TRUE(source.ok()) << source.status();
  livox::LogInputOptions recording;
  recording.fixed_pose = options.fixed_pose;
  absl::StatusOr<std::unique_ptr<io::ScanLog>> frames =
      livox::OpenMid360Recording("tests/livox/fixtures/stream.pkts", recording);
  ASSERT_TRUE(frames.ok()) << frames.status();
  ASSERT_EQ((*source)->size(), 3u);
  ASSERT_EQ((*frames)->size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    absl::StatusOr<PosedScan> scan = (*source)->Read(i);
    ASSERT_TRUE(scan.ok()) << scan.status();
    const Scan want = *(*frames)->ReadScan(i);
    EXPECT_EQ(scan->scan.t_ns, want.t_ns);
    ASSERT_EQ(scan->scan.points.size(), want.points.size());
    EXPECT_EQ(scan->scan.points.back().x, want.points.back().x);
    EXPECT_EQ(scan->scan.time_offset_ns, want.time_offset_ns);
    EXPECT_EQ(scan->pose.position, Eigen::Vector3d(1, 2, 12));
  }
  const std::string dir = FreshDir("recorded");
  sim::PresetOptions preset;
  preset.num_scans = 2;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 1);
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir + "/log", /*overwrite=*/true).ok());
  EXPECT_THAT(OpenLog(dir + "/log", options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "is a recorded log directory (it holds its own ego poses and one sensor's scans); not for "
                       "it: --fixed_pose"));
  EXPECT_THAT(OpenLog("tests/livox/fixtures/stream.pcap", input::LogOptions{}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "a recording holds no poses"));
}

TEST(ScanSourceTest, BadPcdDirectoriesAreRefusedNamingTheFile) {
  const std::string dir = FreshDir("bad");
  const std::vector<sim::SimFrame> frames = Frames(1);
  ASSERT_TRUE(io::WriteTumFile(dir + "/poses.tum", {{frames[0].scan.t_ns, frames[0].sensor_pose}}).ok());
  EXPECT_THAT(OpenPcdDirectory(dir, dir + "/poses.tum").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "no .pcd files"));
  ASSERT_TRUE(io::WritePcdFile(dir + "/scan_one.pcd", frames[0].scan).ok());
  EXPECT_THAT(OpenPcdDirectory(dir, dir + "/poses.tum").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "scan_one.pcd: the name is not a time"));
  std::filesystem::remove(dir + "/scan_one.pcd");
  // A scan an hour after the last pose has none.
  ASSERT_TRUE(io::WritePcdFile(dir + "/" + std::to_string(frames[0].scan.t_ns + 3'600'000'000'000) + ".pcd",
                               frames[0].scan).ok());
  EXPECT_THAT(OpenPcdDirectory(dir, dir + "/poses.tum").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "no pose in"));
  EXPECT_THAT(OpenPcdDirectory(dir + "/missing", dir + "/poses.tum").status(),
              StatusIs(absl::StatusCode::kNotFound, "missing"));
}

}  // namespace
}  // namespace uavtrack::client
