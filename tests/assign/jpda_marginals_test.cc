#include "lib/assign/jpda_marginals.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack::assign {
namespace {

using ::testing::HasSubstr;

// ---------------------------------------------------------------------------
// Helpers.

// Weights 10^U(lo, hi) on a fraction `density` of the pairs, misses in
// [0.05, 1.5].
JpdaProblem RandomProblem(std::mt19937& rng, int n, int m, double density, double log10_lo = -3.0,
                          double log10_hi = 3.0) {
  std::uniform_real_distribution<double> coin(0.0, 1.0), exponent(log10_lo, log10_hi), miss(0.05, 1.5);
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Zero(n, m);
  p.miss.resize(n);
  for (int i = 0; i < n; ++i) {
    p.miss(i) = miss(rng);
    for (int j = 0; j < m; ++j) {
      if (coin(rng) < density) p.weight(i, j) = std::pow(10.0, exponent(rng));
    }
  }
  return p;
}

double MaxAbsDiff(const JpdaMarginals& a, const JpdaMarginals& b) {
  EXPECT_EQ(a.beta.rows(), b.beta.rows());
  EXPECT_EQ(a.beta.cols(), b.beta.cols());
  EXPECT_EQ(a.beta_miss.size(), b.beta_miss.size());
  double d = 0.0;
  if (a.beta.size() > 0) d = (a.beta - b.beta).cwiseAbs().maxCoeff();
  if (a.beta_miss.size() > 0) d = std::max(d, (a.beta_miss - b.beta_miss).cwiseAbs().maxCoeff());
  return d;
}

// Rows of [beta | beta_miss] sum to 1, columns of beta to at most 1, every
// entry a probability.
void ExpectProbabilities(const JpdaMarginals& r, double tol = 1e-12) {
  for (Eigen::Index i = 0; i < r.beta.rows(); ++i) {
    EXPECT_NEAR(r.beta.row(i).sum() + r.beta_miss(i), 1.0, tol) << "row " << i;
    EXPECT_GE(r.beta_miss(i), 0.0);
    EXPECT_LE(r.beta_miss(i), 1.0 + tol);
  }
  for (Eigen::Index j = 0; j < r.beta.cols(); ++j)
    EXPECT_LE(r.beta.col(j).sum(), 1.0 + tol) << "column " << j;
  for (Eigen::Index k = 0; k < r.beta.size(); ++k) {
    EXPECT_TRUE(std::isfinite(r.beta.data()[k]));
    EXPECT_GE(r.beta.data()[k], 0.0);
  }
}

JpdaMarginals Compute(const JpdaProblem& p, int max_exact_side = JpdaOptions{}.max_exact_side) {
  JpdaOptions options;
  options.max_exact_side = max_exact_side;
  absl::StatusOr<JpdaMarginals> r = ComputeJpdaMarginals(p, options);
  EXPECT_TRUE(r.ok()) << r.status();
  return r.ok() ? *r : JpdaMarginals{};
}

// An independent reference for weights beyond the double range: the log
// weight of every joint event, combined by log-sum-exp.
JpdaMarginals LogDomainEnumeration(const JpdaProblem& p) {
  const int n = static_cast<int>(p.weight.rows()), m = static_cast<int>(p.weight.cols());
  std::vector<std::pair<double, std::vector<int>>> events;
  std::vector<int> choice(n, -1);
  std::vector<bool> used(m, false);
  std::function<void(int, double)> visit = [&](int i, double log_w) {
    if (i == n) {
      events.push_back({log_w, choice});
      return;
    }
    choice[i] = -1;
    visit(i + 1, log_w + std::log(p.miss(i)));
    for (int j = 0; j < m; ++j) {
      if (used[j] || p.weight(i, j) <= 0.0) continue;
      used[j] = true;
      choice[i] = j;
      visit(i + 1, log_w + std::log(p.weight(i, j)));
      used[j] = false;
      choice[i] = -1;
    }
  };
  visit(0, 0.0);
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& e : events) top = std::max(top, e.first);
  JpdaMarginals r;
  r.beta = Eigen::MatrixXd::Zero(n, m);
  r.beta_miss = Eigen::VectorXd::Zero(n);
  double total = 0.0;
  for (const auto& [log_w, c] : events) {
    const double w = std::exp(log_w - top);
    total += w;
    for (int i = 0; i < n; ++i) (c[i] < 0 ? r.beta_miss(i) : r.beta(i, c[i])) += w;
  }
  r.beta /= total;
  r.beta_miss /= total;
  return r;
}

