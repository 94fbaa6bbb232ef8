// Reading markdown tables back in tests: the cells of one table line.
#ifndef UAVTRACK_TESTS_TESTING_MARKDOWN_CELLS_H_
#define UAVTRACK_TESTS_TESTING_MARKDOWN_CELLS_H_

#include <string>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/string_view.h"

namespace uavtrack::testing_util {

// The cells of a line "| a | b |", trimmed, split at '|' not preceded by
// '\'; escapes are kept, so "a\|b" stays one cell.
inline std::vector<std::string> MarkdownCells(absl::string_view line) {
  std::vector<std::string> cells;
  std::string cell;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|' && line[i - 1] != '\\') {
      cells.push_back(std::string(absl::StripAsciiWhitespace(cell)));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_MARKDOWN_CELLS_H_
