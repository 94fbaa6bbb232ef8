#include "lib/report/plot_marks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace uavtrack::report {
namespace {

// Beyond this many marks on one line the step is absurd for the plot (a
// caller's tiny time step over hours): the line gets none rather than
// megabytes of them.
constexpr int64_t kMaxMarksPerLine = 2000;
constexpr double kDirectionWindowPx = 8.0;
constexpr int64_t kMaxArrowsPerLine = 12;
constexpr double kMinArrowPathPx = 24.0;
// Between a tick's end and its label's box.
constexpr double kTickLabelGapPx = 2.0;
// The heading triangle: tip ahead of its centre, base behind, so that its
// centroid is the sensor's position; narrow (31 degrees at the tip) so that
// no side could be taken for the one it points to.
constexpr double kHeadingTipPx = 12.0;
constexpr double kHeadingBackPx = 6.0;
constexpr double kHeadingHalfWidthPx = 5.0;

std::string Point(const Eigen::Vector2d& p) { return absl::StrCat(Px(p.x()), ",", Px(p.y())); }

// Half the extent of a label at kMarkFontPx, a pixel of margin around it.
Eigen::Vector2d LabelHalf(const std::string& text) {
  return {0.5 * TextWidthPx(text) * kMarkFontPx / kFontPx + 1.0, 0.5 * kMarkFontPx + 1.0};
}

// A label beside a mark of half size `mark_half` at `at`: the first of
// right above, right below, left above, left below, right, left that is
// free, or (if `forced`) the first. False when not placed.
bool PlaceBeside(const Eigen::Vector2d& at, double mark_half, const std::string& text, bool forced, LabelSpace& space,
                 Eigen::Vector2d& centre) {
  const Eigen::Vector2d half = LabelHalf(text);
  const double dx = mark_half + 1.0 + half.x();
  const double dy = half.y();
  const Eigen::Vector2d offsets[] = {{dx, -dy}, {dx, dy}, {-dx, -dy}, {-dx, dy}, {dx, 0.0}, {-dx, 0.0}};
  for (const Eigen::Vector2d& offset : offsets) {
    if (space.TryTake(at + offset, half)) {
      centre = at + offset;
      return true;
    }
  }
  if (!forced) return false;
  centre = at + offsets[0];
  space.Take(centre, half);
  return true;
}

Eigen::AlignedBox2d BoxOf(const Eigen::Vector2d& centre, const Eigen::Vector2d& half) {
  return Eigen::AlignedBox2d(centre - half, centre + half);
}

// Left of a direction of travel on screen (y down).
Eigen::Vector2d LeftOf(const Eigen::Vector2d& direction) { return {direction.y(), -direction.x()}; }

void AppendArrowhead(std::string& d, const Eigen::Vector2d& at, const Eigen::Vector2d& direction) {
  const Eigen::Vector2d tip = at + kArrowHalfLengthPx * direction;
  const Eigen::Vector2d back = at - kArrowHalfLengthPx * direction;
  const Eigen::Vector2d side = kArrowHalfWidthPx * LeftOf(direction);
  absl::StrAppend(&d, "M", Point(tip), "L", Point(back + side), "L", Point(back - side), "Z");
}

}  // namespace

PixelPath::PixelPath(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  cumulative_.reserve(points_.size());
  double length = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) length += (points_[i] - points_[i - 1]).norm();
    cumulative_.push_back(length);
  }
}

double PixelPath::LengthAt(size_t i, double w) const {
  if (i + 1 >= cumulative_.size()) return length();
  return cumulative_[i] + w * (cumulative_[i + 1] - cumulative_[i]);
}

