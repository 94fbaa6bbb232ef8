// Hand-worked MOT cases: each test derives its expected numbers in a comment
// from the definitions in lib/eval/mot_metrics.h, so a failure says which
// rule the code breaks. Threshold 2 m unless a test says otherwise.
#include "lib/eval/mot_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::eval {
namespace {

using testing_util::StatusIs;

TargetTruth T(int64_t t_ns, int64_t id, double x, double y = 0, bool visible = true) {
  TargetTruth r;
  r.t_ns = t_ns;
  r.target_id = id;
  r.position = Eigen::Vector3d(x, y, 10);
  r.visible = visible;
  return r;
}

TrackEstimate H(int64_t t_ns, int64_t id, double x, double y = 0, TrackStatus status = TrackStatus::kConfirmed) {
  TrackEstimate r;
  r.t_ns = t_ns;
  r.track_id = id;
  r.position = Eigen::Vector3d(x, y, 10);
  r.status = status;
  return r;
}

MotMetrics Evaluate(const std::vector<TargetTruth>& truth, const std::vector<TrackEstimate>& tracks,
                    const MotOptions& options = {}) {
  absl::StatusOr<MotMetrics> m = EvaluateMot(truth, tracks, options);
  EXPECT_TRUE(m.ok()) << m.status();
  return m.ok() ? *m : MotMetrics{};
}

// The CLEAR MOT counts in one line, so that each test states them all.
struct Clear {
  int64_t frames, gt, matches, fp, fn, idsw, frag;
};

void ExpectClear(const MotMetrics& m, const Clear& e) {
  EXPECT_EQ(m.frames, e.frames);
  EXPECT_EQ(m.gt, e.gt);
  EXPECT_EQ(m.matches, e.matches);
  EXPECT_EQ(m.false_positives, e.fp);
  EXPECT_EQ(m.misses, e.fn);
  EXPECT_EQ(m.id_switches, e.idsw);
  EXPECT_EQ(m.fragmentations, e.frag);
}

void ExpectIdentity(const MotMetrics& m, int64_t idtp, int64_t idfp, int64_t idfn, double idf1) {
  EXPECT_EQ(m.idtp, idtp);
  EXPECT_EQ(m.idfp, idfp);
  EXPECT_EQ(m.idfn, idfn);
  EXPECT_NEAR(m.idf1, idf1, 1e-12);
}

constexpr double kEps = 1e-12;

TEST(MotMetricsTest, CleanMatch) {
  // One target, one track 0.3 m beside it in y and 0.4 m in x: 0.5 m away
  // in each of 4 frames. Every frame a match: GT 4, matches 4, no FP/FN/IDSW,
  // MOTA = 1 - 0/4 = 1, MOTP = RMSE = 0.5. Matched 4/4: mostly tracked.
  // IDTP 4 (the one pair, 4 frames), IDFP = 4 - 4 = 0, IDFN 0, IDF1 1.
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  for (int t = 1; t <= 4; ++t) {
    truth.push_back(T(t, 1, t, 0));
    tracks.push_back(H(t, 7, t + 0.4, 0.3));
  }
  const MotMetrics m = Evaluate(truth, tracks);
  ExpectClear(m, {4, 4, 4, 0, 0, 0, 0});
  EXPECT_NEAR(m.mota, 1.0, kEps);
  EXPECT_NEAR(m.motp_m, 0.5, kEps);
  EXPECT_NEAR(m.rmse_m, 0.5, kEps);
  EXPECT_EQ(m.targets, 1);
  EXPECT_EQ(m.mostly_tracked, 1);
  EXPECT_EQ(m.partly_tracked, 0);
  EXPECT_EQ(m.mostly_lost, 0);
  ExpectIdentity(m, 4, 0, 0, 1.0);
}

TEST(MotMetricsTest, MotpIsTheMeanDistanceAndRmseTheRootMeanSquare) {
  // Distances 0.1 and 0.7: MOTP = (0.1 + 0.7) / 2 = 0.4;
  // RMSE = sqrt((0.01 + 0.49) / 2) = sqrt(0.25) = 0.5.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(2, 1, 0)}, {H(1, 3, 0.1), H(2, 3, -0.7)});
  EXPECT_EQ(m.matches, 2);
  EXPECT_NEAR(m.motp_m, 0.4, kEps);
  EXPECT_NEAR(m.rmse_m, 0.5, kEps);
}

TEST(MotMetricsTest, MissIsAFalseNegative) {
  // Target in frames 1-4, track only in frames 1-2. Frames 3 and 4 have a
  // target and no track: FN 2, matches 2, FP 0. MOTA = 1 - 2/4 = 0.5.
  // No match after the gap, so no fragmentation. Matched 2/4 = 50 %: partly
  // tracked. IDTP 2, IDFN = 4 - 2 = 2, IDFP = 2 - 2 = 0,
  // IDF1 = 2*2 / (2*2 + 0 + 2) = 2/3.
  const MotMetrics m =
      Evaluate({T(1, 1, 0), T(2, 1, 0), T(3, 1, 0), T(4, 1, 0)}, {H(1, 5, 0), H(2, 5, 0)});
  ExpectClear(m, {4, 4, 2, 0, 2, 0, 0});
  EXPECT_NEAR(m.mota, 0.5, kEps);
  EXPECT_EQ(m.partly_tracked, 1);
  ExpectIdentity(m, 2, 0, 2, 2.0 / 3.0);
}

TEST(MotMetricsTest, FalseTrackIsAFalsePositive) {
  // Target 1 at x = 0 in frames 1-2, matched by track 1. Track 2 at x = 10
  // (10 m from the target) in frames 1-3, frame 3 having no truth at all:
  // it is a frame (the tracks' times count) with one FP. FP 3, GT 2,
  // MOTA = 1 - 3/2 = -0.5 (MOTA is not bounded below). IDTP 2 (target 1 ->
  // track 1), IDFP = 5 track rows - 2 = 3, IDFN 0, IDF1 = 4 / (4 + 3) = 4/7.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(2, 1, 0)},
                                {H(1, 1, 0), H(1, 2, 10), H(2, 1, 0), H(2, 2, 10), H(3, 2, 10)});
  ExpectClear(m, {3, 2, 2, 3, 0, 0, 0});
  EXPECT_NEAR(m.mota, -0.5, kEps);
  EXPECT_EQ(m.mostly_tracked, 1);
  ExpectIdentity(m, 2, 3, 0, 4.0 / 7.0);
}

