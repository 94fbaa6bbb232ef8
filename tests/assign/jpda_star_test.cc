#include "lib/assign/jpda_star.h"

#include <cmath>

#include "gtest/gtest.h"

namespace uavtrack::assign {
namespace {

// Two tracks, two measurements: the events are {}, {1a}, {1b}, {2a}, {2b},
// {1a 2b}, {1b 2a}; JPDA* drops the lesser of the last two.
TEST(JpdaStarTest, TwoByTwoInClosedForm) {
  JpdaProblem p;
  p.weight.resize(2, 2);
  p.weight << 4.0, 1.0,  //
      2.0, 3.0;
  p.miss = Eigen::Vector2d(0.5, 0.25);
  const std::optional<JpdaMarginals> star = BestPermutationJpdaMarginals(p, 100);
  ASSERT_TRUE(star.has_value());
  // Event weights: {} .125, {1a} 4*.25, {1b} 1*.25, {2a} .5*2, {2b} .5*3,
  // {1a 2b} 12 (kept), {1b 2a} 2 (dropped).
  const double e0 = 0.125, e1a = 1.0, e1b = 0.25, e2a = 1.0, e2b = 1.5, e1a2b = 12.0;
  const double total = e0 + e1a + e1b + e2a + e2b + e1a2b;
  EXPECT_NEAR(star->beta(0, 0), (e1a + e1a2b) / total, 1e-12);
  EXPECT_NEAR(star->beta(0, 1), e1b / total, 1e-12);
  EXPECT_NEAR(star->beta(1, 0), e2a / total, 1e-12);
  EXPECT_NEAR(star->beta(1, 1), (e2b + e1a2b) / total, 1e-12);
  EXPECT_NEAR(star->beta_miss(0), (e0 + e2a + e2b) / total, 1e-12);
  EXPECT_NEAR(star->beta_miss(1), (e0 + e1a + e1b) / total, 1e-12);
}

TEST(JpdaStarTest, WithoutPermutationsItEqualsJpda) {
  // One track: no two events share their sets, so nothing is pruned.
  JpdaProblem p;
  p.weight.resize(1, 3);
  p.weight << 1.0, 0.0, 7.0;
  p.miss = Eigen::VectorXd::Constant(1, 0.3);
  const std::optional<JpdaMarginals> star = BestPermutationJpdaMarginals(p, 100);
  const JpdaMarginals jpda = EnumerateJpdaMarginals(p);
  ASSERT_TRUE(star.has_value());
  EXPECT_TRUE(star->beta.isApprox(jpda.beta, 1e-12));
  EXPECT_NEAR(star->beta_miss(0), jpda.beta_miss(0), 1e-12);
}

TEST(JpdaStarTest, CountsEventsAndRefusesTooMany) {
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Ones(3, 3);
  p.miss = Eigen::VectorXd::Ones(3);
  // sum_k C(3,k)^2 k! = 1 + 9 + 18 + 6.
  EXPECT_EQ(CountJointEvents(p, 1000), 34);
  EXPECT_EQ(CountJointEvents(p, 10), 11);
  EXPECT_FALSE(BestPermutationJpdaMarginals(p, 33).has_value());
  EXPECT_TRUE(BestPermutationJpdaMarginals(p, 34).has_value());
}

TEST(JpdaStarTest, HugeWeightRatiosStayFinite) {
  JpdaProblem p;
  p.weight.resize(2, 2);
  p.weight << 1e300, 1e-300,  //
      1e-300, 1e300;
  p.miss = Eigen::Vector2d(1e-300, 1.0);
  const std::optional<JpdaMarginals> star = BestPermutationJpdaMarginals(p, 100);
  ASSERT_TRUE(star.has_value());
  EXPECT_NEAR(star->beta(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(star->beta(1, 1), 1.0, 1e-12);
  EXPECT_TRUE(star->beta.allFinite());
}

}  // namespace
}  // namespace uavtrack::assign
