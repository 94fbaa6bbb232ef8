#include "lib/detect/dbscan.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/pcl_reference.h"

namespace uavtrack::detect {
namespace {

using ::testing::ElementsAre;
using Points = std::vector<Eigen::Vector3f>;
using testing_util::PartitionOf;
using testing_util::PclEuclideanClusters;

float SquaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  float d = dx * dx;
  d += dy * dy;
  d += dz * dz;
  return d;
}

// DBSCAN written straight from the documented semantics, O(n^2): the
// reference the grid implementation must equal.
std::vector<int> BruteForceLabels(const Points& p, const std::vector<float>& eps, int min_pts) {
  const int n = static_cast<int>(p.size());
  auto neighbours = [&](int i, int j) {
    const float e = std::max(eps[i], eps[j]);
    return SquaredDistance(p[i], p[j]) < static_cast<float>(double(e) * double(e));
  };
  std::vector<char> core(n);
  for (int i = 0; i < n; ++i) {
    int count = 0;
    for (int j = 0; j < n; ++j) count += neighbours(i, j);
    core[i] = count >= min_pts;
  }
  std::vector<int> component(n, -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    if (!core[i] || component[i] >= 0) continue;
    std::vector<int> stack{i};
    component[i] = next;
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      for (int b = 0; b < n; ++b) {
        if (core[b] && component[b] < 0 && neighbours(a, b)) {
          component[b] = next;
          stack.push_back(b);
        }
      }
    }
    ++next;
  }
  std::vector<int> label(n, kNoise);
  for (int i = 0; i < n; ++i) {
    if (core[i]) {
      label[i] = component[i];
      continue;
    }
    float best = std::numeric_limits<float>::infinity();
    for (int j = 0; j < n; ++j) {
      if (!core[j] || !neighbours(i, j)) continue;
      const float d = SquaredDistance(p[i], p[j]);
      if (d < best) {  // j ascending: the lower index wins a tie
        best = d;
        label[i] = component[j];
      }
    }
  }
  return label;
}

// Same partition (labels equal up to renaming, noise equal).
void ExpectSamePartitionOf(const std::vector<int>& expected, const Clustering& actual) {
  ASSERT_EQ(expected.size(), actual.label.size());
  std::vector<int> map_forward(expected.size() + 1, -2), map_back(expected.size() + 1, -2);
  for (size_t i = 0; i < expected.size(); ++i) {
    const int e = expected[i], a = actual.label[i];
    ASSERT_EQ(e == kNoise, a == kNoise) << "point " << i;
    if (e == kNoise) continue;
    if (map_forward[e] == -2) map_forward[e] = a;
    if (map_back[a] == -2) map_back[a] = e;
    ASSERT_EQ(map_forward[e], a) << "point " << i;
    ASSERT_EQ(map_back[a], e) << "point " << i;
  }
}

// Clumps of points (like targets and clutter) plus uniform background.
Points RandomClumpedCloud(uint32_t seed, int n, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(-extent, extent);
  std::normal_distribution<float> clump(0.0f, 0.3f);
  Points p;
  while (static_cast<int>(p.size()) < n) {
    const Eigen::Vector3f centre(uniform(rng), uniform(rng), uniform(rng));
    const int size = 1 + static_cast<int>(rng() % 12);
    for (int k = 0; k < size && static_cast<int>(p.size()) < n; ++k) {
      p.emplace_back(centre.x() + clump(rng), centre.y() + clump(rng), centre.z() + clump(rng));
    }
    p.emplace_back(uniform(rng), uniform(rng), uniform(rng));
  }
  p.resize(n);
  return p;
}

TEST(AdaptiveEpsTest, FollowsEquationTwo) {
  v1::ClusteringConfig config;
  config.set_eps0(0.6);
  config.set_alpha(0.02);
  config.set_r_ref(10.0);
  EXPECT_DOUBLE_EQ(AdaptiveEps(config, 5.0), 0.6);    // below r_ref: eps0
  EXPECT_DOUBLE_EQ(AdaptiveEps(config, 10.0), 0.6);
  EXPECT_DOUBLE_EQ(AdaptiveEps(config, 25.0), 0.6 + 0.02 * 15.0);
  config.set_alpha(0.0);
  EXPECT_DOUBLE_EQ(AdaptiveEps(config, 40.0), 0.6);
}

TEST(DbscanTest, EmptyInputHasNoClusters) {
  const Clustering c = Dbscan({}, 0.5f, 2);
  EXPECT_EQ(c.num_clusters(), 0);
  EXPECT_TRUE(c.label.empty());
}

