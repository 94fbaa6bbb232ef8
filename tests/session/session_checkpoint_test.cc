// A session restored from a checkpoint continues as the session it was
// taken from: the same later scans give the same frames, every detection and
// every TrackEstimate field equal to the last bit.
#include "lib/session/session_checkpoint.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/session/perception_session.h"
#include "lib/sim/scenario_presets.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::session {
namespace checkpoint_test {

using testing_util::Bits;
using testing_util::StatusIs;

// 150 scans of sc2-crossings: past the static-scene model's 5 s warm-up.
const std::vector<sim::SimFrame>& CheckpointFrames() {
  static const auto* frames = [] {
    auto* out = new std::vector<sim::SimFrame>;
    sim::PresetOptions preset;
    preset.num_scans = 150;
    auto spec = sim::MakeScenarioPreset("sc2-crossings", preset);
    EXPECT_TRUE(spec.ok()) << spec.status();
    auto scenario = sim::Scenario::Create(*spec, 3);
    EXPECT_TRUE(scenario.ok());
    for (int k = 0; k < scenario->num_scans(); ++k) out->push_back(*scenario->Next());
    return out;
  }();
  return *frames;
}

void ExpectSameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    EXPECT_EQ(Bits(a.data()[i]), Bits(b.data()[i])) << what << " [" << i << "]";
}

void ExpectSameTrack(const TrackEstimate& a, const TrackEstimate& b) {
  const std::string what = "track " + std::to_string(a.track_id) + " at " + std::to_string(a.t_ns);
  EXPECT_EQ(a.track_id, b.track_id) << what;
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.t_ns, b.t_ns) << what;
  ExpectSameBits(a.position, b.position, what + " position");
  ExpectSameBits(a.velocity, b.velocity, what + " velocity");
  ExpectSameBits(a.covariance, b.covariance, what + " covariance");
  for (int m = 0; m < 3; ++m) EXPECT_EQ(Bits(a.model_probabilities[m]), Bits(b.model_probabilities[m])) << what;
  EXPECT_EQ(a.hits, b.hits) << what;
  EXPECT_EQ(a.misses, b.misses) << what;
  EXPECT_EQ(Bits(a.time_since_update_s), Bits(b.time_since_update_s)) << what;
}

void ExpectSameFrames(const std::vector<PerceptionFrame>& a, const std::vector<PerceptionFrame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t_ns, b[k].t_ns);
    EXPECT_EQ(a[k].sensor_id, b[k].sensor_id);
    ASSERT_EQ(a[k].detections.size(), b[k].detections.size()) << "at t_ns " << a[k].t_ns;
    for (size_t i = 0; i < a[k].detections.size(); ++i) {
      ExpectSameBits(a[k].detections[i].position_global, b[k].detections[i].position_global, "detection");
    }
    ASSERT_EQ(a[k].tracks.size(), b[k].tracks.size()) << "at t_ns " << a[k].t_ns;
    for (size_t i = 0; i < a[k].tracks.size(); ++i) ExpectSameTrack(a[k].tracks[i], b[k].tracks[i]);
  }
}

struct RunTotals {
  int confirmed = 0;   // confirmed estimates after the checkpoint
  int detections = 0;  // after the checkpoint
};

// Runs `original` on the first `split` scans of every sensor in `sensors`,
// checkpoints it through bytes, restores, and feeds both the rest.
RunTotals CheckpointAndContinue(PerceptionSession& original, size_t split, const std::vector<std::string>& sensors) {
  auto submit = [&](PerceptionSession& s, size_t k) {
    std::vector<PerceptionFrame> all;
    for (const std::string& sensor : sensors) {
      Scan scan = CheckpointFrames()[k].scan;
      scan.sensor_id = sensor;
      auto frames = s.Submit(scan, CheckpointFrames()[k].sensor_pose);
      EXPECT_TRUE(frames.ok()) << frames.status();
      if (frames.ok()) all.insert(all.end(), frames->begin(), frames->end());
    }
    return all;
  };
  for (size_t k = 0; k < split; ++k) submit(original, k);
  const std::string bytes = SerializeSessionState(original.Checkpoint());
  absl::StatusOr<v1::SessionState> parsed = ParseSessionState(bytes);
  EXPECT_TRUE(parsed.ok()) << parsed.status();
  auto restored = PerceptionSession::Restore(*parsed);
  EXPECT_TRUE(restored.ok()) << restored.status();
  if (!restored.ok()) return {};
  // Restored, it holds what the original held: its own checkpoint is the
  // same bytes.
  EXPECT_EQ(SerializeSessionState((*restored)->Checkpoint()), bytes);
  RunTotals totals;
  for (size_t k = split; k < CheckpointFrames().size(); ++k) {
    const std::vector<PerceptionFrame> a = submit(original, k);
    const std::vector<PerceptionFrame> b = submit(**restored, k);
    ExpectSameFrames(a, b);
    for (const PerceptionFrame& f : a) {
      totals.detections += static_cast<int>(f.detections.size());
      for (const TrackEstimate& t : f.tracks) totals.confirmed += t.status == TrackStatus::kConfirmed;
    }
  }
  auto flushed_a = original.Flush();
  auto flushed_b = (*restored)->Flush();
  EXPECT_TRUE(flushed_a.ok() && flushed_b.ok());
  if (flushed_a.ok() && flushed_b.ok()) ExpectSameFrames(*flushed_a, *flushed_b);
  EXPECT_EQ(original.stats().frames, (*restored)->stats().frames);
  EXPECT_EQ(original.stats().detections, (*restored)->stats().detections);
  return totals;
}

