#include "lib/track/tracker.h"

#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/eval/mot_metrics.h"
#include "lib/sim/point_targets.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::track {
namespace {

using ::absl::StatusCode;
using testing_util::IsOk;
using testing_util::StatusIs;

using testing_util::kScanNs;

Detection At(const Eigen::Vector3d& p) {
  Detection d;
  d.position_global = p;
  d.point_count = 1;
  return d;
}

std::unique_ptr<Tracker> MakeTracker(const v1::TrackerConfig& config = v1::TrackerConfig()) {
  absl::StatusOr<std::unique_ptr<Tracker>> tracker = Tracker::Create(config);
  EXPECT_THAT(tracker, IsOk());
  return std::move(tracker).value();
}

// The life-cycle tests below are timed for dormancy after 1 s (the default
// is 3 s): quicker to step through, and the rules are the same.
v1::TrackerConfig DormantAfterOneSecond() {
  v1::TrackerConfig config;
  config.mutable_management()->set_dormant_after(1.0);
  return config;
}

std::vector<TrackEstimate> MustStep(Tracker& tracker, int64_t t_ns,
                                    const std::vector<Detection>& detections) {
  absl::StatusOr<std::vector<TrackEstimate>> out = tracker.Step(t_ns, detections);
  EXPECT_THAT(out, IsOk());
  return out.ok() ? *out : std::vector<TrackEstimate>{};
}

// Runs a tracker over simulated frames; returns every step's estimates.
std::vector<std::vector<TrackEstimate>> RunTracker(Tracker& tracker,
                                            const std::vector<sim::PointFrame>& frames) {
  std::vector<std::vector<TrackEstimate>> out;
  for (const sim::PointFrame& f : frames) out.push_back(MustStep(tracker, f.t_ns, f.detections));
  return out;
}

std::vector<sim::PointFrame> Simulate(const std::vector<sim::PointTarget>& targets,
                                      const sim::PointSensorModel& sensor, int frames,
                                      uint64_t seed) {
  absl::StatusOr<std::vector<sim::PointFrame>> f =
      sim::SimulatePointTargets(targets, sensor, frames, 0.1, seed);
  EXPECT_THAT(f, IsOk());
  return f.ok() ? *f : std::vector<sim::PointFrame>{};
}

// One target flying straight at `velocity` from `start`, seen in every
// frame with `noise_sigma_m` of noise, no clutter.
std::vector<sim::PointFrame> SimulateStraightTarget(const Eigen::Vector3d& start,
                                                    const Eigen::Vector3d& velocity,
                                                    double noise_sigma_m, int frames,
                                                    uint64_t seed) {
  sim::PointTarget target;
  target.segments.position = start;
  target.segments.velocity = velocity;
  sim::PointSensorModel sensor;
  sensor.detection_probability = 1.0;
  sensor.noise_sigma_m = noise_sigma_m;
  return Simulate({target}, sensor, frames, seed);
}

TEST(TrackerTest, RejectsAnInvalidConfig) {
  v1::TrackerConfig config;
  config.mutable_motion()->set_q_low(-1.0);
  EXPECT_THAT(Tracker::Create(config), StatusIs(StatusCode::kInvalidArgument, "motion.q_low"));
}

TEST(TrackerTest, ConfirmsAndFollowsOneTarget) {
  const auto frames = SimulateStraightTarget(Eigen::Vector3d(10, 5, 12), Eigen::Vector3d(2, 0, 0),
                                             0.1, 50, 1);
  auto tracker = MakeTracker();
  const auto steps = RunTracker(*tracker, frames);
  // 5 of 15 with a hit every step: tentative for four steps, then confirmed.
  ASSERT_EQ(steps[0].size(), 1u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(steps[k][0].status, TrackStatus::kTentative) << "step " << k;
  EXPECT_EQ(steps[4][0].status, TrackStatus::kConfirmed);
  const TrackEstimate& last = steps.back().at(0);
  EXPECT_EQ(last.track_id, 1);
  EXPECT_EQ(last.t_ns, frames.back().t_ns);
  EXPECT_EQ(last.hits, 50);
  EXPECT_EQ(last.misses, 0);
  EXPECT_EQ(last.time_since_update_s, 0.0);
  EXPECT_LT((last.position - frames.back().truth[0].position).norm(), 0.3);
  EXPECT_LT((last.velocity - Eigen::Vector3d(2, 0, 0)).norm(), 0.5);
  double mu = 0.0;
  for (double p : last.model_probabilities) mu += p;
  EXPECT_NEAR(mu, 1.0, 1e-9);
  EXPECT_GT(last.covariance(0, 0), 0.0);
  EXPECT_EQ(tracker->stats().tracks_started, 1);
  EXPECT_EQ(tracker->stats().tracks_confirmed, 1);
}

TEST(TrackerTest, TimeGoingBackIsRejectedAndChangesNothing) {
  auto a = MakeTracker();
  auto b = MakeTracker();
  const std::vector<Detection> d = {At(Eigen::Vector3d(10, 0, 10))};
  MustStep(*a, 10 * kScanNs, d);
  MustStep(*b, 10 * kScanNs, d);
  EXPECT_THAT(a->Step(9 * kScanNs, d), StatusIs(StatusCode::kInvalidArgument, "before the previous"));
  // The same instant again is allowed (two sensors' scans of one time).
  const auto same_a = MustStep(*a, 10 * kScanNs, d);
  const auto same_b = MustStep(*b, 10 * kScanNs, d);
  ASSERT_EQ(same_a.size(), same_b.size());
  EXPECT_EQ(same_a[0].position, same_b[0].position);
  EXPECT_EQ(same_a[0].hits, same_b[0].hits);
  EXPECT_EQ(a->stats().steps, b->stats().steps);
}

TEST(TrackerTest, TooManyDetectionsAreRefusedAndChangeNothing) {
  v1::TrackerConfig config;
  config.set_max_detections_per_step(3);
  auto tracker = MakeTracker(config);
  MustStep(*tracker, 0, {At(Eigen::Vector3d(10, 0, 10))});
  std::vector<Detection> many(4, At(Eigen::Vector3d(0, 0, 10)));
  EXPECT_THAT(tracker->Step(kScanNs, many),
              StatusIs(StatusCode::kResourceExhausted, "max_detections_per_step = 3"));
  EXPECT_EQ(tracker->stats().steps, 1);
  const auto out = MustStep(*tracker, kScanNs, {At(Eigen::Vector3d(10, 0, 10))});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].hits, 2);
}