TEST(DbscanTest, CorePointsBorderPointsAndNoise) {
  // A line of points 0.4 apart, eps 0.5, min_pts 3: the inner points have
  // three neighbours (themselves included) and are core; the two ends have
  // two and are border points; a point 5 m away is noise.
  const Points p = {{0, 0, 0}, {0.4f, 0, 0}, {0.8f, 0, 0}, {1.2f, 0, 0}, {5, 0, 0}};
  const Clustering c = Dbscan(p, 0.5f, 3);
  ASSERT_EQ(c.num_clusters(), 1);
  EXPECT_THAT(c.label, ElementsAre(0, 0, 0, 0, kNoise));
  EXPECT_THAT(std::vector<int>(c.cluster(0).begin(), c.cluster(0).end()),
              ElementsAre(0, 1, 2, 3));
}

TEST(DbscanTest, MinPtsCountsThePointItself) {
  const Points pair = {{0, 0, 0}, {0.3f, 0, 0}};
  EXPECT_EQ(Dbscan(pair, 0.5f, 2).num_clusters(), 1);  // 2 neighbours each
  EXPECT_EQ(Dbscan(pair, 0.5f, 3).num_clusters(), 0);  // both noise
  const Points single = {{1, 2, 3}};
  EXPECT_EQ(Dbscan(single, 0.5f, 1).num_clusters(), 1);
  EXPECT_EQ(Dbscan(single, 0.5f, 2).num_clusters(), 0);
}

TEST(DbscanTest, NeighbourhoodIsStrictlyInsideEps) {
  // 0.5 is exact in float; a pair exactly eps apart is not neighbours (as in
  // PCL's radius search).
  const Points p = {{0, 0, 0}, {0.5f, 0, 0}};
  EXPECT_EQ(Dbscan(p, 0.5f, 1).num_clusters(), 2);
  EXPECT_EQ(Dbscan(p, 0.50001f, 1).num_clusters(), 1);
}

TEST(DbscanTest, BorderPointJoinsItsNearestCore) {
  // Two clumps of four core points; between them a point with one neighbour
  // in each clump (three with itself, below min_pts = 4): a border point,
  // 0.95 from the left clump and 0.9 from the right one.
  const Points p = {{0, 0, 0},    {0.05f, 0, 0}, {0.1f, 0, 0},  {0.15f, 0, 0},
                    {2.0f, 0, 0}, {2.1f, 0, 0},  {2.15f, 0, 0}, {2.2f, 0, 0},
                    {1.1f, 0, 0}};
  const Clustering c = Dbscan(p, 0.97f, 4);
  ASSERT_EQ(c.num_clusters(), 2);
  EXPECT_EQ(c.label[8], c.label[4]);
  EXPECT_NE(c.label[8], c.label[0]);
  // Brute force agrees, so the point is indeed border and not core.
  ExpectSamePartitionOf(BruteForceLabels(p, std::vector<float>(p.size(), 0.97f), 4), c);
}

TEST(DbscanTest, ClustersAreNumberedByTheirLowestIndex) {
  const Points p = {{10, 0, 0}, {0, 0, 0}, {10.1f, 0, 0}, {0.1f, 0, 0}};
  const Clustering c = Dbscan(p, 0.5f, 2);
  EXPECT_THAT(c.label, ElementsAre(0, 1, 0, 1));
}

TEST(DbscanTest, MatchesBruteForceOnRandomClouds) {
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    const Points p = RandomClumpedCloud(seed, 400, 6.0f);
    const float eps = 0.2f + 0.05f * static_cast<float>(seed % 10);
    const int min_pts = 1 + static_cast<int>(seed % 5);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " eps " << eps << " min_pts " << min_pts);
    ExpectSamePartitionOf(BruteForceLabels(p, std::vector<float>(p.size(), eps), min_pts),
                        Dbscan(p, eps, min_pts));
  }
}

TEST(DbscanTest, PerPointEpsMatchesBruteForce) {
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const Points p = RandomClumpedCloud(seed, 300, 8.0f);
    std::vector<float> eps(p.size());
    for (size_t i = 0; i < p.size(); ++i) eps[i] = 0.2f + 0.05f * p[i].norm();
    const int min_pts = 1 + static_cast<int>(seed % 4);
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    ExpectSamePartitionOf(BruteForceLabels(p, eps, min_pts), DbscanPerPointEps(p, eps, min_pts));
  }
}

