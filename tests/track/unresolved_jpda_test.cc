#include "lib/track/unresolved_jpda.h"

#include <cmath>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/track/jpda_associator.h"
#include "tests/testing/status_matchers.h"
#include "tests/track/hypothesis_builders.h"

namespace uavtrack::track {
namespace {

using testing_util::IsOk;
using track_testing::Pair;

// Sum over the feasible joint events of a plain problem (each row at most
// one column, each column at most one row): the normaliser and, unscaled,
// each (row, column)'s share of it.
struct Sums {
  double total = 0.0;
  Eigen::MatrixXd beta;
};

void Visit(const assign::JpdaProblem& p, int row, double w, std::vector<int>& choice, std::vector<char>& used,
           Sums& sums) {
  if (row == p.weight.rows()) {
    sums.total += w;
    for (int i = 0; i < row; ++i) {
      if (choice[i] >= 0) sums.beta(i, choice[i]) += w;
    }
    return;
  }
  choice[row] = -1;
  Visit(p, row + 1, w * p.miss(row), choice, used, sums);
  for (int j = 0; j < p.weight.cols(); ++j) {
    if (used[j] || p.weight(row, j) <= 0.0) continue;
    used[j] = 1;
    choice[row] = j;
    Visit(p, row + 1, w * p.weight(row, j), choice, used, sums);
    used[j] = 0;
  }
  choice[row] = -1;
}

Sums BruteForce(const assign::JpdaProblem& p) {
  Sums sums;
  sums.beta = Eigen::MatrixXd::Zero(p.weight.rows(), p.weight.cols());
  std::vector<int> choice(p.weight.rows(), -1);
  std::vector<char> used(p.weight.cols(), 0);
  Visit(p, 0, 1.0, choice, used, sums);
  return sums;
}

// The reference: the events with unresolved pairs are a mixture of plain
// problems. For every subset S of the pairs, with the weight
// prod_{p in S} u_p prod_{p not in S} (1 - u_p): the plain problem in which
// each pair of S is one row (its pair weights and miss) and the others
// stay two rows. Summed over the subsets by brute force.
UnresolvedMarginals Mixture(const assign::JpdaProblem& problem, const std::vector<ClusterPair>& pairs) {
  const int n = static_cast<int>(problem.miss.size());
  const int m = static_cast<int>(problem.weight.cols());
  UnresolvedMarginals out;
  out.beta = Eigen::MatrixXd::Zero(n, m);
  out.paired.assign(pairs.size(), Eigen::VectorXd::Zero(m));
  double total = 0.0;
  for (unsigned subset = 0; subset < (1u << pairs.size()); ++subset) {
    double factor = 1.0;
    std::vector<int> row_of;  // reduced row -> original row, or -(pair + 1)
    std::vector<char> dropped(n, 0);
    for (size_t p = 0; p < pairs.size(); ++p) {
      const bool merged = (subset >> p) & 1u;
      factor *= merged ? pairs[p].probability : 1.0 - pairs[p].probability;
      if (merged) dropped[pairs[p].row_a] = dropped[pairs[p].row_b] = 1;
    }
    for (int i = 0; i < n; ++i) {
      if (!dropped[i]) row_of.push_back(i);
    }
    for (size_t p = 0; p < pairs.size(); ++p) {
      if ((subset >> p) & 1u) row_of.push_back(-static_cast<int>(p) - 1);
    }
    assign::JpdaProblem reduced;
    reduced.weight = Eigen::MatrixXd::Zero(static_cast<int>(row_of.size()), m);
    reduced.miss = Eigen::VectorXd::Zero(static_cast<int>(row_of.size()));
    for (size_t r = 0; r < row_of.size(); ++r) {
      if (row_of[r] >= 0) {
        reduced.weight.row(r) = problem.weight.row(row_of[r]);
        reduced.miss(r) = problem.miss(row_of[r]);
      } else {
        const ClusterPair& pair = pairs[-row_of[r] - 1];
        reduced.weight.row(r) = pair.weight.transpose();
        reduced.miss(r) = pair.miss;
      }
    }
    const Sums sums = BruteForce(reduced);
    total += factor * sums.total;
    for (size_t r = 0; r < row_of.size(); ++r) {
      if (row_of[r] >= 0) {
        out.beta.row(row_of[r]) += factor * sums.beta.row(r);
      } else {
        out.paired[-row_of[r] - 1] += factor * sums.beta.row(r).transpose();
      }
    }
  }
  out.beta /= total;
  for (Eigen::VectorXd& v : out.paired) v /= total;
  return out;
}

assign::JpdaProblem RandomProblem(std::mt19937_64& rng, int n, int m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  assign::JpdaProblem p;
  p.weight = Eigen::MatrixXd::Zero(n, m);
  p.miss = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    p.miss(i) = 0.05 + u(rng);
    for (int j = 0; j < m; ++j) {
      if (u(rng) < 0.7) p.weight(i, j) = 10.0 * u(rng);
    }
  }
  return p;
}

ClusterPair RandomPair(std::mt19937_64& rng, int row_a, int row_b, int m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ClusterPair pair;
  pair.row_a = row_a;
  pair.row_b = row_b;
  pair.probability = u(rng);
  pair.miss = 0.05 + u(rng);
  pair.weight = Eigen::VectorXd::Zero(m);
  for (int j = 0; j < m; ++j) {
    if (u(rng) < 0.7) pair.weight(j) = 10.0 * u(rng);
  }
  return pair;
}

TEST(UnresolvedJpdaTest, WithoutPairsItIsPlainJpda) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const assign::JpdaProblem p = RandomProblem(rng, 1 + trial % 4, trial % 5);
    absl::StatusOr<UnresolvedMarginals> got = EnumerateUnresolvedJpda(p, {});
    ASSERT_THAT(got, IsOk());
    const assign::JpdaMarginals reference = assign::EnumerateJpdaMarginals(p);
    if (p.weight.cols() > 0) {
      EXPECT_LT((got->beta - reference.beta).cwiseAbs().maxCoeff(), 1e-12) << trial;
    }
  }
}

