// Top-down (XY) trajectory plots as standalone SVG, like the paper's Fig. 3:
// ground truth dashed, tracks solid, one colour per track id. SVG because a
// browser or a markdown viewer shows it with nothing installed, and a test
// can read it as text.
#ifndef UAVTRACK_REPORT_XY_PLOT_SVG_H_
#define UAVTRACK_REPORT_XY_PLOT_SVG_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/ground_truth.h"
#include "lib/core/track_estimate.h"

namespace uavtrack::report {

enum class LineStyle { kSolid, kDashed };

// One polyline of the plot, in metres of the global frame G (x right, y up).
struct XySeries {
  std::string label;  // shown in the legend; series with equal labels share one entry
  std::vector<Eigen::Vector2d> points;
  LineStyle style = LineStyle::kSolid;
  std::string colour;  // CSS colour, e.g. "#1f77b4"
};

struct XyPlot {
  std::string title;
  std::vector<XySeries> series;
  // Optional markers (e.g. the observer's position), drawn as small crosses.
  std::vector<Eigen::Vector2d> markers;
  std::string marker_label;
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

// A standalone SVG 1.1 document: axes with tick labels in metres at 1, 2, 5 x
// 10^k steps, a grid, every series (y up) and, right of the plot, a legend
// with each non-empty series' label once (first appearance's style and
// colour) and marker_label. Empty series are skipped; a series whose points
// all fall on one pixel is a dot (a ring if dashed). Data narrower than 1 mm,
// a single point or no points at all still render: a 2 m square around the
// point, or the origin. InvalidArgument for a non-finite coordinate (naming
// the series and point, or the marker), non-positive sizes or a bad
// padding_fraction.
absl::StatusOr<std::string> RenderXyPlotSvg(const XyPlot& plot, const SvgOptions& options = {});

struct TrackPlotOptions {
  // Which track rows are drawn: confirmed always; tentative and dormant only
  // if asked (dormant rows repeat the frozen last position).
  bool include_tentative = false;
  bool include_dormant = false;
  // A track's line is broken where consecutive drawn rows are further apart
  // in time than this, so a track that vanished and returned is not joined
  // across the gap by a straight line.
  double max_gap_s = 0.5;
};

// The plot of one scenario: one dashed series per target id ("truth N", in
// black and greys, never a track colour), one solid series per drawn track
// id ("track N", split at gaps), the k-th track id in PaletteColour(k): a
// plot's first 18 tracks have distinct colours, so a new colour is a new
// identity. `truth` and `tracks` in any order (sorted by time internally).
XyPlot MakeTrackPlot(std::string title, absl::Span<const TargetTruth> truth,
                     absl::Span<const TrackEstimate> tracks, const TrackPlotOptions& options = {});

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_XY_PLOT_SVG_H_
