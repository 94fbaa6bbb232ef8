#include "lib/report/xy_plot_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"
#include "lib/report/plot_marks.h"
#include "lib/report/svg_text.h"

namespace uavtrack::report {
namespace {

// Tableau 20 (matplotlib's "tab20") without its two greys, which are the
// short-lived tracks' (track_plot.h): the nine strong colours first, their
// light partners after. Chosen to stay apart from each other on white and
// for most colour-vision deficiencies.
constexpr std::array<const char*, 18> kPalette = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf",
    "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94", "#f7b6d2", "#dbdb8d", "#9edae5",
};
// Ground truth: dark colours of distinct hues, all darker than any of
// kPalette (CIELAB L* 30-38 against 48 and more), so that a dashed truth line
// never reads as a track; tests/report/xy_plot_svg_test.cc measures the
// distances the header promises.
constexpr std::array<const char*, 6> kTruthPalette = {"#0b0b8f", "#a0005a", "#005a32", "#6b3d00", "#00646e", "#5c2d91"};

template <size_t N>
std::string Cycle(const std::array<const char*, N>& palette, int64_t index) {
  constexpr int64_t n = static_cast<int64_t>(N);
  // C++'s % keeps the dividend's sign; fold negatives into [0, n).
  return palette[static_cast<size_t>((index % n + n) % n)];
}

// Layout, in px.
constexpr double kTitleBandPx = 36.0;  // above the plot when there is a title
constexpr double kEdgePx = 16.0;       // free edge where nothing else is
constexpr double kBottomPx = 44.0;     // x tick labels, then "x (m)"
constexpr double kYLabelPx = 18.0;     // band left of the y tick labels for "y (m)"
constexpr double kTickGapPx = 6.0;     // between the plot frame and a tick label
constexpr double kLegendGapPx = 16.0;  // between the plot and the legend
constexpr double kLegendRowPx = 18.0;
constexpr double kLegendSamplePx = 24.0;  // length of a legend's line sample
constexpr double kMarkerHalfPx = 4.0;     // half the size of a marker's cross
constexpr double kPointRadiusPx = 3.0;    // a series of one point
constexpr double kMinStepPx = 0.5;        // between the points of a line written
// Arrowheads at the 1, 2, 5 x 10^k m step at least this far apart.
constexpr double kArrowSpacingPx = 90.0;
// An automatic time step gives at most this many steps over the plot's span.
constexpr double kMaxTimeSteps = 8.0;

// Below this extent (m) the data is treated as a single point: no LiDAR
// resolves it, and it would make the tick steps meaningless.
constexpr double kMinExtentM = 1e-3;
// Half the side of the view around a single point, or the origin.
constexpr double kPointViewHalfM = 1.0;

constexpr char kSensorColour[] = "#000000";
constexpr char kKeyColour[] = "#333333";  // the legend's key to the marks

struct Box {
  double x_lo, x_hi, y_lo, y_hi;
};

// What a legend row shows left of its text.
enum class Glyph { kLine, kCross, kSensor, kStart, kEnd, kArrow, kTick, kNone };

struct LegendEntry {
  std::string label;
  Glyph glyph = Glyph::kLine;
  LineStyle style = LineStyle::kSolid;
  std::string colour = kKeyColour;
  bool faded = false;
};

// The steps of the marks, fixed once the scale is known.
struct MarkSteps {
  double time_s = 0.0;   // 0: no time ticks
  double arrow_m = 0.0;  // 0: no arrows
};

const char* DashArray(LineStyle style) {
  switch (style) {
    case LineStyle::kSolid:
      return "";
    case LineStyle::kDashed:
      return "6 4";
    // Round caps make a near-zero dash a dot of the line's width.
    case LineStyle::kDotted:
      return "0.1 3.5";
    case LineStyle::kDashDot:
      return "8 3 0.1 3";
  }
  return "";
}

std::string StrokeAttributes(const std::string& colour, LineStyle style, bool faded) {
  std::string out = absl::StrFormat(" stroke=\"%s\"", EscapeXml(colour));
  if (const char* dashes = DashArray(style); *dashes != '\0') {
    absl::StrAppendFormat(&out, " stroke-dasharray=\"%s\"", dashes);
  }
  if (faded) absl::StrAppendFormat(&out, " stroke-width=\"1\" opacity=\"%s\"", Px(kFadedOpacity));
  return out;
}

std::string SeriesName(size_t i, const std::string& label) {
  return label.empty() ? absl::StrCat(i, " (no label)") : absl::StrCat("\"", label, "\"");
}

// Coordinates finite; times (if any) one per point, finite and in order.
absl::Status CheckLine(const std::string& what, const std::vector<Eigen::Vector2d>& points,
                       const std::vector<double>& times_s) {
  for (size_t j = 0; j < points.size(); ++j) {
    if (!points[j].allFinite())
      return absl::InvalidArgumentError(absl::StrCat(what, " point ", j, ": non-finite coordinate"));
  }
  if (times_s.empty()) return absl::OkStatus();
  if (times_s.size() != points.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": ", times_s.size(), " times for ", points.size(), " points (one per point, or none)"));
  }
  for (size_t j = 0; j < times_s.size(); ++j) {
    if (!std::isfinite(times_s[j]))
      return absl::InvalidArgumentError(absl::StrCat(what, " point ", j, ": non-finite time"));
    if (j > 0 && times_s[j] < times_s[j - 1]) {
      return absl::InvalidArgumentError(absl::StrCat(what, " point ", j, ": time earlier than the point before"));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckPlot(const XyPlot& plot) {
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const XySeries& s = plot.series[i];
    if (absl::Status st = CheckLine(absl::StrCat("series ", SeriesName(i, s.label)), s.points, s.times_s); !st.ok()) {
      return st;
    }
  }
  for (size_t i = 0; i < plot.sensors.size(); ++i) {
    const SensorTrace& s = plot.sensors[i];
    const std::string what = absl::StrCat("sensor ", SeriesName(i, s.label));
    if (absl::Status st = CheckLine(what, s.points, s.times_s); !st.ok()) return st;
    if (std::isinf(s.heading_rad)) return absl::InvalidArgumentError(absl::StrCat(what, ": infinite heading"));
  }
  for (size_t j = 0; j < plot.markers.size(); ++j) {
    if (!plot.markers[j].allFinite())
      return absl::InvalidArgumentError(absl::StrCat("marker ", j, ": non-finite coordinate"));
  }
  if (!std::isfinite(plot.time_step_s) || plot.time_step_s < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("time_step_s = %g: must be a finite number >= 0 (0 chooses one)", plot.time_step_s));
  }
  return absl::OkStatus();
}