TEST(TrackerTest, NonFiniteDetectionsAreDroppedAndCounted) {
  auto tracker = MakeTracker();
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const auto out = MustStep(*tracker, 0,
                            {At(Eigen::Vector3d(nan, 0, 10)), At(Eigen::Vector3d(10, 0, 10)),
                             At(Eigen::Vector3d(0, inf, 10))});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].position, Eigen::Vector3d(10, 0, 10));
  EXPECT_EQ(tracker->stats().dropped_non_finite, 2);
  EXPECT_EQ(tracker->stats().detections, 3);
}

TEST(TrackerTest, EmptyFramesTakeATrackThroughDormancyToDeletion) {
  auto tracker = MakeTracker(DormantAfterOneSecond());  // dormant after 1 s, deleted after 10 s
  const Eigen::Vector3d p(10, 0, 10);
  for (int k = 0; k < 5; ++k) MustStep(*tracker, k * kScanNs, {At(p)});
  std::vector<TrackEstimate> out;
  for (int k = 5; k <= 14; ++k) out = MustStep(*tracker, k * kScanNs, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].status, TrackStatus::kDormant);  // 1.0 s since the hit at 0.4 s
  EXPECT_NEAR(out[0].time_since_update_s, 1.0, 1e-12);
  EXPECT_EQ(out[0].misses, 10);
  // Frozen at its last known position.
  EXPECT_LT((out[0].position - p).norm(), 0.05);
  for (int k = 15; k < 104; ++k) out = MustStep(*tracker, k * kScanNs, {});
  ASSERT_EQ(out.size(), 1u);
  out = MustStep(*tracker, 104 * kScanNs, {});
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(tracker->stats().tracks_deleted, 1);
  // A new target there later gets a new id: ids are never reused.
  out = MustStep(*tracker, 105 * kScanNs, {At(p)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 2);
}

double PositionSigma(const TrackEstimate& e) { return std::sqrt(e.covariance.topLeftCorner<3, 3>().trace()); }