Eigen::Vector2d PixelPath::At(double s) const {
  if (points_.empty()) return Eigen::Vector2d::Zero();
  if (s <= 0.0) return points_.front();
  if (s >= length()) return points_.back();
  // The first point further along than s ends the segment holding it.
  const size_t j =
      static_cast<size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin());
  const double segment = cumulative_[j] - cumulative_[j - 1];
  const double w = segment > 0.0 ? (s - cumulative_[j - 1]) / segment : 0.0;
  return points_[j - 1] + w * (points_[j] - points_[j - 1]);
}

Eigen::Vector2d PixelPath::DirectionAt(double s, double half_window) const {
  const Eigen::Vector2d chord = At(s + half_window) - At(s - half_window);
  const double norm = chord.norm();
  return norm > 1e-9 ? Eigen::Vector2d(chord / norm) : Eigen::Vector2d::Zero();
}

LabelSpace::LabelSpace(double width_px, double height_px)
    : columns_(std::max<int64_t>(1, static_cast<int64_t>(std::ceil(width_px / kCellPx)))),
      rows_(std::max<int64_t>(1, static_cast<int64_t>(std::ceil(height_px / kCellPx)))),
      cells_(static_cast<size_t>(columns_ * rows_)) {}

std::vector<size_t> LabelSpace::CellsOf(const Eigen::AlignedBox2d& box) const {
  // Boxes beyond the image fall into its edge cells.
  auto cell = [](double v, int64_t n) {
    return std::clamp<int64_t>(static_cast<int64_t>(std::floor(v / kCellPx)), 0, n - 1);
  };
  std::vector<size_t> out;
  for (int64_t r = cell(box.min().y(), rows_); r <= cell(box.max().y(), rows_); ++r) {
    for (int64_t c = cell(box.min().x(), columns_); c <= cell(box.max().x(), columns_); ++c) {
      out.push_back(static_cast<size_t>(r * columns_ + c));
    }
  }
  return out;
}

bool LabelSpace::IsFree(const Eigen::Vector2d& centre, const Eigen::Vector2d& half) const {
  const Eigen::AlignedBox2d box = BoxOf(centre, half);
  for (size_t cell : CellsOf(box)) {
    for (const Eigen::AlignedBox2d& taken : cells_[cell]) {
      const bool apart =
          (box.min().array() >= taken.max().array()).any() || (taken.min().array() >= box.max().array()).any();
      if (!apart) return false;
    }
  }
  return true;
}

void LabelSpace::Take(const Eigen::Vector2d& centre, const Eigen::Vector2d& half) {
  const Eigen::AlignedBox2d box = BoxOf(centre, half);
  for (size_t cell : CellsOf(box)) cells_[cell].push_back(box);
}

bool LabelSpace::TryTake(const Eigen::Vector2d& centre, const Eigen::Vector2d& half) {
  if (!IsFree(centre, half)) return false;
  Take(centre, half);
  return true;
}

PixelPath ToPixels(const std::vector<Eigen::Vector2d>& points, const Frame& frame) {
  std::vector<Eigen::Vector2d> px;
  px.reserve(points.size());
  for (const Eigen::Vector2d& p : points) px.emplace_back(frame.X(p.x()), frame.Y(p.y()));
  return PixelPath(std::move(px));
}

void AppendArrows(std::string& out, const PixelPath& path, double spacing_px, const std::string& colour,
                  const std::string& element_class) {
  if (!(spacing_px > 0.0) || path.length() < kMinArrowPathPx) return;
  // A long line (laps of a circuit, an hour of a live map) takes a multiple
  // of the spacing, so that its arrows show the way and do not become a
  // texture.
  spacing_px *= std::max(1.0, std::ceil(path.length() / (spacing_px * static_cast<double>(kMaxArrowsPerLine))));
  std::vector<double> at;
  if (path.length() < 0.5 * spacing_px) {
    at.push_back(0.5 * path.length());
  } else {
    for (double s = 0.5 * spacing_px; s < path.length(); s += spacing_px) at.push_back(s);
  }
  std::string d;
  for (double s : at) {
    const Eigen::Vector2d direction = path.DirectionAt(s, kDirectionWindowPx);
    if (direction.isZero()) continue;
    AppendArrowhead(d, path.At(s), direction);
  }
  if (d.empty()) return;
  absl::StrAppendFormat(&out, "<path class=\"%s\" d=\"%s\" fill=\"%s\" stroke=\"none\"/>\n", element_class, d,
                        EscapeXml(colour));
}

