// The map of a run as an XyPlot (xy_plot_svg.h): its ground truth, its
// tracks and where the sensor was, with what an operator reads a map by:
// each line's start, end, direction and times, the sensor's path and
// heading, and short-lived (mostly false) tracks faded so that the real ones
// stand out.
#ifndef UAVTRACK_REPORT_TRACK_PLOT_H_
#define UAVTRACK_REPORT_TRACK_PLOT_H_

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "lib/core/ground_truth.h"
#include "lib/core/track_estimate.h"
#include "lib/core/trajectory.h"
#include "lib/report/xy_plot_svg.h"

namespace uavtrack::report {

// One sensor's ego poses over time: the sensor frame L in G (lib/core/pose.h).
struct SensorPoses {
  std::string name;                // the legend says "sensor <name>", or "sensor" when empty
  std::vector<StampedPose> poses;  // any order (sorted by time here)
};

struct TrackPlotOptions {
  // Which track rows are drawn: confirmed always; tentative and dormant only
  // if asked (dormant rows repeat the frozen last position).
  bool include_tentative = false;
  bool include_dormant = false;
  // A track's line is broken where consecutive drawn rows are further apart
  // in time than this, so a track that vanished and returned is not joined
  // across the gap by a straight line.
  double max_gap_s = 0.5;
  // A track confirmed for less than this (its last confirmed row's time
  // minus its first's; 0 for one that never was) is short-lived: drawn thin,
  // translucent and grey under one legend entry ("short-lived, < 2 s: 3
  // tracks"), with no palette colour of its own. 0 fades none.
  double short_lived_s = 2.0;
  // XyPlot::time_step_s: 0 lets the renderer choose from the run's span.
  double time_step_s = 0.0;
};

// The heading of a sensor whose frame L has `orientation` in G: the
// direction of L's x axis (the Mid-360's forward) projected onto G's xy
// plane, in radians counter-clockwise from G's x axis, in [-pi, pi]. G is
// the world frame the poses are given in; with G east-north-up it is the
// ENU yaw (0 = east, pi/2 = north). nullopt when L's x axis is within 0.1
// degree of G's z axis (looking straight up or down: no heading) or the
// quaternion is zero; normalised first otherwise.
std::optional<double> HeadingInG(const Eigen::Quaterniond& orientation);

// The colour and line style of the k-th (from 0) long-lived track of a plot:
// PaletteColour(k), solid for k < 18, dotted for 18 <= k < 36, dash-dot for
// 36 <= k < 54, then solid again (each track's id is written at its end
// mark, which still tells the 55th from the first).
LineStyle TrackLineStyle(int64_t rank);

// The plot of one run, times in seconds from its earliest row or pose
// (XyPlot::time_zero_ns):
// - truth: one dashed series per target id ("truth N") in TruthColour by
//   rank of id, with start and end marks ("T<id>" at the end), time ticks
//   labelled on the right;
// - tracks: one series per drawn track id ("track N", split at gaps), the
//   k-th long-lived id in PaletteColour(k) and TrackLineStyle(k), with
//   start and end marks (its id at the end), arrows, time ticks labelled on
//   the left; short-lived ones faded (see TrackPlotOptions::short_lived_s);
// - sensors: each sensor's positions in time order, with its heading
//   (HeadingInG) at its latest pose; a pose with a non-unit quaternion is
//   normalised, a zero one has no heading.
// `truth`, `tracks` and the poses in any order (sorted by time internally).
XyPlot MakeTrackPlot(std::string title, absl::Span<const TargetTruth> truth, absl::Span<const TrackEstimate> tracks,
                     absl::Span<const SensorPoses> sensors, const TrackPlotOptions& options = {});
// The same without sensors.
XyPlot MakeTrackPlot(std::string title, absl::Span<const TargetTruth> truth, absl::Span<const TrackEstimate> tracks,
                     const TrackPlotOptions& options = {});

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_TRACK_PLOT_H_