JpdaProblem Transposed(const JpdaProblem& p) {
  JpdaProblem t;
  t.weight = p.weight.transpose();
  t.miss = Eigen::VectorXd::Ones(p.weight.cols());
  return t;
}

double Binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

double Factorial(int n) { return n <= 1 ? 1.0 : n * Factorial(n - 1); }

// ---------------------------------------------------------------------------
// Clusters.

TEST(SplitIntoClustersTest, HandMadeGraphWithThreeComponentsAndAnIsolatedMeasurement) {
  // Tracks 0..3, measurements 0..4:
  //   T0-M1, T2-M1, T2-M3  -> {T0, T2} x {M1, M3}
  //   T1-M0, T1-M4         -> {T1} x {M0, M4}
  //   T3 gates nothing     -> {T3} x {}
  //   M2 is gated by none  -> no cluster
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(4, 5);
  w(2, 3) = 0.5;  // entered out of order on purpose
  w(0, 1) = 2.0;
  w(2, 1) = 1e-9;
  w(1, 4) = 3.0;
  w(1, 0) = 1e3;
  const std::vector<AssociationCluster> c = SplitIntoClusters(w);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].tracks, (std::vector<int>{0, 2}));
  EXPECT_EQ(c[0].measurements, (std::vector<int>{1, 3}));
  EXPECT_EQ(c[1].tracks, (std::vector<int>{1}));
  EXPECT_EQ(c[1].measurements, (std::vector<int>{0, 4}));
  EXPECT_EQ(c[2].tracks, (std::vector<int>{3}));
  EXPECT_TRUE(c[2].measurements.empty());
}

