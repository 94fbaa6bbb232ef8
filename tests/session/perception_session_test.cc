#include "lib/session/perception_session.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/scenario_presets.h"
#include "lib/track/tracker.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::session {
namespace {

using testing_util::StatusIs;

// The first `n` scans of sc2-crossings: two targets always in view.
std::vector<sim::SimFrame>* MakeFrames(int n) {
  auto* out = new std::vector<sim::SimFrame>;
  sim::PresetOptions preset;
  preset.num_scans = n;
  auto spec = sim::MakeScenarioPreset("sc2-crossings", preset);
  EXPECT_TRUE(spec.ok()) << spec.status();
  auto scenario = sim::Scenario::Create(*spec, 3);
  EXPECT_TRUE(scenario.ok());
  for (int k = 0; k < scenario->num_scans(); ++k) out->push_back(*scenario->Next());
  return out;
}

const std::vector<sim::SimFrame>& Frames() {
  static const auto* frames = MakeFrames(40);
  return *frames;
}

// Long enough for the static-scene model's warm-up (5 s) and a while after.
const std::vector<sim::SimFrame>& LongFrames() {
  static const auto* frames = MakeFrames(150);
  return *frames;
}

v1::DetectorConfig Preset(const std::string& name) { return *config::DetectorPreset(name); }

void ExpectSameTracks(const std::vector<TrackEstimate>& a, const std::vector<TrackEstimate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].track_id, b[i].track_id);
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);
    EXPECT_EQ(a[i].position, b[i].position);  // bit for bit
    EXPECT_EQ(a[i].covariance, b[i].covariance);
  }
}

// No logic lives only in the session: its frames are the detector's and the
// tracker's own outputs, bit for bit.
TEST(PerceptionSessionTest, OneSensorGivesExactlyTheLibrariesOutputScanByScan) {
  auto session = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(session.ok()) << session.status();
  auto detector = detect::Detector::Create(*config::ResolveDetectorConfig(Preset("A_s")));
  auto tracker = track::Tracker::Create(v1::TrackerConfig());
  ASSERT_TRUE(detector.ok() && tracker.ok());
  int64_t detections = 0, confirmed = 0;
  for (const sim::SimFrame& f : Frames()) {
    auto frames = (*session)->Submit(f.scan, f.sensor_pose);
    ASSERT_TRUE(frames.ok()) << frames.status();
    ASSERT_EQ(frames->size(), 1u);  // one sensor: no waiting
    const PerceptionFrame& frame = frames->front();
    EXPECT_EQ(frame.t_ns, f.scan.t_ns);
    EXPECT_EQ(frame.sensor_id, f.scan.sensor_id);
    auto direct = detector->Process(f.scan, f.sensor_pose);
    ASSERT_TRUE(direct.ok());
    ASSERT_EQ(frame.detections.size(), direct->detections.size());
    for (size_t i = 0; i < frame.detections.size(); ++i) {
      EXPECT_EQ(frame.detections[i].position_global, direct->detections[i].position_global);
    }
    auto tracks = (*tracker)->Step(f.scan.t_ns, direct->detections);
    ASSERT_TRUE(tracks.ok());
    ExpectSameTracks(frame.tracks, *tracks);
    detections += static_cast<int64_t>(frame.detections.size());
    for (const TrackEstimate& t : frame.tracks) confirmed += t.status == TrackStatus::kConfirmed;
  }
  EXPECT_GT(detections, 20);  // the comparison compared something
  EXPECT_GT(confirmed, 10);
  const SessionStats& stats = (*session)->stats();
  EXPECT_EQ(stats.scans, 40);
  EXPECT_EQ(stats.frames, 40);
  EXPECT_EQ(stats.tracker_steps, 40);
  EXPECT_EQ(stats.detections, detections);
  EXPECT_EQ(stats.sensors, 1);
}

