#include "lib/config/field_checks.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack::config {
namespace {

using ::testing::HasSubstr;

TEST(FieldChecksTest, CheckAbove) {
  EXPECT_TRUE(CheckAbove("f", 1.0, 0.0, false).ok());
  EXPECT_FALSE(CheckAbove("f", 0.0, 0.0, false).ok());
  EXPECT_TRUE(CheckAbove("f", 0.0, 0.0, true).ok());
  EXPECT_THAT(CheckAbove("a.b", -2.0, 0.0, true).message(), HasSubstr("a.b = -2: must be >= 0"));
  EXPECT_THAT(CheckAbove("a.b", std::nan(""), 0.0, true).message(), HasSubstr("finite"));
}

TEST(FieldChecksTest, CheckInRange) {
  EXPECT_TRUE(CheckInRange("f", 1.0, 1.0, 2.0).ok());
  EXPECT_TRUE(CheckInRange("f", 2.0, 1.0, 2.0).ok());
  EXPECT_THAT(CheckInRange("x.y", 3.0, 1.0, 2.0).message(), HasSubstr("x.y = 3: must be in [1, 2]"));
  EXPECT_FALSE(CheckInRange("f", INFINITY, 1.0, 2.0).ok());
}

TEST(FieldChecksTest, CheckIntInRange) {
  EXPECT_TRUE(CheckIntInRange("n", 5, 1, 5).ok());
  EXPECT_THAT(CheckIntInRange("n", 0, 1, 5).message(), HasSubstr("n = 0: must be in [1, 5]"));
}

}  // namespace
}  // namespace uavtrack::config