TEST(MotMetricsTest, IdentitySwapAtACrossing) {
  // Targets 1 and 2 fly towards each other along x and cross between frames
  // 2 and 3: target 1 at -4.5, -1.5, 1.5, 4.5, 7.5, target 2 mirrored. The
  // targets are always >= 3 m apart, so a track is within 2 m of at most one.
  // Track 11 follows target 1 in frames 1-2 and then turns back with target
  // 2; track 12 does the opposite: the tracks exchange identities.
  //
  // Frames 1-2: 1-11, 2-12. Frame 3: the kept pairs are 3 m apart, beyond the
  // threshold, so the assignment pairs 1-12 and 2-11: each target's track
  // differs from its last, IDSW 2. Frames 4-5: kept, no switch.
  // GT 10, matches 10, IDSW 2: MOTA = 1 - 2/10 = 0.8; MOTP 0.
  // Overlaps: (1,11) 2, (2,12) 2, (1,12) 3, (2,11) 3. The best one-to-one
  // mapping is {1-12, 2-11}: IDTP 6, IDFN = 10 - 6 = 4, IDFP = 10 - 6 = 4,
  // IDF1 = 12 / (12 + 4 + 4) = 0.6.
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  for (int t = 1; t <= 5; ++t) {
    const double x = -4.5 + 3.0 * (t - 1);
    truth.push_back(T(t, 1, x));
    truth.push_back(T(t, 2, -x));
    tracks.push_back(H(t, 11, t <= 2 ? x : -x));
    tracks.push_back(H(t, 12, t <= 2 ? -x : x));
  }
  const MotMetrics m = Evaluate(truth, tracks);
  ExpectClear(m, {5, 10, 10, 0, 0, 2, 0});
  EXPECT_NEAR(m.mota, 0.8, kEps);
  EXPECT_NEAR(m.motp_m, 0.0, kEps);
  EXPECT_EQ(m.targets, 2);
  EXPECT_EQ(m.mostly_tracked, 2);
  ExpectIdentity(m, 6, 4, 4, 0.6);

  // The frames' matches, as EvaluateMot hands them out: 1-11 and 2-12
  // until the crossing, 1-12 and 2-11 after it.
  std::vector<MotCorrespondence> pairs;
  ASSERT_TRUE(EvaluateMot(truth, tracks, {}, &pairs).ok());
  ASSERT_EQ(pairs.size(), 10u);
  for (int t = 1; t <= 5; ++t) {
    const MotCorrespondence& first = pairs[2 * (t - 1)];
    const MotCorrespondence& second = pairs[2 * (t - 1) + 1];
    EXPECT_EQ(first.t_ns, t);
    EXPECT_EQ(first.target_id, 1);
    EXPECT_EQ(first.track_id, t <= 2 ? 11 : 12) << "frame " << t;
    EXPECT_EQ(second.t_ns, t);
    EXPECT_EQ(second.target_id, 2);
    EXPECT_EQ(second.track_id, t <= 2 ? 12 : 11) << "frame " << t;
  }

  // The input's order does not matter.
  std::mt19937 rng(7);
  for (int k = 0; k < 5; ++k) {
    std::shuffle(truth.begin(), truth.end(), rng);
    std::shuffle(tracks.begin(), tracks.end(), rng);
    const MotMetrics s = Evaluate(truth, tracks);
    ExpectClear(s, {5, 10, 10, 0, 0, 2, 0});
    ExpectIdentity(s, 6, 4, 4, 0.6);
  }
}