TEST(SplitIntoClustersTest, ChainThroughMeasurementsIsOneClusterOrderedBySmallestTrack) {
  // T3-M0-T1, T1-M2-T4: one cluster; T0 and T2 alone, listed before and
  // between by their own indices.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(5, 3);
  w(3, 0) = w(1, 0) = w(1, 2) = w(4, 2) = 1.0;
  const std::vector<AssociationCluster> c = SplitIntoClusters(w);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].tracks, (std::vector<int>{0}));
  EXPECT_EQ(c[1].tracks, (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(c[1].measurements, (std::vector<int>{0, 2}));
  EXPECT_EQ(c[2].tracks, (std::vector<int>{2}));
}

TEST(SplitIntoClustersTest, EmptyShapes) {
  EXPECT_TRUE(SplitIntoClusters(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_TRUE(SplitIntoClusters(Eigen::MatrixXd(0, 4)).empty());
  const std::vector<AssociationCluster> c = SplitIntoClusters(Eigen::MatrixXd::Zero(2, 0));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].tracks, (std::vector<int>{1}));
}

// ---------------------------------------------------------------------------
// Cases worked out by hand, checked on all three functions.

void ExpectAllThree(const JpdaProblem& p, const Eigen::MatrixXd& beta, const Eigen::VectorXd& miss) {
  for (const JpdaMarginals& r : {EnumerateJpdaMarginals(p), ExactJpdaMarginals(p), Compute(p)}) {
    ASSERT_EQ(r.beta.rows(), beta.rows());
    ASSERT_EQ(r.beta.cols(), beta.cols());
    EXPECT_LT((r.beta - beta).cwiseAbs().maxCoeff(), 1e-14) << r.beta;
    EXPECT_LT((r.beta_miss - miss).cwiseAbs().maxCoeff(), 1e-14) << r.beta_miss.transpose();
  }
}

TEST(JpdaMarginalsTest, SharedMeasurementWithEqualWeightsSplitsEvenly) {
  // Two tracks, one measurement, weight 2 each, miss 1. Events: neither
  // takes it (1 * 1 = 1), T0 takes it (2 * 1 = 2), T1 takes it (1 * 2 = 2);
  // Z = 5: beta = 2/5 each, beta_miss = 3/5 each.
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Constant(2, 1, 2.0);
  p.miss = Eigen::VectorXd::Ones(2);
  ExpectAllThree(p, Eigen::MatrixXd::Constant(2, 1, 0.4), Eigen::VectorXd::Constant(2, 0.6));
}

TEST(JpdaMarginalsTest, SharedMeasurementSplitsInProportionToWeights) {
  // Weights 3 and 1, miss 1: events 1, 3, 1; Z = 5. beta = 3/5 and 1/5 (the
  // 3:1 of the weights), T0 misses when T1 takes it or nobody does: 2/5,
  // T1 misses in the other two: 4/5.
  JpdaProblem p;
  p.weight = (Eigen::MatrixXd(2, 1) << 3.0, 1.0).finished();
  p.miss = Eigen::VectorXd::Ones(2);
  ExpectAllThree(p, (Eigen::MatrixXd(2, 1) << 0.6, 0.2).finished(),
                 (Eigen::VectorXd(2) << 0.4, 0.8).finished());
}

TEST(JpdaMarginalsTest, MissWeightEntersEveryEventOfItsTrack) {
  // Equal weights 1 but miss 1 and 3: events neither 1 * 3 = 3, T0 takes it
  // 1 * 3 = 3, T1 takes it 1 * 1 = 1; Z = 7. The track that is likelier to
  // miss claims less: 3/7 against 1/7.
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Ones(2, 1);
  p.miss = (Eigen::VectorXd(2) << 1.0, 3.0).finished();
  ExpectAllThree(p, (Eigen::MatrixXd(2, 1) << 3.0 / 7, 1.0 / 7).finished(),
                 (Eigen::VectorXd(2) << 4.0 / 7, 6.0 / 7).finished());
}

TEST(JpdaMarginalsTest, TwoByTwoByHand) {
  // weight = [[2, 1], [1, 2]], miss 1. Events: none 1; one pair 2, 1, 1, 2;
  // both pairs T0-M0 + T1-M1 = 4, T0-M1 + T1-M0 = 1. Z = 12.
  // T0: takes M0 in {2, 4} = 6/12, M1 in {1, 1} = 2/12, none in {1, 1, 2} =
  // 4/12; T1 symmetric.
  JpdaProblem p;
  p.weight = (Eigen::MatrixXd(2, 2) << 2.0, 1.0, 1.0, 2.0).finished();
  p.miss = Eigen::VectorXd::Ones(2);
  ExpectAllThree(p, (Eigen::MatrixXd(2, 2) << 0.5, 1.0 / 6, 1.0 / 6, 0.5).finished(),
                 Eigen::VectorXd::Constant(2, 1.0 / 3));
}

TEST(JpdaMarginalsTest, EmptyShapesAndUngatedTracks) {
  for (auto [n, m] : {std::pair{0, 0}, {0, 3}, {3, 0}, {2, 2}}) {
    JpdaProblem p;
    p.weight = Eigen::MatrixXd::Zero(n, m);
    p.miss = Eigen::VectorXd::Constant(n, 0.4);
    for (const JpdaMarginals& r : {EnumerateJpdaMarginals(p), ExactJpdaMarginals(p), Compute(p)}) {
      EXPECT_EQ(r.beta.rows(), n);
      EXPECT_EQ(r.beta.cols(), m);
      EXPECT_TRUE(r.beta.isZero(0.0));
      EXPECT_TRUE(r.beta_miss.isOnes(0.0));
    }
  }
}

// ---------------------------------------------------------------------------
// Against enumeration.

TEST(ExactJpdaMarginalsTest, EqualsEnumerationOnRandomProblemsBothOrientations) {
  std::mt19937 rng(20261214);
  const double densities[] = {0.15, 0.4, 0.7, 1.0};
  int tall = 0, wide = 0;
  for (int n = 1; n <= 6; ++n) {
    for (int m = 0; m <= 7; ++m) {
      for (int trial = 0; trial < 12; ++trial) {
        const JpdaProblem p = RandomProblem(rng, n, m, densities[trial % 4]);
        const JpdaMarginals exact = ExactJpdaMarginals(p);
        const JpdaMarginals reference = EnumerateJpdaMarginals(p);
        ASSERT_LT(MaxAbsDiff(exact, reference), 1e-9) << n << "x" << m << " trial " << trial << "\n"
                                                      << p.weight;
        ExpectProbabilities(exact);
        (n < m ? wide : tall) += 1;
      }
    }
  }
  EXPECT_GT(wide, 100);  // inner side = tracks
  EXPECT_GT(tall, 100);  // inner side = measurements
}

TEST(ExactJpdaMarginalsTest, TransposedProblemGivesTransposedMarginals) {
  // With miss = 1 a track and a measurement play the same part, so solving
  // the transpose swaps the orientation of the recursion and must give
  // beta^T, with the leftover measurements as the transposed misses.
  std::mt19937 rng(7);
  for (auto [n, m] : {std::pair{3, 9}, {5, 5}, {12, 13}, {13, 12}, {4, 16}}) {
    JpdaProblem p = RandomProblem(rng, n, m, 0.6, -1.0, 2.0);
    p.miss.setOnes();
    const JpdaMarginals a = ExactJpdaMarginals(p), b = ExactJpdaMarginals(Transposed(p));
    EXPECT_LT((a.beta.transpose() - b.beta).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::VectorXd leftover = Eigen::VectorXd::Ones(m) - a.beta.colwise().sum().transpose();
    EXPECT_LT((leftover - b.beta_miss).cwiseAbs().maxCoeff(), 1e-12);
    ExpectProbabilities(a);
    ExpectProbabilities(b);
  }
}

// Tracks and measurements dealt into `groups` groups; pairs gated only
// inside a group, so the gating graph has several clusters.
JpdaProblem MultiClusterProblem(std::mt19937& rng, int n, int m, int groups, double density) {
  JpdaProblem p = RandomProblem(rng, n, m, density);
  std::uniform_int_distribution<int> group(0, groups - 1);
  std::vector<int> track_group(n), meas_group(m);
  for (int& g : track_group) g = group(rng);
  for (int& g : meas_group) g = group(rng);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (track_group[i] != meas_group[j]) p.weight(i, j) = 0.0;
    }
  }
  return p;
}

