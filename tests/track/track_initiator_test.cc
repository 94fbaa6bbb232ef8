#include "lib/track/track_initiator.h"

#include <vector>

#include "gtest/gtest.h"

namespace uavtrack::track {
namespace {

Detection At(double x, double y, double z, int points = 1) {
  Detection d;
  d.position_global = Eigen::Vector3d(x, y, z);
  d.point_count = points;
  return d;
}

std::vector<int> All(size_t n) {
  std::vector<int> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<int>(i);
  return v;
}

TEST(TrackInitiatorTest, StartsTentativeTracksWithFreshIds) {
  TrackInitiator initiator{v1::TrackerConfig()};
  const std::vector<Detection> d = {At(0, 0, 10), At(5, 0, 10)};
  int64_t next_id = 7;
  InitiationResult r = initiator.Initiate(123, d, All(d.size()), {}, 100, &next_id);
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].id, 7);
  EXPECT_EQ(r.tracks[1].id, 8);
  EXPECT_EQ(next_id, 9);
  const Track& t = r.tracks[1];
  EXPECT_EQ(t.status, TrackStatus::kTentative);
  EXPECT_EQ(t.hits, 1);
  EXPECT_EQ(t.steps, 1);
  EXPECT_EQ(t.created_ns, 123);
  EXPECT_EQ(t.last_hit_ns, 123);
  EXPECT_EQ(t.anchor_position, Eigen::Vector3d(5, 0, 10));
  for (const auto& model : t.state.models) {
    EXPECT_EQ(model.mean.head<3>(), Eigen::Vector3d(5, 0, 10));
    EXPECT_EQ(model.mean.tail<3>(), Eigen::Vector3d::Zero());
    EXPECT_DOUBLE_EQ(model.covariance(0, 0), 0.15 * 0.15);
    EXPECT_DOUBLE_EQ(model.covariance(4, 4), 3.0 * 3.0);
    EXPECT_DOUBLE_EQ(model.covariance(0, 3), 0.0);
  }
  EXPECT_NEAR(t.state.probabilities.sum(), 1.0, 1e-15);
}

TEST(TrackInitiatorTest, NoDuplicateNearExistingTracksOrEachOther) {
  TrackInitiator initiator{v1::TrackerConfig()};  // 1.5 m separation
  // Two returns of one target 0.3 m apart, one beside an existing track, one
  // alone.
  const std::vector<Detection> d = {At(0, 0, 10), At(0.3, 0, 10), At(10, 1.0, 10), At(20, 0, 10)};
  const std::vector<Eigen::Vector3d> existing = {Eigen::Vector3d(10, 0, 10)};
  int64_t next_id = 1;
  InitiationResult r = initiator.Initiate(0, d, All(d.size()), existing, 100, &next_id);
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].anchor_position, Eigen::Vector3d(0, 0, 10));
  EXPECT_EQ(r.tracks[1].anchor_position, Eigen::Vector3d(20, 0, 10));
}

TEST(TrackInitiatorTest, OnlyCandidatesWithEnoughPointsAndWithinCapacity) {
  v1::TrackerConfig config;
  config.mutable_management()->set_min_initiation_points(2);
  TrackInitiator initiator(config);
  const std::vector<Detection> d = {At(0, 0, 10, 1), At(5, 0, 10, 2), At(10, 0, 10, 3),
                                    At(15, 0, 10, 2), At(20, 0, 10, 5)};
  int64_t next_id = 1;
  // Detection 4 is not a candidate; 0 has too few points; capacity 1.
  InitiationResult r = initiator.Initiate(0, d, {0, 1, 2, 3}, {}, 1, &next_id);
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].anchor_position, Eigen::Vector3d(5, 0, 10));
  EXPECT_EQ(r.dropped_by_limit, 2);
  EXPECT_EQ(next_id, 2);
}

}  // namespace
}  // namespace uavtrack::track