TEST(MotMetricsTest, TrackThatLeavesAndComesBackIsAFragmentation) {
  // Target 1 at x = 0 in frames 1-6; track 5 there in frames 1-2 and 5-6.
  // Frames 3-4: FN 2, a run of unmatched frames between matched ones:
  // fragmentation 1. The same track resumes: no IDSW. MOTA = 1 - 2/6 = 2/3.
  // Matched 4/6 = 67 %: partly tracked. IDTP 4, IDFN 2, IDFP 0,
  // IDF1 = 8 / (8 + 0 + 2) = 0.8.
  std::vector<TargetTruth> truth;
  for (int t = 1; t <= 6; ++t) truth.push_back(T(t, 1, 0));
  const MotMetrics m = Evaluate(truth, {H(1, 5, 0), H(2, 5, 0), H(5, 5, 0), H(6, 5, 0)});
  ExpectClear(m, {6, 6, 4, 0, 2, 0, 1});
  EXPECT_NEAR(m.mota, 2.0 / 3.0, kEps);
  EXPECT_EQ(m.partly_tracked, 1);
  ExpectIdentity(m, 4, 0, 2, 0.8);
}

TEST(MotMetricsTest, TrackThatComesBackWithANewIdIsAnIdentitySwitch) {
  // As above, but frames 5-6 are track 9. Target 1 was last matched to track
  // 5 in frame 2, two frames before: the switch is against the last match in
  // any earlier frame, not only the previous frame. IDSW 1, fragmentation 1.
  // MOTA = 1 - (2 FN + 0 FP + 1 IDSW) / 6 = 0.5.
  // Overlaps (1,5) 2 and (1,9) 2: IDTP 2, IDFN = 6 - 2 = 4,
  // IDFP = 4 - 2 = 2, IDF1 = 4 / (4 + 2 + 4) = 0.4.
  std::vector<TargetTruth> truth;
  for (int t = 1; t <= 6; ++t) truth.push_back(T(t, 1, 0));
  const MotMetrics m = Evaluate(truth, {H(1, 5, 0), H(2, 5, 0), H(5, 9, 0), H(6, 9, 0)});
  ExpectClear(m, {6, 6, 4, 0, 2, 1, 1});
  EXPECT_NEAR(m.mota, 0.5, kEps);
  ExpectIdentity(m, 2, 2, 4, 0.4);
}

TEST(MotMetricsTest, FragmentationsCountOnlyClosedRunsOfTheTargetsOwnFrames) {
  // Target 1 in frames 1-8 except frame 4, when it is absent from the truth
  // (the frame exists through target 2, matched by track 20 throughout).
  // Target 1, track 5: frame 1 matched, 2 not (track away), 3 matched,
  // [4 absent], 5 matched, 6-8 not.
  // Run {2}: matched before and after: 1 fragmentation. Frame 4 is not one
  // of the target's frames, so 3 -> 5 is not a break. Run {6, 7, 8} has no
  // match after it: not a fragmentation. Total 1.
  // Target 1: 7 frames, 3 matched (43 %): partly tracked. Target 2: 8/8, MT.
  // GT 15, matches 11, FN 4 (target 1 in 2, 6, 7, 8), FP 4 (track 5 at 50 m
  // in those frames), IDSW 0: MOTA = 1 - 8/15.
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  for (int t = 1; t <= 8; ++t) {
    truth.push_back(T(t, 2, 100));
    tracks.push_back(H(t, 20, 100));
    if (t == 4) continue;
    truth.push_back(T(t, 1, 0));
    const bool near = t == 1 || t == 3 || t == 5;
    tracks.push_back(H(t, 5, near ? 0.0 : 50.0));
  }
  const MotMetrics m = Evaluate(truth, tracks);
  ExpectClear(m, {8, 15, 11, 4, 4, 0, 1});
  EXPECT_NEAR(m.mota, 1.0 - 8.0 / 15.0, kEps);
  EXPECT_EQ(m.mostly_tracked, 1);
  EXPECT_EQ(m.partly_tracked, 1);
}

TEST(MotMetricsTest, KeepsThePreviousCorrespondenceWhileWithinThreshold) {
  // Frame 1: target 1 at 0, only track 1 at 1.5 m: matched (1.5).
  // Frame 2: track 2 appears 0.1 m from the target, track 1 still 1.5 m away.
  // The pair 1-1 is within 2 m, so it is kept although track 2 is closer:
  // no IDSW, track 2 is an FP. (A nearest-track assignment would switch.)
  // Frame 3: track 1 moves to 2.5 m, beyond the threshold: the pair breaks,
  // the target is matched to track 2 (0.1 m): IDSW 1, track 1 an FP.
  // GT 3, matches 3, FP 2, FN 0, IDSW 1: MOTA = 1 - 3/3 = 0.
  // MOTP = (1.5 + 1.5 + 0.1) / 3; RMSE = sqrt((2.25 + 2.25 + 0.01) / 3).
  // Overlaps (1,1) 2 (frames 1-2), (1,2) 2 (frames 2-3): IDTP 2,
  // IDFN = 3 - 2 = 1, IDFP = 5 track rows - 2 = 3, IDF1 = 4 / (4 + 3 + 1) = 0.5.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(2, 1, 0), T(3, 1, 0)},
                                {H(1, 1, 1.5), H(2, 1, 1.5), H(2, 2, 0.1), H(3, 1, 2.5), H(3, 2, 0.1)});
  ExpectClear(m, {3, 3, 3, 2, 0, 1, 0});
  EXPECT_NEAR(m.mota, 0.0, kEps);
  EXPECT_NEAR(m.motp_m, 3.1 / 3.0, kEps);
  EXPECT_NEAR(m.rmse_m, std::sqrt(4.51 / 3.0), kEps);
  ExpectIdentity(m, 2, 3, 1, 0.5);
}