TEST(ComputeJpdaMarginalsTest, EqualsEnumerationOnRandomMultiClusterProblems) {
  std::mt19937 rng(99);
  int multi = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::uniform_int_distribution<int> size(1, 8);
    const int n = size(rng), m = size(rng);
    const JpdaProblem p = MultiClusterProblem(rng, n, m, 1 + trial % 4, 0.4 + 0.2 * (trial % 4));
    const JpdaMarginals r = Compute(p);
    ASSERT_LT(MaxAbsDiff(r, EnumerateJpdaMarginals(p)), 1e-9) << p.weight;
    ExpectProbabilities(r);
    EXPECT_EQ(r.clusters, static_cast<int>(SplitIntoClusters(p.weight).size()));
    EXPECT_EQ(r.approximated_clusters, 0);
    EXPECT_EQ(r.error_bound, 0.0);
    if (r.clusters > 1) ++multi;
  }
  EXPECT_GT(multi, 80);
}

TEST(ComputeJpdaMarginalsTest, Statistics) {
  // Clusters {T0, T2} x {M1, M3}, {T1} x {M0, M4}, {T3} x {} (see above) plus
  // {T4, T5} x {M2, M5, M6}: the largest is 2 x 3.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(6, 7);
  w(2, 3) = 0.5;
  w(0, 1) = 2.0;
  w(2, 1) = 1e-9;
  w(1, 4) = 3.0;
  w(1, 0) = 1e3;
  w(4, 2) = w(4, 5) = w(5, 5) = w(5, 6) = 1.0;
  const JpdaMarginals r = Compute({w, Eigen::VectorXd::Constant(6, 0.5)});
  EXPECT_EQ(r.clusters, 4);
  EXPECT_EQ(r.approximated_clusters, 0);
  EXPECT_EQ(r.largest_cluster_tracks, 2);
  EXPECT_EQ(r.largest_cluster_measurements, 3);
  EXPECT_EQ(r.beta_miss(3), 1.0);  // T3 gates nothing
  EXPECT_GT(r.beta.col(2).sum(), 0.0);  // M2 is gated by T4
  EXPECT_EQ(r.error_bound, 0.0);
}