// The default preset: the static-scene map, learned for 8 s, then 7 s on.
TEST(SessionCheckpointTest, RestoredWithTheStaticSceneMapContinuesBitForBit) {
  auto session = PerceptionSession::Create(*config::DetectorPreset(config::kDefaultPreset), v1::TrackerConfig());
  ASSERT_TRUE(session.ok()) << session.status();
  const RunTotals totals = CheckpointAndContinue(**session, 80, {""});
  EXPECT_GT(totals.detections, 30);  // the comparison compared something
  EXPECT_GT(totals.confirmed, 30);
}

// Layers 2 and 3 (their candidate history) and JIPDA (existence, P_D by
// range and the clutter map, all learned).
TEST(SessionCheckpointTest, RestoredWithJumpConsistencyAndJipdaContinuesBitForBit) {
  v1::TrackerConfig tracker;
  tracker.set_association(v1::ASSOCIATION_JIPDA);
  auto session = PerceptionSession::Create(*config::DetectorPreset("A_s"), tracker);
  ASSERT_TRUE(session.ok()) << session.status();
  const RunTotals totals = CheckpointAndContinue(**session, 40, {""});
  EXPECT_GT(totals.detections, 30);
  EXPECT_GT(totals.confirmed, 30);
}

// Two sensors: the checkpoint falls between the scans of one instant, with
// uav-a's scan held by the re-order buffer for uav-b's.
TEST(SessionCheckpointTest, RestoredWithAHeldScanReleasesItAsTheOriginalDoes) {
  SessionOptions options;
  options.expected_sensors = {"uav-a", "uav-b"};
  auto session = PerceptionSession::Create(*config::DetectorPreset("B_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(session.ok());
  for (size_t k = 0; k < 20; ++k) {
    for (const char* sensor : {"uav-a", "uav-b"}) {
      Scan scan = CheckpointFrames()[k].scan;
      scan.sensor_id = sensor;
      ASSERT_TRUE((*session)->Submit(scan, CheckpointFrames()[k].sensor_pose).ok());
    }
  }
  Scan held = CheckpointFrames()[20].scan;
  held.sensor_id = "uav-a";
  ASSERT_TRUE((*session)->Submit(held, CheckpointFrames()[20].sensor_pose).value().empty());
  const v1::SessionState state = (*session)->Checkpoint();
  ASSERT_EQ(state.buffer().held_size(), 1);
  EXPECT_EQ(state.sensors_size(), 2);
  auto restored = PerceptionSession::Restore(state);
  ASSERT_TRUE(restored.ok()) << restored.status();
  Scan next = CheckpointFrames()[20].scan;
  next.sensor_id = "uav-b";
  auto a = (*session)->Submit(next, CheckpointFrames()[20].sensor_pose);
  auto b = (*restored)->Submit(next, CheckpointFrames()[20].sensor_pose);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 2u);
  ExpectSameFrames(*a, *b);
  // The restored buffer knows uav-a's latest time: going back is refused.
  EXPECT_THAT((*restored)->Submit(held, CheckpointFrames()[20].sensor_pose).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, ""));
}

// The comparison can fail: a fresh session fed the same later scans gives
// other tracks (other ids, no history).
TEST(SessionCheckpointTest, AFreshSessionOnTheSameLaterScansDiffers) {
  auto original = PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  auto fresh = PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(original.ok() && fresh.ok());
  for (size_t k = 0; k < 40; ++k)
    ASSERT_TRUE((*original)->Submit(CheckpointFrames()[k].scan, CheckpointFrames()[k].sensor_pose).ok());
  auto a = (*original)->Submit(CheckpointFrames()[40].scan, CheckpointFrames()[40].sensor_pose);
  auto b = (*fresh)->Submit(CheckpointFrames()[40].scan, CheckpointFrames()[40].sensor_pose);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a->front().tracks.size(), b->front().tracks.size());
}