// Steps a target seen at 0.1 s intervals for `hits` steps, moving at 2 m/s,
// then unseen; returns the estimates of track 1 from the first miss on,
// until it is dormant.
std::vector<TrackEstimate> CoastUntilDormant(const v1::TrackerConfig& config, int hits) {
  auto tracker = MakeTracker(config);
  const Eigen::Vector3d p(10, 0, 10), v(2, 0, 0);
  for (int k = 0; k < hits; ++k) MustStep(*tracker, k * kScanNs, {At(p + v * (k * 0.1))});
  std::vector<TrackEstimate> coasting;
  for (int k = hits; k < hits + 40; ++k) {
    for (const TrackEstimate& e : MustStep(*tracker, k * kScanNs, {})) {
      if (e.track_id == 1) coasting.push_back(e);
    }
    if (!coasting.empty() && coasting.back().status == TrackStatus::kDormant) break;
  }
  return coasting;
}

TEST(TrackerTest, ACoastingTrackIsReportedOnlyWhileItsPredictionIsCertainEnough) {
  const v1::TrackerConfig config;  // max_coast_sigma 3 m, dormant_after 3 s
  for (const int hits : {5, 50}) {
    const std::vector<TrackEstimate> coasting = CoastUntilDormant(config, hits);
    ASSERT_FALSE(coasting.empty());
    ASSERT_EQ(coasting.back().status, TrackStatus::kDormant) << hits << " hits";
    // Dormant before the clock, and every confirmed row before it within
    // the bound.
    EXPECT_LT(coasting.back().time_since_update_s, 3.0) << hits << " hits";
    for (size_t i = 0; i + 1 < coasting.size(); ++i) {
      EXPECT_EQ(coasting[i].status, TrackStatus::kConfirmed);
      EXPECT_LE(PositionSigma(coasting[i]), 3.0) << hits << " hits, row " << i;
    }
  }
  // The track confirmed from 5 returns knows its velocity worse and stops
  // being reported sooner than the one confirmed from 50.
  EXPECT_LT(CoastUntilDormant(config, 5).size(), CoastUntilDormant(config, 50).size());
  // Without the bound: the clock, 3 s.
  v1::TrackerConfig clock_only;
  clock_only.mutable_management()->set_max_coast_sigma(0.0);
  EXPECT_NEAR(CoastUntilDormant(clock_only, 5).back().time_since_update_s, 3.0, 1e-9);
}

// Two targets start 2 m apart (two tracks: new ones must be 1.5 m from
// each other), close in to 0.6 m over 2 s, hover there, seen apart, for
// 3 s, then give one detection at their midpoint for 1 s. The default JPDA
// takes that detection as the unresolved pair's and moves both tracks by
// it, so they keep their separation; plain JPDA pulls both onto it.
double SeparationAfterMerging(const v1::TrackerConfig& config, int64_t* unresolved_clusters) {
  auto tracker = MakeTracker(config);
  const Eigen::Vector3d centre(10, 0, 10), side(0, 1, 0);
  int k = 0;
  for (; k < 10; ++k) MustStep(*tracker, k * kScanNs, {At(centre - side), At(centre + side)});
  for (int j = 1; j <= 20; ++j, ++k) {
    const double half = 1.0 - 0.035 * j;  // 0.965 m .. 0.3 m
    MustStep(*tracker, k * kScanNs, {At(centre - half * side), At(centre + half * side)});
  }
  for (; k < 60; ++k) MustStep(*tracker, k * kScanNs, {At(centre - 0.3 * side), At(centre + 0.3 * side)});
  std::vector<TrackEstimate> out;
  for (; k < 70; ++k) out = MustStep(*tracker, k * kScanNs, {At(centre)});
  std::vector<Eigen::Vector3d> confirmed;
  for (const TrackEstimate& e : out) {
    if (e.status == TrackStatus::kConfirmed) confirmed.push_back(e.position);
  }
  EXPECT_EQ(confirmed.size(), 2u);
  EXPECT_EQ(tracker->stats().jpda_unresolved_too_large, 0);
  *unresolved_clusters = tracker->stats().jpda_unresolved_clusters;
  return confirmed.size() == 2 ? (confirmed[0] - confirmed[1]).norm() : 0.0;
}

