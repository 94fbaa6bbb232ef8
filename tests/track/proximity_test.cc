// Sustained proximity: two targets 0.6-1.4 m apart for 60 s, then apart.
// Close together their detections often merge into one (one LiDAR cluster
// for both), which is where JPDA's soft updates pull both tracks onto the
// same place (track coalescence). The tracks must stay two and keep their
// identities through the 60 s and the separation.
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/eval/mot_metrics.h"
#include "lib/sim/point_targets.h"
#include "lib/track/tracker.h"
#include "lib/config/tracker_config.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::track {
namespace {

using testing_util::IsOk;

constexpr double kPeriodS = 0.1;
constexpr int kFrames = 800;          // 80 s
constexpr double kTogetherS = 60.0;   // then target 2 turns away
constexpr double kMergeBelowM = 1.0;  // closer than this, detections may merge

// Target 1 weaves 0.4 m either side of a line 1 m from target 2's, both
// flying along +x at 2 m/s, 15 m from the sensor; after 60 s target 2
// accelerates away sideways.
std::vector<sim::PointTarget> Pair() {
  sim::PointTarget a;
  a.target_id = 1;
  a.kind = sim::PointTarget::Kind::kWeave;
  a.weave.centre = Eigen::Vector3d(-60.0, 15.0, 8.0);
  a.weave.drift = Eigen::Vector3d(2.0, 0.0, 0.0);
  a.weave.amplitude = Eigen::Vector3d(0.0, 0.4, 0.0);
  a.weave.period_s = 12.0;
  sim::PointTarget b;
  b.target_id = 2;
  b.segments.position = Eigen::Vector3d(-60.0, 16.0, 8.0);
  b.segments.velocity = Eigen::Vector3d(2.0, 0.0, 0.0);
  b.segments.segments = {{kTogetherS, Eigen::Vector3d::Zero()}, {2.0, Eigen::Vector3d(0.0, 1.5, 0.0)}};
  return {a, b};
}

// Point-target frames with merging: when both targets were detected less
// than kMergeBelowM apart, half the time one detection at their mean
// replaces the two.
std::vector<sim::PointFrame> Frames(uint64_t seed) {
  sim::PointSensorModel sensor;
  sensor.detection_probability = 0.6;
  sensor.noise_sigma_m = 0.1;
  sensor.clutter_per_frame = 0.5;
  absl::StatusOr<std::vector<sim::PointFrame>> frames = sim::SimulatePointTargets(Pair(), sensor, kFrames, kPeriodS, seed);
  EXPECT_THAT(frames, IsOk());
  std::mt19937_64 rng(seed + 1000);
  std::bernoulli_distribution merge(0.5);
  for (sim::PointFrame& f : *frames) {
    if ((f.truth[0].position - f.truth[1].position).norm() >= kMergeBelowM) continue;
    int first = -1, second = -1;
    for (size_t k = 0; k < f.detections.size(); ++k) {
      if (f.detection_source[k] == 1) first = static_cast<int>(k);
      if (f.detection_source[k] == 2) second = static_cast<int>(k);
    }
    if (first < 0 || second < 0 || !merge(rng)) continue;
    Detection& d = f.detections[first];
    d.position_global = 0.5 * (d.position_global + f.detections[second].position_global);
    d.position_sensor = d.position_global;
    d.range = d.position_global.norm();
    f.detections.erase(f.detections.begin() + second);
    f.detection_source.erase(f.detection_source.begin() + second);
  }
  return *frames;
}

struct Outcome {
  eval::MotMetrics mot;
  // Steps, after the first 5 s, with two confirmed tracks less than 0.3 m
  // apart: coalesced.
  int coalesced_steps = 0;
};

Outcome RunPair(const v1::TrackerConfig& config, uint64_t seed) {
  absl::StatusOr<std::unique_ptr<Tracker>> tracker = Tracker::Create(config);
  EXPECT_THAT(tracker, IsOk());
  std::vector<TargetTruth> truth;
  std::vector<TrackEstimate> tracks;
  Outcome out;
  for (const sim::PointFrame& f : Frames(seed)) {
    absl::StatusOr<std::vector<TrackEstimate>> step = (*tracker)->Step(f.t_ns, f.detections);
    EXPECT_THAT(step, IsOk());
    std::vector<Eigen::Vector3d> confirmed;
    for (const TrackEstimate& e : *step) {
      tracks.push_back(e);
      if (e.status == TrackStatus::kConfirmed) confirmed.push_back(e.position);
    }
    if (f.t_ns > 5'000'000'000) {
      for (size_t i = 0; i < confirmed.size(); ++i) {
        for (size_t j = i + 1; j < confirmed.size(); ++j) out.coalesced_steps += (confirmed[i] - confirmed[j]).norm() < 0.3;
      }
    }
    truth.insert(truth.end(), f.truth.begin(), f.truth.end());
  }
  eval::MotOptions options;
  options.threshold_m = 0.5;  // the targets are 0.6-1.4 m apart
  absl::StatusOr<eval::MotMetrics> mot = eval::EvaluateMot(truth, tracks, options);
  EXPECT_THAT(mot, IsOk());
  out.mot = *mot;
  return out;
}

struct Variant {
  std::string name;
  v1::TrackerConfig config;
};

std::vector<Variant> Variants() {
  std::vector<Variant> variants;
  for (const auto method : {v1::ASSOCIATION_HUNGARIAN, v1::ASSOCIATION_JPDA, v1::ASSOCIATION_JPDA,
                            v1::ASSOCIATION_JIPDA, v1::ASSOCIATION_JIPDA_STAR}) {
    Variant v;
    v.config.set_association(method);
    v.name = std::string(config::AssociationMethodName(method));
    variants.push_back(v);
  }
  // The second JPDA without unresolved pairs.
  variants[2].config.mutable_jpda()->set_unresolved_distance(0.0);
  variants[2].name = "jpda without unresolved pairs";
  return variants;
}

TEST(ProximityTest, TwoCloseTargetsKeepTwoTracksAndTheirIdentities) {
  constexpr int kSeeds = 10;
  const std::vector<Variant> variants = Variants();
  enum { kHungarian, kJpda, kPlainJpda, kJipda, kJipdaStar };
  std::vector<int64_t> switches(variants.size(), 0), coalesced(variants.size(), 0);
  std::vector<double> mota(variants.size(), 0.0);
  for (size_t k = 0; k < variants.size(); ++k) {
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const Outcome o = RunPair(variants[k].config, seed);
      switches[k] += o.mot.id_switches;
      coalesced[k] += o.coalesced_steps;
      mota[k] += o.mot.mota / kSeeds;
    }
    std::cout << variants[k].name << ": identity switches " << switches[k] << ", coalesced steps " << coalesced[k]
              << ", mean MOTA " << mota[k] << " (" << kSeeds << " runs of 80 s)\n";
  }
  // The default JPDA weighs the merged detection as the unresolved pair's:
  // fewer switches than Hungarian, at most 0.01 of MOTA below it, and far
  // less coalescence than JPDA without the pairs.
  EXPECT_LT(switches[kJpda], switches[kHungarian]);
  EXPECT_GE(mota[kJpda], mota[kHungarian] - 0.01);
  EXPECT_LT(2 * switches[kJpda], switches[kPlainJpda]);
  EXPECT_LT(coalesced[kJpda], coalesced[kPlainJpda]);
  // JIPDA* prunes the permutations that pull two tracks onto the mean of
  // their detections: it coalesces and switches less than plain JPDA and
  // JIPDA.
  EXPECT_LT(coalesced[kJipdaStar], coalesced[kPlainJpda]);
  EXPECT_LT(coalesced[kJipdaStar], coalesced[kJipda]);
  EXPECT_LT(switches[kJipdaStar], switches[kPlainJpda]);
  EXPECT_LT(switches[kJipdaStar], switches[kJipda]);
  // Hungarian, with one detection per track, coalesces least of all
  // (docs/tracking.md, "Sustained proximity").
  EXPECT_LT(coalesced[kHungarian], coalesced[kJpda]);
  EXPECT_LT(coalesced[kHungarian], coalesced[kJipdaStar]);
}

}  // namespace
}  // namespace uavtrack::track
