#include "lib/track/hypothesiser.h"

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include "gtest/gtest.h"
#include "lib/track/imm_parameters.h"
#include "lib/track/track_initiator.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::track {
namespace {

using testing_util::kScanNs;

// A track at `position` with velocity `velocity`, its covariance `sigma`^2
// per position axis and 0.01 per velocity axis, predicted over `dt`.
struct Fixture {
  Track track;
  filter::ImmPrediction prediction;
};

Fixture MakeTrack(const v1::TrackerConfig& config, const Eigen::Vector3d& position,
                  const Eigen::Vector3d& velocity, double sigma, double dt_s) {
  Fixture f;
  filter::GaussianState s;
  s.mean << position, velocity;
  s.covariance.setZero();
  s.covariance.diagonal() << sigma * sigma, sigma * sigma, sigma * sigma, 0.01, 0.01, 0.01;
  f.track.state = filter::StartImm(s, Eigen::Vector3d::Constant(1.0 / 3.0));
  f.track.anchor_position = position;
  f.track.anchor_t_ns = 0;
  f.prediction = *filter::ImmPredict(f.track.state, dt_s, ImmParametersFromConfig(config));
  return f;
}

TEST(HypothesiserTest, FloorRaisesOnlySmallEigenvalues) {
  Eigen::Matrix3d s = Eigen::Vector3d(0.01, 1.0, 4.0).asDiagonal();
  const Eigen::Matrix3d floored = Hypothesiser::FloorCovariance(s, 0.5);
  EXPECT_NEAR(floored(0, 0), 0.25, 1e-12);
  EXPECT_NEAR(floored(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(floored(2, 2), 4.0, 1e-12);
  // A rotated S: eigenvalues floored, eigenvectors kept.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d rotated = Hypothesiser::FloorCovariance(r * s * r.transpose(), 0.5);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(rotated);
  EXPECT_NEAR(eigen.eigenvalues()(0), 0.25, 1e-12);
  EXPECT_NEAR(eigen.eigenvalues()(2), 4.0, 1e-12);
  EXPECT_EQ(Hypothesiser::FloorCovariance(s, 0.0), s);
}

// Unresolved pairs: the nearest two tracks closer than unresolved_distance
// (the third, nearer to one of them than that, pairs with nobody: a track
// is in one pair at most), with the probability 1 - d / distance, the half
// separation, and the detections gated to both scored at their midpoint.
TEST(HypothesiserTest, PairsTheNearestTracksCloserThanTheUnresolvedDistance) {
  v1::TrackerConfig config;  // JPDA, unresolved_distance 1 m
  const Hypothesiser hypothesiser(config);
  const Fixture a = MakeTrack(config, Eigen::Vector3d(10, 0, 10), Eigen::Vector3d::Zero(), 0.1, 0.0);
  const Fixture b = MakeTrack(config, Eigen::Vector3d(10.4, 0, 10), Eigen::Vector3d::Zero(), 0.1, 0.0);
  const Fixture c = MakeTrack(config, Eigen::Vector3d(10.4, 0.7, 10), Eigen::Vector3d::Zero(), 0.1, 0.0);
  const std::vector<const Track*> tracks = {&a.track, &b.track, &c.track};
  const std::vector<filter::ImmPrediction> predictions = {a.prediction, b.prediction, c.prediction};
  const std::vector<Eigen::Vector3d> detections = {Eigen::Vector3d(10.2, 0.05, 10), Eigen::Vector3d(10, 5, 10)};
  const HypothesisTable table = hypothesiser.Gate(0, tracks, predictions, detections);
  ASSERT_EQ(table.unresolved.size(), 1u);
  const UnresolvedPair& pair = table.unresolved[0];
  EXPECT_EQ(pair.track_a, 0);
  EXPECT_EQ(pair.track_b, 1);
  EXPECT_NEAR(pair.probability, 0.6, 1e-12);
  EXPECT_TRUE(pair.half_separation.isApprox(Eigen::Vector3d(-0.2, 0, 0), 1e-12));
  ASSERT_EQ(pair.detections, std::vector<int>{0});
  // 0.05 m off the midpoint: ln N(y; 0, S) with S = (S_a + S_b) / 4 + R / 2.
  const Eigen::Matrix3d s = 0.25 * (a.prediction.fused_measurement.innovation_covariance +
                                    b.prediction.fused_measurement.innovation_covariance) +
                            0.5 * ImmParametersFromConfig(config).measurement_noise;
  const Eigen::Vector3d y(0.0, 0.05, 0.0);
  EXPECT_NEAR(pair.log_likelihoods[0],
              -0.5 * (y.dot(s.inverse() * y) + std::log(s.determinant()) + 3.0 * std::log(2.0 * M_PI)), 1e-9);

  // A track without a confident detection of its own for longer than
  // unresolved_anchor_age pairs with nobody: b's anchor 2.5 s old leaves
  // the pair to a and c.
  Fixture stale = b;
  stale.track.anchor_t_ns = -2'500'000'000;
  const std::vector<const Track*> with_stale = {&a.track, &stale.track, &c.track};
  const HypothesisTable without_b = hypothesiser.Gate(0, with_stale, predictions, detections);
  ASSERT_EQ(without_b.unresolved.size(), 1u);
  EXPECT_EQ(without_b.unresolved[0].track_a, 0);
  EXPECT_EQ(without_b.unresolved[0].track_b, 2);

  v1::TrackerConfig plain = config;
  plain.mutable_jpda()->set_unresolved_distance(0.0);
  EXPECT_TRUE(Hypothesiser(plain).Gate(0, tracks, predictions, detections).unresolved.empty());
  v1::TrackerConfig hungarian = config;
  hungarian.set_association(v1::ASSOCIATION_HUNGARIAN);
  EXPECT_TRUE(Hypothesiser(hungarian).Gate(0, tracks, predictions, detections).unresolved.empty());
}

TEST(HypothesiserTest, GatesOnMahalanobisDistance) {
  v1::TrackerConfig config;
  config.mutable_gating()->set_min_innovation_sigma(0.0);
  const Hypothesiser hypothesiser(config);
  const Fixture f = MakeTrack(config, Eigen::Vector3d(10, 0, 10), Eigen::Vector3d::Zero(), 0.2, 0.0);
  const double s = f.prediction.fused_measurement.innovation_covariance(0, 0);
  const double r = std::sqrt(hypothesiser.gate() * s);  // gate radius along x
  const std::vector<Eigen::Vector3d> z = {Eigen::Vector3d(10 + 0.99 * r, 0, 10),
                                          Eigen::Vector3d(10 + 1.01 * r, 0, 10),
                                          Eigen::Vector3d(10, 0, 10)};
  const Track* tracks[] = {&f.track};
  const HypothesisTable table = hypothesiser.Gate(0, tracks, {&f.prediction, 1}, z);
  ASSERT_EQ(table.gated.size(), 2u);
  EXPECT_EQ(table.gated[0].detection, 0);
  EXPECT_NEAR(table.gated[0].mahalanobis_squared, 0.99 * 0.99 * hypothesiser.gate(), 1e-9);
  EXPECT_EQ(table.gated[1].detection, 2);
  EXPECT_NEAR(table.gated[1].mahalanobis_squared, 0.0, 1e-12);
  EXPECT_NEAR(table.gated[1].log_likelihood,
              filter::ImmLogLikelihood(f.prediction, z[2]), 1e-12);
  EXPECT_DOUBLE_EQ(table.gate_probability[0], 0.99);
}

TEST(HypothesiserTest, TheFloorKeepsAWellTrackedTargetsGateOpen) {
  // A track updated many times: position sigma 1 cm, so S ~ R = 0.15^2. A
  // detection 0.6 m off (a manoeuvre) lies at d = 4 sigma: outside the
  // 0.99 gate (3.37 sigma) without the floor, inside with a 0.25 m floor.
  v1::TrackerConfig config;
  config.mutable_motion()->set_measurement_sigma(0.15);
  const Fixture f = MakeTrack(config, Eigen::Vector3d(10, 0, 10), Eigen::Vector3d::Zero(), 0.01, 0.0);
  const std::vector<Eigen::Vector3d> z = {Eigen::Vector3d(10.6, 0, 10)};
  const Track* tracks[] = {&f.track};
  config.mutable_gating()->set_min_innovation_sigma(0.0);
  EXPECT_TRUE(Hypothesiser(config).Gate(0, tracks, {&f.prediction, 1}, z).gated.empty());
  config.mutable_gating()->set_min_innovation_sigma(0.25);
  EXPECT_EQ(Hypothesiser(config).Gate(0, tracks, {&f.prediction, 1}, z).gated.size(), 1u);
}

TEST(HypothesiserTest, AnchorDistanceAndVelocityMismatch) {
  v1::TrackerConfig config;
  const Hypothesiser hypothesiser(config);
  Fixture f = MakeTrack(config, Eigen::Vector3d(10, 0, 10), Eigen::Vector3d(1, 0, 0), 0.2, 0.5);
  f.track.anchor_position = Eigen::Vector3d(9.5, 0, 10);
  f.track.anchor_t_ns = 0;
  // At t = 0.5 s, a detection at 10.5: 1.0 m from the anchor, implying
  // 2 m/s where the track says 1 m/s.
  const std::vector<Eigen::Vector3d> z = {Eigen::Vector3d(10.5, 0, 10)};
  const Track* tracks[] = {&f.track};
  const HypothesisTable table = hypothesiser.Gate(5 * kScanNs, tracks, {&f.prediction, 1}, z);
  ASSERT_EQ(table.gated.size(), 1u);
  EXPECT_NEAR(table.gated[0].anchor_distance, 1.0, 1e-12);
  EXPECT_NEAR(table.gated[0].velocity_mismatch, 1.0, 1e-9);
  // An anchor from this very step gives no velocity.
  f.track.anchor_t_ns = 5 * kScanNs;
  EXPECT_EQ(hypothesiser.Gate(5 * kScanNs, tracks, {&f.prediction, 1}, z).gated[0].velocity_mismatch, 0.0);
}

// A dormant track's state as a confirmed track leaves it: its velocity known
// to 0.1 m/s (a fresh track's 3 m/s would open the flown-on gate wide).
void KnowVelocity(Track& track, const Eigen::Vector3d& velocity) {
  for (filter::GaussianState& model : track.state.models) {
    model.mean.tail<3>() = velocity;
    model.covariance.topRightCorner<3, 3>().setZero();
    model.covariance.bottomLeftCorner<3, 3>().setZero();
    model.covariance.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * 0.01;
  }
}

TEST(HypothesiserTest, DormantGateGrowsWithTimeAndIsCapped) {
  v1::TrackerConfig config;
  config.mutable_gating()->set_dormant_spread_speed(0.5);
  config.mutable_gating()->set_max_dormant_distance(8.0);
  const Hypothesiser hypothesiser(config);
  Track track;
  track.state = TrackInitiator(config).StartState(Eigen::Vector3d(0, 0, 10));
  KnowVelocity(track, Eigen::Vector3d::Zero());
  track.last_hit_ns = 0;
  const Track* tracks[] = {&track};
  const std::vector<Eigen::Vector3d> z = {Eigen::Vector3d(3, 0, 10), Eigen::Vector3d(0, 9, 10),
                                          Eigen::Vector3d(0, 0, 10.1)};
  const std::vector<int> candidates = {0, 1, 2};
  // After 1 s the spread is 0.5 m: 3 m away is ~5.8 sigma, outside the
  // 0.9999 gate (4.6 sigma); 0.1 m away is inside.
  HypothesisTable early = hypothesiser.GateDormant(10 * kScanNs, tracks, z, candidates);
  ASSERT_EQ(early.gated.size(), 1u);
  EXPECT_EQ(early.gated[0].detection, 2);
  EXPECT_DOUBLE_EQ(early.gate_probability[0], 0.9999);
  // After 4 s the spread is 2 m: 3 m is inside; 9 m is beyond the cap
  // whatever the gate says.
  HypothesisTable late = hypothesiser.GateDormant(40 * kScanNs, tracks, z, candidates);
  ASSERT_EQ(late.gated.size(), 2u);
  EXPECT_EQ(late.gated[0].detection, 0);
  EXPECT_NEAR(late.gated[0].anchor_distance, 3.0, 1e-12);
  EXPECT_EQ(late.gated[1].detection, 2);
  // Candidate indices map table columns to detections.
  HypothesisTable subset = hypothesiser.GateDormant(40 * kScanNs, tracks, z, std::vector<int>{2});
  ASSERT_EQ(subset.gated.size(), 1u);
  EXPECT_EQ(subset.gated[0].detection, 0);
  EXPECT_EQ(subset.detections, 1);
}

TEST(HypothesiserTest, DormantGateAlsoLooksWhereTheTargetWouldHaveFlownOn) {
  v1::TrackerConfig config;
  // A slow spread (0.4 m after 4 s, 0.8 m after 8 s) keeps the two centres'
  // gates apart.
  config.mutable_gating()->set_dormant_spread_speed(0.1);
  config.mutable_gating()->set_dormant_extrapolation_horizon(5.0);
  const Hypothesiser hypothesiser(config);
  Track track;
  track.state = TrackInitiator(config).StartState(Eigen::Vector3d(0, 0, 10));
  // Last seen at the origin flying +x at 2 m/s.
  KnowVelocity(track, Eigen::Vector3d(2, 0, 0));
  track.last_hit_ns = 0;
  const Track* tracks[] = {&track};
  // After 4 s behind an obstacle: 8 m on, where it would have flown; 8 m
  // back, where it would not; and where it was lost.
  const std::vector<Eigen::Vector3d> z = {Eigen::Vector3d(8.3, 0, 10), Eigen::Vector3d(-8.3, 0, 10),
                                          Eigen::Vector3d(0.2, 0, 10)};
  HypothesisTable table = hypothesiser.GateDormant(40 * kScanNs, tracks, z, std::vector<int>{0, 1, 2});
  ASSERT_EQ(table.gated.size(), 2u);
  EXPECT_EQ(table.gated[0].detection, 0);
  EXPECT_NEAR(table.gated[0].anchor_distance, 0.3, 1e-9);  // from the flown-on centre
  EXPECT_EQ(table.gated[1].detection, 2);
  EXPECT_NEAR(table.gated[1].anchor_distance, 0.2, 1e-9);  // from the last position
  // The flown-on centre stops at the horizon: after 8 s it is 8 m on (the
  // 10 m of 5 s at 2 m/s, capped at max_dormant_distance), not 16.
  const std::vector<Eigen::Vector3d> late = {Eigen::Vector3d(8, 0, 10), Eigen::Vector3d(16, 0, 10)};
  table = hypothesiser.GateDormant(80 * kScanNs, tracks, late, std::vector<int>{0, 1});
  ASSERT_EQ(table.gated.size(), 1u);
  EXPECT_EQ(table.gated[0].detection, 0);
  EXPECT_NEAR(table.gated[0].anchor_distance, 0.0, 1e-9);
  // A velocity's uncertainty widens the flown-on gate: 1 m/s after 4 s
  // (4 m) takes in a detection 4 m beside the flown-on centre that the
  // 0.1 m/s gate (0.6 m with spread and noise, 2.8 m at 0.9999) does not.
  const std::vector<Eigen::Vector3d> beside = {Eigen::Vector3d(8, 4, 10)};
  EXPECT_TRUE(hypothesiser.GateDormant(40 * kScanNs, tracks, beside, std::vector<int>{0}).gated.empty());
  for (filter::GaussianState& model : track.state.models) {
    model.covariance.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity();
  }
  EXPECT_EQ(hypothesiser.GateDormant(40 * kScanNs, tracks, beside, std::vector<int>{0}).gated.size(), 1u);
  // A horizon of 0: the last position only.
  config.mutable_gating()->set_dormant_extrapolation_horizon(0.0);
  EXPECT_TRUE(Hypothesiser(config).GateDormant(40 * kScanNs, tracks, z, std::vector<int>{0}).gated.empty());
}

}  // namespace
}  // namespace uavtrack::track
