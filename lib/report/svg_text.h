// What the SVG writers of lib/report share: text and numbers as SVG wants
// them, and the plot frame mapping metres to pixels.
#ifndef UAVTRACK_REPORT_SVG_TEXT_H_
#define UAVTRACK_REPORT_SVG_TEXT_H_

#include <string>

#include "absl/strings/string_view.h"

namespace uavtrack::report {

// Text sizes are estimates (no font metrics in a plain text file): 12 px
// sans-serif averages about 7 px per character.
inline constexpr double kFontPx = 12.0;
inline constexpr double kCharPx = 7.0;

// Text and attribute values: the five special characters as entities, and the
// control characters XML 1.0 forbids even as entities as spaces.
std::string EscapeXml(absl::string_view text);

// A pixel value to 0.01 px (invisible), trailing zeros dropped, so a plot of
// thousands of points stays small.
std::string Px(double v);

// Estimated width of a text at kFontPx: UTF-8 continuation bytes do not count.
double TextWidthPx(absl::string_view text);

// The smallest step of the form {1, 2, 5} x 10^k that is at least `raw` (> 0).
double NiceStepAtLeast(double raw);

// A multiple of `step` (> 0) with as many decimals as the step needs (at
// most 9), never "-0".
std::string StepLabel(double value, double step);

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

}  // namespace uavtrack::report

#endif  // UAVTRACK_REPORT_SVG_TEXT_H_