void AppendTimeTicks(std::string& out, const PixelPath& path, const std::vector<double>& times_s, double step_s,
                     TickLabels side, const std::string& colour, const std::string& id, LabelSpace& space) {
  if (!(step_s > 0.0) || times_s.size() != path.points().size() || times_s.empty()) return;
  const double k_lo = std::ceil(times_s.front() / step_s - 1e-9);
  const double k_hi = std::floor(times_s.back() / step_s + 1e-9);
  if (!(k_hi >= k_lo) || k_hi - k_lo >= static_cast<double>(kMaxMarksPerLine)) return;
  std::string ticks;
  std::string labels;
  for (double k = k_lo; k <= k_hi; k += 1.0) {
    const double t = k * step_s;
    // The last point at or before t starts the segment holding it.
    size_t i = static_cast<size_t>(std::upper_bound(times_s.begin(), times_s.end(), t) - times_s.begin());
    i = i == 0 ? 0 : i - 1;
    const double span = i + 1 < times_s.size() ? times_s[i + 1] - times_s[i] : 0.0;
    const double w = span > 0.0 ? std::clamp((t - times_s[i]) / span, 0.0, 1.0) : 0.0;
    const double s = path.LengthAt(i, w);
    Eigen::Vector2d direction = path.DirectionAt(s, kDirectionWindowPx);
    if (direction.isZero()) direction = Eigen::Vector2d(1.0, 0.0);  // a still line: ticks upright
    const Eigen::Vector2d at = path.At(s);
    const Eigen::Vector2d left = LeftOf(direction);
    absl::StrAppend(&ticks, "M", Point(at + kTickHalfPx * left), "L", Point(at - kTickHalfPx * left));
    if (side == TickLabels::kNone) continue;
    const std::string text = absl::StrCat(StepLabel(t, step_s), " s");
    const Eigen::Vector2d half = LabelHalf(text);
    // Far enough along the normal that the label's box clears the tick,
    // however the line runs: the box's extent along the normal.
    const double reach = half.x() * std::abs(left.x()) + half.y() * std::abs(left.y());
    const Eigen::Vector2d anchor =
        at + (side == TickLabels::kLeft ? 1.0 : -1.0) * (kTickHalfPx + kTickLabelGapPx + reach) * left;
    if (!space.TryTake(anchor, half)) continue;
    absl::StrAppendFormat(&labels, "<text x=\"%s\" y=\"%s\" dy=\"0.35em\">%s</text>\n", Px(anchor.x()), Px(anchor.y()),
                          text);
  }
  absl::StrAppendFormat(&out,
                        "<g class=\"time-ticks\" id=\"%s\" fill=\"%s\" font-size=\"%s\" text-anchor=\"middle\">\n",
                        EscapeXml(id), EscapeXml(colour), Px(kMarkFontPx));
  absl::StrAppendFormat(&out, "<path d=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"/>\n", ticks,
                        EscapeXml(colour));
  absl::StrAppendFormat(&out, "%s</g>\n", labels);
}

void ReserveEndMarks(const PixelPath& path, const EndMarks& marks, LabelSpace& space) {
  if (path.points().empty()) return;
  const Eigen::Vector2d start_half(kStartRadiusPx + 1.0, kStartRadiusPx + 1.0);
  const Eigen::Vector2d end_half(kEndHalfPx + 1.0, kEndHalfPx + 1.0);
  if (marks.start) space.Take(path.points().front(), start_half);
  if (marks.end) space.Take(path.points().back(), end_half);
}