// The bounding box of every point, sensor position and marker; `empty`
// when there are none.
void DataBox(const XyPlot& plot, Box& box, bool& empty) {
  empty = true;
  auto add = [&](const Eigen::Vector2d& p) {
    if (empty) {
      box = {p.x(), p.x(), p.y(), p.y()};
      empty = false;
      return;
    }
    box.x_lo = std::min(box.x_lo, p.x());
    box.x_hi = std::max(box.x_hi, p.x());
    box.y_lo = std::min(box.y_lo, p.y());
    box.y_hi = std::max(box.y_hi, p.y());
  };
  for (const XySeries& s : plot.series) std::for_each(s.points.begin(), s.points.end(), add);
  for (const SensorTrace& s : plot.sensors) std::for_each(s.points.begin(), s.points.end(), add);
  std::for_each(plot.markers.begin(), plot.markers.end(), add);
}

// What must be visible: the data box padded by padding_fraction of its larger
// side on every side (an equal frame all round), or a square around a point.
Box ViewBox(const Box& data, bool empty, double padding_fraction) {
  if (empty) return {-kPointViewHalfM, kPointViewHalfM, -kPointViewHalfM, kPointViewHalfM};
  const double extent = std::max(data.x_hi - data.x_lo, data.y_hi - data.y_lo);
  if (extent < kMinExtentM) {
    const double cx = 0.5 * (data.x_lo + data.x_hi);
    const double cy = 0.5 * (data.y_lo + data.y_hi);
    return {cx - kPointViewHalfM, cx + kPointViewHalfM, cy - kPointViewHalfM, cy + kPointViewHalfM};
  }
  const double pad = padding_fraction * extent;
  return {data.x_lo - pad, data.x_hi + pad, data.y_lo - pad, data.y_hi + pad};
}

// The largest scale at which `view` fits the plot area, centred in it; the
// spare px on the other axis show more data around it.
Frame FitFrame(const Box& view, double left, double top, double width, double height) {
  Frame f;
  f.left = left;
  f.top = top;
  f.width = std::max(1.0, width);
  f.height = std::max(1.0, height);
  f.scale = std::min(f.width / (view.x_hi - view.x_lo), f.height / (view.y_hi - view.y_lo));
  f.x_lo = 0.5 * (view.x_lo + view.x_hi) - 0.5 * f.width / f.scale;
  f.y_hi = 0.5 * (view.y_lo + view.y_hi) + 0.5 * f.height / f.scale;
  return f;
}