TEST(SessionCheckpointTest, RefusesAnotherVersionAndMalformedStates) {
  auto session = PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(session.ok());
  for (size_t k = 0; k < 30; ++k)
    ASSERT_TRUE((*session)->Submit(CheckpointFrames()[k].scan, CheckpointFrames()[k].sensor_pose).ok());
  v1::SessionState state = (*session)->Checkpoint();
  ASSERT_GT(state.tracker().tracks_size(), 0);

  v1::SessionState other_version = state;
  other_version.set_format_version(kSessionStateFormatVersion + 1);
  EXPECT_THAT(PerceptionSession::Restore(other_version).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "format_version"));
  EXPECT_THAT(ParseSessionState(SerializeSessionState(other_version)).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "format_version"));
  EXPECT_THAT(ParseSessionState("not a protobuf \xff\xff\xff").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, ""));

  v1::SessionState short_mean = state;
  short_mean.mutable_tracker()->mutable_tracks(0)->mutable_state()->mutable_models(0)->mutable_mean()->RemoveLast();
  EXPECT_THAT(PerceptionSession::Restore(short_mean).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "track.state.mean"));

  v1::SessionState bad_status = state;
  bad_status.mutable_tracker()->mutable_tracks(0)->set_status(7);
  EXPECT_THAT(PerceptionSession::Restore(bad_status).status(), StatusIs(absl::StatusCode::kInvalidArgument, ""));

  v1::SessionState reused_id = state;
  reused_id.mutable_tracker()->set_next_id(state.tracker().tracks(0).id());
  EXPECT_THAT(PerceptionSession::Restore(reused_id).status(), StatusIs(absl::StatusCode::kInvalidArgument, "next_id"));

  // The range images and the static-scene map are the default preset's.
  auto mapped = PerceptionSession::Create(*config::DetectorPreset(config::kDefaultPreset), v1::TrackerConfig());
  ASSERT_TRUE(mapped.ok());
  for (size_t k = 0; k < 5; ++k) {
    ASSERT_TRUE((*mapped)->Submit(CheckpointFrames()[k].scan, CheckpointFrames()[k].sensor_pose).ok());
  }
  const v1::SessionState mapped_state = (*mapped)->Checkpoint();
  ASSERT_EQ(mapped_state.sensors(0).detector().images_size(), 5);
  ASSERT_GT(mapped_state.sensors(0).detector().static_map().cells_size(), 1);
  v1::SessionState short_image = mapped_state;
  short_image.mutable_sensors(0)->mutable_detector()->mutable_images(0)->mutable_nearest()->RemoveLast();
  EXPECT_THAT(PerceptionSession::Restore(short_image).status(), StatusIs(absl::StatusCode::kInvalidArgument, "bins"));
}

// A failed session stays failed when restored.
TEST(SessionCheckpointTest, AFailedSessionIsRestoredFailed) {
  auto session = PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(session.ok());
  v1::SessionState state = (*session)->Checkpoint();
  state.set_failure("session failed: tracker at t_ns 5: boom; close it");
  auto restored = PerceptionSession::Restore(state);
  ASSERT_TRUE(restored.ok());
  EXPECT_THAT((*restored)->Submit(CheckpointFrames()[0].scan, CheckpointFrames()[0].sensor_pose).status(),
              StatusIs(absl::StatusCode::kInternal, "boom"));
}

// The scans of a gap, from the sensor's mean period: a 10 Hz sensor's
// scans 1-30 at 0.1 s, then the next at scan 36 (35 sent, 5 lost).
TEST(SessionCheckpointTest, ScansInGapCountsTheMissedPeriods) {
  const SensorScans ten_hz{30, 100'000'000, 3'000'000'000};
  EXPECT_EQ(ScansInGap(ten_hz, 3'600'000'000), 5);
  EXPECT_EQ(ScansInGap(ten_hz, 3'100'000'000), 0);                // the next scan: none lost
  EXPECT_EQ(ScansInGap(ten_hz, 3'140'000'000), 0);                // jitter within half a period
  EXPECT_EQ(ScansInGap(ten_hz, 3'000'000'000), 0);                // no time passed
  EXPECT_EQ(ScansInGap(SensorScans{1, 5, 5}, 1'000'000'000), 0);  // period unknown
}

// The session keeps each sensor's scan count and times, and so does its
// checkpoint.
TEST(SessionCheckpointTest, KeepsEachSensorsScans) {
  auto session = PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(session.ok());
  for (size_t k = 0; k < 12; ++k) {
    ASSERT_TRUE((*session)->Submit(CheckpointFrames()[k].scan, CheckpointFrames()[k].sensor_pose).ok());
  }
  auto restored = PerceptionSession::Restore((*session)->Checkpoint());
  ASSERT_TRUE(restored.ok());
  const SensorScans& clock = (*restored)->sensor_scans().at(CheckpointFrames()[0].scan.sensor_id);
  EXPECT_EQ(clock.scans, 12);
  EXPECT_EQ(clock.first_t_ns, CheckpointFrames()[0].scan.t_ns);
  EXPECT_EQ(clock.last_t_ns, CheckpointFrames()[11].scan.t_ns);
}

}  // namespace checkpoint_test
}  // namespace uavtrack::session