// ---------------------------------------------------------------------------
// Approximation of clusters beyond max_exact_side.

TEST(ComputeJpdaMarginalsTest, ApproximationStaysWithinItsBound) {
  std::mt19937 rng(4242);
  int approximated = 0, meaningful = 0;
  for (int trial = 0; trial < 120; ++trial) {
    std::uniform_int_distribution<int> size(3, 7);
    const int n = size(rng), m = size(rng);
    // Weights over six decades: some pairs weak, some strong.
    const JpdaProblem p = RandomProblem(rng, n, m, 0.35 + 0.15 * (trial % 4), -4.0, 2.0);
    const int limit = 2 + trial % 2;
    const JpdaMarginals approx = Compute(p, limit);
    const JpdaMarginals exact = EnumerateJpdaMarginals(p);
    ExpectProbabilities(approx);
    EXPECT_LE(MaxAbsDiff(approx, exact), approx.error_bound + 1e-12) << p.weight;
    int too_big = 0;
    for (const AssociationCluster& c : SplitIntoClusters(p.weight)) {
      too_big += std::min(c.tracks.size(), c.measurements.size()) > static_cast<std::size_t>(limit);
    }
    EXPECT_EQ(approx.approximated_clusters, too_big);
    if (too_big > 0) {
      ++approximated;
      EXPECT_GT(approx.error_bound, 0.0);
      if (approx.error_bound < 1.0) ++meaningful;
    } else {
      EXPECT_EQ(approx.error_bound, 0.0);
    }
  }
  EXPECT_GT(approximated, 50);
  EXPECT_GT(meaningful, 10);
}

TEST(ComputeJpdaMarginalsTest, WeakBridgeBetweenStrongBlocksGivesSmallBound) {
  // Two fully ambiguous 3 x 3 blocks (w' 5..50) joined by one pair of
  // w' = 1e-6: one 6 x 6 cluster. With max_exact_side = 3 only the bridge is
  // dropped: bound 1e-6 / (1 + 1e-6), and the real error is smaller still.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> strong(5.0, 50.0);
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Zero(6, 6);
  p.miss = Eigen::VectorXd::Ones(6);
  for (int b = 0; b < 2; ++b) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) p.weight(3 * b + i, 3 * b + j) = strong(rng);
    }
  }
  p.weight(2, 3) = 1e-6;
  const JpdaMarginals approx = Compute(p, 3);
  EXPECT_EQ(approx.clusters, 1);
  EXPECT_EQ(approx.approximated_clusters, 1);
  EXPECT_NEAR(approx.error_bound, 1e-6 / (1 + 1e-6), 1e-18);
  const JpdaMarginals exact = EnumerateJpdaMarginals(p);
  const double error = MaxAbsDiff(approx, exact);
  EXPECT_LE(error, approx.error_bound);
  EXPECT_EQ(approx.beta(2, 3), 0.0);
  EXPECT_GT(exact.beta(2, 3), 0.0);
  // And with room for the whole cluster the answer is exact again.
  const JpdaMarginals whole = Compute(p, 6);
  EXPECT_EQ(whole.approximated_clusters, 0);
  EXPECT_LT(MaxAbsDiff(whole, exact), 1e-12);
}

// ---------------------------------------------------------------------------
// Extreme weights.