// plot.time_step_s, or the smallest 1, 2, 5 x 10^k s giving at most
// kMaxTimeSteps steps over the span of all times; 0 when no line has times
// (or they span nothing).
double TimeStep(const XyPlot& plot) {
  double lo = INFINITY;
  double hi = -INFINITY;
  auto add = [&](const std::vector<double>& times) {
    if (times.empty()) return;
    lo = std::min(lo, times.front());
    hi = std::max(hi, times.back());
  };
  for (const XySeries& s : plot.series) {
    if (!s.faded) add(s.times_s);
  }
  for (const SensorTrace& s : plot.sensors) add(s.times_s);
  if (!(hi >= lo)) return 0.0;
  if (plot.time_step_s > 0.0) return plot.time_step_s;
  if (!(hi - lo > 1e-9)) return 0.0;
  return NiceStepAtLeast((hi - lo) / kMaxTimeSteps);
}

std::string StepText(double step) { return StepLabel(step, step); }

// The key to the marks that are drawn, after the lines' entries.
void AppendKey(const XyPlot& plot, const MarkSteps& steps, std::vector<LegendEntry>& entries) {
  bool start = false, end = false, arrows = false, ticks = false;
  for (const XySeries& s : plot.series) {
    if (s.points.empty()) continue;
    start |= s.start_mark;
    end |= s.end_mark;
    arrows |= s.arrows && !s.faded && s.points.size() > 1;
    ticks |= !s.times_s.empty() && !s.faded;
  }
  for (const SensorTrace& s : plot.sensors) ticks |= !s.times_s.empty();
  if (start) entries.push_back({"start", Glyph::kStart});
  if (end) entries.push_back({"end, with its id", Glyph::kEnd});
  if (arrows && steps.arrow_m > 0.0) {
    entries.push_back({absl::StrCat("direction, ", StepText(steps.arrow_m), " m apart or more"), Glyph::kArrow});
  }
  if (ticks && steps.time_s > 0.0) {
    entries.push_back({absl::StrCat("tick every ", StepText(steps.time_s), " s"), Glyph::kTick});
    if (!plot.time_zero.empty()) entries.push_back({absl::StrCat("0 s = ", plot.time_zero), Glyph::kNone});
  }
}

// Lines first (faded ones after the others), then sensors, markers and the
// key to the marks.
std::vector<LegendEntry> Legend(const XyPlot& plot, const MarkSteps& steps) {
  std::vector<LegendEntry> entries;
  for (bool faded : {false, true}) {
    for (const XySeries& s : plot.series) {
      if (s.points.empty() || s.label.empty() || s.faded != faded) continue;
      const bool seen =
          std::any_of(entries.begin(), entries.end(), [&](const LegendEntry& e) { return e.label == s.label; });
      if (!seen) entries.push_back({s.label, Glyph::kLine, s.style, s.colour, s.faded});
    }
  }
  for (const SensorTrace& s : plot.sensors) {
    if (!s.points.empty() && !s.label.empty())
      entries.push_back({s.label, Glyph::kSensor, LineStyle::kSolid, kSensorColour});
  }
  if (!plot.markers.empty() && !plot.marker_label.empty()) {
    entries.push_back({plot.marker_label, Glyph::kCross, LineStyle::kSolid, "#000000"});
  }
  AppendKey(plot, steps, entries);
  return entries;
}

void AppendCross(std::string& path, double x, double y) {
  const double h = kMarkerHalfPx;
  absl::StrAppendFormat(&path, "M%s %sL%s %sM%s %sL%s %s", Px(x - h), Px(y - h), Px(x + h), Px(y + h), Px(x - h),
                        Px(y + h), Px(x + h), Px(y - h));
}

// The legend's columns of rows right of the plot.
struct LegendLayout {
  double width = 0.0;  // 0 without a legend
  int64_t rows = 1;    // per column
  double column_width = 0.0;
};

// Everything the drawing needs: the plot area, its ticks and the legend's
// columns.
struct Layout {
  Frame frame;
  double x_step, y_step;
  std::vector<double> x_ticks, y_ticks;
  LegendLayout legend;

  double right() const { return frame.left + frame.width; }
  double bottom() const { return frame.top + frame.height; }
};

absl::Status CheckSvgOptions(const SvgOptions& options) {
  if (options.width_px <= 0 || options.height_px <= 0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("width_px = %d, height_px = %d: both must be > 0", options.width_px, options.height_px));
  }
  if (!std::isfinite(options.padding_fraction) || options.padding_fraction < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrFormat("padding_fraction = %g: must be a finite number >= 0", options.padding_fraction));
  }
  return absl::OkStatus();
}

