// Top-down (XY) trajectory plots as standalone SVG, like the paper's Fig. 3:
// ground truth dashed, tracks solid, one colour per track id, and what an
// operator needs to read a map: where each line starts and ends, which way
// it goes, when it was where, and where the sensor was and looked. SVG
// because a browser or a markdown viewer shows it with nothing installed,
// and a test can read it as text. track_plot.h builds such a plot from truth
// rows, track rows and sensor poses.
#ifndef UAVTRACK_REPORT_XY_PLOT_SVG_H_
#define UAVTRACK_REPORT_XY_PLOT_SVG_H_

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace uavtrack::report {

// kDashed is ground truth's; kDotted and kDashDot tell tracks apart once the
// palette's colours repeat (track_plot.h).
enum class LineStyle { kSolid, kDashed, kDotted, kDashDot };

// Which side of its line (looking along it) a series' time tick labels go:
// tracks and truth on opposite sides, so that a track lying on its truth
// leaves both readable.
enum class TickLabels { kLeft, kRight, kNone };

// One polyline of the plot, in metres of the global frame G (x right, y up).
struct XySeries {
  std::string label;  // shown in the legend; series with equal labels share one entry
  std::vector<Eigen::Vector2d> points;
  LineStyle style = LineStyle::kSolid;
  std::string colour;  // CSS colour, e.g. "#1f77b4"
  // Optional: each point's time in seconds (any origin all series of the
  // plot share), as many as `points`, finite and non-decreasing. A series
  // with times carries a tick across its line at every multiple of the
  // plot's time step, labelled with that time.
  std::vector<double> times_s;
  TickLabels tick_labels = TickLabels::kLeft;
  bool start_mark = false;  // an open circle on the first point
  bool end_mark = false;    // a filled square on the last point, end_label beside it
  std::string end_label;    // e.g. the track's id
  bool arrows = false;      // arrowheads along the line, pointing the way it goes
  // Thin and translucent, drawn beneath every other series, without arrows
  // or time ticks, and listed last in the legend: lines that are there but
  // should not draw the eye (short-lived tracks).
  bool faded = false;
};

// A sensor's path over time and its heading at the last (latest) point.
struct SensorTrace {
  std::string label;                    // the legend's text and the mark's caption
  std::vector<Eigen::Vector2d> points;  // in time order; a fixed sensor has one
  std::vector<double> times_s;          // optional, as XySeries::times_s
  // At the last point: counter-clockwise from G's x axis in radians (the
  // direction of the sensor's own x axis, track_plot.h's HeadingInG). NaN:
  // unknown, drawn as a dot instead of a triangle.
  double heading_rad = std::numeric_limits<double>::quiet_NaN();
};

struct XyPlot {
  std::string title;
  std::vector<XySeries> series;
  std::vector<SensorTrace> sensors;
  // Optional markers, drawn as small crosses.
  std::vector<Eigen::Vector2d> markers;
  std::string marker_label;
  // The step of the time ticks in seconds; 0 chooses one from the span of
  // all times: the smallest 1, 2, 5 x 10^k s giving at most 8 steps over it.
  double time_step_s = 0.0;
  // What time 0 of the series' times is, for the legend ("12:00:03 UTC");
  // empty says nothing.
  std::string time_zero;
  // For the caller: the instant (ns) that MakeTrackPlot took as time 0, its
  // earliest row or pose. The renderer does not read it.
  int64_t time_zero_ns = 0;
};

struct SvgOptions {
  int width_px = 720;
  int height_px = 720;
  // Equal scale on both axes (a circle stays round), with the data's bounding
  // box padded on each side by this fraction of its larger side (an equal
  // frame all round). Finite and >= 0.
  double padding_fraction = 0.05;
};

// The i-th colour of a fixed categorical palette of 18 (Tableau 20 without
// its greys, the strong colours first, "#1f77b4" first of all), cycling for
// any index, negative ones too.
std::string PaletteColour(int64_t index);

// The i-th colour of ground truth's own palette of 6 dark colours (navy,
// magenta, green, brown, teal, violet), cycling for any index: at least 24
// apart from each other and from every PaletteColour and grey in CIELAB
// (Delta E 1976), so truth never reads as a track.
std::string TruthColour(int64_t index);

// A standalone SVG 1.1 document: axes with tick labels in metres at 1, 2, 5 x
// 10^k steps, a grid, the faded series, the others (y up) with their marks
// (arrowheads every 1, 2, 5 x 10^k m, at least 90 px apart, or a multiple
// of that giving at most 12 on a long line; time ticks;
// start and end marks), the sensors' paths with a triangle along each
// heading at its last point, and, right of the plot, a legend: each
// non-empty series' label once (first appearance's style and colour; faded
// ones last), each sensor, marker_label, then a key to the marks drawn
// (start, end, arrow spacing, time step and time_zero). Empty series are
// skipped; a series whose points all fall on one pixel is a dot (a ring if
// dashed). Data narrower than 1 mm, a single point or no points at all
// still render: a 2 m square around the point, or the origin.
// InvalidArgument for a non-finite coordinate or time, times out of order
// or not one per point (naming the series or sensor and the point, or the
// marker), an infinite heading, non-positive sizes, a bad padding_fraction
// or time_step_s.
absl::StatusOr<std::string> RenderXyPlotSvg(const XyPlot& plot, const SvgOptions& options = {});

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_XY_PLOT_SVG_H_
