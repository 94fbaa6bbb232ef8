#include "lib/io/text_file.h"

#include <limits>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/double_bits.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::io {
namespace {

using ::testing::HasSubstr;
using testing_util::AwkwardDoubles;
using testing_util::Bits;

TEST(FormatDoubleTest, ReadsBackBitForBit) {
  for (const double v : AwkwardDoubles(100000, 1)) {
    const std::string text = FormatDouble(v);
    absl::StatusOr<double> back = ParseDouble("v", text);
    ASSERT_TRUE(back.ok()) << text << ": " << back.status();
    ASSERT_EQ(Bits(*back), Bits(v)) << text;
  }
}

TEST(FormatDoubleTest, WritesTheShortestText) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatDouble(-2.0), "-2");
  EXPECT_EQ(FormatDouble(-0.0), "-0");
  EXPECT_EQ(FormatDouble(1e300), "1e+300");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(FormatDoubles({1.5, -0.25, 3.0}, ","), "1.5,-0.25,3");
  EXPECT_EQ(FormatDoubles({}, ","), "");
}

TEST(DataLinesTest, SkipsBlankAndCommentLinesAndKeepsNumbers) {
  const auto lines = DataLines("a,b\r\n\n# comment\n  \nc,d\n  # indented comment\ne");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].number, 1);
  EXPECT_EQ(lines[0].text, "a,b");
  EXPECT_EQ(lines[1].number, 5);
  EXPECT_EQ(lines[1].text, "c,d");
  EXPECT_EQ(lines[2].number, 7);
  EXPECT_EQ(lines[2].text, "e");
}

TEST(ParseSecondsAsNsTest, IsExactForUnixTimes) {
  EXPECT_EQ(*ParseSecondsAsNs("t", "1700000000.100000001"), 1700000000100000001);
  EXPECT_EQ(*ParseSecondsAsNs("t", "1700000000.1"), 1700000000100000000);
  EXPECT_EQ(*ParseSecondsAsNs("t", "12"), 12000000000);
  EXPECT_EQ(*ParseSecondsAsNs("t", ".5"), 500000000);
  EXPECT_EQ(*ParseSecondsAsNs("t", "-1.25"), -1250000000);
  EXPECT_EQ(*ParseSecondsAsNs("t", "1.5e2"), 150000000000);
}

TEST(ParseSecondsAsNsTest, RejectsWhatIsNotATime) {
  for (const char* bad : {"", ".", "abc", "1.2.3", "1.0000000001", "1,5", "--1", "-+5", "- 5", "1 .5", "+-1"}) {
    auto t = ParseSecondsAsNs("t_s", bad);
    EXPECT_FALSE(t.ok()) << bad;
    EXPECT_THAT(t.status().message(), HasSubstr("t_s")) << bad;
  }
}

TEST(FormatNsAsSecondsTest, IsTheInverseOfParsing) {
  for (int64_t ns : {int64_t{0}, int64_t{1}, int64_t{1700000000100000001}, int64_t{-1250000000}}) {
    EXPECT_EQ(*ParseSecondsAsNs("t", FormatNsAsSeconds(ns)), ns) << FormatNsAsSeconds(ns);
  }
  EXPECT_EQ(FormatNsAsSeconds(1500000000), "1.500000000");
}

TEST(ParseNumberTest, NamesTheFieldInErrors) {
  EXPECT_EQ(*ParseInt64("n", " 42 "), 42);
  EXPECT_THAT(ParseInt64("index", "4x").status().message(), HasSubstr("index: not an integer: '4x'"));
  EXPECT_THAT(ParseDouble("x", "").status().message(), HasSubstr("x: not a number"));
}

TEST(TextFileTest, WritesAtomicallyAndReadsBack) {
  const std::string path = testing_util::MakeTempDir() + "/f.txt";
  ASSERT_TRUE(WriteTextFileAtomically(path, "hello\n").ok());
  EXPECT_EQ(*ReadTextFile(path), "hello\n");
  ASSERT_TRUE(WriteTextFileAtomically(path, "again\n").ok());
  EXPECT_EQ(*ReadTextFile(path), "again\n");
  EXPECT_EQ(ReadTextFile(path + ".missing").status().code(), absl::StatusCode::kNotFound);
}

TEST(TextFileTest, ADirectoryIsRefusedByName) {
  const std::string dir = testing_util::MakeTempDir();
  const absl::StatusOr<std::string> text = ReadTextFile(dir);
  EXPECT_EQ(text.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(text.status().message(), HasSubstr(dir + ": is a directory, not a file"));
}

}  // namespace
}  // namespace uavtrack::io