// A step giving 4-11 ticks over `range_m` (the {1, 2, 5} steps are at most
// 2.5 apart), coarsened until ticks are `min_spacing_px` apart so that their
// labels do not overlap.
double TickStep(double range_m, double scale, double min_spacing_px) {
  double step = NiceStepAtLeast(range_m / 10.0);
  for (int i = 0; i < 40 && step * scale < min_spacing_px; ++i) step = NiceStepAtLeast(step * 1.5);
  return step;
}

// The multiples of `step` in [lo, hi]; none when there would be absurdly
// many (coordinates far from the origin compared to the extent).
std::vector<double> Ticks(double lo, double hi, double step) {
  const double k_lo = std::ceil(lo / step - 1e-9);
  const double k_hi = std::floor(hi / step + 1e-9);
  if (!(std::abs(k_lo) < 1e15 && std::abs(k_hi) < 1e15) || k_hi - k_lo > 1000) return {};
  std::vector<double> ticks;
  for (int64_t k = static_cast<int64_t>(k_lo); k <= static_cast<int64_t>(k_hi); ++k) {
    ticks.push_back(static_cast<double>(k) * step);
  }
  return ticks;
}

double WidestLabelPx(const std::vector<double>& ticks, double step) {
  double widest = 0.0;
  for (double t : ticks) widest = std::max(widest, TextWidthPx(StepLabel(t, step)));
  return widest;
}

// As many rows per column as the plot's height holds, as many columns as the
// entries need. The legend's text is not known before the scale (the arrow
// spacing depends on it): the key's rows are estimated at their widest.
LegendLayout LayOutLegend(const std::vector<LegendEntry>& legend, double plot_h, double image_w) {
  LegendLayout layout;
  if (legend.empty()) return layout;
  double widest = 0.0;
  for (const LegendEntry& e : legend) widest = std::max(widest, TextWidthPx(e.label));
  layout.rows = std::max<int64_t>(1, static_cast<int64_t>(plot_h / kLegendRowPx));
  const int64_t columns = (static_cast<int64_t>(legend.size()) + layout.rows - 1) / layout.rows;
  layout.column_width = kLegendSamplePx + 6.0 + widest + 12.0;
  // Capped so that many long labels cannot squeeze the plot to nothing;
  // beyond the cap the legend is clipped at the image's edge.
  layout.width = std::min(0.5 * image_w, static_cast<double>(columns) * layout.column_width);
  return layout;
}

// Title band on top, tick labels and axis labels left and below, the legend
// in columns to the right so that it never hides data.
Layout LayOut(const XyPlot& plot, const Box& view, const SvgOptions& options, const std::vector<LegendEntry>& legend) {
  const double width = options.width_px;
  const double height = options.height_px;
  const double top = plot.title.empty() ? kEdgePx : kTitleBandPx;
  const double plot_h = std::max(1.0, height - top - kBottomPx);
  Layout layout;
  layout.legend = LayOutLegend(legend, plot_h, width);
  const double right = legend.empty() ? kEdgePx + 8.0 : kLegendGapPx + layout.legend.width;

  // The left margin holds the y tick labels, which depend on the scale, which
  // depends on the margin: start from the narrowest margin and widen it to
  // the measured labels until they fit (in practice once).
  auto frame_with_left = [&](double left) { return FitFrame(view, left, top, width - left - right, plot_h); };
  auto y_step_of = [](const Frame& f) { return TickStep(f.height / f.scale, f.scale, kFontPx + 6.0); };
  double left = kYLabelPx + 2.0 * kTickGapPx + kCharPx;
  Frame frame = frame_with_left(left);
  for (int pass = 0; pass < 3; ++pass) {
    const double step = y_step_of(frame);
    const double labels = WidestLabelPx(Ticks(frame.y_lo(), frame.y_hi, step), step);
    const double needed = kYLabelPx + 2.0 * kTickGapPx + labels;
    if (needed <= left) break;
    left = needed;
    frame = frame_with_left(left);
  }
  layout.frame = frame;
  layout.y_step = y_step_of(frame);
  layout.y_ticks = Ticks(frame.y_lo(), frame.y_hi, layout.y_step);
  // x labels sit side by side: coarsen the step until the widest fits
  // between two ticks (a coarser step never needs longer labels).
  const double x_range = frame.width / frame.scale;
  double x_step = TickStep(x_range, frame.scale, 0.0);
  layout.x_step =
      TickStep(x_range, frame.scale, WidestLabelPx(Ticks(frame.x_lo, frame.x_hi(), x_step), x_step) + kCharPx);
  layout.x_ticks = Ticks(frame.x_lo, frame.x_hi(), layout.x_step);
  return layout;
}

