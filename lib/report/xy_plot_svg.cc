#include "lib/report/xy_plot_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"

namespace uavtrack::report {
namespace {

// Tableau 10 (matplotlib's "tab10"): ten colours chosen to stay apart from
// each other on white and for most colour-vision deficiencies.
// Tableau 20 without its two greys (they would read as truth): the nine
// strong colours first, their light partners after.
constexpr std::array<const char*, 18> kPalette = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf",
    "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94", "#f7b6d2", "#dbdb8d", "#9edae5",
};
// Ground truth in black and greys, dashed: never a track's colour.
constexpr std::array<const char*, 3> kTruthPalette = {"#000000", "#555555", "#999999"};
constexpr int64_t kPaletteSize = static_cast<int64_t>(kPalette.size());

// Layout, in px. Text sizes are estimates (no font metrics in a plain text
// file): 12 px sans-serif averages about 7 px per character.
constexpr double kFontPx = 12.0;
constexpr double kCharPx = 7.0;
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

// Below this extent (m) the data is treated as a single point: no LiDAR
// resolves it, and it would make the tick steps meaningless.
constexpr double kMinExtentM = 1e-3;
// Half the side of the view around a single point, or the origin.
constexpr double kPointViewHalfM = 1.0;

constexpr char kDashArray[] = "6 4";

struct Box {
  double x_lo, x_hi, y_lo, y_hi;
};

// The plot area in px and the data (m) it shows; one scale for both axes.
struct Frame {
  double left, top, width, height;
  double x_lo, y_hi;  // data at the plot's top-left corner
  double scale;       // px per m

  double X(double x) const { return left + (x - x_lo) * scale; }
  double Y(double y) const { return top + (y_hi - y) * scale; }  // y up
  double x_hi() const { return x_lo + width / scale; }
  double y_lo() const { return y_hi - height / scale; }
};

struct LegendEntry {
  std::string label;
  LineStyle style;
  std::string colour;
  bool is_marker;
};

// Text and attribute values: the five special characters as entities, and the
// control characters XML 1.0 forbids even as entities as spaces.
std::string EscapeXml(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        const bool forbidden = static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r';
        out += forbidden ? ' ' : c;
    }
  }
  return out;
}

// A pixel value to 0.01 px (invisible), trailing zeros dropped, so a plot of
// thousands of points stays small.
std::string Px(double v) {
  std::string s = absl::StrFormat("%.2f", v);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

// Estimated width of a text: UTF-8 continuation bytes do not count.
double TextWidthPx(absl::string_view text) {
  int64_t chars = 0;
  for (char c : text) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return static_cast<double>(chars) * kCharPx;
}

// The smallest step of the form {1, 2, 5} x 10^k that is at least `raw` (> 0).
double NiceStepAtLeast(double raw) {
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    // The slack absorbs log10's rounding (raw = 1000 may give decade 100).
    if (m * decade >= raw * (1.0 - 1e-9)) return m * decade;
  }
  return 10.0 * decade;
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

// A tick value in metres with as many decimals as the step needs.
std::string TickLabel(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0"
  return absl::StrFormat("%.*f", decimals, value);
}

double WidestLabelPx(const std::vector<double>& ticks, double step) {
  double widest = 0.0;
  for (double t : ticks) widest = std::max(widest, TextWidthPx(TickLabel(t, step)));
  return widest;
}

// Checks every coordinate and sets `box` to the bounding box of all points
// and markers; `empty` when there are none.
absl::Status DataBox(const XyPlot& plot, Box& box, bool& empty) {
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
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const XySeries& s = plot.series[i];
    for (size_t j = 0; j < s.points.size(); ++j) {
      if (!s.points[j].allFinite()) {
        const std::string name =
            s.label.empty() ? absl::StrCat(i, " (no label)") : absl::StrCat("\"", s.label, "\"");
        return absl::InvalidArgumentError(
            absl::StrCat("series ", name, " point ", j, ": non-finite coordinate"));
      }
      add(s.points[j]);
    }
  }
  for (size_t j = 0; j < plot.markers.size(); ++j) {
    if (!plot.markers[j].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("marker ", j, ": non-finite coordinate"));
    }
    add(plot.markers[j]);
  }
  return absl::OkStatus();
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

std::vector<LegendEntry> Legend(const XyPlot& plot) {
  std::vector<LegendEntry> entries;
  for (const XySeries& s : plot.series) {
    if (s.points.empty() || s.label.empty()) continue;
    const bool seen = std::any_of(entries.begin(), entries.end(),
                                  [&](const LegendEntry& e) { return e.label == s.label; });
    if (!seen) entries.push_back({s.label, s.style, s.colour, false});
  }
  if (!plot.markers.empty() && !plot.marker_label.empty()) {
    entries.push_back({plot.marker_label, LineStyle::kSolid, "#000000", true});
  }
  return entries;
}

std::string StrokeAttributes(const std::string& colour, LineStyle style) {
  std::string out = absl::StrFormat(" stroke=\"%s\"", EscapeXml(colour));
  if (style == LineStyle::kDashed) absl::StrAppendFormat(&out, " stroke-dasharray=\"%s\"", kDashArray);
  return out;
}