TEST(TrackerTest, AnUnresolvedPairKeepsItsSeparationThroughAMergedDetection) {
  const v1::TrackerConfig with_pairs;  // JPDA, unresolved_distance 1 m
  v1::TrackerConfig plain;
  plain.mutable_jpda()->set_unresolved_distance(0.0);
  int64_t with_pairs_clusters = 0, plain_clusters = 0;
  const double kept = SeparationAfterMerging(with_pairs, &with_pairs_clusters);
  const double pulled = SeparationAfterMerging(plain, &plain_clusters);
  // Counted: pairs were formed at least through the 10 merged scans.
  EXPECT_GE(with_pairs_clusters, 10);
  EXPECT_EQ(plain_clusters, 0);
  // 0.6 m before the merge: the pair's tracks end 0.42 m apart (the small
  // weight left to "one of them took it" pulls them in a little), plain
  // JPDA's 0.05 m.
  EXPECT_GT(kept, 0.35) << "pulled " << pulled;
  EXPECT_LT(pulled, 0.1) << "kept " << kept;
}

TEST(TrackerTest, ADormantTrackIsResurrectedWithItsId) {
  auto tracker = MakeTracker();
  const Eigen::Vector3d p(10, 0, 10);
  for (int k = 0; k < 5; ++k) MustStep(*tracker, k * kScanNs, {At(p)});
  // A 4 s occlusion (as in the paper's Sc-I), then the target reappears
  // 1 m from where it was lost.
  std::vector<TrackEstimate> out;
  for (int k = 5; k < 45; ++k) out = MustStep(*tracker, k * kScanNs, {});
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].status, TrackStatus::kDormant);
  const Eigen::Vector3d q = p + Eigen::Vector3d(1, 0, 0);
  out = MustStep(*tracker, 45 * kScanNs, {At(q)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  // On probation: tentative until 2 hits of the window
  // (resurrection_confirm_hits) confirm it again.
  EXPECT_EQ(out[0].status, TrackStatus::kTentative);
  EXPECT_EQ(out[0].time_since_update_s, 0.0);
  EXPECT_EQ(out[0].misses, 0);
  EXPECT_EQ(out[0].position, q);
  out = MustStep(*tracker, 46 * kScanNs, {At(q)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 1);
  EXPECT_EQ(out[0].status, TrackStatus::kConfirmed);
  EXPECT_EQ(tracker->stats().resurrections, 1);
  EXPECT_EQ(tracker->stats().tracks_started, 1);
}

TEST(TrackerTest, OneClutterDetectionDoesNotKeepALostTrackAlive) {
  auto tracker = MakeTracker(DormantAfterOneSecond());  // dormant after 1 s, deleted after 10 s
  const Eigen::Vector3d p(10, 0, 10);
  for (int k = 0; k < 5; ++k) MustStep(*tracker, k * kScanNs, {At(p)});  // last hit 0.4 s
  std::vector<TrackEstimate> out;
  // Every 2 s a single clutter return 1 m from where the target was lost.
  for (int k = 5; k <= 104; ++k) {
    const bool clutter = k % 20 == 0;
    out = MustStep(*tracker, k * kScanNs, clutter ? std::vector<Detection>{At(p + Eigen::Vector3d(0, 1, 0))}
                                                  : std::vector<Detection>{});
    // Dormant from 1.4 s (1 s after the last hit); after that, clutter must
    // never make it a confirmed track again.
    for (const TrackEstimate& e : out) {
      if (e.track_id == 1 && k >= 14) {
        EXPECT_NE(e.status, TrackStatus::kConfirmed) << "step " << k;
      }
    }
  }
  EXPECT_GT(tracker->stats().resurrections, 0);
  // Deleted 10 s after its last real hit, as if no clutter had come.
  for (const TrackEstimate& e : out) EXPECT_NE(e.track_id, 1);
}

TEST(TrackerTest, AGapBetweenScansExpiresTracksBeforeAssociation) {
  auto tracker = MakeTracker();
  const Eigen::Vector3d p(10, 0, 10);
  for (int k = 0; k < 5; ++k) MustStep(*tracker, k * kScanNs, {At(p)});
  // 12 s later (past delete_after), a detection 5 m away: the old track is
  // gone rather than dragged there.
  auto out = MustStep(*tracker, 124 * kScanNs, {At(p + Eigen::Vector3d(5, 0, 0))});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].track_id, 2);
  EXPECT_EQ(out[0].status, TrackStatus::kTentative);
  // 3 s later (dormant, not deleted): a detection 20 m away, beyond the 8 m
  // dormant cap, starts a new track and leaves the dormant one in place.
  auto t2 = MakeTracker();
  for (int k = 0; k < 5; ++k) MustStep(*t2, k * kScanNs, {At(p)});
  out = MustStep(*t2, 34 * kScanNs, {At(p + Eigen::Vector3d(20, 0, 0))});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].track_id, 1);
  EXPECT_EQ(out[0].status, TrackStatus::kDormant);
  EXPECT_LT((out[0].position - p).norm(), 0.1);
  EXPECT_EQ(out[1].track_id, 2);
}