void AppendDocumentStart(std::string& out, const XyPlot& plot, const SvgOptions& options) {
  absl::StrAppendFormat(&out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  absl::StrAppendFormat(&out,
                        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" "
                        "height=\"%d\" viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"%s\">\n",
                        options.width_px, options.height_px, options.width_px, options.height_px, Px(kFontPx));
  if (!plot.title.empty()) absl::StrAppendFormat(&out, "<title>%s</title>\n", EscapeXml(plot.title));
  absl::StrAppendFormat(&out, "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", options.width_px,
                        options.height_px);
}

// Grid, then the frame over it.
void AppendGridAndFrame(std::string& out, const Layout& layout) {
  const Frame& frame = layout.frame;
  absl::StrAppendFormat(&out, "<g class=\"grid\" stroke=\"#e5e5e5\" stroke-width=\"1\">\n");
  for (double t : layout.x_ticks) {
    const std::string x = Px(frame.X(t));
    absl::StrAppendFormat(&out, "<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\"/>\n", x, Px(frame.top), x,
                          Px(layout.bottom()));
  }
  for (double t : layout.y_ticks) {
    const std::string y = Px(frame.Y(t));
    absl::StrAppendFormat(&out, "<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\"/>\n", Px(frame.left), y,
                          Px(layout.right()), y);
  }
  absl::StrAppendFormat(&out, "</g>\n");
  absl::StrAppendFormat(&out,
                        "<rect x=\"%s\" y=\"%s\" width=\"%s\" height=\"%s\" fill=\"none\" "
                        "stroke=\"#333333\" stroke-width=\"1\"/>\n",
                        Px(frame.left), Px(frame.top), Px(frame.width), Px(frame.height));
}

// Tick labels, axis labels and the title. dy = 0.35em centres a label on its
// y.
void AppendLabels(std::string& out, const Layout& layout, const std::string& title, double image_w) {
  const Frame& frame = layout.frame;
  absl::StrAppendFormat(&out, "<g class=\"x-ticks\" text-anchor=\"middle\" fill=\"#333333\">\n");
  for (double t : layout.x_ticks) {
    absl::StrAppendFormat(&out, "<text x=\"%s\" y=\"%s\">%s</text>\n", Px(frame.X(t)),
                          Px(layout.bottom() + kTickGapPx + kFontPx), StepLabel(t, layout.x_step));
  }
  absl::StrAppendFormat(&out, "</g>\n");
  absl::StrAppendFormat(&out, "<g class=\"y-ticks\" text-anchor=\"end\" fill=\"#333333\">\n");
  for (double t : layout.y_ticks) {
    absl::StrAppendFormat(&out, "<text x=\"%s\" y=\"%s\" dy=\"0.35em\">%s</text>\n", Px(frame.left - kTickGapPx),
                          Px(frame.Y(t)), StepLabel(t, layout.y_step));
  }
  absl::StrAppendFormat(&out, "</g>\n");
  const double mid_x = frame.left + 0.5 * frame.width;
  const double mid_y = frame.top + 0.5 * frame.height;
  absl::StrAppendFormat(&out, "<text x=\"%s\" y=\"%s\" text-anchor=\"middle\">x (m)</text>\n", Px(mid_x),
                        Px(layout.bottom() + kBottomPx - 8.0));
  absl::StrAppendFormat(&out,
                        "<text x=\"%s\" y=\"%s\" text-anchor=\"middle\" transform=\"rotate(-90 %s %s)\">"
                        "y (m)</text>\n",
                        Px(kYLabelPx), Px(mid_y), Px(kYLabelPx), Px(mid_y));
  if (!title.empty()) {
    absl::StrAppendFormat(&out,
                          "<text x=\"%s\" y=\"%s\" text-anchor=\"middle\" font-size=\"14\" "
                          "font-weight=\"bold\">%s</text>\n",
                          Px(0.5 * image_w), Px(kTitleBandPx - 12.0), EscapeXml(title));
  }
}

// One line, its points at least kMinStepPx apart: a dormant track repeats its
// frozen position for many rows, and an hour at 10 Hz is 36,000 rows. A line on one
// pixel is a dot when `dot` says so, else nothing.
void AppendLine(std::string& out, const std::vector<Eigen::Vector2d>& points, const Frame& frame,
                const std::string& colour, LineStyle style, const std::string& element_class, bool faded,
                bool dot = true) {
  // A point closer than kMinStepPx to the last one kept adds nothing a
  // viewer shows (the line is 1.5 px wide); the last point is always kept,
  // where the end mark sits.
  std::vector<std::pair<std::string, std::string>> pixels;
  Eigen::Vector2d kept = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d px(frame.X(points[i].x()), frame.Y(points[i].y()));
    const bool last = i + 1 == points.size();
    if (!pixels.empty() && (px - kept).norm() < kMinStepPx && !last) continue;
    std::pair<std::string, std::string> text(Px(px.x()), Px(px.y()));
    if (!pixels.empty() && text == pixels.back()) continue;
    // The last point replaces a kept one closer than the step.
    if (last && pixels.size() > 1 && (px - kept).norm() < kMinStepPx) pixels.pop_back();
    pixels.push_back(std::move(text));
    kept = px;
  }
  if (pixels.empty()) return;
  const std::string cls = element_class.empty() ? "" : absl::StrFormat(" class=\"%s\"", element_class);
  if (pixels.size() == 1) {
    if (!dot) return;
    // A polyline of one point draws nothing. Truth (dashed) as a ring,
    // tracks as a dot, as their lines would differ.
    const bool dashed = style == LineStyle::kDashed;
    const std::string c = EscapeXml(colour);
    absl::StrAppendFormat(&out, "<circle%s cx=\"%s\" cy=\"%s\" r=\"%s\" fill=\"%s\" stroke=\"%s\"%s/>\n", cls,
                          pixels[0].first, pixels[0].second, Px(kPointRadiusPx), dashed ? "none" : c, c,
                          faded ? absl::StrFormat(" opacity=\"%s\"", Px(kFadedOpacity)) : "");
    return;
  }
  std::string list;
  for (const auto& [x, y] : pixels) absl::StrAppend(&list, list.empty() ? "" : " ", x, ",", y);
  absl::StrAppendFormat(&out, "<polyline%s points=\"%s\"%s/>\n", cls, list, StrokeAttributes(colour, style, faded));
}