void AppendCross(std::string& path, double x, double y) {
  const double h = kMarkerHalfPx;
  absl::StrAppendFormat(&path, "M%s %sL%s %sM%s %sL%s %s", Px(x - h), Px(y - h), Px(x + h), Px(y + h),
                        Px(x - h), Px(y + h), Px(x + h), Px(y - h));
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
    return absl::InvalidArgumentError(absl::StrFormat(
        "width_px = %d, height_px = %d: both must be > 0", options.width_px, options.height_px));
  }
  if (!std::isfinite(options.padding_fraction) || options.padding_fraction < 0.0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "padding_fraction = %g: must be a finite number >= 0", options.padding_fraction));
  }
  return absl::OkStatus();
}

// As many rows per column as the plot's height holds, as many columns as the
// entries need.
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
Layout LayOut(const XyPlot& plot, const Box& view, const SvgOptions& options,
              const std::vector<LegendEntry>& legend) {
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
  auto frame_with_left = [&](double left) {
    return FitFrame(view, left, top, width - left - right, plot_h);
  };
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
  layout.x_step = TickStep(x_range, frame.scale,
                           WidestLabelPx(Ticks(frame.x_lo, frame.x_hi(), x_step), x_step) + kCharPx);
  layout.x_ticks = Ticks(frame.x_lo, frame.x_hi(), layout.x_step);
  return layout;
}

void AppendDocumentStart(std::string& out, const XyPlot& plot, const SvgOptions& options) {
  absl::StrAppendFormat(&out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  absl::StrAppendFormat(&out,
                        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" "
                        "height=\"%d\" viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"%s\">\n",
                        options.width_px, options.height_px, options.width_px, options.height_px,
                        Px(kFontPx));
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
                          Px(layout.bottom() + kTickGapPx + kFontPx), TickLabel(t, layout.x_step));
  }
  absl::StrAppendFormat(&out, "</g>\n");
  absl::StrAppendFormat(&out, "<g class=\"y-ticks\" text-anchor=\"end\" fill=\"#333333\">\n");
  for (double t : layout.y_ticks) {
    absl::StrAppendFormat(&out, "<text x=\"%s\" y=\"%s\" dy=\"0.35em\">%s</text>\n",
                          Px(frame.left - kTickGapPx), Px(frame.Y(t)), TickLabel(t, layout.y_step));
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

// One series. Consecutive points on the same 0.01 px are written once: a
// dormant track repeats its frozen position for many rows.
void AppendSeries(std::string& out, const XySeries& s, const Frame& frame) {
  std::vector<std::pair<std::string, std::string>> pixels;
  for (const Eigen::Vector2d& p : s.points) {
    std::pair<std::string, std::string> px(Px(frame.X(p.x())), Px(frame.Y(p.y())));
    if (pixels.empty() || px != pixels.back()) pixels.push_back(std::move(px));
  }
  if (pixels.empty()) return;
  if (pixels.size() == 1) {
    // A polyline of one point draws nothing. Truth (dashed) as a ring,
    // tracks as a dot, as their lines would differ.
    const bool dashed = s.style == LineStyle::kDashed;
    const std::string colour = EscapeXml(s.colour);
    absl::StrAppendFormat(&out, "<circle cx=\"%s\" cy=\"%s\" r=\"%s\" fill=\"%s\" stroke=\"%s\"/>\n",
                          pixels[0].first, pixels[0].second, Px(kPointRadiusPx), dashed ? "none" : colour,
                          colour);
    return;
  }
  std::string points;
  for (const auto& [x, y] : pixels) absl::StrAppend(&points, points.empty() ? "" : " ", x, ",", y);
  absl::StrAppendFormat(&out, "<polyline points=\"%s\"%s/>\n", points, StrokeAttributes(s.colour, s.style));
}

// The series, then the markers over them.
void AppendData(std::string& out, const XyPlot& plot, const Frame& frame) {
  absl::StrAppendFormat(&out,
                        "<g class=\"series\" fill=\"none\" stroke-width=\"1.5\" stroke-linejoin=\"round\" "
                        "stroke-linecap=\"round\">\n");
  for (const XySeries& s : plot.series) AppendSeries(out, s, frame);
  absl::StrAppendFormat(&out, "</g>\n");
  if (!plot.markers.empty()) {
    std::string path;
    for (const Eigen::Vector2d& m : plot.markers) AppendCross(path, frame.X(m.x()), frame.Y(m.y()));
    absl::StrAppendFormat(&out, "<path class=\"markers\" d=\"%s\" fill=\"none\" stroke=\"#000000\" "
                                "stroke-width=\"1.5\"/>\n", path);
  }
}

// Legend: columns of rows right of the plot, top-aligned with it.
void AppendLegend(std::string& out, const std::vector<LegendEntry>& legend, const Layout& layout) {
  if (legend.empty()) return;
  absl::StrAppendFormat(&out, "<g class=\"legend\" fill=\"none\" stroke-width=\"1.5\">\n");
  for (size_t i = 0; i < legend.size(); ++i) {
    const LegendEntry& e = legend[i];
    const int64_t column = static_cast<int64_t>(i) / layout.legend.rows;
    const int64_t row = static_cast<int64_t>(i) % layout.legend.rows;
    const double x = layout.right() + kLegendGapPx + static_cast<double>(column) * layout.legend.column_width;
    const double y = layout.frame.top + (static_cast<double>(row) + 0.5) * kLegendRowPx;
    if (e.is_marker) {
      std::string path;
      AppendCross(path, x + 0.5 * kLegendSamplePx, y);
      absl::StrAppendFormat(&out, "<path d=\"%s\" stroke=\"#000000\"/>\n", path);
    } else {
      absl::StrAppendFormat(&out, "<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\"%s/>\n", Px(x), Px(y),
                            Px(x + kLegendSamplePx), Px(y), StrokeAttributes(e.colour, e.style));
    }
    absl::StrAppendFormat(&out, "<text x=\"%s\" y=\"%s\" dy=\"0.35em\" fill=\"#000000\">%s</text>\n",
                          Px(x + kLegendSamplePx + 6.0), Px(y), EscapeXml(e.label));
  }
  absl::StrAppendFormat(&out, "</g>\n");
}

}  // namespace

