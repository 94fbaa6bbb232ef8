// The ground station's live table on a terminal: the board's latest tracks,
// redrawn in place at every frame.
#ifndef UAVTRACK_CLIENT_STATION_TABLE_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_TABLE_OUTPUT_H_

#include <cstdio>
#include <memory>

#include "client/station/frame_sink.h"

namespace uavtrack::client {

// Draws on `out` (stdout).
std::unique_ptr<FrameSink> MakeTableOutput(std::FILE* out);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_TABLE_OUTPUT_H_