// The lines, faded ones beneath the others, then the sensors' paths.
void AppendLines(std::string& out, const XyPlot& plot, const Frame& frame) {
  absl::StrAppendFormat(&out,
                        "<g class=\"series\" fill=\"none\" stroke-width=\"1.5\" stroke-linejoin=\"round\" "
                        "stroke-linecap=\"round\">\n");
  for (bool faded : {true, false}) {
    for (const XySeries& s : plot.series) {
      if (s.faded == faded) AppendLine(out, s.points, frame, s.colour, s.style, faded ? "faded" : "", faded);
    }
  }
  absl::StrAppendFormat(&out, "</g>\n");
  if (plot.sensors.empty()) return;
  // Thinner than the lines: a hovering sensor's sway is a scribble, not data.
  absl::StrAppendFormat(&out,
                        "<g class=\"sensor-paths\" fill=\"none\" stroke-width=\"1\" stroke-linejoin=\"round\" "
                        "stroke-linecap=\"round\">\n");
  for (const SensorTrace& s : plot.sensors) {
    // A sensor that stayed on one pixel has its heading mark, not a dot.
    AppendLine(out, s.points, frame, kSensorColour, LineStyle::kSolid, "sensor-path", false, /*dot=*/false);
  }
  absl::StrAppendFormat(&out, "</g>\n");
}

// Arrows and time ticks of the lines that are not faded, then of the
// sensors' paths. Later series are drawn over earlier ones, and their tick
// labels take the room first (a plot's tracks over its truth).
std::string AlongLines(const XyPlot& plot, const Frame& frame, const MarkSteps& steps, LabelSpace& space) {
  std::string out;
  for (size_t i = plot.series.size(); i-- > 0;) {
    const XySeries& s = plot.series[i];
    if (s.faded || s.points.empty()) continue;
    const PixelPath path = ToPixels(s.points, frame);
    if (s.arrows) AppendArrows(out, path, steps.arrow_m * frame.scale, s.colour);
    if (!s.times_s.empty()) {
      AppendTimeTicks(out, path, s.times_s, steps.time_s, s.tick_labels, s.colour, absl::StrCat("ticks-", i), space);
    }
  }
  for (size_t i = 0; i < plot.sensors.size(); ++i) {
    const SensorTrace& s = plot.sensors[i];
    if (s.times_s.empty() || s.points.empty()) continue;
    AppendTimeTicks(out, ToPixels(s.points, frame), s.times_s, steps.time_s, TickLabels::kLeft, kSensorColour,
                    absl::StrCat("ticks-sensor-", i), space);
  }
  return out;
}

EndMarks EndMarksOf(const XySeries& s) { return {s.start_mark, s.end_mark, s.end_label, s.colour, s.faded}; }