TEST(ExactJpdaMarginalsTest, UniformHugeAndTinyWeightsOnRectangularClusters) {
  // Six measurements competing for two tracks at w' = 1e200: the partial
  // events with no pair weigh 1 and those with two pairs 1e400, and both
  // matter, which scaling each layer by its maximum alone would lose.
  for (double w : {1e200, 1e-200, 1e300}) {
    for (auto [n, m] : {std::pair{6, 2}, {2, 6}, {5, 5}}) {
      JpdaProblem p;
      p.weight = Eigen::MatrixXd::Constant(n, m, w);
      p.miss = Eigen::VectorXd::Ones(n);
      const JpdaMarginals reference = LogDomainEnumeration(p);
      const JpdaMarginals exact = ExactJpdaMarginals(p);
      ExpectProbabilities(exact);
      EXPECT_LT(MaxAbsDiff(exact, reference), 1e-9) << w << " " << n << "x" << m;
      EXPECT_LT(MaxAbsDiff(Compute(p), reference), 1e-9);
      EXPECT_LT(MaxAbsDiff(EnumerateJpdaMarginals(p), reference), 1e-9);
    }
  }
}

TEST(ExactJpdaMarginalsTest, RowScalingByExtremeFactorsChangesNothing) {
  // Multiplying a track's weights and its miss by the same factor leaves
  // every marginal unchanged: the scaled problems must match the enumeration
  // of the unscaled one.
  std::mt19937 rng(11);
  const double factors[] = {1e200, 1e-200, 1e150, 1e-250, 1.0, 1e280};
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 5, m = 1 + (trial * 7) % 6;
    const JpdaProblem p = RandomProblem(rng, n, m, 0.7);
    JpdaProblem scaled = p;
    for (int i = 0; i < n; ++i) {
      const double f = factors[(i + trial) % 6];
      scaled.weight.row(i) *= f;
      scaled.miss(i) *= f;
    }
    const JpdaMarginals reference = EnumerateJpdaMarginals(p);
    EXPECT_LT(MaxAbsDiff(ExactJpdaMarginals(scaled), reference), 1e-9);
    EXPECT_LT(MaxAbsDiff(Compute(scaled), reference), 1e-9);
    EXPECT_LT(MaxAbsDiff(EnumerateJpdaMarginals(scaled), reference), 1e-9);
  }
}

TEST(ExactJpdaMarginalsTest, MixedExtremeWeightsMatchLogDomainEnumeration) {
  std::mt19937 rng(5);
  const double levels[] = {1e200, 1e-200, 1e100, 1e-100, 1.0, 1e260, 1e-300, 3.7};
  const double misses[] = {1.0, 1e-150, 1e150, 0.3};
  std::uniform_int_distribution<int> level(0, 7), miss(0, 3);
  std::uniform_real_distribution<double> coin(0.0, 1.0), jitter(0.5, 2.0);
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 1 + trial % 6, m = 1 + (trial / 6) % 6;
    JpdaProblem p;
    p.weight = Eigen::MatrixXd::Zero(n, m);
    p.miss.resize(n);
    for (int i = 0; i < n; ++i) {
      p.miss(i) = misses[miss(rng)];
      for (int j = 0; j < m; ++j) {
        if (coin(rng) < 0.75) p.weight(i, j) = levels[level(rng)] * jitter(rng);
      }
    }
    const JpdaMarginals reference = LogDomainEnumeration(p);
    const JpdaMarginals exact = ExactJpdaMarginals(p);
    ExpectProbabilities(exact);
    ASSERT_LT(MaxAbsDiff(exact, reference), 1e-9) << p.weight << "\nmiss " << p.miss.transpose();
    EXPECT_LT(MaxAbsDiff(Compute(p), reference), 1e-9);
    EXPECT_LT(MaxAbsDiff(EnumerateJpdaMarginals(p), reference), 1e-9);
  }
}

TEST(ExactJpdaMarginalsTest, HugeWeightsOnALargeAmbiguousCluster) {
  // 12 x 14 with likelihood ratios up to e^600 (what the associator passes
  // at most) next to 1e-100: finite, normalised, and equal to the same
  // problem solved in the transposed orientation.
  std::mt19937 rng(8);
  JpdaProblem p = RandomProblem(rng, 12, 14, 0.8, -100.0, 260.0);
  p.miss.setOnes();
  const JpdaMarginals a = ExactJpdaMarginals(p), b = ExactJpdaMarginals(Transposed(p));
  ExpectProbabilities(a);
  ExpectProbabilities(b);
  EXPECT_LT((a.beta.transpose() - b.beta).cwiseAbs().maxCoeff(), 1e-12);
}

