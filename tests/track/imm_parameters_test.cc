#include "lib/track/imm_parameters.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::track {
namespace {

using testing_util::IsOk;

TEST(ImmParametersTest, DefaultTransitionIsStochasticWithTheStayProbability) {
  const filter::ImmParameters p = ImmParametersFromConfig(v1::TrackerConfig());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.transition.row(i).sum(), 1.0, 1e-15);
    EXPECT_DOUBLE_EQ(p.transition(i, i), 0.95);
  }
  EXPECT_NEAR(p.transition(0, 2), 0.025, 1e-15);
  EXPECT_DOUBLE_EQ(p.q[0], 0.3);
  EXPECT_DOUBLE_EQ(p.q[2], 5.0);
  EXPECT_DOUBLE_EQ(p.measurement_noise(1, 1), 0.15 * 0.15);
  EXPECT_DOUBLE_EQ(p.measurement_noise(0, 1), 0.0);
}

TEST(ImmParametersTest, ExplicitTransitionAndInitialProbabilitiesAreUsed) {
  v1::TrackerConfig c;
  for (double v : {0.8, 0.1, 0.1, 0.2, 0.7, 0.1, 0.0, 0.5, 0.5}) c.mutable_motion()->add_transition(v);
  for (double v : {0.5, 0.3, 0.2}) c.mutable_motion()->add_initial_model_probabilities(v);
  ASSERT_THAT(config::ValidateTrackerConfig(c), IsOk());
  const filter::ImmParameters p = ImmParametersFromConfig(c);
  EXPECT_DOUBLE_EQ(p.transition(1, 0), 0.2);
  EXPECT_DOUBLE_EQ(p.transition(2, 2), 0.5);
  EXPECT_EQ(InitialModelProbabilities(c), Eigen::Vector3d(0.5, 0.3, 0.2));
  EXPECT_EQ(InitialModelProbabilities(v1::TrackerConfig()), Eigen::Vector3d::Constant(1.0 / 3.0));
}

}  // namespace
}  // namespace uavtrack::track
