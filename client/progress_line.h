// The replay's progress bar: one line for a terminal, redrawn in place
// ("\r", the line, clear to its end), so it must never wrap: a wrapped line
// leaves its first part behind at every redraw.
#ifndef UAVTRACK_CLIENT_PROGRESS_LINE_H_
#define UAVTRACK_CLIENT_PROGRESS_LINE_H_

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace uavtrack::client {

// "[#####     ] 120/1305 scans  45.2 scans/s  ETA 26 s" for `sent` of
// `total` scans after `elapsed_s` (no rate nor ETA in the first half
// second); `ending`, when not empty, replaces the ETA ("done",
// "interrupted"). At most `columns` - 1 characters
// (the last column stays empty: a terminal may wrap on writing it), the bar
// as wide as the text leaves room for (at most 40), no bar when fewer than
// 10 columns are left for it, the text itself cut at the end when even it
// is too wide. `columns` 0 (no terminal) counts as 80.
std::string ProgressLine(size_t sent, size_t total, double elapsed_s, int columns, absl::string_view ending = "");

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_PROGRESS_LINE_H_
