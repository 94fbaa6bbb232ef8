#include "lib/detect/consistency_validator.h"

#include <cmath>

#include "gtest/gtest.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::detect {
namespace {

using testing_util::kMs;

v1::ConsistencyConfig TestConsistencyConfig() {
  v1::ConsistencyConfig c;
  c.set_enabled(true);
  c.set_m(2);
  c.set_k(4);
  c.set_d_cons(1.0);
  c.set_t_cons(0.5);
  return c;
}

// Scans every 100 ms up to t = 400 ms, one candidate each at x = xs[i].
CandidateHistory History(std::vector<double> xs) {
  CandidateHistory h(10);
  for (size_t i = 0; i < xs.size(); ++i) {
    ScanCandidates s{static_cast<int64_t>(i) * 100 * kMs, {}};
    if (!std::isnan(xs[i])) s.positions.push_back({xs[i], 0, 0});
    h.Push(s);
  }
  return h;
}

TEST(ConsistencyValidatorTest, CountsScansWithANearbyCandidate) {
  const double none = std::nan("");
  // Scans at 0..400 ms; query at 500 ms near x = 0.
  const CandidateHistory h = History({0.1, 5.0, none, 0.9, -0.2});
  EXPECT_EQ(CountConsistentScans(TestConsistencyConfig(), h, 500 * kMs, {0, 0, 0}), 2);  // 400 and 300 ms
  EXPECT_TRUE(PassesConsistency(TestConsistencyConfig(), h, 500 * kMs, {0, 0, 0}));
  v1::ConsistencyConfig strict = TestConsistencyConfig();
  strict.set_m(3);
  EXPECT_FALSE(PassesConsistency(strict, h, 500 * kMs, {0, 0, 0}));
}

TEST(ConsistencyValidatorTest, DistanceMustBeStrictlyBelowDCons) {
  const CandidateHistory h = History({0.0, 1.0});
  EXPECT_EQ(CountConsistentScans(TestConsistencyConfig(), h, 200 * kMs, {0, 0, 0}), 1);
}

TEST(ConsistencyValidatorTest, OlderThanTConsDoesNotCount) {
  // The scan at 0 ms is 0.5 s before the query: not younger than t_cons.
  const CandidateHistory h = History({0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(CountConsistentScans(TestConsistencyConfig(), h, 500 * kMs, {0, 0, 0}), 4);
  v1::ConsistencyConfig wide = TestConsistencyConfig();
  wide.set_k(10);
  EXPECT_EQ(CountConsistentScans(wide, h, 500 * kMs, {0, 0, 0}), 4);  // t_cons cuts at 4
  wide.set_t_cons(1.0);
  EXPECT_EQ(CountConsistentScans(wide, h, 500 * kMs, {0, 0, 0}), 5);
}

TEST(ConsistencyValidatorTest, OnlyTheLastKScansVote) {
  const CandidateHistory h = History({0.0, 0.0, 0.0, 0.0, 0.0});
  v1::ConsistencyConfig c = TestConsistencyConfig();
  c.set_t_cons(10.0);
  c.set_k(2);
  EXPECT_EQ(CountConsistentScans(c, h, 500 * kMs, {0, 0, 0}), 2);
}

TEST(ConsistencyValidatorTest, EachScanVotesOnce) {
  CandidateHistory h(5);
  h.Push({0, {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}}});
  EXPECT_EQ(CountConsistentScans(TestConsistencyConfig(), h, 100 * kMs, {0, 0, 0}), 1);
  EXPECT_FALSE(PassesConsistency(TestConsistencyConfig(), h, 100 * kMs, {0, 0, 0}));
}

TEST(ConsistencyValidatorTest, DisabledLayerPassesEverything) {
  v1::ConsistencyConfig c = TestConsistencyConfig();
  c.set_enabled(false);
  EXPECT_TRUE(PassesConsistency(c, CandidateHistory(1), 0, {0, 0, 0}));
}

}  // namespace
}  // namespace uavtrack::detect
