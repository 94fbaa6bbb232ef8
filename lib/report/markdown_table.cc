#include "lib/report/markdown_table.h"

#include <algorithm>

#include "absl/strings/str_replace.h"

namespace uavtrack::report {
namespace {

std::string Line(const std::vector<std::string>& cells, const std::vector<size_t>& widths) {
  std::string line = "|";
  for (size_t c = 0; c < widths.size(); ++c) {
    const std::string cell = c < cells.size() ? cells[c] : "";
    line += " " + cell + std::string(widths[c] - cell.size(), ' ') + " |";
  }
  return line + "\n";
}

}  // namespace

std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
  auto escape = [](const std::vector<std::string>& cells) {
    std::vector<std::string> out;
    for (const std::string& cell : cells) out.push_back(absl::StrReplaceAll(cell, {{"|", "\\|"}}));
    return out;
  };
  std::vector<std::string> head = escape(header);
  std::vector<std::vector<std::string>> body;
  for (const auto& row : rows) body.push_back(escape(row));
  // A row longer than the header widens the table (extra header cells
  // empty) rather than losing its last cells.
  size_t columns = head.size();
  for (const auto& row : body) columns = std::max(columns, row.size());
  head.resize(columns);
  std::vector<size_t> widths(columns, 3);
  for (size_t c = 0; c < head.size(); ++c) {
    widths[c] = std::max(widths[c], head[c].size());
    for (const auto& row : body) {
      if (c < row.size()) widths[c] = std::max(widths[c], row[c].size());
    }
  }
  std::string out = Line(head, widths);
  out += "|";
  for (const size_t w : widths) out += std::string(w + 2, '-') + "|";
  out += "\n";
  for (const auto& row : body) out += Line(row, widths);
  return out;
}

}  // namespace uavtrack::report
