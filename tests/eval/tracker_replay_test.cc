#include "lib/eval/tracker_replay.h"

#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::eval {
namespace {

using ::absl::StatusCode;
using testing_util::IsOk;
using testing_util::StatusIs;

Detection At(int64_t t_ns, double x) {
  Detection d;
  d.t_ns = t_ns;
  d.position_global = Eigen::Vector3d(x, 0, 10);
  d.point_count = 1;
  return d;
}

TEST(TrackerReplayTest, OneStepPerScanIncludingEmptyOnes) {
  const std::vector<int64_t> scans = {0, 100, 200, 300};
  // Scan 200 has no detection: a miss, not a skipped step. Confirmed by 3
  // hits of 5 (the paper's rule), so that four scans show it.
  const std::vector<Detection> detections = {At(0, 10), At(100, 10), At(300, 10)};
  v1::TrackerConfig config;
  config.mutable_management()->set_confirm_hits(3);
  config.mutable_management()->set_confirm_window(5);
  absl::StatusOr<TrackerReplay> replay = ReplayTracker(scans, detections, config);
  ASSERT_THAT(replay, IsOk());
  ASSERT_EQ(replay->tracks.size(), 4u);
  EXPECT_EQ(replay->tracks[2].t_ns, 200);
  EXPECT_EQ(replay->tracks[2].misses, 1);
  EXPECT_EQ(replay->tracks[3].hits, 3);
  EXPECT_EQ(replay->tracks[3].status, TrackStatus::kConfirmed);
  EXPECT_EQ(replay->stats.steps, 4);

  // The same as stepping a tracker by hand.
  auto tracker = *track::Tracker::Create(config);
  std::vector<TrackEstimate> manual;
  for (int64_t t : scans) {
    std::vector<Detection> now;
    for (const Detection& d : detections) {
      if (d.t_ns == t) now.push_back(d);
    }
    absl::StatusOr<std::vector<TrackEstimate>> step = tracker->Step(t, now);
    ASSERT_THAT(step, IsOk());
    manual.insert(manual.end(), step->begin(), step->end());
  }
  ASSERT_EQ(manual.size(), replay->tracks.size());
  for (size_t i = 0; i < manual.size(); ++i) {
    EXPECT_EQ(manual[i].position, replay->tracks[i].position);
  }
}

TEST(TrackerReplayTest, RejectsMisalignedInput) {
  const v1::TrackerConfig config;
  EXPECT_THAT(ReplayTracker({0, 100, 100}, {}, config),
              StatusIs(StatusCode::kInvalidArgument, "scan 2"));
  EXPECT_THAT(ReplayTracker({0, 100}, {At(50, 1)}, config),
              StatusIs(StatusCode::kInvalidArgument, "detection 0: time 50 ns is no scan's time"));
  EXPECT_THAT(ReplayTracker({0, 100}, {At(100, 1), At(0, 1)}, config),
              StatusIs(StatusCode::kInvalidArgument, "detection 1: time 0 ns is out of time order"));
  EXPECT_THAT(ReplayTracker({0, 100}, {At(200, 1)}, config),
              StatusIs(StatusCode::kInvalidArgument, "after the last scan"));
  v1::TrackerConfig bad;
  bad.mutable_motion()->set_q_low(0);
  EXPECT_THAT(ReplayTracker({0}, {}, bad), StatusIs(StatusCode::kInvalidArgument, "q_low"));
}

}  // namespace
}  // namespace uavtrack::eval