// Start and end marks, faded ones beneath; the lines that are not faded
// label their ends first.
void AppendEnds(std::string& out, const XyPlot& plot, const Frame& frame, LabelSpace& space) {
  std::vector<std::string> pieces(plot.series.size());
  for (bool faded : {false, true}) {
    for (size_t i = 0; i < plot.series.size(); ++i) {
      const XySeries& s = plot.series[i];
      if (s.faded != faded || s.points.empty() || !(s.start_mark || s.end_mark)) continue;
      AppendEndMarks(pieces[i], ToPixels(s.points, frame), EndMarksOf(s), space);
    }
  }
  absl::StrAppendFormat(&out, "<g class=\"ends\">\n");
  for (bool faded : {true, false}) {
    for (size_t i = 0; i < plot.series.size(); ++i) {
      if (plot.series[i].faded == faded) out += pieces[i];
    }
  }
  absl::StrAppendFormat(&out, "</g>\n");
}

Eigen::Vector2d PixelOf(const Eigen::Vector2d& p, const Frame& frame) { return {frame.X(p.x()), frame.Y(p.y())}; }

// Whether a sensor moved far enough on the plot for a start mark of its own.
bool Moved(const SensorTrace& s, const Frame& frame) {
  return (PixelOf(s.points.back(), frame) - PixelOf(s.points.front(), frame)).norm() > 2.0 * kStartRadiusPx;
}

// The marks on points: ends, markers and the sensors' marks on top of
// everything. Their room is taken first, so that no label hides them.
std::string PointMarks(const XyPlot& plot, const Frame& frame, LabelSpace& space) {
  EndMarks sensor_start;
  sensor_start.start = true;
  sensor_start.colour = kSensorColour;
  for (const SensorTrace& s : plot.sensors) {
    if (s.points.empty()) continue;
    ReserveHeadingMark(PixelOf(s.points.back(), frame), space);
    if (Moved(s, frame)) ReserveEndMarks(PixelPath({PixelOf(s.points.front(), frame)}), sensor_start, space);
  }
  for (const XySeries& s : plot.series) {
    if (!s.points.empty()) ReserveEndMarks(ToPixels(s.points, frame), EndMarksOf(s), space);
  }
  std::string out;
  AppendEnds(out, plot, frame, space);
  if (!plot.markers.empty()) {
    std::string path;
    for (const Eigen::Vector2d& m : plot.markers) AppendCross(path, frame.X(m.x()), frame.Y(m.y()));
    absl::StrAppendFormat(&out,
                          "<path class=\"markers\" d=\"%s\" fill=\"none\" stroke=\"#000000\" "
                          "stroke-width=\"1.5\"/>\n",
                          path);
  }
  if (plot.sensors.empty()) return out;
  // Captions only tell several sensors apart; one is named by the legend.
  const bool captions = plot.sensors.size() > 1;
  absl::StrAppendFormat(&out, "<g class=\"sensors\" fill=\"#000000\">\n");
  for (const SensorTrace& s : plot.sensors) {
    if (s.points.empty()) continue;
    if (Moved(s, frame)) AppendEndMarks(out, PixelPath({PixelOf(s.points.front(), frame)}), sensor_start, space);
    AppendHeadingMark(out, PixelOf(s.points.back(), frame), s.heading_rad, captions ? s.label : "", space);
  }
  absl::StrAppendFormat(&out, "</g>\n");
  return out;
}

// The glyph of a legend row in the kLegendSamplePx left of its text, centred
// on y.
void AppendGlyph(std::string& out, const LegendEntry& e, double x, double y) {
  const double mid = x + 0.5 * kLegendSamplePx;
  const std::string colour = EscapeXml(e.colour);
  auto line = [&](double x1, double x2, const std::string& attributes) {
    absl::StrAppendFormat(&out, "<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\"%s/>\n", Px(x1), Px(y), Px(x2), Px(y),
                          attributes);
  };
  switch (e.glyph) {
    case Glyph::kLine:
      line(x, x + kLegendSamplePx, StrokeAttributes(e.colour, e.style, e.faded));
      break;
    case Glyph::kCross: {
      std::string path;
      AppendCross(path, mid, y);
      absl::StrAppendFormat(&out, "<path d=\"%s\" stroke=\"%s\"/>\n", path, colour);
      break;
    }
    case Glyph::kSensor:
      line(x, mid, absl::StrFormat(" stroke=\"%s\" stroke-width=\"1\"", colour));
      absl::StrAppendFormat(&out, "<polygon points=\"%s,%s %s,%s %s,%s\" fill=\"%s\" stroke=\"none\"/>\n",
                            Px(mid + 12.0), Px(y), Px(mid - 6.0), Px(y - 5.0), Px(mid - 6.0), Px(y + 5.0), colour);
      break;
    case Glyph::kStart:
      absl::StrAppendFormat(&out, "<circle cx=\"%s\" cy=\"%s\" r=\"%s\" fill=\"#ffffff\" stroke=\"%s\"/>\n", Px(mid),
                            Px(y), Px(kStartRadiusPx), colour);
      break;
    case Glyph::kEnd:
      absl::StrAppendFormat(&out, "<rect x=\"%s\" y=\"%s\" width=\"%s\" height=\"%s\" fill=\"%s\" stroke=\"none\"/>\n",
                            Px(mid - kEndHalfPx), Px(y - kEndHalfPx), Px(2.0 * kEndHalfPx), Px(2.0 * kEndHalfPx),
                            colour);
      break;
    case Glyph::kArrow:
      AppendArrows(out, PixelPath({{x, y}, {x + kLegendSamplePx, y}}), kLegendSamplePx, e.colour, "arrow-key");
      break;
    case Glyph::kTick:
      line(x, x + kLegendSamplePx, absl::StrFormat(" stroke=\"%s\" stroke-width=\"1\"", colour));
      absl::StrAppendFormat(&out, "<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"%s\"/>\n", Px(mid),
                            Px(y - kTickHalfPx), Px(mid), Px(y + kTickHalfPx), colour);
      break;
    case Glyph::kNone:
      break;
  }
}

