#include "lib/assign/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "gtest/gtest.h"

namespace uavtrack::assign {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every partial one-to-one assignment, enumerated: the best (most allowed
// pairs, then least cost).
std::pair<int, double> BruteForce(const Eigen::MatrixXd& c) {
  const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
  std::pair<int, double> best{0, 0.0};
  std::vector<char> used(m, false);
  auto recurse = [&](auto&& self, int row, int pairs, double cost) -> void {
    if (row == n) {
      if (pairs > best.first || (pairs == best.first && cost < best.second)) best = {pairs, cost};
      return;
    }
    self(self, row + 1, pairs, cost);  // row left unassigned
    for (int j = 0; j < m; ++j) {
      if (used[j] || !std::isfinite(c(row, j))) continue;
      used[j] = true;
      self(self, row + 1, pairs + 1, cost + c(row, j));
      used[j] = false;
    }
  };
  recurse(recurse, 0, 0, 0.0);
  return best;
}

void ExpectConsistent(const Eigen::MatrixXd& c, const Assignment& a) {
  int pairs = 0;
  double cost = 0.0;
  for (int r = 0; r < c.rows(); ++r) {
    const int col = a.col_of_row[r];
    if (col == kUnassigned) continue;
    ASSERT_TRUE(std::isfinite(c(r, col)));
    ASSERT_EQ(a.row_of_col[col], r);
    ++pairs;
    cost += c(r, col);
  }
  EXPECT_EQ(pairs, a.pairs);
  EXPECT_NEAR(cost, a.cost, 1e-9);
}

TEST(LinearAssignmentTest, EqualsBruteForceOnEveryShapeUpToSixBySix) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> cost(-5.0, 20.0);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  int checked = 0;
  for (int n = 0; n <= 6; ++n) {
    for (int m = 0; m <= 6; ++m) {
      for (int trial = 0; trial < 60; ++trial) {
        const double forbidden = (trial % 4) * 0.25;  // 0 %, 25 %, 50 %, 75 % gated out
        Eigen::MatrixXd c(n, m);
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < m; ++j) c(i, j) = coin(rng) < forbidden ? kInf : cost(rng);
        if (trial % 10 == 9 && n > 0 && m > 0) c = c.array().round().matrix();  // ties
        const Assignment a = SolveAssignment(c);
        const auto [pairs, best] = BruteForce(c);
        SCOPED_TRACE(testing::Message() << n << "x" << m << " trial " << trial << "\n" << c);
        ExpectConsistent(c, a);
        EXPECT_EQ(a.pairs, pairs);
        EXPECT_NEAR(a.cost, best, 1e-9);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 49 * 60);
}

TEST(LinearAssignmentTest, PrefersMorePairsOverLowerCost) {
  // Row 0 alone could take column 0 at cost 1; two pairs (cost 100 + 100)
  // beat one.
  Eigen::MatrixXd c(2, 2);
  c << 1, 100, 100, kInf;
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.pairs, 2);
  EXPECT_EQ(a.col_of_row[0], 1);
  EXPECT_EQ(a.col_of_row[1], 0);
}

TEST(LinearAssignmentTest, ForbiddenEverywhereAssignsNothing) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Constant(3, 4, kInf);
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.pairs, 0);
  EXPECT_EQ(std::count(a.col_of_row.begin(), a.col_of_row.end(), kUnassigned), 3);
}

TEST(LinearAssignmentTest, NanIsForbiddenAndEmptyIsFine) {
  Eigen::MatrixXd c(1, 2);
  c << std::nan(""), 3.0;
  EXPECT_EQ(SolveAssignment(c).col_of_row[0], 1);
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd(0, 5)).pairs, 0);
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd(4, 0)).row_of_col.size(), 0u);
}

TEST(LinearAssignmentTest, HugeCostsDoNotOverflow) {
  // A span near 2 * DBL_MAX once made the forbidden-pair cost infinite and
  // the solver loop for ever.
  const double m = std::numeric_limits<double>::max();
  Eigen::MatrixXd c(2, 2);
  c << -m, m, m, kInf;
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.pairs, 2);
  EXPECT_EQ(a.col_of_row[0], 1);
  EXPECT_EQ(a.col_of_row[1], 0);
  Eigen::MatrixXd d(1, 2);
  d << m, -m;
  EXPECT_EQ(SolveAssignment(d).col_of_row[0], 1);
}

TEST(LinearAssignmentTest, TallMatricesAreSolvedToo) {
  Eigen::MatrixXd c(4, 2);
  c << 5, 9, 1, 8, 7, 2, 6, 6;
  const Assignment a = SolveAssignment(c);
  EXPECT_EQ(a.pairs, 2);
  EXPECT_DOUBLE_EQ(a.cost, 3.0);  // row 1 -> col 0, row 2 -> col 1
  EXPECT_EQ(a.row_of_col[0], 1);
  EXPECT_EQ(a.row_of_col[1], 2);
}

}  // namespace
}  // namespace uavtrack::assign