TEST(MotMetricsTest, NewPairsMaximiseMatchesThenMinimiseDistance) {
  // Targets 1 at 0 and 2 at 1.8; tracks 7 at 0.9 and 8 at -1.0.
  // Greedy nearest would pair 1-7 (0.9) and leave target 2 (0.9 from 7, 2.8
  // from 8) unmatched. The assignment takes the most pairs first: 1-8 (1.0)
  // and 2-7 (0.9): matches 2, FP 0, FN 0, MOTP = 0.95.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(1, 2, 1.8)}, {H(1, 7, 0.9), H(1, 8, -1.0)});
  ExpectClear(m, {1, 2, 2, 0, 0, 0, 0});
  EXPECT_NEAR(m.motp_m, 0.95, kEps);
}

TEST(MotMetricsTest, ThresholdIsInclusive) {
  // Exactly 2 m apart with threshold 2: a match (distance <= threshold).
  const MotMetrics at = Evaluate({T(1, 1, 0)}, {H(1, 4, 2.0)});
  ExpectClear(at, {1, 1, 1, 0, 0, 0, 0});
  EXPECT_NEAR(at.motp_m, 2.0, kEps);
  // Just beyond: a miss and a false positive, MOTA = 1 - 2/1 = -1, and no
  // identity overlap either: IDTP 0, IDF1 0.
  const MotMetrics beyond = Evaluate({T(1, 1, 0)}, {H(1, 4, 2.000001)});
  ExpectClear(beyond, {1, 1, 0, 1, 1, 0, 0});
  EXPECT_NEAR(beyond.mota, -1.0, kEps);
  ExpectIdentity(beyond, 0, 1, 1, 0.0);
  // The same pair with a threshold just below 2 m: no match.
  MotOptions tight;
  tight.threshold_m = 1.999999;
  EXPECT_EQ(Evaluate({T(1, 1, 0)}, {H(1, 4, 2.0)}, tight).matches, 0);
  // A kept correspondence is held to the same boundary: 1.0, then 2.0 (kept),
  // then 2.000001 (broken, the track is an FP).
  const MotMetrics kept =
      Evaluate({T(1, 1, 0), T(2, 1, 0), T(3, 1, 0)}, {H(1, 4, 1.0), H(2, 4, 2.0), H(3, 4, 2.000001)});
  ExpectClear(kept, {3, 3, 2, 1, 1, 0, 0});
}

TEST(MotMetricsTest, MostlyTrackedPartlyTrackedMostlyLost) {
  // Five targets over 10 frames, target i matched by its own track in the
  // first k_i frames and then lost: k = 8, 7, 3, 2, 0.
  //   8/10 = 80 %  -> mostly tracked (>= 80 %)
  //   7/10, 3/10, 2/10 = 20 % -> partly tracked (py-motmetrics: ML < 20 %)
  //   0/10 -> mostly lost
  // GT 50, matches 20, FN 30, FP 0, no fragmentation (no match after a
  // loss): MOTA = 1 - 30/50 = 0.4. IDTP 20, IDFN 30, IDFP 0,
  // IDF1 = 40 / (40 + 30) = 4/7.
  const int matched[] = {8, 7, 3, 2, 0};
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  for (int t = 0; t < 10; ++t) {
    for (int i = 0; i < 5; ++i) {
      truth.push_back(T(t, i + 1, 100.0 * i));
      if (t < matched[i]) tracks.push_back(H(t, 10 + i, 100.0 * i));
    }
  }
  const MotMetrics m = Evaluate(truth, tracks);
  ExpectClear(m, {10, 50, 20, 0, 30, 0, 0});
  EXPECT_NEAR(m.mota, 0.4, kEps);
  EXPECT_EQ(m.targets, 5);
  EXPECT_EQ(m.mostly_tracked, 1);
  EXPECT_EQ(m.partly_tracked, 3);
  EXPECT_EQ(m.mostly_lost, 1);
  ExpectIdentity(m, 20, 0, 30, 4.0 / 7.0);
}