// The static-scene model is session state: a session with the default
// preset gives the libraries' outputs bit for bit, and the same scans give
// the same frames in a second session.
TEST(PerceptionSessionTest, WithTheStaticSceneModelTwoRunsAndTheLibrariesAgreeBitForBit) {
  auto first = PerceptionSession::Create(Preset(config::kDefaultPreset), v1::TrackerConfig());
  auto second = PerceptionSession::Create(Preset(config::kDefaultPreset), v1::TrackerConfig());
  auto detector = detect::Detector::Create(*config::ResolveDetectorConfig(Preset(config::kDefaultPreset)));
  auto tracker = track::Tracker::Create(v1::TrackerConfig());
  ASSERT_TRUE(first.ok() && second.ok() && detector.ok() && tracker.ok());
  ASSERT_NE(detector->static_map(), nullptr);
  int64_t detections = 0, confirmed = 0;
  for (const sim::SimFrame& f : LongFrames()) {
    auto a = (*first)->Submit(f.scan, f.sensor_pose);
    auto b = (*second)->Submit(f.scan, f.sensor_pose);
    auto direct = detector->Process(f.scan, f.sensor_pose);
    ASSERT_TRUE(a.ok() && b.ok() && direct.ok());
    ASSERT_EQ(a->size(), 1u);
    ASSERT_EQ(b->size(), 1u);
    auto tracks = (*tracker)->Step(f.scan.t_ns, direct->detections);
    ASSERT_TRUE(tracks.ok());
    for (const PerceptionFrame* frame : {&a->front(), &b->front()}) {
      ASSERT_EQ(frame->detections.size(), direct->detections.size());
      for (size_t i = 0; i < frame->detections.size(); ++i) {
        EXPECT_EQ(frame->detections[i].position_global, direct->detections[i].position_global);
      }
      ExpectSameTracks(frame->tracks, *tracks);
    }
    detections += static_cast<int64_t>(direct->detections.size());
    for (const TrackEstimate& t : *tracks) confirmed += t.status == TrackStatus::kConfirmed;
  }
  EXPECT_GT(detections, 50);  // after the warm-up, the comparison compared something
  EXPECT_GT(confirmed, 20);
  EXPECT_GT(detector->static_map()->stats().static_cells, 100);
}

// Two observers scanning at the same instants: one detector each, one
// tracker step per instant with both scans' detections.
TEST(PerceptionSessionTest, TwoSensorsAtOneInstantShareATrackerStep) {
  SessionOptions options;
  options.expected_sensors = {"uav-a", "uav-b"};
  auto session = PerceptionSession::Create(Preset("B_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  for (size_t k = 0; k < 10; ++k) {
    Scan a = Frames()[k].scan;
    Scan b = Frames()[k].scan;
    a.sensor_id = "uav-a";
    b.sensor_id = "uav-b";
    auto first = (*session)->Submit(a, Frames()[k].sensor_pose);
    ASSERT_TRUE(first.ok()) << first.status();
    EXPECT_TRUE(first->empty()) << k;  // waits for uav-b's scan of the instant
    auto second = (*session)->Submit(b, Frames()[k].sensor_pose);
    ASSERT_TRUE(second.ok()) << second.status();
    ASSERT_EQ(second->size(), 2u);
    EXPECT_EQ((*second)[0].sensor_id, "uav-a");
    EXPECT_EQ((*second)[1].sensor_id, "uav-b");
    ExpectSameTracks((*second)[0].tracks, (*second)[1].tracks);
    EXPECT_EQ((*second)[0].detections.size(), (*second)[1].detections.size());  // the same scan twice
  }
  EXPECT_EQ((*session)->stats().sensors, 2);
  EXPECT_EQ((*session)->stats().frames, 20);
  EXPECT_EQ((*session)->stats().tracker_steps, 10);
}

TEST(PerceptionSessionTest, RejectedScansChangeNothing) {
  auto clean = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig());
  auto noisy = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(clean.ok() && noisy.ok());
  for (size_t k = 0; k < 20; ++k) {
    const sim::SimFrame& f = Frames()[k];
    if (k == 5) {
      Pose nan_pose = f.sensor_pose;
      nan_pose.position.x() = std::nan("");
      EXPECT_THAT((*noisy)->Submit(f.scan, nan_pose), StatusIs(absl::StatusCode::kInvalidArgument, "position"));
      Pose unnormalised = f.sensor_pose;
      unnormalised.orientation.coeffs() *= 1.5;
      EXPECT_EQ((*noisy)->Submit(f.scan, unnormalised).status().code(), absl::StatusCode::kInvalidArgument);
      Scan bad_offsets = f.scan;
      bad_offsets.time_offset_ns.pop_back();
      EXPECT_THAT((*noisy)->Submit(bad_offsets, f.sensor_pose),
                  StatusIs(absl::StatusCode::kInvalidArgument, "time_offset_ns"));
    }
    if (k == 8) {
      Scan back = Frames()[3].scan;  // timestamps going back
      EXPECT_THAT((*noisy)->Submit(back, Frames()[3].sensor_pose),
                  StatusIs(absl::StatusCode::kInvalidArgument, "not later"));
    }
    auto a = (*clean)->Submit(f.scan, f.sensor_pose);
    auto b = (*noisy)->Submit(f.scan, f.sensor_pose);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->size(), b->size());
    for (size_t i = 0; i < a->size(); ++i) ExpectSameTracks((*a)[i].tracks, (*b)[i].tracks);
  }
  EXPECT_EQ((*noisy)->stats().rejected_scans, 4);
  EXPECT_EQ((*noisy)->stats().scans, 20);
}

