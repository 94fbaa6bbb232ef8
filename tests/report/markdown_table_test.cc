// The table is read back line by line and cell by cell: what a terminal
// shows (equal-length lines) and what a markdown renderer parses (cells
// between unescaped '|').
#include "lib/report/markdown_table.h"

#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/markdown_cells.h"

namespace uavtrack::report {
namespace {

using ::testing::ElementsAre;
using ::testing::Each;
using ::testing::SizeIs;

std::vector<std::string> Lines(const std::string& table) {
  EXPECT_FALSE(table.empty());
  EXPECT_EQ(table.back(), '\n') << "every line, the last included, ends with a newline";
  std::vector<std::string> lines = absl::StrSplit(table, '\n');
  lines.pop_back();  // after the final newline
  return lines;
}

// The cells of one line, trimmed, split at '|' not preceded by '\'; the
// escapes are kept, so "a\|b" stays one cell.
std::vector<std::string> Cells(const std::string& line) {
  EXPECT_GE(line.size(), 2u);
  EXPECT_EQ(line.front(), '|') << line;
  EXPECT_EQ(line.back(), '|') << line;
  return testing_util::MarkdownCells(line);
}

std::vector<size_t> Lengths(const std::vector<std::string>& lines) {
  std::vector<size_t> out;
  for (const std::string& line : lines) out.push_back(line.size());
  return out;
}

TEST(MarkdownTableTest, HeaderSeparatorAndRowsExactly) {
  const std::string table = MarkdownTable({"cfg", "TP"}, {{"MR", "318"}, {"S1", "9"}});
  EXPECT_EQ(table,
            "| cfg | TP  |\n"
            "|-----|-----|\n"
            "| MR  | 318 |\n"
            "| S1  | 9   |\n");
}

TEST(MarkdownTableTest, ColumnsTakeTheWidestCellAndAtLeastThree) {
  const std::string table = MarkdownTable({"a", "long header"}, {{"wide cell here", "x"}, {"y", "z"}});
  const std::vector<std::string> lines = Lines(table);
  ASSERT_THAT(lines, SizeIs(4));
  EXPECT_EQ(lines[0], "| a              | long header |");
  EXPECT_EQ(lines[1], "|----------------|-------------|");
  EXPECT_EQ(lines[2], "| wide cell here | x           |");
  EXPECT_EQ(lines[3], "| y              | z           |");
}

TEST(MarkdownTableTest, AllLinesHaveEqualLengthAndColumnsLineUp) {
  const std::vector<std::vector<std::string>> rows = {
      {"1", "22", "333"}, {"4444", "", "5"}, {"a b c d e f", "x", "long long long"}};
  const std::vector<std::string> lines = Lines(MarkdownTable({"h1", "header two", "3"}, rows));
  ASSERT_THAT(lines, SizeIs(2 + rows.size()));
  EXPECT_THAT(Lengths(lines), Each(lines[0].size()));
  // The column boundaries ('|') sit at the same offsets on every line.
  std::vector<size_t> bars;
  for (size_t i = 0; i < lines[0].size(); ++i) {
    if (lines[0][i] == '|') bars.push_back(i);
  }
  ASSERT_THAT(bars, SizeIs(4));
  for (const std::string& line : lines) {
    for (const size_t at : bars) EXPECT_EQ(line[at], '|') << line;
  }
  EXPECT_THAT(Cells(lines[4]), ElementsAre("a b c d e f", "x", "long long long"));
  EXPECT_THAT(Cells(lines[3]), ElementsAre("4444", "", "5"));
}

TEST(MarkdownTableTest, SeparatorIsDashesOnly) {
  const std::vector<std::string> lines = Lines(MarkdownTable({"x", "yyyyy"}, {{"1", "2"}}));
  ASSERT_THAT(lines, SizeIs(3));
  for (const std::string& cell : Cells(lines[1])) {
    EXPECT_GE(cell.size(), 3u);
    EXPECT_EQ(cell.find_first_not_of('-'), std::string::npos) << cell;
  }
}

TEST(MarkdownTableTest, PipesInCellsAreEscaped) {
  const std::string table = MarkdownTable({"a|b", "c"}, {{"x | y", "||"}});
  const std::vector<std::string> lines = Lines(table);
  ASSERT_THAT(lines, SizeIs(3));
  EXPECT_THAT(Cells(lines[0]), ElementsAre("a\\|b", "c"));
  EXPECT_THAT(Cells(lines[2]), ElementsAre("x \\| y", "\\|\\|"));
  // The escape counts in the width: lines still line up.
  EXPECT_THAT(Lengths(lines), Each(lines[0].size()));
  EXPECT_EQ(lines[2], "| x \\| y | \\|\\| |");
}

TEST(MarkdownTableTest, ShortRowsGetEmptyCells) {
  const std::vector<std::string> lines = Lines(MarkdownTable({"a", "b", "c"}, {{"1"}, {}, {"1", "2", "3"}}));
  ASSERT_THAT(lines, SizeIs(5));
  EXPECT_EQ(lines[2], "| 1   |     |     |");
  EXPECT_EQ(lines[3], "|     |     |     |");
  EXPECT_THAT(Cells(lines[2]), ElementsAre("1", "", ""));
  EXPECT_THAT(Lengths(lines), Each(lines[0].size()));
}

TEST(MarkdownTableTest, LongRowsWidenTheTableInsteadOfLosingCells) {
  const std::vector<std::string> lines =
      Lines(MarkdownTable({"a", "b"}, {{"1", "2", "three", "4"}, {"5"}}));
  ASSERT_THAT(lines, SizeIs(4));
  EXPECT_THAT(Cells(lines[0]), ElementsAre("a", "b", "", ""));
  EXPECT_THAT(Cells(lines[1]), SizeIs(4));
  EXPECT_THAT(Cells(lines[2]), ElementsAre("1", "2", "three", "4"));
  EXPECT_THAT(Cells(lines[3]), ElementsAre("5", "", "", ""));
  EXPECT_THAT(Lengths(lines), Each(lines[0].size()));
  EXPECT_EQ(lines[0], "| a   | b   |       |     |");
}

TEST(MarkdownTableTest, NoRowsIsHeaderAndSeparator) {
  EXPECT_EQ(MarkdownTable({"only"}, {}), "| only |\n|------|\n");
}

TEST(MarkdownTableTest, EmptyHeaderTakesTheRowsWidth) {
  const std::vector<std::string> lines = Lines(MarkdownTable({}, {{"x", "y"}}));
  ASSERT_THAT(lines, SizeIs(3));
  EXPECT_THAT(Cells(lines[0]), ElementsAre("", ""));
  EXPECT_THAT(Cells(lines[2]), ElementsAre("x", "y"));
}

}  // namespace
}  // namespace uavtrack::report