TEST(TrackerTest, ADormantTrackIsFrozenAtItsLastHit) {
  // A target at 3 m/s observed for 2 s, then lost: the dormant track stays
  // where it was last seen, not where the velocity would carry it.
  const auto frames = SimulateStraightTarget(Eigen::Vector3d(0, 5, 12), Eigen::Vector3d(3, 0, 0),
                                             0.05, 40, 5);
  auto tracker = MakeTracker(DormantAfterOneSecond());
  for (int k = 0; k < 20; ++k) MustStep(*tracker, frames[k].t_ns, frames[k].detections);
  const Eigen::Vector3d last_seen = frames[19].truth[0].position;
  std::vector<TrackEstimate> out;
  for (int k = 20; k < 40; ++k) out = MustStep(*tracker, frames[k].t_ns, {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].status, TrackStatus::kDormant);
  EXPECT_LT((out[0].position - last_seen).norm(), 0.2);
}

TEST(TrackerTest, ATargetThatFliesOnBehindAnObstacleKeepsItsIdentity) {
  // 2 m/s along x, seen for 2 s, hidden for 5 s (dormant after 3 s),
  // reappearing 10 m on from where it was lost: beyond max_dormant_distance
  // (8 m) from its last position, at the centre its velocity carried on.
  // Without that centre (horizon 0) it is a new track.
  const auto frames = SimulateStraightTarget(Eigen::Vector3d(-8, 5, 12), Eigen::Vector3d(2, 0, 0), 0.05, 90, 7);
  for (const double horizon : {5.0, 0.0}) {
    v1::TrackerConfig config;
    config.mutable_gating()->set_dormant_extrapolation_horizon(horizon);
    auto tracker = MakeTracker(config);
    for (int k = 0; k < 20; ++k) MustStep(*tracker, frames[k].t_ns, frames[k].detections);
    std::vector<TrackEstimate> out;
    for (int k = 20; k < 70; ++k) out = MustStep(*tracker, frames[k].t_ns, {});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].status, TrackStatus::kDormant);
    for (int k = 70; k < 90; ++k) out = MustStep(*tracker, frames[k].t_ns, frames[k].detections);
    if (horizon > 0.0) {
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(out[0].track_id, 1);
      EXPECT_EQ(out[0].status, TrackStatus::kConfirmed);
      EXPECT_EQ(tracker->stats().resurrections, 1);
      EXPECT_EQ(tracker->stats().tracks_started, 1);
    } else {
      ASSERT_EQ(out.size(), 2u);
      EXPECT_EQ(out[0].status, TrackStatus::kDormant);
      EXPECT_EQ(out[1].track_id, 2);
      EXPECT_EQ(tracker->stats().resurrections, 0);
    }
  }
}

TEST(TrackerTest, TimesWhoseDifferencesWouldOverflowAreRejected) {
  auto tracker = MakeTracker();
  MustStep(*tracker, std::numeric_limits<int64_t>::min() + 10, {At(Eigen::Vector3d(10, 0, 10))});
  EXPECT_THAT(tracker->Step(std::numeric_limits<int64_t>::max() - 10, {}),
              StatusIs(StatusCode::kInvalidArgument, "overflow"));
  EXPECT_EQ(tracker->stats().steps, 1);
}

TEST(TrackerTest, ADetectionFarFromADormantTrackStartsANewOne) {
  auto tracker = MakeTracker(DormantAfterOneSecond());
  const Eigen::Vector3d p(10, 0, 10);
  for (int k = 0; k < 5; ++k) MustStep(*tracker, k * kScanNs, {At(p)});
  for (int k = 5; k < 20; ++k) MustStep(*tracker, k * kScanNs, {});
  // 1.5 s dormant: spread 0.75 m; 6 m away is far outside the dormant gate.
  const auto out = MustStep(*tracker, 20 * kScanNs, {At(p + Eigen::Vector3d(0, 6, 0))});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].status, TrackStatus::kDormant);
  EXPECT_EQ(out[1].track_id, 2);
  EXPECT_EQ(out[1].status, TrackStatus::kTentative);
}