TEST(UnresolvedJpdaTest, EqualsTheMixtureOfPlainProblemsOnRandomClusters) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 4, m = trial % 5;
    const assign::JpdaProblem p = RandomProblem(rng, n, m);
    // Pairs of adjacent rows and of rows with another row between them.
    std::vector<ClusterPair> pairs = {n >= 3 && trial % 3 == 0 ? RandomPair(rng, 0, 2, m) : RandomPair(rng, 0, 1, m)};
    if (n >= 4 && trial % 2 == 0) {
      pairs.push_back(pairs[0].row_b == 2 ? RandomPair(rng, 1, 3, m) : RandomPair(rng, 2, n - 1, m));
    }
    absl::StatusOr<UnresolvedMarginals> got = EnumerateUnresolvedJpda(p, pairs);
    ASSERT_THAT(got, IsOk());
    const UnresolvedMarginals reference = Mixture(p, pairs);
    if (m == 0) continue;
    EXPECT_LT((got->beta - reference.beta).cwiseAbs().maxCoeff(), 1e-12) << trial;
    for (size_t k = 0; k < pairs.size(); ++k) {
      EXPECT_LT((got->paired[k] - reference.paired[k]).cwiseAbs().maxCoeff(), 1e-12) << trial;
    }
    // A track's probabilities (alone or in its pair) never pass 1.
    for (int i = 0; i < n; ++i) {
      double total = got->beta.row(i).sum();
      for (size_t k = 0; k < pairs.size(); ++k) {
        if (pairs[k].row_a == i || pairs[k].row_b == i) total += got->paired[k].sum();
      }
      EXPECT_LE(total, 1.0 + 1e-12);
    }
  }
}

