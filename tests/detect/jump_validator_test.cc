#include "lib/detect/jump_validator.h"

#include "gtest/gtest.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::detect {
namespace {

using testing_util::kMs;

v1::JumpConfig TestJumpConfig() {
  v1::JumpConfig c;
  c.set_tau_min(0.5);
  c.set_v_max(10.0);
  return c;
}

TEST(JumpValidatorTest, NoReferenceKeepsEveryCandidate) {
  CandidateHistory history(1);
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 100 * kMs, {50, 0, 0}));
  history.Push({0, {}});  // previous scan without candidates
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 100 * kMs, {50, 0, 0}));
}

TEST(JumpValidatorTest, BoundIsVMaxTimesDtOrTauMin) {
  CandidateHistory history(1);
  history.Push({0, {{0, 0, 0}}});
  // dt = 0.1 s: bound = max(0.5, 1.0) = 1.0 m.
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 100 * kMs, {0.99, 0, 0}));
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 100 * kMs, {1.0, 0, 0}));
  EXPECT_FALSE(PassesJump(TestJumpConfig(), history, 100 * kMs, {1.01, 0, 0}));
  // dt = 0.02 s: v_max dt = 0.2 m, so tau_min = 0.5 m rules.
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 20 * kMs, {0.49, 0, 0}));
  EXPECT_FALSE(PassesJump(TestJumpConfig(), history, 20 * kMs, {0.51, 0, 0}));
}

TEST(JumpValidatorTest, OneNearbyPreviousCandidateIsEnough) {
  CandidateHistory history(1);
  history.Push({0, {{20, 0, 0}, {0, 0, 0}, {-20, 5, 0}}});
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 100 * kMs, {0, 0.8, 0}));
  EXPECT_FALSE(PassesJump(TestJumpConfig(), history, 100 * kMs, {10, 0, 0}));
}

TEST(JumpValidatorTest, OnlyThePreviousScanIsTheReference) {
  CandidateHistory history(5);
  history.Push({0, {{0, 0, 0}}});
  history.Push({100 * kMs, {{30, 0, 0}}});
  EXPECT_FALSE(PassesJump(TestJumpConfig(), history, 200 * kMs, {0, 0, 0}));
  EXPECT_TRUE(PassesJump(TestJumpConfig(), history, 200 * kMs, {30.5, 0, 0}));
}

TEST(JumpValidatorTest, DisabledLayerPassesEverything) {
  v1::JumpConfig c = TestJumpConfig();
  c.set_enabled(false);
  CandidateHistory history(1);
  history.Push({0, {{0, 0, 0}}});
  EXPECT_TRUE(PassesJump(c, history, 100 * kMs, {100, 0, 0}));
}

}  // namespace
}  // namespace uavtrack::detect
