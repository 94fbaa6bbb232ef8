#include "lib/session/reorder_buffer.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::session {
namespace {

using ::testing::ElementsAre;
using testing_util::StatusIs;

TimedScan At(const std::string& sensor, int64_t t_ns) {
  TimedScan s;
  s.scan.sensor_id = sensor;
  s.scan.t_ns = t_ns;
  return s;
}

// "sensor@t" of each scan, in order.
std::vector<std::string> Names(const std::vector<TimedScan>& scans) {
  std::vector<std::string> out;
  for (const TimedScan& s : scans) out.push_back(s.scan.sensor_id + "@" + std::to_string(s.scan.t_ns));
  return out;
}

TEST(ReorderBufferTest, OneSensorsScansPassStraightThrough) {
  ReorderBuffer buffer(200);
  for (const int64_t t : {0, 100, 200}) {
    ASSERT_TRUE(buffer.Add(At("a", t)).ok());
    EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@" + std::to_string(t)));
  }
  EXPECT_EQ(buffer.pending(), 0u);
}

TEST(ReorderBufferTest, WaitsForTheSlowerSensorThenReleasesInTimeOrder) {
  ReorderBuffer buffer(1000);
  ASSERT_TRUE(buffer.Add(At("a", 0)).ok());
  ASSERT_TRUE(buffer.Add(At("b", 0)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@0", "b@0"));  // one instant, by sensor id
  ASSERT_TRUE(buffer.Add(At("a", 200)).ok());
  EXPECT_THAT(buffer.Add(At("a", 100)), StatusIs(absl::StatusCode::kInvalidArgument, "not later"));
  EXPECT_TRUE(buffer.TakeReady().empty());  // b may still send something before 200
  ASSERT_TRUE(buffer.Add(At("b", 150)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("b@150"));
  ASSERT_TRUE(buffer.Add(At("b", 250)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@200"));
  EXPECT_EQ(buffer.pending(), 1u);  // b@250 waits for a
  EXPECT_THAT(Names(buffer.TakeAll()), ElementsAre("b@250"));
}

TEST(ReorderBufferTest, ASilentSensorStallsNoOneLongerThanTheWindow) {
  ReorderBuffer buffer(200);
  ASSERT_TRUE(buffer.Add(At("a", 0)).ok());
  ASSERT_TRUE(buffer.Add(At("b", 0)).ok());
  buffer.TakeReady();
  // b falls silent; a's scans wait until they are 200 ns older than the newest.
  ASSERT_TRUE(buffer.Add(At("a", 100)).ok());
  EXPECT_TRUE(buffer.TakeReady().empty());
  ASSERT_TRUE(buffer.Add(At("a", 200)).ok());
  EXPECT_TRUE(buffer.TakeReady().empty());
  ASSERT_TRUE(buffer.Add(At("a", 300)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@100"));
  ASSERT_TRUE(buffer.Add(At("a", 500)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@200", "a@300"));
  // b's scan from before the window closed on it is late, and rejected.
  EXPECT_THAT(buffer.Add(At("b", 250)), StatusIs(absl::StatusCode::kOutOfRange, "late"));
  EXPECT_EQ(buffer.pending(), 1u);
  // ... while a later one is accepted.
  EXPECT_TRUE(buffer.Add(At("b", 400)).ok());
}

TEST(ReorderBufferTest, ExpectedSensorsAreWaitedForFromTheFirstScan) {
  ReorderBuffer buffer(1000, {"a", "b"});
  ASSERT_TRUE(buffer.Add(At("a", 0)).ok());
  EXPECT_TRUE(buffer.TakeReady().empty());
  ASSERT_TRUE(buffer.Add(At("b", 0)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@0", "b@0"));
  // Without the announcement, b's scan at the instant already processed is late.
  ReorderBuffer unannounced(1000);
  ASSERT_TRUE(unannounced.Add(At("a", 0)).ok());
  unannounced.TakeReady();
  EXPECT_THAT(unannounced.Add(At("b", 0)), StatusIs(absl::StatusCode::kOutOfRange, "late"));
}

// A sensor that is expected but never sends holds scans for at most the
// window of scan time; a client sending many scans inside that window must
// not fill the memory: past max_held_points the oldest go.
TEST(ReorderBufferTest, HeldPointsAreBoundedAndTheOldestGoFirst) {
  ReorderBuffer buffer(1'000'000, {"a", "silent"}, 25);
  for (int64_t t = 1; t <= 5; ++t) {
    TimedScan scan = At("a", t);
    scan.scan.points.resize(10);
    ASSERT_TRUE(buffer.Add(std::move(scan)).ok());
    const std::vector<TimedScan> ready = buffer.TakeReady();
    // Two scans (20 points) fit; the third pushes the oldest out.
    if (t <= 2) {
      EXPECT_TRUE(ready.empty());
    } else {
      EXPECT_THAT(Names(ready), ElementsAre("a@" + std::to_string(t - 2)));
    }
    EXPECT_LE(buffer.held_points(), 25);
  }
  // The silent sensor's scan from before is now late.
  EXPECT_THAT(buffer.Add(At("silent", 2)), StatusIs(absl::StatusCode::kOutOfRange, "late"));
  EXPECT_THAT(Names(buffer.TakeAll()), ElementsAre("a@4", "a@5"));
  EXPECT_EQ(buffer.held_points(), 0);
}

TEST(ReorderBufferTest, TimeGoingBackIsInvalidAndChangesNothing) {
  ReorderBuffer buffer(0);
  ASSERT_TRUE(buffer.Add(At("a", 100)).ok());
  EXPECT_THAT(buffer.Add(At("a", 100)), StatusIs(absl::StatusCode::kInvalidArgument, "not later than the previous"));
  EXPECT_THAT(buffer.Add(At("a", 50)), StatusIs(absl::StatusCode::kInvalidArgument, "sensor \"a\""));
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@100"));
  EXPECT_TRUE(buffer.Add(At("a", 101)).ok());
}

TEST(ReorderBufferTest, ExtremeTimesDoNotOverflow) {
  ReorderBuffer buffer(1'000'000'000);
  const int64_t min = std::numeric_limits<int64_t>::min();
  ASSERT_TRUE(buffer.Add(At("a", min)).ok());
  EXPECT_THAT(Names(buffer.TakeReady()), ElementsAre("a@" + std::to_string(min)));
  ASSERT_TRUE(buffer.Add(At("a", std::numeric_limits<int64_t>::max())).ok());
  EXPECT_EQ(buffer.TakeReady().size(), 1u);
}

}  // namespace
}  // namespace uavtrack::session
