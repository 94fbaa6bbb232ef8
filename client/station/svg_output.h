// The ground station's --svg: the confirmed tracks' history as an SVG map
// (lib/report/xy_plot_svg.h).
#ifndef UAVTRACK_CLIENT_STATION_SVG_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_SVG_OUTPUT_H_

#include <memory>
#include <string>

#include "client/station/frame_sink.h"

namespace uavtrack::client {

// Written at Close and on Flush.
std::unique_ptr<FrameSink> MakeSvgOutput(std::string path);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_SVG_OUTPUT_H_