TEST(DbscanTest, PerPointEpsWithEqualRadiiIsPlainDbscan) {
  const Points p = RandomClumpedCloud(7, 500, 5.0f);
  const std::vector<float> eps(p.size(), 0.45f);
  EXPECT_EQ(PartitionOf(DbscanPerPointEps(p, eps, 3)), PartitionOf(Dbscan(p, 0.45f, 3)));
}

TEST(DbscanTest, ResultDoesNotDependOnInputOrder) {
  const Points p = RandomClumpedCloud(11, 600, 5.0f);
  std::vector<int> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
  Points shuffled(p.size());
  for (size_t i = 0; i < p.size(); ++i) shuffled[i] = p[perm[i]];

  const Clustering a = Dbscan(p, 0.5f, 3);
  const Clustering b = Dbscan(shuffled, 0.5f, 3);
  std::vector<int> b_in_original_order(p.size());
  for (size_t i = 0; i < p.size(); ++i) b_in_original_order[perm[i]] = b.label[i];
  Clustering b_relabelled = b;
  b_relabelled.label = b_in_original_order;
  ExpectSamePartitionOf(a.label, b_relabelled);
}

TEST(DbscanTest, NoPositiveRadiusMeansAllNoiseWithoutHanging) {
  const Points p = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  for (float eps : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
    const Clustering c = Dbscan(p, eps, 1);
    EXPECT_EQ(c.num_clusters(), 0) << eps;
    EXPECT_THAT(c.label, ElementsAre(kNoise, kNoise, kNoise));
  }
  // Per point: mismatched sizes, and radii that are not positive.
  EXPECT_EQ(DbscanPerPointEps(p, std::vector<float>{0.5f}, 1).num_clusters(), 0);
  const Clustering mixed = DbscanPerPointEps(p, std::vector<float>{0.5f, 0.0f, 0.5f}, 2);
  // Points 0 and 1 coincide; pair radius max(0.5, 0) = 0.5 makes them
  // neighbours, point 1 has no radius of its own but is reached by point 0.
  EXPECT_EQ(mixed.label[0], mixed.label[1]);
  EXPECT_NE(mixed.label[0], kNoise);
}

TEST(DbscanTest, AClustererReusedOnAnEmptyCloudForgetsItsGrid) {
  DbscanClusterer clusterer;
  clusterer.Run(RandomClumpedCloud(3, 100, 2.0f), 0.5f, 2);
  EXPECT_GT(clusterer.grid().num_points(), 0);
  EXPECT_EQ(clusterer.Run({}, 0.5f, 2).num_clusters(), 0);
  EXPECT_EQ(clusterer.grid().num_points(), 0);
}

TEST(DbscanTest, HandlesAHugeExtentWithATinyRadius) {
  // Cells of 1 mm over 20 km would not fit one 62-bit key; the grid coarsens.
  const Points p = {{-10000, 0, 0}, {-10000, 0, 0.0005f}, {10000, 0, 0}, {0, 10000, -10000}};
  const Clustering c = Dbscan(p, 0.001f, 1);
  EXPECT_THAT(c.label, ElementsAre(0, 0, 1, 2));
}

TEST(DbscanTest, MinPtsOneEqualsPclEuclideanClusterExtraction) {
  for (uint32_t seed = 1; seed <= 25; ++seed) {
    const Points p = RandomClumpedCloud(seed, 2000, 10.0f);
    const float eps = 0.1f + 0.04f * static_cast<float>(seed % 15);
    SCOPED_TRACE(testing::Message() << "seed " << seed << " eps " << eps);
    EXPECT_EQ(PartitionOf(Dbscan(p, eps, 1)), PclEuclideanClusters(p, eps));
  }
}

TEST(DbscanTest, MinPtsOneEqualsPclOnAGridWithExactTies) {
  // Points on a 0.25 m lattice with eps = 0.25: every lattice neighbour is
  // exactly eps away, so the strict inequality decides; PCL agrees.
  Points p;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) p.emplace_back(0.25f * i, 0.25f * j, 0.0f);
  EXPECT_EQ(PartitionOf(Dbscan(p, 0.25f, 1)), PclEuclideanClusters(p, 0.25f));
  EXPECT_EQ(Dbscan(p, 0.25f, 1).num_clusters(), 36);
  EXPECT_EQ(PartitionOf(Dbscan(p, 0.2501f, 1)), PclEuclideanClusters(p, 0.2501f));
  EXPECT_EQ(Dbscan(p, 0.2501f, 1).num_clusters(), 1);
}

}  // namespace
}  // namespace uavtrack::detect