TEST(PerceptionSessionTest, LimitsAreResourceExhausted) {
  SessionOptions options;
  options.max_sensors_per_session = 1;
  options.max_points_per_scan = 100;
  auto session = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  Scan small;
  small.t_ns = 1;
  small.sensor_id = "a";
  small.points.resize(100);
  EXPECT_TRUE((*session)->Submit(small, Pose()).ok());
  Scan big = small;
  big.t_ns = 2;
  big.points.resize(101);
  EXPECT_THAT((*session)->Submit(big, Pose()), StatusIs(absl::StatusCode::kResourceExhausted, "max_points_per_scan"));
  Scan other = small;
  other.t_ns = 3;
  other.sensor_id = "b";
  EXPECT_THAT((*session)->Submit(other, Pose()), StatusIs(absl::StatusCode::kResourceExhausted, "max_sensors_per_session"));
  EXPECT_EQ((*session)->stats().sensors, 1);
}

TEST(PerceptionSessionTest, LateScansAreOutOfRangeAndFlushEmptiesTheWindow) {
  SessionOptions options;
  options.reorder_window_ns = 200'000'000;
  options.expected_sensors = {"a", "b"};
  auto session = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  auto scan = [](const std::string& sensor, int64_t t_ns) {
    Scan s;
    s.sensor_id = sensor;
    s.t_ns = t_ns;
    return s;
  };
  EXPECT_TRUE((*session)->Submit(scan("a", 0), Pose())->empty());
  EXPECT_EQ((*session)->Submit(scan("b", 0), Pose())->size(), 2u);
  // b goes silent; a's scans wait out the window, then go ahead alone.
  EXPECT_TRUE((*session)->Submit(scan("a", 100'000'000), Pose())->empty());
  EXPECT_TRUE((*session)->Submit(scan("a", 200'000'000), Pose())->empty());
  EXPECT_EQ((*session)->Submit(scan("a", 300'000'000), Pose())->size(), 1u);
  EXPECT_THAT((*session)->Submit(scan("b", 50'000'000), Pose()), StatusIs(absl::StatusCode::kOutOfRange, "late"));
  EXPECT_EQ((*session)->stats().late_scans, 1);
  auto rest = (*session)->Flush();
  ASSERT_TRUE(rest.ok());
  ASSERT_EQ(rest->size(), 2u);
  EXPECT_EQ((*rest)[0].t_ns, 200'000'000);
  EXPECT_EQ((*rest)[1].t_ns, 300'000'000);
}

// The session hands the detector the pose it was given: normalising the
// quaternion once more would change the bits of a direct run's output.
TEST(PerceptionSessionTest, ASlightlyNonUnitPoseGivesTheDetectorsOwnOutput) {
  auto session = PerceptionSession::Create(Preset("B_s"), v1::TrackerConfig());
  auto detector = detect::Detector::Create(*config::ResolveDetectorConfig(Preset("B_s")));
  ASSERT_TRUE(session.ok() && detector.ok());
  int64_t compared = 0;
  for (size_t k = 0; k < 20; ++k) {
    Pose pose = Frames()[k].sensor_pose;
    pose.orientation.coeffs() *= 1.0 + (k % 2 == 0 ? 3e-7 : -3e-7);
    auto frames = (*session)->Submit(Frames()[k].scan, pose);
    auto direct = detector->Process(Frames()[k].scan, pose);
    ASSERT_TRUE(frames.ok() && direct.ok());
    ASSERT_EQ(frames->front().detections.size(), direct->detections.size());
    for (size_t i = 0; i < direct->detections.size(); ++i) {
      EXPECT_EQ(frames->front().detections[i].position_global, direct->detections[i].position_global);
      ++compared;
    }
  }
  EXPECT_GT(compared, 10);
}