// Two tracks (misses m_a, m_b; weights w_a, w_b on the one detection), one
// pair (probability u, weight w_p, miss m_p). The events and their weights:
//   both missed     (1 - u) m_a m_b + u m_p
//   a took it       (1 - u) w_a m_b
//   b took it       (1 - u) m_a w_b
//   the pair did    u w_p
TEST(UnresolvedJpdaTest, TwoTracksAndOneDetectionMatchTheClosedForm) {
  const double ma = 0.4, mb = 0.5, wa = 3.0, wb = 2.0, u = 0.3, wp = 6.0, mp = 0.45;
  assign::JpdaProblem p;
  p.weight = (Eigen::MatrixXd(2, 1) << wa, wb).finished();
  p.miss = (Eigen::VectorXd(2) << ma, mb).finished();
  ClusterPair pair;
  pair.row_a = 0;
  pair.row_b = 1;
  pair.probability = u;
  pair.weight = Eigen::VectorXd::Constant(1, wp);
  pair.miss = mp;
  absl::StatusOr<UnresolvedMarginals> got = EnumerateUnresolvedJpda(p, {pair});
  ASSERT_THAT(got, IsOk());
  const double z = (1 - u) * ma * mb + u * mp + (1 - u) * wa * mb + (1 - u) * ma * wb + u * wp;
  EXPECT_NEAR(got->beta(0, 0), (1 - u) * wa * mb / z, 1e-15);
  EXPECT_NEAR(got->beta(1, 0), (1 - u) * ma * wb / z, 1e-15);
  EXPECT_NEAR(got->paired[0](0), u * wp / z, 1e-15);
}