TEST(MotMetricsTest, AMissedTargetIsMatchedAfreshAndSwitchesToTheNearerTrack) {
  // One target at x = 0 in frames 1-3; track A (id 1) and track B (id 2).
  // Frame 1: A at 1.5 m, the only track: matched, M(1) = {target-A}.
  // Frame 2: A at 3.0 m, beyond the 2 m threshold: the pair is not valid,
  //   the target is missed (FN 1) and A is a false positive (FP 1); M(2) is
  //   empty.
  // Frame 3: A at 1.5 m, B at 0.5 m. Nothing is carried over from M(2), so
  //   the target is matched afresh, to the nearer B (0.5 < 1.5); A is an FP.
  //   The target's last track ever was A: an identity switch.
  // GT 3, matches 2, FN 1, FP 2, IDSW 1: MOTA = 1 - (1 + 2 + 1)/3 = -1/3.
  // (Keeping the target's last pair A across the miss would give IDSW 0 and
  // MOTA 1 - 3/3 = 0.) The miss between two matches is a fragmentation.
  // MOTP = (1.5 + 0.5) / 2 = 1. Overlaps (target, A) 2 (frames 1, 3),
  // (target, B) 1: IDTP 2, IDFN = 3 - 2 = 1, IDFP = 4 rows - 2 = 2,
  // IDF1 = 4 / (4 + 2 + 1) = 4/7.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(2, 1, 0), T(3, 1, 0)},
                                {H(1, 1, 1.5), H(2, 1, 3.0), H(3, 1, 1.5), H(3, 2, 0.5)});
  ExpectClear(m, {3, 3, 2, 2, 1, 1, 1});
  EXPECT_NEAR(m.mota, -1.0 / 3.0, kEps);
  EXPECT_NEAR(m.motp_m, 1.0, kEps);
  ExpectIdentity(m, 2, 2, 1, 4.0 / 7.0);
}

TEST(MotMetricsTest, ACorrespondenceDoesNotSurviveAFrameWithoutItsTrack) {
  // As above, but track A is absent in frame 2 (and B at 0.1 m in frame 3):
  // frame 2 is a miss with no false positive, M(2) is empty, and frame 3
  // matches afresh, to B: IDSW 1, A an FP. GT 3, matches 2, FN 1, FP 1,
  // IDSW 1: MOTA = 1 - 3/3 = 0; one fragmentation.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(2, 1, 0), T(3, 1, 0)}, {H(1, 1, 1.5), H(3, 1, 1.5), H(3, 2, 0.1)});
  ExpectClear(m, {3, 3, 2, 1, 1, 1, 1});
  EXPECT_NEAR(m.mota, 0.0, kEps);
}

TEST(MotMetricsTest, ACorrespondenceIsNotCarriedAcrossAFrameWithoutTheTarget) {
  // Target 1 at 0 is matched to track 1 (1.5 m) in frame 1, absent from
  // frame 2 (the frame exists through target 2 and track 20 at 100 m), and
  // back in frame 3 with track 1 at 1.5 m and track 2 at 0.2 m. M(2) holds
  // only 2-20, so target 1 is matched afresh, to track 2: IDSW 1, track 1 an
  // FP. GT 5, matches 5, FP 1, FN 0: MOTA = 1 - 2/5 = 0.6. No fragmentation:
  // frame 2 is not one of target 1's frames.
  const MotMetrics m = Evaluate({T(1, 1, 0), T(1, 2, 100), T(2, 2, 100), T(3, 1, 0), T(3, 2, 100)},
                                {H(1, 1, 1.5), H(1, 20, 100), H(2, 20, 100), H(3, 1, 1.5), H(3, 2, 0.2), H(3, 20, 100)});
  ExpectClear(m, {3, 5, 5, 1, 0, 1, 0});
  EXPECT_NEAR(m.mota, 0.6, kEps);
}

// CLEAR MOT straight from the definition, by brute force and independent of
// lib/assign: per frame, the valid pairs of M(t-1) are kept; then every
// matching of the free targets and free tracks within the threshold is
// tried, and one with the most pairs and, among those, the least total
// distance is taken. A switch is a match to a track other than the target's
// last one ever.
struct ReferenceClear {
  int64_t matches = 0, fp = 0, fn = 0, idsw = 0;
  double distance_sum = 0.0;
  std::vector<MotCorrespondence> pairs;  // by frame, then target id
};

struct Point {
  int64_t id;
  double x, y;
};

