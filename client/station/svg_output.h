// The ground station's --svg: a map (lib/report/track_plot.h) of the
// confirmed tracks' history of every session it follows, with each sensor's
// path and heading from the frames' ego poses. Rewritten while frames come,
// so that a station killed outright (kill -9, a power cut) leaves a
// complete map a few seconds old at most.
#ifndef UAVTRACK_CLIENT_STATION_SVG_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_SVG_OUTPUT_H_

#include <memory>
#include <string>

#include "absl/time/time.h"
#include "client/station/frame_sink.h"
#include "lib/report/track_plot.h"

namespace uavtrack::client {

struct SvgOutputOptions {
  // A Tick rewrites the map when something changed since it was last
  // written and this long has passed (the station ticks about twice a
  // second, so the map is at most period + 0.5 s behind).
  absl::Duration period = absl::Seconds(2);
  report::TrackPlotOptions plot;
};

// Written by Tick (see SvgOutputOptions::period), on Flush (SIGUSR1) and at
// Close, each time whole: to `path`.tmp beside it, fsynced, then renamed
// over `path` (io::ReplaceFileDurably). The sensor poses are those of every
// frame received, one path per session and sensor id (several sensors' frames
// of one instant each carry their own pose; a frame not later than its
// sensor's latest adds none). Times in the map count from its earliest row
// or pose, written in UTC in the legend when it is a UNIX time.
std::unique_ptr<FrameSink> MakeSvgOutput(std::string path, SvgOutputOptions options = {});

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_SVG_OUTPUT_H_
