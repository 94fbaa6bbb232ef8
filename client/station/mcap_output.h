// The ground station's --mcap: every frame recorded for Foxglove Studio as
// it arrives (client/mcap_recording.h), a file per session when the
// station follows several tickets, one file a replacing session continues
// otherwise.
#ifndef UAVTRACK_CLIENT_STATION_MCAP_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_MCAP_OUTPUT_H_

#include <memory>
#include <string>

#include "client/station/frame_sink.h"

namespace uavtrack::client {

std::unique_ptr<FrameSink> MakeMcapOutput(std::string path, bool several);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_MCAP_OUTPUT_H_