double Distance(const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Tries every matching of the free targets to the unused tracks within the
// threshold and keeps one with the most pairs, then the least distance.
struct BruteForceMatching {
  const std::vector<Point>& targets;
  const std::vector<Point>& tracks;
  const std::vector<int>& free_targets;
  double threshold;
  std::vector<bool> used;  // tracks taken
  std::vector<int> current, best;  // per target: its track's index, or -1
  int best_pairs = -1;
  double best_distance = 0.0;

  void Search(size_t k, int pairs, double distance) {
    if (k == free_targets.size()) {
      if (pairs > best_pairs || (pairs == best_pairs && distance < best_distance)) {
        best_pairs = pairs;
        best_distance = distance;
        best = current;
      }
      return;
    }
    const int i = free_targets[k];
    Search(k + 1, pairs, distance);  // target i left unmatched
    for (size_t j = 0; j < tracks.size(); ++j) {
      const double d = Distance(targets[i], tracks[j]);
      if (used[j] || d > threshold) continue;
      used[j] = true;
      current[i] = static_cast<int>(j);
      Search(k + 1, pairs + 1, distance + d);
      current[i] = -1;
      used[j] = false;
    }
  }
};

ReferenceClear ReferenceClearMot(const std::vector<std::vector<Point>>& truth_frames,
                                 const std::vector<std::vector<Point>>& track_frames, double threshold) {
  ReferenceClear r;
  std::map<int64_t, int64_t> previous, last_ever;
  for (size_t t = 0; t < truth_frames.size(); ++t) {
    const std::vector<Point>& targets = truth_frames[t];
    const std::vector<Point>& tracks = track_frames[t];
    std::vector<int> track_of(targets.size(), -1);
    std::vector<bool> used(tracks.size(), false);
    std::vector<int> free_targets;
    for (size_t i = 0; i < targets.size(); ++i) {
      const auto kept = previous.find(targets[i].id);
      for (size_t j = 0; kept != previous.end() && j < tracks.size(); ++j) {
        if (tracks[j].id == kept->second && Distance(targets[i], tracks[j]) <= threshold) {
          track_of[i] = static_cast<int>(j);
          used[j] = true;
        }
      }
      if (track_of[i] < 0) free_targets.push_back(static_cast<int>(i));
    }
    BruteForceMatching matching{targets, tracks, free_targets, threshold, used, track_of, track_of};
    matching.Search(0, 0, 0.0);
    const std::vector<int>& best = matching.best;
    previous.clear();
    r.fp += static_cast<int64_t>(tracks.size());  // every track, less those matched below
    for (size_t i = 0; i < targets.size(); ++i) {
      if (best[i] < 0) {
        ++r.fn;
        continue;
      }
      const Point& track = tracks[best[i]];
      ++r.matches;
      --r.fp;
      r.distance_sum += Distance(targets[i], track);
      r.pairs.push_back({static_cast<int64_t>(t), targets[i].id, track.id});
      const auto last = last_ever.find(targets[i].id);
      if (last != last_ever.end() && last->second != track.id) ++r.idsw;
      last_ever[targets[i].id] = track.id;
      previous[targets[i].id] = track.id;
    }
  }
  return r;
}

TEST(MotMetricsTest, RandomSequencesAgreeWithABruteForceReference) {
  // 300 sequences of 12 frames: up to 3 targets and 4 tracks per frame, each
  // present with probability 0.8, scattered over 5 m x 5 m so that pairs
  // compete, tracks break off and return, and ids change hands. Positions
  // are continuous, so equal-distance ties do not occur.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coordinate(0.0, 5.0);
  std::bernoulli_distribution present(0.8);
  for (int sequence = 0; sequence < 300; ++sequence) {
    std::vector<TargetTruth> truth;
    std::vector<TrackEstimate> tracks;
    std::vector<std::vector<Point>> truth_frames(12), track_frames(12);
    for (int t = 0; t < 12; ++t) {
      for (int64_t id = 1; id <= 3; ++id) {
        if (!present(rng)) continue;
        truth_frames[t].push_back({id, coordinate(rng), coordinate(rng)});
        truth.push_back(T(t, id, truth_frames[t].back().x, truth_frames[t].back().y));
      }
      for (int64_t id = 11; id <= 14; ++id) {
        if (!present(rng)) continue;
        track_frames[t].push_back({id, coordinate(rng), coordinate(rng)});
        tracks.push_back(H(t, id, track_frames[t].back().x, track_frames[t].back().y));
      }
    }
    const ReferenceClear want = ReferenceClearMot(truth_frames, track_frames, 2.0);
    std::vector<MotCorrespondence> pairs;
    const absl::StatusOr<MotMetrics> evaluated = EvaluateMot(truth, tracks, {}, &pairs);
    ASSERT_TRUE(evaluated.ok()) << evaluated.status();
    const MotMetrics& got = *evaluated;
    ASSERT_EQ(pairs.size(), want.pairs.size()) << "sequence " << sequence;
    for (size_t k = 0; k < pairs.size(); ++k) {
      EXPECT_EQ(pairs[k].t_ns, want.pairs[k].t_ns) << "sequence " << sequence << " pair " << k;
      EXPECT_EQ(pairs[k].target_id, want.pairs[k].target_id) << "sequence " << sequence << " pair " << k;
      EXPECT_EQ(pairs[k].track_id, want.pairs[k].track_id) << "sequence " << sequence << " pair " << k;
    }
    EXPECT_EQ(got.matches, want.matches) << "sequence " << sequence;
    EXPECT_EQ(got.false_positives, want.fp) << "sequence " << sequence;
    EXPECT_EQ(got.misses, want.fn) << "sequence " << sequence;
    EXPECT_EQ(got.id_switches, want.idsw) << "sequence " << sequence;
    if (want.matches > 0) {
      EXPECT_NEAR(got.motp_m, want.distance_sum / static_cast<double>(want.matches), 1e-12) << "sequence " << sequence;
    }
  }
}

TEST(MotMetricsTest, TrackStatusFiltering) {
  // Target 1 at 0 in frames 1-3; track 1 on it, tentative in frame 1,
  // confirmed in 2, dormant in 3. Track 2 (tentative, 50 m away) in frame 1
  // and track 3 (tentative) alone at time 4.
  const std::vector<TargetTruth> truth = {T(1, 1, 0), T(2, 1, 0), T(3, 1, 0)};
  const std::vector<TrackEstimate> tracks = {
      H(1, 1, 0, 0, TrackStatus::kTentative), H(1, 2, 50, 0, TrackStatus::kTentative),
      H(2, 1, 0, 0, TrackStatus::kConfirmed), H(3, 1, 0, 0, TrackStatus::kDormant),
      H(4, 3, 50, 0, TrackStatus::kTentative)};
  // Default, confirmed only: frame 2 matched, frames 1 and 3 missed; the
  // tentative tracks are not FPs and time 4 is not a frame. Frames 3, GT 3,
  // matches 1, FN 2, FP 0. IDTP 1, IDFP = 1 row - 1 = 0, IDFN 2.
  MotOptions options;
  MotMetrics m = Evaluate(truth, tracks, options);
  ExpectClear(m, {3, 3, 1, 0, 2, 0, 0});
  ExpectIdentity(m, 1, 0, 2, 2.0 / 4.0);
  // With tentative: frames 1-2 matched, frame 3 missed, tracks 2 and 3 FPs,
  // time 4 a frame. Frames 4, matches 2, FN 1, FP 2. IDTP 2, IDFP = 4 - 2.
  options.count_tentative = true;
  m = Evaluate(truth, tracks, options);
  ExpectClear(m, {4, 3, 2, 2, 1, 0, 0});
  ExpectIdentity(m, 2, 2, 1, 4.0 / 7.0);
  // With dormant too: all three frames matched. MOTA = 1 - 2/3.
  options.count_dormant = true;
  m = Evaluate(truth, tracks, options);
  ExpectClear(m, {4, 3, 3, 2, 0, 0, 0});
  EXPECT_NEAR(m.mota, 1.0 / 3.0, kEps);
  // Dormant without tentative: frames 2-3 matched, frame 1 missed and then
  // resumed, which is no fragmentation (nothing matched before it).
  options.count_tentative = false;
  m = Evaluate(truth, tracks, options);
  ExpectClear(m, {3, 3, 2, 0, 1, 0, 0});
}

TEST(MotMetricsTest, InvisibleTruthOption) {
  // Target 1 at 0 in frames 1-4, visible in 1-2, invisible in 3-4; track 1 on
  // it in frames 1, 2 and 4 (coasting; absent in 3).
  const std::vector<TargetTruth> truth = {T(1, 1, 0, 0, true), T(2, 1, 0, 0, true), T(3, 1, 0, 0, false),
                                          T(4, 1, 0, 0, false)};
  const std::vector<TrackEstimate> tracks = {H(1, 1, 0), H(2, 1, 0), H(4, 1, 0)};
  // Default, invisible rows count: GT 4, matches 3, FN 1 (frame 3), and the
  // gap in frame 3 is a fragmentation. MOTA = 1 - 1/4 = 0.75.
  // IDTP 3, IDFN 1, IDFP 0, IDF1 = 6 / 7.
  MotMetrics m = Evaluate(truth, tracks);
  ExpectClear(m, {4, 4, 3, 0, 1, 0, 1});
  EXPECT_NEAR(m.mota, 0.75, kEps);
  ExpectIdentity(m, 3, 0, 1, 6.0 / 7.0);
  // Visible only: frames 3-4 have no counted target (still frames), GT 2,
  // matches 2, and the track in frame 4 is an FP. MOTA = 1 - 1/2 = 0.5.
  // IDTP 2, IDFP = 3 - 2 = 1, IDFN 0, IDF1 = 4 / 5.
  MotOptions visible_only;
  visible_only.count_invisible_truth = false;
  m = Evaluate(truth, tracks, visible_only);
  ExpectClear(m, {4, 2, 2, 1, 0, 0, 0});
  EXPECT_NEAR(m.mota, 0.5, kEps);
  EXPECT_EQ(m.mostly_tracked, 1);
  ExpectIdentity(m, 2, 1, 0, 0.8);
}

TEST(MotMetricsTest, IdentityMappingMaximisesOverlapNotPairs) {
  // Target 1 (A) with track 21 (X) in frames 1-10; A with track 22 (Y) in
  // frame 11; target 2 (B) with X in frame 12.
  // Overlaps: A-X 10, A-Y 1, B-X 1, B-Y 0. Mapping {A-X, B-Y} gives IDTP 10;
  // {A-Y, B-X} has two overlapping pairs but gives 2. A solver told that
  // zero-overlap pairs are forbidden would prefer the latter.
  // IDTP 10, IDFN = 12 - 10 = 2, IDFP = 12 - 10 = 2, IDF1 = 20/24.
  // CLEAR MOT: all 12 matched, A switches X -> Y in frame 11: IDSW 1.
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  for (int t = 1; t <= 10; ++t) {
    truth.push_back(T(t, 1, 0));
    tracks.push_back(H(t, 21, 0));
  }
  truth.push_back(T(11, 1, 0));
  tracks.push_back(H(11, 22, 0));
  truth.push_back(T(12, 2, 100));
  tracks.push_back(H(12, 21, 100));
  const MotMetrics m = Evaluate(truth, tracks);
  ExpectClear(m, {12, 12, 12, 0, 0, 1, 0});
  EXPECT_NEAR(m.mota, 1.0 - 1.0 / 12.0, kEps);
  ExpectIdentity(m, 10, 2, 2, 20.0 / 24.0);
}

TEST(MotMetricsTest, EmptyInputsGiveZeros) {
  const MotMetrics m = Evaluate({}, {});
  ExpectClear(m, {0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(m.mota, 0.0);
  EXPECT_EQ(m.motp_m, 0.0);
  EXPECT_EQ(m.rmse_m, 0.0);
  EXPECT_EQ(m.targets, 0);
  ExpectIdentity(m, 0, 0, 0, 0.0);
  // Tracks without truth: GT 0, MOTA 0 by convention, IDF1 = 0 / (0 + 1 + 0).
  const MotMetrics only_tracks = Evaluate({}, {H(1, 1, 0)});
  ExpectClear(only_tracks, {1, 0, 0, 1, 0, 0, 0});
  EXPECT_EQ(only_tracks.mota, 0.0);
  ExpectIdentity(only_tracks, 0, 1, 0, 0.0);
}

TEST(MotMetricsTest, Errors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double threshold : {0.0, -1.0, nan, inf}) {
    MotOptions options;
    options.threshold_m = threshold;
    EXPECT_THAT(EvaluateMot({T(1, 1, 0)}, {H(1, 1, 0)}, options),
                StatusIs(absl::StatusCode::kInvalidArgument, "threshold_m"))
        << threshold;
  }
  EXPECT_THAT(EvaluateMot({T(5, 1, 0), T(6, 1, 0), T(5, 1, 3)}, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, "target 1 appears twice at t_ns 5"));
  // A duplicate is an error even in a track the options would not count.
  EXPECT_THAT(EvaluateMot({}, {H(5, 3, 0, 0, TrackStatus::kTentative), H(5, 3, 9, 0, TrackStatus::kTentative)}),
              StatusIs(absl::StatusCode::kInvalidArgument, "track 3 appears twice at t_ns 5"));
  EXPECT_THAT(EvaluateMot({T(5, 1, nan)}, {}),
              StatusIs(absl::StatusCode::kInvalidArgument, "target 1 at t_ns 5: position is not finite"));
  EXPECT_THAT(EvaluateMot({}, {H(5, 2, 0, inf)}),
              StatusIs(absl::StatusCode::kInvalidArgument, "track 2 at t_ns 5: position is not finite"));
  // The same ids at different times, or a target and a track sharing an id,
  // are fine.
  EXPECT_TRUE(EvaluateMot({T(5, 1, 0), T(6, 1, 0)}, {H(5, 1, 0), H(6, 1, 0)}).ok());
}

TEST(MotMetricsTest, FormatsOneKeyValueLinePerFieldInOrder) {
  // The crossing above, in two frames: frame 1 matched 1-11 (0.5 m) and 2-12,
  // frame 2 swapped. MOTA = 1 - 2/4 = 0.5; MOTP = 0.5 / 4 = 0.125;
  // RMSE = sqrt(0.25 / 4) = 0.25. Overlaps all 1: IDTP 2, IDFP 2, IDFN 2.
  const MotMetrics m = Evaluate({T(1, 1, -5), T(1, 2, 5), T(2, 1, -5), T(2, 2, 5)},
                                {H(1, 11, -4.5), H(1, 12, 5), H(2, 11, 5), H(2, 12, -5)});
  EXPECT_EQ(FormatMotMetrics(m),
            "frames 2\n"
            "gt 4\n"
            "matches 4\n"
            "false_positives 0\n"
            "misses 0\n"
            "id_switches 2\n"
            "fragmentations 0\n"
            "mota 0.500000\n"
            "motp_m 0.125000\n"
            "rmse_m 0.250000\n"
            "targets 2\n"
            "mostly_tracked 2\n"
            "partly_tracked 0\n"
            "mostly_lost 0\n"
            "idtp 2\n"
            "idfp 2\n"
            "idfn 2\n"
            "idf1 0.500000\n");
}

}  // namespace
}  // namespace uavtrack::eval