// Legend: columns of rows right of the plot, top-aligned with it.
void AppendLegend(std::string& out, const std::vector<LegendEntry>& legend, const Layout& layout) {
  if (legend.empty()) return;
  absl::StrAppendFormat(&out, "<g class=\"legend\" fill=\"none\" stroke-width=\"1.5\" stroke-linecap=\"round\">\n");
  for (size_t i = 0; i < legend.size(); ++i) {
    const LegendEntry& e = legend[i];
    const int64_t column = static_cast<int64_t>(i) / layout.legend.rows;
    const int64_t row = static_cast<int64_t>(i) % layout.legend.rows;
    const double x = layout.right() + kLegendGapPx + static_cast<double>(column) * layout.legend.column_width;
    const double y = layout.frame.top + (static_cast<double>(row) + 0.5) * kLegendRowPx;
    AppendGlyph(out, e, x, y);
    absl::StrAppendFormat(&out, "<text x=\"%s\" y=\"%s\" dy=\"0.35em\" fill=\"#000000\">%s</text>\n",
                          Px(e.glyph == Glyph::kNone ? x : x + kLegendSamplePx + 6.0), Px(y), EscapeXml(e.label));
  }
  absl::StrAppendFormat(&out, "</g>\n");
}

}  // namespace

std::string PaletteColour(int64_t index) { return Cycle(kPalette, index); }

std::string TruthColour(int64_t index) { return Cycle(kTruthPalette, index); }

absl::StatusOr<std::string> RenderXyPlotSvg(const XyPlot& plot, const SvgOptions& options) {
  if (absl::Status s = CheckSvgOptions(options); !s.ok()) return s;
  if (absl::Status s = CheckPlot(plot); !s.ok()) return s;
  Box data;
  bool empty = true;
  DataBox(plot, data, empty);
  const Box view = ViewBox(data, empty, options.padding_fraction);
  if (!std::isfinite(view.x_hi - view.x_lo) || !std::isfinite(view.y_hi - view.y_lo)) {
    return absl::InvalidArgumentError("the plot's extent is not finite: coordinates or padding_fraction too large");
  }
  // The arrows' spacing depends on the scale, which depends on the legend's
  // width, which holds the spacing: lay out with a spacing of the widest
  // text ("500 m"), then keep the spacing of that scale (the final one
  // differs by the width of a digit or two).
  MarkSteps steps{.time_s = TimeStep(plot), .arrow_m = 500.0};
  const Layout first = LayOut(plot, view, options, Legend(plot, steps));
  steps.arrow_m = NiceStepAtLeast(kArrowSpacingPx / first.frame.scale);
  const std::vector<LegendEntry> legend = Legend(plot, steps);
  const Layout layout = LayOut(plot, view, options, legend);
  std::string out;
  AppendDocumentStart(out, plot, options);
  AppendGridAndFrame(out, layout);
  AppendLabels(out, layout, plot.title, options.width_px);
  // Marks on points take their room before the labels along the lines, and
  // are drawn over them.
  LabelSpace space(options.width_px, options.height_px);
  const std::string point_marks = PointMarks(plot, layout.frame, space);
  const std::string along_lines = AlongLines(plot, layout.frame, steps, space);
  AppendLines(out, plot, layout.frame);
  out += along_lines;
  out += point_marks;
  AppendLegend(out, legend, layout);
  absl::StrAppendFormat(&out, "</svg>\n");
  return out;
}

}  // namespace uavtrack::report
