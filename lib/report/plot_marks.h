// The marks RenderXyPlotSvg draws on a line (xy_plot_svg.h): arrowheads
// along it, time ticks across it, its start and end marks, and a sensor's
// heading triangle. All in pixels of the plot (y down), on a PixelPath.
#ifndef UAVTRACK_REPORT_PLOT_MARKS_H_
#define UAVTRACK_REPORT_PLOT_MARKS_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "lib/report/svg_text.h"
#include "lib/report/xy_plot_svg.h"

namespace uavtrack::report {

// Sizes of the marks in px.
inline constexpr double kStartRadiusPx = 4.0;  // the open circle
inline constexpr double kEndHalfPx = 3.5;      // half the filled square's side
inline constexpr double kArrowHalfLengthPx = 4.5;
inline constexpr double kArrowHalfWidthPx = 3.5;
inline constexpr double kTickHalfPx = 4.0;  // a time tick, each side of the line
inline constexpr double kMarkFontPx = 10.0;
inline constexpr double kFadedOpacity = 0.4;

// A line in px with the arc length up to each point, for putting marks at a
// distance along it. Repeated points are kept (they carry times).
class PixelPath {
 public:
  explicit PixelPath(std::vector<Eigen::Vector2d> points);

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  // The arc length at point i plus the fraction w of segment i.
  double LengthAt(size_t i, double w) const;
  // The point at arc length s, clamped to the path.
  Eigen::Vector2d At(double s) const;
  // The unit direction of travel at s: the chord from s - half_window to
  // s + half_window (so a jagged track's arrows follow its course, not its
  // noise), or zero on a path without length.
  Eigen::Vector2d DirectionAt(double s, double half_window) const;

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> cumulative_;  // per point
};

// The boxes (px) taken by marks and labels, so that a label goes where it
// hides no other label or mark: labels that find no room are left out
// (time ticks) or put where they overlap least badly (ids).
class LabelSpace {
 public:
  LabelSpace(double width_px, double height_px);

  // Whether the box of half extents `half` centred on `centre` overlaps none
  // taken (touching is no overlap).
  bool IsFree(const Eigen::Vector2d& centre, const Eigen::Vector2d& half) const;
  void Take(const Eigen::Vector2d& centre, const Eigen::Vector2d& half);
  bool TryTake(const Eigen::Vector2d& centre, const Eigen::Vector2d& half);

 private:
  // A grid of cells, each listing the boxes that reach into it, so that a
  // plot of thousands of labels checks only its neighbours.
  static constexpr double kCellPx = 32.0;
  std::vector<size_t> CellsOf(const Eigen::AlignedBox2d& box) const;

  int64_t columns_, rows_;
  std::vector<std::vector<Eigen::AlignedBox2d>> cells_;
};

// The path of `points` (m) on `frame`.
PixelPath ToPixels(const std::vector<Eigen::Vector2d>& points, const Frame& frame);

// A filled arrowhead every `spacing_px` of the path (or the smallest
// multiple of it that gives at most 12), the first half a spacing from its
// start (one in the middle of a path shorter than that, if it is at least
// 24 px long), as one <path class="..."> of `element_class`.
void AppendArrows(std::string& out, const PixelPath& path, double spacing_px, const std::string& colour,
                  const std::string& element_class = "arrows");

// A tick across the line at every multiple of `step_s` within `times_s`
// (one per point of `path`), labelled "<t> s" on `side` where `space` has
// room for the label; one <g class="time-ticks" id="...">.
void AppendTimeTicks(std::string& out, const PixelPath& path, const std::vector<double>& times_s, double step_s,
                     TickLabels side, const std::string& colour, const std::string& id, LabelSpace& space);

struct EndMarks {
  bool start = false;
  bool end = false;
  std::string end_label;
  std::string colour;
  bool faded = false;
};
// Takes the room of the start and end marks in `space`.
void ReserveEndMarks(const PixelPath& path, const EndMarks& marks, LabelSpace& space);
// <circle class="start"> on the first point, <rect class="end"> centred on
// the last and <text class="end-label"> beside it, on the first side
// `space` has room on (a faded line's label only if there is room).
void AppendEndMarks(std::string& out, const PixelPath& path, const EndMarks& marks, LabelSpace& space);

// Takes the room of a heading mark at `at` in `space`.
void ReserveHeadingMark(const Eigen::Vector2d& at, LabelSpace& space);
// A filled triangle (<polygon class="heading">) centred on `at` with its
// tip along `heading_rad` (counter-clockwise from the plot's x axis), or a
// dot (<circle class="sensor-position">) for a NaN heading; `caption` beside
// it when not empty.
void AppendHeadingMark(std::string& out, const Eigen::Vector2d& at, double heading_rad, const std::string& caption,
                       LabelSpace& space);

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_PLOT_MARKS_H_