TEST(UnresolvedJpdaTest, AtProbabilityOneOnlyThePairsEventsRemain) {
  assign::JpdaProblem p;
  p.weight = (Eigen::MatrixXd(2, 2) << 5.0, 1.0, 2.0, 4.0).finished();
  p.miss = Eigen::VectorXd::Constant(2, 0.5);
  ClusterPair pair;
  pair.row_a = 0;
  pair.row_b = 1;
  pair.probability = 1.0;
  pair.weight = (Eigen::VectorXd(2) << 3.0, 1.0).finished();
  pair.miss = 0.5;
  absl::StatusOr<UnresolvedMarginals> got = EnumerateUnresolvedJpda(p, {pair});
  ASSERT_THAT(got, IsOk());
  EXPECT_EQ(got->beta.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(got->paired[0](0), 3.0 / 4.5, 1e-15);
  EXPECT_NEAR(got->paired[0](1), 1.0 / 4.5, 1e-15);
}

TEST(UnresolvedJpdaTest, MalformedPairsAreRefused) {
  assign::JpdaProblem p;
  p.weight = Eigen::MatrixXd::Constant(3, 1, 1.0);
  p.miss = Eigen::VectorXd::Constant(3, 0.5);
  ClusterPair pair;
  pair.row_a = 0;
  pair.row_b = 1;
  pair.probability = 0.5;
  pair.weight = Eigen::VectorXd::Constant(1, 1.0);
  ClusterPair sharing = pair;
  sharing.row_a = 1;
  sharing.row_b = 2;
  EXPECT_EQ(EnumerateUnresolvedJpda(p, {pair, sharing}).status().code(), absl::StatusCode::kInvalidArgument);
  ClusterPair reversed = pair;
  std::swap(reversed.row_a, reversed.row_b);
  EXPECT_EQ(EnumerateUnresolvedJpda(p, {reversed}).status().code(), absl::StatusCode::kInvalidArgument);
  ClusterPair improbable = pair;
  improbable.probability = 1.5;
  EXPECT_EQ(EnumerateUnresolvedJpda(p, {improbable}).status().code(), absl::StatusCode::kInvalidArgument);
  ClusterPair short_weights = pair;
  short_weights.weight = Eigen::VectorXd::Constant(2, 1.0);
  EXPECT_EQ(EnumerateUnresolvedJpda(p, {short_weights}).status().code(), absl::StatusCode::kInvalidArgument);
}

// Through the associator: the pair's detection updates both tracks, shifted
// by their halves of the separation, and is claimed once.
TEST(UnresolvedJpdaTest, TheAssociatorGivesThePairsDetectionToBothTracksShifted) {
  v1::JpdaConfig config;
  config.set_detection_probability(0.6);
  config.set_clutter_density(1e-3);
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 1;
  table.gate_probability = {0.99, 0.99};
  table.gated = {Pair(0, 0, std::log(0.1)), Pair(1, 0, std::log(0.1))};
  UnresolvedPair pair;
  pair.track_a = 0;
  pair.track_b = 1;
  pair.probability = 0.8;
  pair.half_separation = Eigen::Vector3d(0.3, 0.0, 0.0);
  pair.detections = {0};
  pair.log_likelihoods = {std::log(0.5)};
  table.unresolved = {pair};
  absl::StatusOr<Association> a = JpdaAssociator(config).Associate(table);
  ASSERT_THAT(a, IsOk());
  ASSERT_EQ(a->track_weights[0].size(), 2u);  // alone, and as the pair
  ASSERT_EQ(a->track_weights[1].size(), 2u);
  const DetectionWeight& a_paired = a->track_weights[0][1];
  const DetectionWeight& b_paired = a->track_weights[1][1];
  EXPECT_EQ(a_paired.shift, Eigen::Vector3d(0.3, 0.0, 0.0));
  EXPECT_EQ(b_paired.shift, Eigen::Vector3d(-0.3, 0.0, 0.0));
  EXPECT_EQ(a_paired.probability, b_paired.probability);
  EXPECT_EQ(a->track_weights[0][0].shift, Eigen::Vector3d::Zero());
  // The closed form above with P_D N / lambda: w_a = w_b = 60, w_p = 300.
  const double miss = 1.0 - 0.6 * 0.99, u = 0.8;
  const double z = (1 - u) * (miss * miss + 2 * 60.0 * miss) + u * (miss + 300.0);
  EXPECT_NEAR(a_paired.probability, u * 300.0 / z, 1e-12);
  EXPECT_NEAR(a->claimed[0], u * 300.0 / z + 2 * (1 - u) * 60.0 * miss / z, 1e-12);
}

// A cluster with a pair but too many joint events to enumerate is solved as
// plain JPDA, and counted.
TEST(UnresolvedJpdaTest, AClusterTooLargeToEnumerateIsSolvedAsPlainJpda) {
  const int n = 8, m = 10;
  HypothesisTable table;
  table.tracks = n;
  table.detections = m;
  table.gate_probability.assign(n, 0.99);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) table.gated.push_back(Pair(i, j, -0.1 * (i + j)));
  }
  HypothesisTable with_pair = table;
  UnresolvedPair pair;
  pair.track_a = 0;
  pair.track_b = 1;
  pair.probability = 0.9;
  for (int j = 0; j < m; ++j) {
    pair.detections.push_back(j);
    pair.log_likelihoods.push_back(0.0);
  }
  with_pair.unresolved = {pair};
  const JpdaAssociator associator{v1::JpdaConfig()};
  absl::StatusOr<Association> plain = associator.Associate(table);
  absl::StatusOr<Association> got = associator.Associate(with_pair);
  ASSERT_THAT(plain, IsOk());
  ASSERT_THAT(got, IsOk());
  EXPECT_EQ(got->unresolved_too_large, 1);
  EXPECT_EQ(got->unresolved_clusters, 0);
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(got->track_weights[i].size(), plain->track_weights[i].size());
    for (size_t k = 0; k < plain->track_weights[i].size(); ++k) {
      EXPECT_EQ(got->track_weights[i][k].probability, plain->track_weights[i][k].probability);
      EXPECT_FALSE(got->track_weights[i][k].unresolved);
    }
  }
}

TEST(UnresolvedJpdaTest, TheAssociatorRefusesAMalformedUnresolvedPair) {
  HypothesisTable table;
  table.tracks = 2;
  table.detections = 1;
  table.gate_probability = {0.99, 0.99};
  table.gated = {Pair(0, 0, 0.0), Pair(1, 0, 0.0)};
  UnresolvedPair pair;
  pair.track_a = 0;
  pair.track_b = 1;
  pair.probability = 0.5;
  pair.detections = {0};
  pair.log_likelihoods = {0.0};
  table.unresolved = {pair};
  const JpdaAssociator associator{v1::JpdaConfig()};
  ASSERT_THAT(associator.Associate(table), IsOk());
  table.unresolved[0].track_b = 2;  // no such track
  EXPECT_EQ(associator.Associate(table).status().code(), absl::StatusCode::kInvalidArgument);
  table.unresolved[0].track_b = 1;
  table.unresolved[0].log_likelihoods = {std::nan("")};
  EXPECT_EQ(associator.Associate(table).status().code(), absl::StatusCode::kInvalidArgument);
  table.unresolved[0].log_likelihoods = {0.0};
  table.unresolved[0].probability = -0.1;
  EXPECT_EQ(associator.Associate(table).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavtrack::track