TEST(TrackerTest, TwoReturnsOfOneTargetStartOneTrack) {
  auto tracker = MakeTracker();
  const auto out = MustStep(*tracker, 0, {At(Eigen::Vector3d(10, 0, 10)), At(Eigen::Vector3d(10.3, 0, 10))});
  EXPECT_EQ(out.size(), 1u);
}

TEST(TrackerTest, ThousandsOfDetectionsInOneFrameAreHandled) {
  v1::TrackerConfig config;
  config.mutable_management()->set_max_tracks(500);
  auto tracker = MakeTracker(config);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::vector<Detection> d;
  for (int k = 0; k < 5000; ++k) d.push_back(At(Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng))));
  auto out = MustStep(*tracker, 0, d);
  EXPECT_EQ(out.size(), 500u);
  EXPECT_GT(tracker->stats().dropped_by_track_limit, 0);
  out = MustStep(*tracker, kScanNs, d);
  EXPECT_LE(out.size(), 500u);
}

TEST(TrackerTest, DeterministicAndIndependentAcrossThreads) {
  sim::PointSensorModel sensor;
  sensor.clutter_per_frame = 2.0;
  const auto frames = Simulate(sim::SeparatedTargets(6, 8.0, 1.5, 4), sensor, 120, 9);
  for (v1::AssociationMethod method : {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA, v1::ASSOCIATION_JIPDA,
                                       v1::ASSOCIATION_JIPDA_STAR}) {
    v1::TrackerConfig config;
    config.set_association(method);
    auto reference_tracker = MakeTracker(config);
    const auto reference = RunTracker(*reference_tracker, frames);
    std::vector<std::vector<std::vector<TrackEstimate>>> results(4);
    std::vector<std::thread> threads;
    for (auto& result : results) {
      threads.emplace_back([&config, &frames, &result] {
        auto t = Tracker::Create(config);
        if (t.ok()) result = RunTracker(**t, frames);
      });
    }
    for (auto& t : threads) t.join();
    for (const auto& result : results) {
      ASSERT_EQ(result.size(), reference.size());
      for (size_t k = 0; k < reference.size(); ++k) {
        ASSERT_EQ(result[k].size(), reference[k].size());
        for (size_t i = 0; i < reference[k].size(); ++i) {
          EXPECT_EQ(result[k][i].track_id, reference[k][i].track_id);
          EXPECT_EQ(result[k][i].position, reference[k][i].position);  // bit for bit
          EXPECT_EQ(result[k][i].covariance, reference[k][i].covariance);
        }
      }
    }
  }
}

v1::TrackerConfig Jipda() {
  v1::TrackerConfig config;
  config.set_association(v1::ASSOCIATION_JIPDA_STAR);
  return config;
}

TEST(TrackerTest, JipdaConfirmsByExistenceAndFollowsOneTarget) {
  const auto frames = SimulateStraightTarget(Eigen::Vector3d(10, 5, 12), Eigen::Vector3d(2, 0, 0), 0.1, 50, 1);
  auto tracker = MakeTracker(Jipda());
  const auto steps = RunTracker(*tracker, frames);
  ASSERT_EQ(steps[0].size(), 1u);
  EXPECT_EQ(steps[0][0].status, TrackStatus::kTentative);  // existence 0.01
  int confirmed_at = -1;
  for (size_t k = 0; k < steps.size() && confirmed_at < 0; ++k) {
    if (steps[k].size() == 1 && steps[k][0].status == TrackStatus::kConfirmed) confirmed_at = static_cast<int>(k);
  }
  // Two hits of likelihood ratio ~1e3 take the odds from 0.01 past 19.
  EXPECT_GE(confirmed_at, 1);
  EXPECT_LE(confirmed_at, 3);
  EXPECT_EQ(steps.back().size(), 1u);
  EXPECT_EQ(steps.back()[0].track_id, 1);
  EXPECT_LT((steps.back()[0].position - frames.back().truth[0].position).norm(), 0.3);
}