// ---------------------------------------------------------------------------
// Validation.

absl::Status ErrorOf(const JpdaProblem& p, int max_exact_side = 14) {
  JpdaOptions options;
  options.max_exact_side = max_exact_side;
  return ComputeJpdaMarginals(p, options).status();
}

TEST(ComputeJpdaMarginalsTest, RejectsInvalidInputNamingTheProblem) {
  JpdaProblem good;
  good.weight = Eigen::MatrixXd::Ones(2, 3);
  good.miss = Eigen::VectorXd::Constant(2, 0.5);
  ASSERT_TRUE(ErrorOf(good).ok());

  auto expect = [](const absl::Status& s, const std::string& text) {
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_THAT(std::string(s.message()), HasSubstr(text));
  };
  JpdaProblem p = good;
  p.miss.resize(3);
  p.miss.setOnes();
  expect(ErrorOf(p), "weight has 2 rows (tracks) but miss has 3 entries");

  const double bad_weights[] = {-0.5, std::nan(""), std::numeric_limits<double>::infinity()};
  for (double w : bad_weights) {
    p = good;
    p.weight(1, 2) = w;
    expect(ErrorOf(p), "weight(1, 2)");
    expect(ErrorOf(p), "must be finite and >= 0");
  }
  const double bad_misses[] = {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()};
  for (double q : bad_misses) {
    p = good;
    p.miss(1) = q;
    expect(ErrorOf(p), "miss(1)");
    expect(ErrorOf(p), "must be finite and > 0");
  }
  expect(ErrorOf(good, 0), "max_exact_side = 0 must be in [1, 20]");
  expect(ErrorOf(good, kMaxExactSide + 1), "max_exact_side = 21");
  EXPECT_TRUE(ErrorOf(good, 1).ok());
  EXPECT_TRUE(ErrorOf(good, kMaxExactSide).ok());
}

// ---------------------------------------------------------------------------
// Large exact clusters.

TEST(ExactJpdaMarginalsTest, TwelveByTwelveFullyAmbiguousSymmetric) {
  // Every pair w = 3, miss 1: all tracks alike, all measurements alike. With
  // Z = sum_p C(12,p)^2 p! 3^p (p pairs: choose the tracks, the
  // measurements, match them), a track misses in the events of the other 11
  // tracks: sum_p C(11,p) C(12,p) p! 3^p.
  const int n = 12;
  const double w = 3.0;
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Constant(n, n, w);
  p.miss = Eigen::VectorXd::Ones(n);
  double z = 0.0, missed = 0.0;
  for (int k = 0; k <= n; ++k) {
    z += Binomial(n, k) * Binomial(n, k) * Factorial(k) * std::pow(w, k);
    missed += Binomial(n - 1, k) * Binomial(n, k) * Factorial(k) * std::pow(w, k);
  }
  const double expected_miss = missed / z;
  for (const JpdaMarginals& r : {ExactJpdaMarginals(p), Compute(p)}) {
    ExpectProbabilities(r);
    EXPECT_EQ(r.approximated_clusters, 0);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(r.beta_miss(i), expected_miss, 1e-13);
      for (int j = 0; j < n; ++j) EXPECT_NEAR(r.beta(i, j), (1.0 - expected_miss) / n, 1e-13);
    }
  }
}

TEST(ExactJpdaMarginalsTest, TwelveByTwelveRandomFullyAmbiguous) {
  std::mt19937 rng(12);
  JpdaProblem p = RandomProblem(rng, 12, 12, 1.0, 1.0, 4.0);
  p.miss.setConstant(0.3);
  const JpdaMarginals exact = ExactJpdaMarginals(p);
  ExpectProbabilities(exact);
  EXPECT_LT(MaxAbsDiff(Compute(p), exact), 1e-15);
  // Same problem through the other orientation (miss folded into weights).
  JpdaProblem unit = p;
  unit.weight /= 0.3;
  unit.miss.setOnes();
  const JpdaMarginals t = ExactJpdaMarginals(Transposed(unit));
  EXPECT_LT((exact.beta.transpose() - t.beta).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace uavtrack::assign
