#include "client/progress_line.h"

#include <algorithm>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack::client::progress_line_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(ProgressLineTest, NeverReachesTheLastColumnOfTheTerminal) {
  for (int columns : {0, 8, 20, 40, 59, 60, 61, 80, 120, 250}) {
    SCOPED_TRACE(columns);
    for (size_t sent : {size_t{0}, size_t{7}, size_t{1305}}) {
      const std::string line = ProgressLine(sent, 1305, 12.5, columns);
      EXPECT_LE(static_cast<int>(line.size()), (columns > 0 ? columns : 80) - 1) << line;
      EXPECT_EQ(line.find('\n'), std::string::npos);
    }
  }
}

TEST(ProgressLineTest, TheBarFillsTheRoomTheTextLeavesUpToForty) {
  // 60 columns: 59 characters, the text taking 34 of them, "[", "] " 3.
  const std::string half = ProgressLine(30, 60, 2.0, 60);
  EXPECT_EQ(half, "[###########           ] 30/60 scans  15.0 scans/s  ETA 2 s");
  EXPECT_EQ(half.size(), 59u);
  const std::string wide = ProgressLine(30, 60, 2.0, 250);
  EXPECT_THAT(wide, StartsWith("[" + std::string(20, '#') + std::string(20, ' ') + "] "));
  // No room for 10 columns of bar: the text alone, cut to fit.
  EXPECT_EQ(ProgressLine(30, 60, 2.0, 40), "30/60 scans  15.0 scans/s  ETA 2 s");
  EXPECT_EQ(ProgressLine(30, 60, 2.0, 20), "30/60 scans  15.0 s");
}

TEST(ProgressLineTest, AnEndingReplacesTheEta) {
  const std::string line = ProgressLine(12, 60, 1.2, 80, "interrupted");
  EXPECT_THAT(line, HasSubstr("12/60 scans  10.0 scans/s  interrupted"));
  EXPECT_THAT(line, Not(HasSubstr("ETA")));
  // No rate in the first half second: it would be one scan's.
  EXPECT_EQ(ProgressLine(1, 60, 0.01, 60), "[" + std::string(40, ' ') + "] 1/60 scans");
  // 59 - 3 - 23 columns of bar.
  EXPECT_EQ(ProgressLine(1, 60, 0.01, 60, "interrupted"), "[" + std::string(33, ' ') + "] 1/60 scans  interrupted");
}

}  // namespace
}  // namespace uavtrack::client::progress_line_test