std::string PaletteColour(int64_t index) {
  // C++'s % keeps the dividend's sign; fold negatives into [0, size).
  return kPalette[static_cast<size_t>((index % kPaletteSize + kPaletteSize) % kPaletteSize)];
}

absl::StatusOr<std::string> RenderXyPlotSvg(const XyPlot& plot, const SvgOptions& options) {
  if (absl::Status s = CheckSvgOptions(options); !s.ok()) return s;
  Box data;
  bool empty = true;
  if (absl::Status s = DataBox(plot, data, empty); !s.ok()) return s;
  const Box view = ViewBox(data, empty, options.padding_fraction);
  if (!std::isfinite(view.x_hi - view.x_lo) || !std::isfinite(view.y_hi - view.y_lo)) {
    return absl::InvalidArgumentError(
        "the plot's extent is not finite: coordinates or padding_fraction too large");
  }
  const std::vector<LegendEntry> legend = Legend(plot);
  const Layout layout = LayOut(plot, view, options, legend);
  std::string out;
  AppendDocumentStart(out, plot, options);
  AppendGridAndFrame(out, layout);
  AppendLabels(out, layout, plot.title, options.width_px);
  AppendData(out, plot, layout.frame);
  AppendLegend(out, legend, layout);
  absl::StrAppendFormat(&out, "</svg>\n");
  return out;
}

XyPlot MakeTrackPlot(std::string title, absl::Span<const TargetTruth> truth,
                     absl::Span<const TrackEstimate> tracks, const TrackPlotOptions& options) {
  XyPlot plot;
  plot.title = std::move(title);

  // std::map orders the ids; stable sorts keep the input order of rows at
  // equal times, so the result depends on nothing but the rows.
  std::map<int64_t, std::vector<const TargetTruth*>> truth_by_id;
  for (const TargetTruth& row : truth) truth_by_id[row.target_id].push_back(&row);
  size_t truth_rank = 0;
  for (auto& [id, rows] : truth_by_id) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const TargetTruth* a, const TargetTruth* b) { return a->t_ns < b->t_ns; });
    XySeries series;
    series.label = absl::StrCat("truth ", id);
    series.style = LineStyle::kDashed;
    series.colour = kTruthPalette[truth_rank++ % kTruthPalette.size()];
    for (const TargetTruth* row : rows) series.points.emplace_back(row->position.x(), row->position.y());
    plot.series.push_back(std::move(series));
  }

  std::map<int64_t, std::vector<const TrackEstimate*>> tracks_by_id;
  for (const TrackEstimate& row : tracks) {
    const bool drawn = row.status == TrackStatus::kConfirmed ||
                       (row.status == TrackStatus::kTentative && options.include_tentative) ||
                       (row.status == TrackStatus::kDormant && options.include_dormant);
    if (drawn) tracks_by_id[row.track_id].push_back(&row);
  }
  // The k-th drawn track (by id, i.e. by creation) gets colour k: distinct
  // for the first 18 tracks of a plot whatever their ids.
  int64_t track_rank = 0;
  for (auto& [id, rows] : tracks_by_id) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const TrackEstimate* a, const TrackEstimate* b) { return a->t_ns < b->t_ns; });
    XySeries series;
    series.label = absl::StrCat("track ", id);
    series.style = LineStyle::kSolid;
    series.colour = PaletteColour(track_rank++);
    for (size_t i = 0; i < rows.size(); ++i) {
      // In double: the difference of two int64 times may not fit an int64.
      const double gap_s =
          i == 0 ? 0.0
                 : (static_cast<double>(rows[i]->t_ns) - static_cast<double>(rows[i - 1]->t_ns)) * 1e-9;
      if (gap_s > options.max_gap_s) {
        plot.series.push_back(series);
        series.points.clear();
      }
      series.points.emplace_back(rows[i]->position.x(), rows[i]->position.y());
    }
    plot.series.push_back(std::move(series));
  }
  return plot;
}

}  // namespace uavtrack::report
