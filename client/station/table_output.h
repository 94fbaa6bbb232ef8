// The ground station's live table on a terminal (layout: track_table.h),
// drawn on the terminal's alternate screen so that the user's own lines are
// untouched, and printed once more on the normal screen at exit, so that
// its last state stays in the scrollback.
//
// Each drawing moves the cursor home and writes every line followed by a
// clear to its end, then clears below the last: nothing of a longer earlier
// drawing stays, and nothing is blanked first (no flicker). It is drawn at
// each frame the board takes (at most ten times a second) and at each clock
// tick, frames or not, so a stopped feed shows as STALE. The terminal's
// size is read at each drawing. The station's lines to the user are shown
// in the table's last lines, and not written to stderr as well when stderr
// is that terminal (they would scroll the table).
#ifndef UAVTRACK_CLIENT_STATION_TABLE_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_TABLE_OUTPUT_H_

#include <cstdio>
#include <functional>
#include <memory>

#include "client/station/frame_sink.h"
#include "client/station/track_table.h"

namespace uavtrack::client {

struct TableOptions {
  // Whether the station's stderr is the terminal the table is drawn on.
  bool stderr_on_terminal = true;
  // The screen's size at each drawing.
  std::function<TableScreen()> screen;
  // The wall clock, for the frames' arrival.
  std::function<absl::Time()> now = [] { return absl::Now(); };
  // How many of the station's latest lines the table shows.
  size_t messages = 3;
};

// Draws on `out` (stdout), the size of the terminal it is, stderr's kind
// as it is.
std::unique_ptr<FrameSink> MakeTableOutput(std::FILE* out);
std::unique_ptr<FrameSink> MakeTableOutput(std::FILE* out, TableOptions options);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_TABLE_OUTPUT_H_