// Two sensors' detections of one instant go to one tracker step together.
TEST(PerceptionSessionTest, OneInstantsDetectionsOfAllSensorsAreTrackedTogether) {
  SessionOptions options;
  options.expected_sensors = {"a", "b"};
  auto session = PerceptionSession::Create(Preset("B_s"), v1::TrackerConfig(), options);
  auto tracker = track::Tracker::Create(v1::TrackerConfig());
  ASSERT_TRUE(session.ok() && tracker.ok());
  for (size_t k = 0; k < 15; ++k) {
    // Sensor b sees scan k + 20 of the recording, from its pose: other
    // detections than a's.
    Scan a = Frames()[k].scan, b = Frames()[k + 20].scan;
    a.sensor_id = "a";
    b.sensor_id = "b";
    b.t_ns = a.t_ns;
    ASSERT_TRUE((*session)->Submit(a, Frames()[k].sensor_pose).ok());
    auto frames = (*session)->Submit(b, Frames()[k + 20].sensor_pose);
    ASSERT_TRUE(frames.ok()) << frames.status();
    ASSERT_EQ(frames->size(), 2u);
    std::vector<Detection> both = (*frames)[0].detections;
    both.insert(both.end(), (*frames)[1].detections.begin(), (*frames)[1].detections.end());
    auto direct = (*tracker)->Step(a.t_ns, both);
    ASSERT_TRUE(direct.ok());
    ExpectSameTracks((*frames)[0].tracks, *direct);
  }
}

// With expected sensors, those are the session's sensors: a typo in a
// sensor id must not add a detector that the others then wait for.
TEST(PerceptionSessionTest, WithExpectedSensorsAScanFromAnotherIdIsRefusedNamingIt) {
  SessionOptions options;
  options.expected_sensors = {"a", "b"};
  auto session = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  Scan scan;
  scan.sensor_id = "a";
  ASSERT_TRUE((*session)->Submit(scan, Pose()).ok());
  scan.sensor_id = "intruder";
  EXPECT_THAT((*session)->Submit(scan, Pose()), StatusIs(absl::StatusCode::kInvalidArgument, "\"intruder\""));
  EXPECT_EQ((*session)->stats().sensors, 1);
  scan.sensor_id = "b";
  EXPECT_TRUE((*session)->Submit(scan, Pose()).ok());
  EXPECT_EQ((*session)->stats().sensors, 2);
}

TEST(PerceptionSessionTest, WithoutExpectedSensorsTheSensorLimitHolds) {
  SessionOptions options;
  options.max_sensors_per_session = 2;
  auto session = PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  Scan scan;
  for (const char* id : {"a", "b"}) {
    scan.sensor_id = id;
    scan.t_ns += 1;
    ASSERT_TRUE((*session)->Submit(scan, Pose()).ok()) << id;
  }
  scan.sensor_id = "c";
  EXPECT_THAT((*session)->Submit(scan, Pose()),
              StatusIs(absl::StatusCode::kResourceExhausted, "max_sensors_per_session"));
}

TEST(PerceptionSessionTest, RefusesAReorderWindowPastItsBoundAndASensorExpectedTwice) {
  SessionOptions options;
  options.reorder_window_ns = std::numeric_limits<int64_t>::max();
  EXPECT_THAT(PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "reorder_window_ns"));
  options.reorder_window_ns = SessionOptions::kMaxReorderWindowNs;
  EXPECT_TRUE(PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options).ok());
  options.reorder_window_ns = SessionOptions::kMaxReorderWindowNs + 1;
  EXPECT_FALSE(PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options).ok());
  options.reorder_window_ns = 0;
  options.expected_sensors = {"left", "right", "left"};
  EXPECT_THAT(PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "\"left\" is named twice"));
}