void AppendEndMarks(std::string& out, const PixelPath& path, const EndMarks& marks, LabelSpace& space) {
  if (path.points().empty()) return;
  const std::string colour = EscapeXml(marks.colour);
  const std::string faded = marks.faded ? absl::StrFormat(" opacity=\"%s\"", Px(kFadedOpacity)) : "";
  const std::string cls = marks.faded ? " faded" : "";
  if (marks.start) {
    const Eigen::Vector2d& p = path.points().front();
    absl::StrAppendFormat(&out,
                          "<circle class=\"start%s\" cx=\"%s\" cy=\"%s\" r=\"%s\" fill=\"#ffffff\" stroke=\"%s\" "
                          "stroke-width=\"1.5\"%s/>\n",
                          cls, Px(p.x()), Px(p.y()), Px(kStartRadiusPx), colour, faded);
  }
  if (!marks.end) return;
  const Eigen::Vector2d& p = path.points().back();
  absl::StrAppendFormat(&out, "<rect class=\"end%s\" x=\"%s\" y=\"%s\" width=\"%s\" height=\"%s\" fill=\"%s\"%s/>\n",
                        cls, Px(p.x() - kEndHalfPx), Px(p.y() - kEndHalfPx), Px(2.0 * kEndHalfPx), Px(2.0 * kEndHalfPx),
                        colour, faded);
  Eigen::Vector2d at;
  // Clear of the start mark too, which a short line has on the same spot.
  const double clear = std::max(kEndHalfPx, kStartRadiusPx) + 1.0;
  if (marks.end_label.empty() || !PlaceBeside(p, clear, marks.end_label, !marks.faded, space, at)) return;
  absl::StrAppendFormat(&out,
                        "<text class=\"end-label%s\" x=\"%s\" y=\"%s\" dy=\"0.35em\" text-anchor=\"middle\" "
                        "font-size=\"%s\" fill=\"%s\"%s>%s</text>\n",
                        cls, Px(at.x()), Px(at.y()), Px(kMarkFontPx), colour, faded, EscapeXml(marks.end_label));
}

void ReserveHeadingMark(const Eigen::Vector2d& at, LabelSpace& space) {
  space.Take(at, Eigen::Vector2d(kHeadingTipPx + 1.0, kHeadingTipPx + 1.0));
}

void AppendHeadingMark(std::string& out, const Eigen::Vector2d& at, double heading_rad, const std::string& caption,
                       LabelSpace& space) {
  if (std::isnan(heading_rad)) {
    absl::StrAppendFormat(&out, "<circle class=\"sensor-position\" cx=\"%s\" cy=\"%s\" r=\"4\" fill=\"#000000\"/>\n",
                          Px(at.x()), Px(at.y()));
  } else {
    const Eigen::Vector2d ahead(std::cos(heading_rad), -std::sin(heading_rad));  // y down on screen
    const Eigen::Vector2d back = at - kHeadingBackPx * ahead;
    const Eigen::Vector2d side = kHeadingHalfWidthPx * LeftOf(ahead);
    absl::StrAppendFormat(&out,
                          "<polygon class=\"heading\" points=\"%s %s %s\" fill=\"#000000\" stroke=\"#ffffff\" "
                          "stroke-width=\"1\" stroke-linejoin=\"round\"/>\n",
                          Point(at + kHeadingTipPx * ahead), Point(back + side), Point(back - side));
  }
  Eigen::Vector2d centre;
  if (caption.empty() || !PlaceBeside(at, kHeadingTipPx, caption, /*forced=*/true, space, centre)) return;
  absl::StrAppendFormat(&out,
                        "<text class=\"sensor-label\" x=\"%s\" y=\"%s\" dy=\"0.35em\" text-anchor=\"middle\" "
                        "font-size=\"%s\">%s</text>\n",
                        Px(centre.x()), Px(centre.y()), Px(kMarkFontPx), EscapeXml(caption));
}

}  // namespace uavtrack::report
