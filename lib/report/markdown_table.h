// Markdown tables: the report's tables are read both rendered (on a web
// page) and raw (in a terminal), so columns are padded to line up in both.
#ifndef UAVTRACK_REPORT_MARKDOWN_TABLE_H_
#define UAVTRACK_REPORT_MARKDOWN_TABLE_H_

#include <string>
#include <vector>

namespace uavtrack::report {

// A table with the header row, the separator and one line per row, each
// cell padded to its column's widest cell (at least 3 characters, so that the
// separator is valid markdown); rows shorter than the header get empty cells.
// A row longer than the header widens the table to the longest row, the
// header getting empty cells, so that no cell is ever dropped. '|' inside a
// cell is escaped as "\|". Widths count bytes, so a cell with multi-byte
// UTF-8 characters is padded less than it looks.
std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows);

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_MARKDOWN_TABLE_H_