// P_D 0.5, no clutter; the target is then unseen for 5 s and seen again:
// the track goes dormant (existence) and is resurrected with its id.
TEST(TrackerTest, JipdaKeepsTheIdentityOfATargetUnseenForFiveSeconds) {
  sim::PointTarget target;
  target.segments.position = Eigen::Vector3d(10, 5, 12);
  target.segments.velocity = Eigen::Vector3d(1, 0, 0);
  sim::PointSensorModel sensor;
  sensor.detection_probability = 0.5;
  sensor.noise_sigma_m = 0.1;
  std::vector<sim::PointFrame> frames = Simulate({target}, sensor, 250, 4);
  for (size_t k = 100; k < 150; ++k) frames[k].detections.clear();  // 10 s to 15 s
  auto tracker = MakeTracker(Jipda());
  const auto steps = RunTracker(*tracker, frames);
  std::set<int64_t> confirmed_ids;
  for (const auto& step : steps) {
    for (const TrackEstimate& e : step) {
      if (e.status == TrackStatus::kConfirmed) confirmed_ids.insert(e.track_id);
    }
  }
  EXPECT_EQ(confirmed_ids.size(), 1u);
  bool dormant_in_gap = false;
  for (const TrackEstimate& e : steps[140]) dormant_in_gap |= e.status == TrackStatus::kDormant;
  EXPECT_TRUE(dormant_in_gap);
  ASSERT_FALSE(steps.back().empty());
  EXPECT_EQ(steps.back()[0].status, TrackStatus::kConfirmed);
  EXPECT_GE(tracker->stats().resurrections, 1);
}

// A target hovering 14.4 m away is detected with P_D 0.5; the prior there
// (the 10-15 m bin) is 0.73: the confirmed track teaches the bin its rate.
TEST(TrackerTest, JipdaLearnsTheDetectionProbabilityAtTheTargetsRange) {
  sim::PointTarget target;
  target.segments.position = Eigen::Vector3d(10, 5, 9);  // 14.4 m
  sim::PointSensorModel sensor;
  sensor.detection_probability = 0.5;
  sensor.noise_sigma_m = 0.1;
  auto tracker = MakeTracker(Jipda());
  EXPECT_GT(tracker->detection_probability().At(14.4), 0.7);
  (void)RunTracker(*tracker, Simulate({target}, sensor, 1500, 6));
  EXPECT_NEAR(tracker->detection_probability().At(14.4), 0.5, 0.05);
}

// Runs `method` on a seeded two-target crossing; returns the MOT metrics of
// its confirmed tracks.
eval::MotMetrics CrossingRun(v1::AssociationMethod method, uint64_t seed) {
  sim::PointSensorModel sensor;
  sensor.detection_probability = 0.7;  // 1.4 detections per scan on average
  sensor.noise_sigma_m = 0.15;
  const auto frames = Simulate(sim::CrossingPair(6.0, 8.0, 1.0), sensor, 320, seed);
  v1::TrackerConfig config;
  config.set_association(method);
  config.mutable_jpda()->set_detection_probability(0.7);
  auto tracker = MakeTracker(config);
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  for (const sim::PointFrame& f : frames) {
    for (const TrackEstimate& e : MustStep(*tracker, f.t_ns, f.detections)) tracks.push_back(e);
    truth.insert(truth.end(), f.truth.begin(), f.truth.end());
  }
  absl::StatusOr<eval::MotMetrics> m = eval::EvaluateMot(truth, tracks);
  EXPECT_THAT(m, IsOk());
  return m.ok() ? *m : eval::MotMetrics{};
}

TEST(TrackerTest, JpdaSwitchesIdentitiesLessThanHungarianAtCrossings) {
  int64_t hungarian = 0, jpda = 0;
  double hungarian_mota = 0.0, jpda_mota = 0.0;
  constexpr int kRuns = 50;
  for (uint64_t seed = 1; seed <= kRuns; ++seed) {
    const eval::MotMetrics h = CrossingRun(v1::ASSOCIATION_HUNGARIAN, seed);
    const eval::MotMetrics j = CrossingRun(v1::ASSOCIATION_JPDA, seed);
    hungarian += h.id_switches;
    jpda += j.id_switches;
    hungarian_mota += h.mota / kRuns;
    jpda_mota += j.mota / kRuns;
  }
  std::cout << "crossing, 50 runs x 32 s (8 crossings each): identity switches Hungarian "
            << hungarian << ", JPDA " << jpda << "; mean MOTA Hungarian " << hungarian_mota
            << ", JPDA " << jpda_mota << "\n";
  ::testing::Test::RecordProperty("idsw_hungarian", static_cast<int>(hungarian));
  ::testing::Test::RecordProperty("idsw_jpda", static_cast<int>(jpda));
  EXPECT_LT(jpda, hungarian);
}

}  // namespace
}  // namespace uavtrack::track
