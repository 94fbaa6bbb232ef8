// Markdown tables: the report's tables are read both rendered (on a web
// page) and raw (in a terminal), so columns are padded to line up in both.
#ifndef UAVTRACK_REPORT_MARKDOWN_TABLE_H_
#define UAVTRACK_REPORT_MARKDOWN_TABLE_H_

#include <string>
#include <vector>

namespace uavtrack::report {

// A table with the header row, the separator and one line per row, each
// cell padded to its column's widest cell; rows shorter than the header get
// empty cells. '|' inside a cell is escaped.
std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows);

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_MARKDOWN_TABLE_H_
