#include "lib/track/track_lifecycle.h"

#include <cstdint>

#include "gtest/gtest.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::track {
namespace {

using testing_util::kScanNs;

Track NewTrack() {
  Track t;
  t.steps = 1;
  t.hits = 1;
  t.window_steps = 1;
  t.window_hits = 1;
  t.last_hit_ns = 0;
  return t;
}

// The paper's 3 of 5, with which the window's mechanics are laid out below.
v1::ManagementConfig ThreeOfFive() {
  v1::ManagementConfig config;
  config.set_confirm_hits(3);
  config.set_confirm_window(5);
  return config;
}

// Steps `track` through hits/misses from step 1 on; returns the step index
// at which it was deleted, or -1.
int RunSteps(Track& track, const std::vector<bool>& hits, const v1::ManagementConfig& config) {
  for (size_t k = 0; k < hits.size(); ++k) {
    const int64_t t = static_cast<int64_t>(k + 1) * kScanNs;
    RecordStep(track, hits[k], t);
    if (AdvanceLifecycle(track, t, config) == LifecycleDecision::kDelete) return static_cast<int>(k + 1);
  }
  return -1;
}

TEST(TrackLifecycleTest, ConfirmedByThreeHitsOfFive) {
  const v1::ManagementConfig config = ThreeOfFive();
  Track track = NewTrack();
  EXPECT_EQ(RunSteps(track, {false, true}, config), -1);
  EXPECT_EQ(track.status, TrackStatus::kTentative);
  EXPECT_EQ(track.hits, 2);  // creation and step 2: not yet 3
  EXPECT_EQ(track.steps, 3);
  EXPECT_EQ(RunSteps(track, {true}, config), -1);
  EXPECT_EQ(track.status, TrackStatus::kConfirmed);
}

TEST(TrackLifecycleTest, TentativeDeletedAsSoonAsConfirmationIsImpossible) {
  const v1::ManagementConfig config = ThreeOfFive();
  Track track = NewTrack();
  // After creation (1 hit) and misses at steps 2, 3, 4 there is one step
  // left and two hits missing.
  EXPECT_EQ(RunSteps(track, {false, false, false, true}, config), 3);
  Track late = NewTrack();
  // 1 hit, miss, miss, hit, hit: confirmed on the fifth step.
  EXPECT_EQ(RunSteps(late, {false, false, true, true}, config), -1);
  EXPECT_EQ(late.status, TrackStatus::kConfirmed);
}

TEST(TrackLifecycleTest, OneHitRuleConfirmsAtOnce) {
  v1::ManagementConfig config;
  config.set_confirm_hits(1);
  config.set_confirm_window(1);
  Track track = NewTrack();
  EXPECT_EQ(AdvanceLifecycle(track, 0, config), LifecycleDecision::kKeep);
  EXPECT_EQ(track.status, TrackStatus::kConfirmed);
}

TEST(TrackLifecycleTest, ConfirmedGoesDormantThenIsDeleted) {
  v1::ManagementConfig config;
  config.set_dormant_after(1.0);
  config.set_delete_after(3.0);
  Track track = NewTrack();
  track.status = TrackStatus::kConfirmed;
  // Nine misses: 0.9 s without a hit, still confirmed.
  EXPECT_EQ(RunSteps(track, std::vector<bool>(9, false), config), -1);
  EXPECT_EQ(track.status, TrackStatus::kConfirmed);
  EXPECT_EQ(track.misses, 9);
  // The tenth: 1.0 s, dormant.
  RecordStep(track, false, 10 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(track, 10 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(track.status, TrackStatus::kDormant);
  // Deleted at 3.0 s.
  RecordStep(track, false, 29 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(track, 29 * kScanNs, config), LifecycleDecision::kKeep);
  RecordStep(track, false, 30 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(track, 30 * kScanNs, config), LifecycleDecision::kDelete);
}

TEST(TrackLifecycleTest, AHitResetsTheMissesAndTheClock) {
  v1::ManagementConfig config;
  Track track = NewTrack();
  track.status = TrackStatus::kConfirmed;
  EXPECT_EQ(RunSteps(track, std::vector<bool>(8, false), config), -1);
  RecordStep(track, true, 9 * kScanNs);
  EXPECT_EQ(track.misses, 0);
  EXPECT_EQ(track.last_hit_ns, 9 * kScanNs);
  RecordStep(track, false, 18 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(track, 18 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(track.status, TrackStatus::kConfirmed);  // 0.9 s since the hit
}

TEST(TrackLifecycleTest, EqualDormantAndDeleteTimesDelete) {
  v1::ManagementConfig config;
  config.set_dormant_after(2.0);
  config.set_delete_after(2.0);
  Track track = NewTrack();
  track.status = TrackStatus::kConfirmed;
  RecordStep(track, false, 20 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(track, 20 * kScanNs, config), LifecycleDecision::kDelete);
}

TEST(TrackLifecycleTest, TimeoutsAfterAGapBetweenScans) {
  v1::ManagementConfig config;  // deleted after 10 s
  config.set_dormant_after(1.0);
  Track confirmed = NewTrack();
  confirmed.status = TrackStatus::kConfirmed;
  confirmed.state.models[0].mean(0) = 99.0;  // drifted since the last hit
  confirmed.last_hit_state.models[0].mean(0) = 5.0;
  EXPECT_EQ(ApplyTimeouts(confirmed, 3 * 1'000'000'000LL, config), LifecycleDecision::kKeep);
  EXPECT_EQ(confirmed.status, TrackStatus::kDormant);
  EXPECT_EQ(confirmed.state.models[0].mean(0), 5.0);  // frozen at the last hit
  EXPECT_EQ(ApplyTimeouts(confirmed, 10 * 1'000'000'000LL, config), LifecycleDecision::kDelete);
  Track stale = NewTrack();
  EXPECT_EQ(ApplyTimeouts(stale, 1'000'000'000LL, config), LifecycleDecision::kDelete);
  Track fresh = NewTrack();
  EXPECT_EQ(ApplyTimeouts(fresh, 9 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(fresh.status, TrackStatus::kTentative);
}

TEST(TrackLifecycleTest, AResurrectedTrackIsOnProbation) {
  v1::ManagementConfig config = ThreeOfFive();
  config.set_resurrection_confirm_hits(0);  // 3 of 5, as a new track
  Track track = NewTrack();
  track.status = TrackStatus::kDormant;
  track.last_hit_ns = 0;
  track.state.models[0].mean(0) = 5.0;
  filter::ImmState restarted;
  restarted.models[0].mean(0) = 7.0;
  const int64_t t0 = 30 * kScanNs;
  Resurrect(track, restarted);
  EXPECT_EQ(track.status, TrackStatus::kTentative);
  EXPECT_TRUE(track.on_probation);
  RecordStep(track, true, t0);
  EXPECT_EQ(track.last_hit_ns, t0);
  EXPECT_EQ(AdvanceLifecycle(track, t0, config), LifecycleDecision::kKeep);
  // Three misses: confirmation is out of reach, so it is dormant again, as
  // it was before (state and last hit), and not deleted.
  for (int k = 1; k <= 3; ++k) {
    RecordStep(track, false, t0 + k * kScanNs);
    EXPECT_EQ(AdvanceLifecycle(track, t0 + k * kScanNs, config), LifecycleDecision::kKeep);
  }
  EXPECT_EQ(track.status, TrackStatus::kDormant);
  EXPECT_FALSE(track.on_probation);
  EXPECT_EQ(track.last_hit_ns, 0);
  EXPECT_EQ(track.state.models[0].mean(0), 5.0);

  // Found again and hit twice more: confirmed, probation over.
  Resurrect(track, restarted);
  for (int k = 0; k < 3; ++k) RecordStep(track, true, t0 + (10 + k) * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(track, t0 + 12 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(track.status, TrackStatus::kConfirmed);
  EXPECT_FALSE(track.on_probation);
}

TEST(TrackLifecycleTest, ByDefaultNewTracksNeedFiveHitsOfFifteen) {
  const v1::ManagementConfig config;
  ASSERT_EQ(config.confirm_hits(), 5);
  ASSERT_EQ(config.confirm_window(), 15);
  // A hit every third step gives 5 hits by step 13.
  Track fresh = NewTrack();
  std::vector<bool> every_third;
  for (int k = 2; k <= 13; ++k) every_third.push_back(k % 3 == 1);
  EXPECT_EQ(RunSteps(fresh, every_third, config), -1);
  EXPECT_EQ(fresh.hits, 5);
  EXPECT_EQ(fresh.status, TrackStatus::kConfirmed);
  // Hits at steps 1, 4, 7 and 10, then none: the fifth could still come at
  // step 15, so it is deleted there (RunSteps' 14th step), not before.
  Track sparse = NewTrack();
  std::vector<bool> four_then_none;
  for (int k = 2; k <= 15; ++k) four_then_none.push_back(k == 4 || k == 7 || k == 10);
  EXPECT_EQ(RunSteps(sparse, four_then_none, config), 14);
}

// One step of `track` at t_ns: RecordStep, then AdvanceLifecycle.
LifecycleDecision Step(Track& track, bool hit, int64_t t_ns, const v1::ManagementConfig& config) {
  RecordStep(track, hit, t_ns);
  return AdvanceLifecycle(track, t_ns, config);
}

// A dormant track (last hit at 0) found again at `t_ns`: resurrected and hit.
Track FoundAgain(int64_t t_ns, const v1::ManagementConfig& config) {
  Track track = NewTrack();
  track.status = TrackStatus::kDormant;
  Resurrect(track, filter::ImmState{});
  EXPECT_EQ(Step(track, true, t_ns, config), LifecycleDecision::kKeep);
  return track;
}

TEST(TrackLifecycleTest, ByDefaultAResurrectedTrackNeedsTwoHits) {
  v1::ManagementConfig config;
  ASSERT_EQ(config.resurrection_confirm_hits(), 2);
  const int64_t t0 = 30 * kScanNs;
  // Found again, a miss, a hit: two hits, confirmed on the third step.
  Track track = FoundAgain(t0, config);
  EXPECT_EQ(track.status, TrackStatus::kTentative);
  EXPECT_EQ(Step(track, false, t0 + kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(track.status, TrackStatus::kTentative);
  EXPECT_EQ(Step(track, true, t0 + 2 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(track.status, TrackStatus::kConfirmed);
  EXPECT_FALSE(track.on_probation);
  // One hit and fourteen misses: dormant again at the window's end, not
  // deleted.
  Track once = FoundAgain(t0, config);
  for (int k = 1; k <= 14; ++k) {
    EXPECT_EQ(once.status, TrackStatus::kTentative) << k;
    EXPECT_EQ(Step(once, false, t0 + k * kScanNs, config), LifecycleDecision::kKeep);
  }
  EXPECT_EQ(once.status, TrackStatus::kDormant);
  // With 1, the detection that finds it confirms it.
  config.set_resurrection_confirm_hits(1);
  EXPECT_EQ(FoundAgain(t0, config).status, TrackStatus::kConfirmed);
}

TEST(TrackLifecycleTest, ProbationDoesNotExtendALostTracksLife) {
  const v1::ManagementConfig config;  // deleted after 10 s
  // On probation when delete_after has passed since its last hit before
  // dormancy: deleted, as it would have been without the new hit.
  Track late = FoundAgain(98 * kScanNs, config);
  EXPECT_EQ(Step(late, false, 99 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(Step(late, false, 100 * kScanNs, config), LifecycleDecision::kDelete);  // 10 s
}

// A confirmed track whose fused position covariance is `variance` I (each
// of the three IMM models alike, same mean, so the fused covariance is the
// same): sqrt(trace) = sqrt(3 variance).
Track CoastingTrack(double variance) {
  Track track = NewTrack();
  track.status = TrackStatus::kConfirmed;
  for (filter::GaussianState& model : track.state.models) {
    model.covariance.topLeftCorner<3, 3>() = variance * Eigen::Matrix3d::Identity();
  }
  for (filter::GaussianState& model : track.last_hit_state.models) model.mean(0) = 5.0;
  return track;
}

TEST(TrackLifecycleTest, ACoastingTrackWhosePredictionIsTooUncertainIsDormantBeforeTheClock) {
  v1::ManagementConfig config;  // 3 m, dormant_after 3 s
  ASSERT_DOUBLE_EQ(config.max_coast_sigma(), 3.0);
  // sqrt(3 * 2.9) = 2.95 m: still confirmed 0.5 s after the hit.
  Track within = CoastingTrack(2.9);
  EXPECT_EQ(ApplyTimeouts(within, 5 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(within.status, TrackStatus::kConfirmed);
  // sqrt(3 * 3.1) = 3.05 m: dormant, frozen at its last hit.
  Track beyond = CoastingTrack(3.1);
  EXPECT_EQ(ApplyTimeouts(beyond, 5 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(beyond.status, TrackStatus::kDormant);
  EXPECT_EQ(beyond.state.models[0].mean(0), 5.0);  // its last hit's, not the prediction's 0
  // At the step of a hit the rule does not apply, however wide the state;
  // at the next scan, before it is predicted, a posterior that wide (a weak
  // hit) makes it dormant, one within the bound does not.
  Track hit = CoastingTrack(3.1);
  RecordStep(hit, true, 5 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(hit, 5 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(hit.status, TrackStatus::kConfirmed);
  EXPECT_EQ(ApplyTimeouts(hit, 6 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(hit.status, TrackStatus::kDormant);
  Track narrow = CoastingTrack(0.1);
  RecordStep(narrow, true, 5 * kScanNs);
  EXPECT_EQ(AdvanceLifecycle(narrow, 5 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(ApplyTimeouts(narrow, 6 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(narrow.status, TrackStatus::kConfirmed);
  // 0 switches the rule off: the clock alone.
  config.set_max_coast_sigma(0.0);
  Track clock_only = CoastingTrack(100.0);
  EXPECT_EQ(ApplyTimeouts(clock_only, 29 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(clock_only.status, TrackStatus::kConfirmed);
  EXPECT_EQ(ApplyTimeouts(clock_only, 30 * kScanNs, config), LifecycleDecision::kKeep);
  EXPECT_EQ(clock_only.status, TrackStatus::kDormant);
  // Tentative tracks keep the clock (default rule, 3 m).
  Track tentative = CoastingTrack(100.0);
  tentative.status = TrackStatus::kTentative;
  EXPECT_EQ(ApplyTimeouts(tentative, 5 * kScanNs, v1::ManagementConfig()), LifecycleDecision::kKeep);
  EXPECT_EQ(tentative.status, TrackStatus::kTentative);
}

}  // namespace
}  // namespace uavtrack::track