// The refusal names the limit the user would have to raise.
TEST(PerceptionSessionTest, APointsRefusalNamesTheLimitThatApplies) {
  v1::DetectorConfig small = Preset("A_s");
  small.set_max_points(10);
  SessionOptions options;
  options.max_points_per_scan = 100;
  auto session = PerceptionSession::Create(small, v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  Scan scan;
  scan.points.resize(11);
  EXPECT_THAT((*session)->Submit(scan, Pose()),
              StatusIs(absl::StatusCode::kResourceExhausted, "detector.max_points = 10"));
  small.set_max_points(1000);
  session = PerceptionSession::Create(small, v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  scan.points.resize(101);
  EXPECT_THAT((*session)->Submit(scan, Pose()),
              StatusIs(absl::StatusCode::kResourceExhausted, "max_points_per_scan = 100"));
}

TEST(PerceptionSessionTest, WhatWouldFailPastTheBufferIsRefusedBeforeIt) {
  v1::DetectorConfig small = Preset("A_s");
  small.set_max_points(10);
  auto session = PerceptionSession::Create(small, v1::TrackerConfig());
  ASSERT_TRUE(session.ok());
  Scan scan;
  scan.sensor_id = "a";
  scan.t_ns = std::numeric_limits<int64_t>::min() + 10;
  scan.points.resize(11);
  EXPECT_THAT((*session)->Submit(scan, Pose()), StatusIs(absl::StatusCode::kResourceExhausted, "11 points"));
  scan.points.resize(10);
  ASSERT_TRUE((*session)->Submit(scan, Pose()).ok());
  scan.t_ns = std::numeric_limits<int64_t>::max() - 10;
  EXPECT_THAT((*session)->Submit(scan, Pose()), StatusIs(absl::StatusCode::kInvalidArgument, "too far"));
  scan.t_ns = 0;
  EXPECT_TRUE((*session)->Submit(scan, Pose()).ok());  // still usable
}

// More detections in one step than the tracker takes must not fail an
// accepted scan: the step takes the first ones, the frames still report all,
// and the rest are counted.
TEST(PerceptionSessionTest, DetectionsBeyondTheTrackersLimitAreReportedAndCountedNotTracked) {
  v1::TrackerConfig tracker;
  tracker.set_max_detections_per_step(1);
  auto session = PerceptionSession::Create(Preset("S1"), tracker);
  ASSERT_TRUE(session.ok());
  auto tracker_alone = track::Tracker::Create(tracker);
  ASSERT_TRUE(tracker_alone.ok());
  int64_t reported = 0, over = 0;
  for (const sim::SimFrame& f : Frames()) {
    absl::StatusOr<std::vector<PerceptionFrame>> frames = (*session)->Submit(f.scan, f.sensor_pose);
    ASSERT_TRUE(frames.ok()) << frames.status();
    ASSERT_EQ(frames->size(), 1u);
    const PerceptionFrame& frame = frames->front();
    reported += static_cast<int64_t>(frame.detections.size());
    over += std::max<int64_t>(0, static_cast<int64_t>(frame.detections.size()) - 1);
    // The tracker was given the first detection only.
    std::vector<Detection> first(frame.detections.begin(), frame.detections.begin() + std::min<size_t>(1, frame.detections.size()));
    absl::StatusOr<std::vector<TrackEstimate>> expected = (*tracker_alone)->Step(frame.t_ns, first);
    ASSERT_TRUE(expected.ok());
    ASSERT_EQ(frame.tracks.size(), expected->size());
    for (size_t i = 0; i < expected->size(); ++i) EXPECT_EQ(frame.tracks[i].position, (*expected)[i].position);
  }
  EXPECT_GT(over, 0);  // the limit was reached
  EXPECT_EQ((*session)->stats().detections, reported);
  EXPECT_EQ((*session)->stats().detections_not_tracked, over);
}

TEST(PerceptionSessionTest, BadConfigsAndOptionsAreRejectedAtCreation) {
  v1::DetectorConfig bad_detector = Preset("A_s");
  bad_detector.mutable_clustering()->set_voxel_size(-1.0);
  EXPECT_THAT(PerceptionSession::Create(bad_detector, v1::TrackerConfig()),
              StatusIs(absl::StatusCode::kInvalidArgument, "clustering.voxel_size"));
  v1::TrackerConfig bad_tracker;
  bad_tracker.mutable_management()->set_dormant_after(0.0);
  EXPECT_THAT(PerceptionSession::Create(Preset("A_s"), bad_tracker),
              StatusIs(absl::StatusCode::kInvalidArgument, "management.dormant_after"));
  SessionOptions options;
  options.reorder_window_ns = -1;
  EXPECT_THAT(PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options),
              StatusIs(absl::StatusCode::kInvalidArgument, "reorder_window_ns"));
  options = SessionOptions();
  options.max_held_points = -1;
  EXPECT_THAT(PerceptionSession::Create(Preset("A_s"), v1::TrackerConfig(), options),
              StatusIs(absl::StatusCode::kInvalidArgument, "max_held_points"));
}

}  // namespace
}  // namespace uavtrack::session
