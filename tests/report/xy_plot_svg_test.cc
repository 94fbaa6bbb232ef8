// The SVG is read back as text (tests/testing/svg_reading.h): element
// counts, attributes and the pixel coordinates of the lines and marks, so
// the tests check what a viewer would draw; an XML parser and librsvg read
// a full plot too.
#include "lib/report/xy_plot_svg.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/svg_reading.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::report {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using testing_util::Attribute;
using testing_util::Count;
using testing_util::Elements;
using testing_util::ExpectWellFormed;
using testing_util::IsOk;
using testing_util::Number;
using testing_util::Pixel;
using testing_util::Polylines;
using testing_util::StatusIs;
using testing_util::TextsOfGroup;

std::vector<double> TickValues(const std::string& doc, const std::string& axis) {
  std::vector<double> out;
  for (const std::string& t : TextsOfGroup(doc, axis + "-ticks")) out.push_back(Number(t));
  return out;
}

XySeries Series(std::string label, std::vector<Eigen::Vector2d> points, LineStyle style = LineStyle::kSolid,
                std::string colour = "#1f77b4") {
  XySeries s;
  s.label = std::move(label);
  s.points = std::move(points);
  s.style = style;
  s.colour = std::move(colour);
  return s;
}

std::string Render(const XyPlot& plot, const SvgOptions& options = {}) {
  absl::StatusOr<std::string> svg = RenderXyPlotSvg(plot, options);
  EXPECT_THAT(svg, IsOk());
  return svg.ok() ? *svg : std::string();
}

TEST(XyPlotSvgTest, IsAStandaloneSvgDocument) {
  XyPlot plot;
  plot.title = "scenario A";
  plot.series.push_back(Series("track 1", {{0, 0}, {10, 5}}));
  const std::string doc = Render(plot, {.width_px = 800, .height_px = 600});
  ExpectWellFormed(doc);
  const std::string svg = Elements(doc, "<svg ")[0];
  EXPECT_EQ(Attribute(svg, "xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(Attribute(svg, "version"), "1.1");
  EXPECT_EQ(Attribute(svg, "width"), "800");
  EXPECT_EQ(Attribute(svg, "height"), "600");
  EXPECT_EQ(Attribute(svg, "viewBox"), "0 0 800 600");
  EXPECT_THAT(doc, HasSubstr("<rect width=\"800\" height=\"600\" fill=\"#ffffff\"/>"));
  EXPECT_THAT(doc, HasSubstr(">x (m)</text>"));
  EXPECT_THAT(doc, HasSubstr(">y (m)</text>"));
  EXPECT_THAT(doc, HasSubstr(">scenario A</text>"));
}

TEST(XyPlotSvgTest, OnePolylinePerNonEmptySeriesAndACircleForOnePoint) {
  XyPlot plot;
  plot.series.push_back(Series("a", {{0, 0}, {1, 1}}));
  plot.series.push_back(Series("b", {}));
  plot.series.push_back(Series("c", {{2, 0}, {3, 1}, {4, 0}}));
  plot.series.push_back(Series("d", {{5, 5}}));
  plot.series.push_back(Series("e", {{1, 3}, {1, 3}}));  // one point, twice
  const std::string doc = Render(plot);
  ExpectWellFormed(doc);
  const std::vector<std::vector<Pixel>> lines = Polylines(doc);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].size(), 2u);
  EXPECT_EQ(lines[1].size(), 3u);
  EXPECT_EQ(Count(doc, "<circle"), 2);
  // The empty series has no legend entry; the others have one each.
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("a", "c", "d", "e"));
}

TEST(XyPlotSvgTest, DashedSeriesHaveADashArrayAndSolidOnesDoNot) {
  XyPlot plot;
  plot.series.push_back(Series("truth 1", {{0, 0}, {1, 1}}, LineStyle::kDashed, "#7f7f7f"));
  plot.series.push_back(Series("track 1", {{0, 1}, {1, 0}}, LineStyle::kSolid, "#ff7f0e"));
  const std::string doc = Render(plot);
  const std::vector<std::string> lines = Elements(doc, "<polyline");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_THAT(lines[0], HasSubstr("stroke-dasharray="));
  EXPECT_EQ(Attribute(lines[0], "stroke"), "#7f7f7f");
  EXPECT_THAT(lines[1], Not(HasSubstr("stroke-dasharray")));
  EXPECT_EQ(Attribute(lines[1], "stroke"), "#ff7f0e");
  // The legend's samples are drawn in the same style.
  const std::vector<std::string> samples = Elements(doc.substr(doc.find("class=\"legend\"")), "<line");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_THAT(samples[0], HasSubstr("stroke-dasharray="));
  EXPECT_EQ(Attribute(samples[0], "stroke"), "#7f7f7f");
  EXPECT_THAT(samples[1], Not(HasSubstr("stroke-dasharray")));
}

TEST(XyPlotSvgTest, XGrowsRightwardAndYUpward) {
  XyPlot plot;
  plot.series.push_back(Series("along x", {{0, 0}, {5, 0}, {10, 0}}));
  plot.series.push_back(Series("along y", {{0, 0}, {0, 5}}));
  const std::string doc = Render(plot, {.width_px = 500, .height_px = 500});
  const std::vector<std::vector<Pixel>> lines = Polylines(doc);
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<Pixel>& x = lines[0];
  ASSERT_EQ(x.size(), 3u);
  EXPECT_LT(x[0].first, x[1].first);
  EXPECT_LT(x[1].first, x[2].first);
  EXPECT_NEAR(x[1].first - x[0].first, x[2].first - x[1].first, 0.02);  // linear
  EXPECT_EQ(x[0].second, x[1].second);
  EXPECT_EQ(x[0].second, x[2].second);
  const std::vector<Pixel>& y = lines[1];
  ASSERT_EQ(y.size(), 2u);
  EXPECT_EQ(y[0], x[0]);  // the same data point, the same pixel
  EXPECT_EQ(y[1].first, y[0].first);
  EXPECT_LT(y[1].second, y[0].second);  // larger y, higher up, smaller pixel y
  // Equal scale: 5 m up is half as long as 10 m across.
  EXPECT_NEAR(y[0].second - y[1].second, 0.5 * (x[2].first - x[0].first), 0.02);
  for (const Pixel& p : x) {
    EXPECT_GT(p.first, 0);
    EXPECT_LT(p.first, 500);
    EXPECT_GT(p.second, 0);
    EXPECT_LT(p.second, 500);
  }
}

TEST(XyPlotSvgTest, EqualScaleOnBothAxesWhateverTheImageShape) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{720, 720}, {1200, 400}, {300, 900}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    XyPlot plot;
    plot.series.push_back(Series("square", {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}));
    const std::vector<std::vector<Pixel>> lines = Polylines(Render(plot, {.width_px = w, .height_px = h}));
    ASSERT_EQ(lines.size(), 1u);
    ASSERT_EQ(lines[0].size(), 5u);
    const double width_px = lines[0][1].first - lines[0][0].first;
    const double height_px = lines[0][1].second - lines[0][2].second;
    EXPECT_GT(width_px, 10.0);
    EXPECT_NEAR(width_px, height_px, 0.02);
  }
}

TEST(XyPlotSvgTest, PaddingShrinksTheDataAndKeepsItInside) {
  XyPlot plot;
  plot.series.push_back(Series("", {{-3, 2}, {7, 2}}));
  auto span_px = [&](double padding) {
    const std::vector<std::vector<Pixel>> lines =
        Polylines(Render(plot, {.width_px = 400, .height_px = 400, .padding_fraction = padding}));
    EXPECT_EQ(lines.size(), 1u);
    for (const Pixel& p : lines.at(0)) {
      EXPECT_GE(p.first, 0);
      EXPECT_LE(p.first, 400);
    }
    return lines.at(0)[1].first - lines.at(0)[0].first;
  };
  const double tight = span_px(0.0);
  const double padded = span_px(0.25);
  // The view of the padded plot is 1.5 times as wide: 10 m + 2 x 2.5 m.
  EXPECT_NEAR(padded, tight / 1.5, 0.05);
}

// The values of an axis's ticks step by one {1, 2, 5} x 10^k step, 4 to 11 of
// them, inside the plotted range; the labels are plain metres.
void ExpectNiceTicks(const std::vector<double>& ticks, double lo, double hi) {
  ASSERT_GE(ticks.size(), 4u);
  ASSERT_LE(ticks.size(), 11u);
  const double step = ticks[1] - ticks[0];
  ASSERT_GT(step, 0);
  for (size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], step, step * 1e-6);
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6)
      << "step " << step;
  EXPECT_LE(ticks.front(), lo + step);
  EXPECT_GE(ticks.back(), hi - step);
  for (double t : ticks) EXPECT_NEAR(std::round(t / step) * step, t, step * 1e-6);
}

TEST(XyPlotSvgTest, TicksAreNiceStepsInMetres) {
  for (double extent : {0.3, 7.0, 37.0, 1234.0, 1e5}) {
    SCOPED_TRACE(testing::Message() << "extent " << extent);
    XyPlot plot;
    plot.series.push_back(Series("a", {{100, -50}, {100 + extent, -50 + 0.6 * extent}}));
    const std::string doc = Render(plot);
    ExpectNiceTicks(TickValues(doc, "x"), 100, 100 + extent);
    ExpectNiceTicks(TickValues(doc, "y"), -50, -50 + 0.6 * extent);
  }
  // Labels carry the decimals the step needs and no more.
  auto labels_of = [](double extent) {
    XyPlot plot;
    plot.series.push_back(Series("a", {{0, 0}, {extent, extent}}));
    const std::string doc = Render(plot);
    std::vector<std::string> labels = TextsOfGroup(doc, "x-ticks");
    for (const std::string& y : TextsOfGroup(doc, "y-ticks")) labels.push_back(y);
    return labels;
  };
  for (const std::string& label : labels_of(20)) {
    EXPECT_EQ(label.find('.'), std::string::npos) << label;
  }
  bool some_fraction = false;
  for (const std::string& label : labels_of(0.3)) {
    const size_t dot = label.find('.');
    if (dot != std::string::npos) {
      some_fraction = true;
      EXPECT_LE(label.size() - dot - 1, 2u) << label;
    }
    EXPECT_NE(label, "-0");
  }
  EXPECT_TRUE(some_fraction);
}

TEST(XyPlotSvgTest, TickLabelsSitAtTheirGridLines) {
  XyPlot plot;
  plot.series.push_back(Series("a", {{0, 0}, {10, 0}}));
  const std::string doc = Render(plot);
  const std::vector<std::vector<Pixel>> lines = Polylines(doc);
  const std::vector<double> ticks = TickValues(doc, "x");
  const std::vector<std::string> labels = Elements(doc.substr(doc.find("class=\"x-ticks\"")), "<text");
  ASSERT_EQ(lines.size(), 1u);
  // 0 m and 10 m are ticks; their labels are at the line's ends.
  for (size_t i = 0; i < ticks.size(); ++i) {
    if (ticks[i] == 0) {
      EXPECT_NEAR(Number(Attribute(labels[i], "x")), lines[0][0].first, 0.011);
    }
    if (ticks[i] == 10) {
      EXPECT_NEAR(Number(Attribute(labels[i], "x")), lines[0][1].first, 0.011);
    }
  }
}

TEST(XyPlotSvgTest, EscapesXmlInEveryText) {
  XyPlot plot;
  plot.title = "a<&>b \"q\" 'r'";
  plot.series.push_back(Series("x<y & z", {{0, 0}, {1, 1}}, LineStyle::kSolid, "#000\"/><script>"));
  plot.markers = {{0.5, 0.5}};
  plot.marker_label = "sensor <1>";
  const std::string doc = Render(plot);
  ExpectWellFormed(doc);
  EXPECT_THAT(doc, Not(HasSubstr("<&>")));
  EXPECT_THAT(doc, Not(HasSubstr("<script")));
  EXPECT_THAT(doc, HasSubstr(">a&lt;&amp;&gt;b &quot;q&quot; &apos;r&apos;</text>"));
  EXPECT_THAT(doc, HasSubstr("<title>a&lt;&amp;&gt;b"));
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("x&lt;y &amp; z", "sensor &lt;1&gt;"));
}

TEST(XyPlotSvgTest, LegendListsEachLabelOnce) {
  XyPlot plot;
  plot.series.push_back(Series("truth 1", {{0, 0}, {1, 0}}, LineStyle::kDashed));
  plot.series.push_back(Series("track 1", {{0, 0}, {1, 0}}));
  plot.series.push_back(Series("track 1", {{2, 0}, {3, 0}}));  // the same track after a gap
  plot.series.push_back(Series("track 2", {{0, 1}, {1, 1}}));
  const std::string doc = Render(plot);
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("truth 1", "track 1", "track 2"));
  EXPECT_EQ(Polylines(doc).size(), 4u);
}

TEST(XyPlotSvgTest, ALongLegendWrapsIntoColumnsInsideTheImage) {
  XyPlot plot;
  for (int i = 0; i < 40; ++i) plot.series.push_back(Series(absl::StrCat("track ", i), {{0, 0}, {1, i}}));
  const std::string doc = Render(plot, {.width_px = 720, .height_px = 400});
  ExpectWellFormed(doc);
  const std::vector<std::string> texts = Elements(doc.substr(doc.find("class=\"legend\"")), "<text");
  ASSERT_EQ(texts.size(), 40u);
  std::set<std::string> columns;
  for (const std::string& t : texts) {
    EXPECT_GT(Number(Attribute(t, "y")), 0);
    EXPECT_LT(Number(Attribute(t, "y")), 400);
    EXPECT_LT(Number(Attribute(t, "x")), 720);
    columns.insert(Attribute(t, "x"));
  }
  EXPECT_GE(columns.size(), 2u);
}

TEST(XyPlotSvgTest, MarkersAreCrossesListedUnderTheirLabel) {
  XyPlot plot;
  plot.series.push_back(Series("track 1", {{0, 0}, {10, 10}}));
  plot.markers = {{0, 0}, {20, -5}};  // outside the series: the view grows to hold it
  plot.marker_label = "sensor";
  const std::string doc = Render(plot, {.width_px = 400, .height_px = 400});
  ExpectWellFormed(doc);
  const std::vector<std::string> paths = Elements(doc, "<path class=\"markers\"");
  ASSERT_EQ(paths.size(), 1u);
  // Two strokes per cross, all inside the image.
  const std::string d = Attribute(paths[0], "d");
  EXPECT_EQ(Count(d, "M"), 4);
  EXPECT_EQ(Count(d, "L"), 4);
  for (absl::string_view v : absl::StrSplit(d, absl::ByAnyChar("ML "), absl::SkipEmpty())) {
    EXPECT_GT(Number(v), 0);
    EXPECT_LT(Number(v), 400);
  }
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("track 1", "sensor"));

  plot.marker_label.clear();
  const std::string unlabelled = Render(plot);
  EXPECT_EQ(Elements(unlabelled, "<path class=\"markers\"").size(), 1u);
  EXPECT_THAT(TextsOfGroup(unlabelled, "legend"), ElementsAre("track 1"));
}

TEST(XyPlotSvgTest, RejectsNonFiniteCoordinatesNamingTheSeries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  XyPlot plot;
  plot.series.push_back(Series("track 1", {{0, 0}, {1, 1}}));
  plot.series.push_back(Series("track 3", {{0, 0}, {1, 1}, {nan, 2}}));
  EXPECT_THAT(RenderXyPlotSvg(plot),
              StatusIs(absl::StatusCode::kInvalidArgument, "series \"track 3\" point 2: non-finite"));
  plot.series[1].points[2] = {2, -inf};
  EXPECT_THAT(RenderXyPlotSvg(plot), StatusIs(absl::StatusCode::kInvalidArgument, "\"track 3\" point 2"));
  plot.series[1].points[2] = {2, 2};
  plot.series[1].label.clear();
  plot.series[1].points[0] = {inf, 0};
  EXPECT_THAT(RenderXyPlotSvg(plot), StatusIs(absl::StatusCode::kInvalidArgument, "series 1 (no label) point 0"));
  plot.series[1].points[0] = {0, 0};
  plot.markers = {{0, 0}, {nan, nan}};
  EXPECT_THAT(RenderXyPlotSvg(plot), StatusIs(absl::StatusCode::kInvalidArgument, "marker 1"));
  plot.markers.clear();
  EXPECT_THAT(RenderXyPlotSvg(plot), IsOk());
}

TEST(XyPlotSvgTest, RejectsBadOptions) {
  XyPlot plot;
  plot.series.push_back(Series("a", {{0, 0}, {1, 1}}));
  const auto invalid = [](const char* text) { return StatusIs(absl::StatusCode::kInvalidArgument, text); };
  EXPECT_THAT(RenderXyPlotSvg(plot, {.width_px = 0}), invalid("width_px = 0"));
  EXPECT_THAT(RenderXyPlotSvg(plot, {.width_px = -5}), invalid("width_px = -5"));
  EXPECT_THAT(RenderXyPlotSvg(plot, {.height_px = 0}), invalid("height_px = 0"));
  EXPECT_THAT(RenderXyPlotSvg(plot, {.padding_fraction = -0.01}), invalid("padding_fraction"));
  EXPECT_THAT(RenderXyPlotSvg(plot, {.padding_fraction = std::numeric_limits<double>::quiet_NaN()}),
              invalid("padding_fraction"));
  EXPECT_THAT(RenderXyPlotSvg(plot, {.padding_fraction = std::numeric_limits<double>::infinity()}),
              invalid("padding_fraction"));
  // Finite but absurd: the view itself overflows.
  EXPECT_THAT(RenderXyPlotSvg(plot, {.padding_fraction = 1e308}), invalid("not finite"));
  EXPECT_THAT(RenderXyPlotSvg(plot, {.width_px = 1, .height_px = 1, .padding_fraction = 0}), IsOk());
}

TEST(XyPlotSvgTest, DegenerateExtentsGiveASquareViewAroundThePoint) {
  struct Case {
    const char* name;
    XyPlot plot;
    double cx, cy;
  };
  auto of = [](std::vector<XySeries> series, std::vector<Eigen::Vector2d> markers = {}) {
    XyPlot plot;
    plot.series = std::move(series);
    plot.markers = std::move(markers);
    return plot;
  };
  std::vector<Case> cases;
  cases.push_back({"no series", of({}), 0, 0});
  cases.push_back({"only empty series", of({Series("a", {})}), 0, 0});
  cases.push_back({"one point", of({Series("a", {{12, -4}})}), 12, -4});
  cases.push_back({"equal points", of({Series("a", {{3, 3}, {3, 3}, {3, 3}})}), 3, 3});
  cases.push_back({"one marker", of({}, {{-7, 2}}), -7, 2});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string doc = Render(c.plot, {.width_px = 500, .height_px = 500});
    ExpectWellFormed(doc);
    EXPECT_EQ(Count(doc, "<polyline"), 0);
    // +-1 m around the point: ticks every 0.2 or 0.5 m from about cx - 1 to cx + 1.
    const std::vector<double> x = TickValues(doc, "x");
    const std::vector<double> y = TickValues(doc, "y");
    ExpectNiceTicks(x, c.cx - 0.9, c.cx + 0.9);
    ExpectNiceTicks(y, c.cy - 0.9, c.cy + 0.9);
    EXPECT_GE(x.front(), c.cx - 1.5);
    EXPECT_LE(x.back(), c.cx + 1.5);
    EXPECT_GE(y.front(), c.cy - 1.5);
    EXPECT_LE(y.back(), c.cy + 1.5);
  }
}

TEST(XyPlotSvgTest, ThousandsOfPointsStaySmall) {
  XyPlot plot;
  XySeries s = Series("track 1", {});
  for (int i = 0; i < 5000; ++i) s.points.emplace_back(20 * std::cos(i * 0.01), 15 * std::sin(i * 0.013));
  plot.series.push_back(s);
  const std::string doc = Render(plot);
  const std::vector<std::string> lines = Elements(doc, "<polyline");
  ASSERT_EQ(lines.size(), 1u);
  // At most 2 decimals per number: "123.45,67.89 " is 13 characters a point.
  for (absl::string_view n : absl::StrSplit(Attribute(lines[0], "points"), absl::ByAnyChar(" ,"))) {
    const size_t dot = n.find('.');
    if (dot != absl::string_view::npos) {
      EXPECT_LE(n.size() - dot - 1, 2u) << n;
    }
  }
  EXPECT_LT(doc.size(), 5000u * 14 + 10000);
}

TEST(XyPlotSvgTest, PointsCloserThanHalfAPixelAreLeftOutButNeverTheEnds) {
  XyPlot plot;
  // 10,000 rows creeping along 10 m, then a last one 1 mm further: what a
  // slow target gives at 10 Hz for a quarter of an hour.
  XySeries s = Series("track 1", {});
  for (int i = 0; i < 10000; ++i) s.points.emplace_back(i * 1e-3, 0.3 * std::sin(i * 1e-3));
  s.points.emplace_back(10.0, 0.3 * std::sin(10.0));
  s.end_mark = true;
  plot.series.push_back(s);
  const std::string doc = Render(plot, {.width_px = 600, .height_px = 600});
  const std::vector<Pixel> line = Polylines(doc).at(0);
  const double scale = (line.back().first - line.front().first) / 10.0;  // px per m
  EXPECT_GT(scale, 30.0);
  EXPECT_LT(line.size(), static_cast<size_t>(10.0 * scale / 0.5) + 2);  // about one point per 0.5 px
  EXPECT_GT(line.size(), static_cast<size_t>(10.0 * scale / 1.0));
  for (size_t i = 1; i + 1 < line.size(); ++i) {
    EXPECT_GE(std::hypot(line[i].first - line[i - 1].first, line[i].second - line[i - 1].second), 0.5 - 0.011) << i;
  }
  // The end mark sits on the line's last point, the last row's.
  const std::vector<std::string> ends = Elements(doc, "<rect class=\"end\"");
  ASSERT_EQ(ends.size(), 1u);
  EXPECT_NEAR(Number(Attribute(ends[0], "x")) + 3.5, line.back().first, 0.011);
  EXPECT_NEAR(Number(Attribute(ends[0], "y")) + 3.5, line.back().second, 0.011);
}

TEST(XyPlotSvgTest, PaletteCyclesAndIsStable) {
  std::set<std::string> distinct;
  for (int64_t i = 0; i < 18; ++i) {
    const std::string c = PaletteColour(i);
    ASSERT_EQ(c.size(), 7u);
    EXPECT_EQ(c[0], '#');
    EXPECT_NE(c, "#7f7f7f");  // no greys: grey is the short-lived tracks'
    EXPECT_NE(c, "#c7c7c7");
    distinct.insert(c);
    EXPECT_EQ(PaletteColour(i + 18), c);
    EXPECT_EQ(PaletteColour(i + 1800), c);
    EXPECT_EQ(PaletteColour(i - 18), c);
  }
  EXPECT_EQ(distinct.size(), 18u);
  EXPECT_EQ(PaletteColour(0), "#1f77b4");  // Tableau's, so plots match matplotlib's
  EXPECT_EQ(PaletteColour(9), "#aec7e8");  // the light partners after the strong nine
  EXPECT_EQ(PaletteColour(-1), PaletteColour(17));
  // 2^63 = 8 mod 18, so -2^63 = 10 and 2^63 - 1 = 7 (mod 18).
  EXPECT_EQ(PaletteColour(std::numeric_limits<int64_t>::min()), PaletteColour(10));
  EXPECT_EQ(PaletteColour(std::numeric_limits<int64_t>::max()), PaletteColour(7));
}

// Pixels of "Mx,yLx,y..." path data: one list per "M".
std::vector<std::vector<Pixel>> Subpaths(const std::string& d) {
  std::vector<std::vector<Pixel>> out;
  for (absl::string_view piece : absl::StrSplit(d, 'M', absl::SkipEmpty())) {
    std::vector<Pixel> points;
    for (absl::string_view xy : absl::StrSplit(piece, absl::ByAnyChar("LZ"), absl::SkipEmpty())) {
      const std::vector<absl::string_view> c = absl::StrSplit(xy, ',');
      EXPECT_EQ(c.size(), 2u) << xy;
      if (c.size() == 2) points.emplace_back(Number(c[0]), Number(c[1]));
    }
    out.push_back(points);
  }
  return out;
}

Pixel Mid(const Pixel& a, const Pixel& b) { return {0.5 * (a.first + b.first), 0.5 * (a.second + b.second)}; }

// A line of `n` m along x from the origin, one point per metre, at 1 m/s.
XySeries Timed(std::string label, int n, double t0 = 0.0) {
  XySeries s = Series(std::move(label), {});
  for (int i = 0; i <= n; ++i) {
    s.points.emplace_back(i, 0.0);
    s.times_s.push_back(t0 + i);
  }
  return s;
}

TEST(XyPlotSvgTest, StartAndEndMarksSitOnTheFirstAndLastPoints) {
  XyPlot plot;
  XySeries s = Series("track 7", {{0, 0}, {5, 2}, {9, -3}});
  s.start_mark = true;
  s.end_mark = true;
  s.end_label = "7";
  plot.series.push_back(s);
  plot.series.push_back(Series("plain", {{0, 5}, {3, 5}}));
  const std::string doc = Render(plot);
  ExpectWellFormed(doc);
  const std::vector<Pixel> line = Polylines(doc).at(0);
  const std::vector<std::string> starts = Elements(doc, "<circle class=\"start\"");
  const std::vector<std::string> ends = Elements(doc, "<rect class=\"end\"");
  ASSERT_EQ(starts.size(), 1u);  // none for the plain series
  ASSERT_EQ(ends.size(), 1u);
  EXPECT_NEAR(Number(Attribute(starts[0], "cx")), line.front().first, 0.011);
  EXPECT_NEAR(Number(Attribute(starts[0], "cy")), line.front().second, 0.011);
  EXPECT_EQ(Attribute(starts[0], "fill"), "#ffffff");  // open
  EXPECT_EQ(Attribute(starts[0], "stroke"), "#1f77b4");
  const double w = Number(Attribute(ends[0], "width"));
  EXPECT_NEAR(Number(Attribute(ends[0], "x")) + 0.5 * w, line.back().first, 0.011);
  EXPECT_NEAR(Number(Attribute(ends[0], "y")) + 0.5 * Number(Attribute(ends[0], "height")), line.back().second, 0.011);
  EXPECT_EQ(Attribute(ends[0], "fill"), "#1f77b4");  // filled
  EXPECT_THAT(TextsOfGroup(doc, "ends"), ElementsAre("7"));
  // The legend explains both marks after the lines.
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("track 7", "plain", "start", "end, with its id"));
}

TEST(XyPlotSvgTest, ArrowsPointTheWayTheLineGoesAtTheSpacingTheLegendSays) {
  for (const bool backwards : {false, true}) {
    SCOPED_TRACE(backwards ? "backwards" : "forwards");
    XyPlot plot;
    XySeries s = Series("track 1", {{0, 0}, {100, 0}});
    if (backwards) std::swap(s.points[0], s.points[1]);
    s.arrows = true;
    plot.series.push_back(s);
    const std::string doc = Render(plot, {.width_px = 800, .height_px = 400});
    const std::vector<Pixel> line = Polylines(doc).at(0);
    const double px_per_m = std::abs(line[1].first - line[0].first) / 100.0;
    const std::vector<std::string> arrows = Elements(doc, "<path class=\"arrows\"");
    ASSERT_EQ(arrows.size(), 1u);
    const std::vector<std::vector<Pixel>> heads = Subpaths(Attribute(arrows[0], "d"));
    const std::vector<std::string> legend = TextsOfGroup(doc, "legend");
    ASSERT_EQ(legend.size(), 2u);
    ASSERT_EQ(legend[1].rfind("direction, ", 0), 0u) << legend[1];
    const double spacing_m = Number(legend[1].substr(11, legend[1].find(" m apart") - 11));
    EXPECT_GE(spacing_m * px_per_m, 90.0 * 0.9);
    EXPECT_EQ(static_cast<double>(heads.size()), std::floor(100.0 / spacing_m - 0.5) + 1);
    double previous = backwards ? 1e9 : -1e9;
    for (const std::vector<Pixel>& h : heads) {
      ASSERT_EQ(h.size(), 3u);  // tip, then the two corners of the base
      const Pixel base = Mid(h[1], h[2]);
      EXPECT_NEAR(h[0].second, line[0].second, 0.011);  // on the line
      EXPECT_NEAR(base.second, line[0].second, 0.011);
      EXPECT_EQ(h[0].first > base.first, !backwards);  // the tip leads
      EXPECT_EQ(h[0].first > previous, !backwards);    // in order along the line
      if (std::abs(previous) < 1e9) {
        EXPECT_NEAR(std::abs(h[0].first - previous), spacing_m * px_per_m, 0.05);
      }
      previous = h[0].first;
    }
  }
}

TEST(XyPlotSvgTest, ALongLineGetsAtMostTwelveArrowsAtAMultipleOfTheSpacing) {
  XyPlot plot;
  XySeries laps = Series("track 1", {});
  for (int lap = 0; lap < 10; ++lap) {  // 2 km of path over a 100 m circle
    for (int i = 0; i < 64; ++i) {
      const double a = 2 * M_PI * i / 64;
      laps.points.emplace_back(31.83 * std::cos(a), 31.83 * std::sin(a));
    }
  }
  laps.arrows = true;
  plot.series.push_back(laps);
  const std::string doc = Render(plot);
  const std::vector<std::string> arrows = Elements(doc, "<path class=\"arrows\"");
  ASSERT_EQ(arrows.size(), 1u);
  const std::vector<std::vector<Pixel>> heads = Subpaths(Attribute(arrows[0], "d"));
  EXPECT_LE(heads.size(), 12u);
  EXPECT_GE(heads.size(), 6u);
  const std::vector<std::string> legend = TextsOfGroup(doc, "legend");
  ASSERT_EQ(legend.size(), 2u);
  EXPECT_THAT(legend[1], ::testing::MatchesRegex("direction, [0-9]+ m apart or more"));
}

// The tick segments (as their midpoints) and labels of a time-ticks group.
struct Ticks {
  std::vector<Pixel> at;
  std::vector<Pixel> ends_a, ends_b;
  std::vector<std::string> labels;
  std::vector<Pixel> label_at;
};

Ticks TimeTicksOf(const std::string& doc, const std::string& id) {
  Ticks ticks;
  const std::string group = testing_util::Group(doc, "<g class=\"time-ticks\" id=\"" + id + "\"");
  EXPECT_FALSE(group.empty()) << id;
  const std::vector<std::string> paths = Elements(group, "<path");
  if (paths.empty()) return ticks;
  for (const std::vector<Pixel>& t : Subpaths(Attribute(paths[0], "d"))) {
    EXPECT_EQ(t.size(), 2u);
    ticks.at.push_back(Mid(t[0], t[1]));
    ticks.ends_a.push_back(t[0]);
    ticks.ends_b.push_back(t[1]);
  }
  ticks.labels = testing_util::Texts(group);
  for (const std::string& e : Elements(group, "<text")) {
    ticks.label_at.emplace_back(Number(Attribute(e, "x")), Number(Attribute(e, "y")));
  }
  return ticks;
}

TEST(XyPlotSvgTest, TimeTicksFallOnTheLineAtMultiplesOfTheStepLabelledInOrder) {
  XyPlot plot;
  plot.series.push_back(Timed("track 1", 37, /*t0=*/3.0));  // 3 s to 40 s
  const std::string doc = Render(plot);
  ExpectWellFormed(doc);
  const std::vector<Pixel> line = Polylines(doc).at(0);
  const double px_per_m = (line.back().first - line.front().first) / 37.0;
  const Ticks ticks = TimeTicksOf(doc, "ticks-0");
  // 37 s over at most 8 steps: 5 s, ticks at 5, 10, ..., 40 s.
  ASSERT_EQ(ticks.at.size(), 8u);
  EXPECT_THAT(ticks.labels, ElementsAre("5 s", "10 s", "15 s", "20 s", "25 s", "30 s", "35 s", "40 s"));
  double previous = -1;
  for (size_t k = 0; k < ticks.at.size(); ++k) {
    const double t = 5.0 * static_cast<double>(k + 1);
    EXPECT_NEAR(ticks.at[k].first, line.front().first + (t - 3.0) * px_per_m, 0.02);
    EXPECT_NEAR(ticks.at[k].second, line.front().second, 0.02);
    EXPECT_NEAR(ticks.ends_a[k].first, ticks.ends_b[k].first, 0.011);  // across the line
    const double value = Number(ticks.labels[k].substr(0, ticks.labels[k].size() - 2));
    EXPECT_GT(value, previous);
    previous = value;
  }
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("track 1", "tick every 5 s"));
}

TEST(XyPlotSvgTest, TickLabelsGoToTheSideAskedAndTheStepAndTimeZeroAsGiven) {
  XyPlot plot;
  plot.series.push_back(Timed("left", 30));
  plot.series.push_back(Timed("right", 30));
  plot.series.back().tick_labels = TickLabels::kRight;
  plot.series.push_back(Timed("none", 30));
  plot.series.back().tick_labels = TickLabels::kNone;
  plot.time_step_s = 10;
  plot.time_zero = "12:00:03 UTC";
  const std::string doc = Render(plot);
  const double line_y = Polylines(doc).at(0).front().second;
  const Ticks left = TimeTicksOf(doc, "ticks-0");
  const Ticks right = TimeTicksOf(doc, "ticks-1");
  const Ticks none = TimeTicksOf(doc, "ticks-2");
  EXPECT_THAT(left.labels, ElementsAre("0 s", "10 s", "20 s", "30 s"));
  EXPECT_EQ(right.labels, left.labels);
  EXPECT_TRUE(none.labels.empty());
  EXPECT_EQ(none.at.size(), 4u);
  // Travelling right (+x), left is up the screen.
  for (const Pixel& p : left.label_at) EXPECT_LT(p.second, line_y - 5);
  for (const Pixel& p : right.label_at) EXPECT_GT(p.second, line_y + 5);
  EXPECT_THAT(TextsOfGroup(doc, "legend"),
              ElementsAre("left", "right", "none", "tick every 10 s", "0 s = 12:00:03 UTC"));
}

TEST(XyPlotSvgTest, FadedSeriesAreThinTranslucentBeneathTheOthersAndLastInTheLegend) {
  XyPlot plot;
  plot.series.push_back(Timed("real", 20));
  plot.series.back().arrows = true;
  plot.series.back().end_mark = true;
  XySeries faint = Timed("short-lived", 20);
  faint.arrows = true;  // ignored: a faded line draws no eye
  faint.end_mark = true;
  faint.colour = "#7f7f7f";
  faint.faded = true;
  for (Eigen::Vector2d& p : faint.points) p.y() = 3;
  plot.series.push_back(faint);
  const std::string doc = Render(plot);
  ExpectWellFormed(doc);
  const std::vector<std::string> lines = Elements(doc, "<polyline");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(Attribute(lines[0], "class"), "faded");  // drawn first, beneath
  EXPECT_EQ(Attribute(lines[0], "stroke"), "#7f7f7f");
  EXPECT_EQ(Attribute(lines[0], "stroke-width"), "1");
  EXPECT_LT(Number(Attribute(lines[0], "opacity")), 0.5);
  EXPECT_EQ(Attribute(lines[1], "class"), "");
  EXPECT_EQ(Attribute(lines[1], "opacity"), "");
  EXPECT_EQ(Attribute(lines[1], "stroke-width"), "");  // the group's 1.5
  EXPECT_EQ(Elements(doc, "<path class=\"arrows\"").size(), 1u);
  EXPECT_EQ(Count(doc, "<g class=\"time-ticks\""), 1);
  const std::vector<std::string> ends = Elements(doc, "<rect class=\"end");
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(Attribute(ends[0], "class"), "end faded");
  EXPECT_LT(Number(Attribute(ends[0], "opacity")), 0.5);
  EXPECT_EQ(Attribute(ends[1], "class"), "end");
  EXPECT_EQ(Attribute(ends[1], "opacity"), "");
  const std::vector<std::string> legend = TextsOfGroup(doc, "legend");
  ASSERT_GE(legend.size(), 2u);
  EXPECT_EQ(legend[0], "real");
  EXPECT_EQ(legend[1], "short-lived");
  const std::vector<std::string> samples = Elements(testing_util::Group(doc, "<g class=\"legend\""), "<line");
  ASSERT_GE(samples.size(), 2u);
  EXPECT_LT(Number(Attribute(samples[1], "opacity")), 0.5);
  EXPECT_EQ(Attribute(samples[0], "opacity"), "");
}

// The centroid of a triangle and the unit vector from it to the first corner.
std::pair<Pixel, Pixel> CentreAndTip(const std::vector<Pixel>& t) {
  const Pixel c{(t[0].first + t[1].first + t[2].first) / 3.0, (t[0].second + t[1].second + t[2].second) / 3.0};
  const double dx = t[0].first - c.first, dy = t[0].second - c.second;
  const double n = std::hypot(dx, dy);
  return {c, {dx / n, dy / n}};
}

TEST(XyPlotSvgTest, SensorTriangleSitsOnTheLatestPointAndPointsAlongTheHeading) {
  for (const double heading : {0.0, M_PI / 2, 3 * M_PI / 4, -M_PI / 6}) {
    SCOPED_TRACE(testing::Message() << "heading " << heading);
    XyPlot plot;
    plot.series.push_back(Series("track 1", {{0, 0}, {30, 20}}));
    SensorTrace sensor;
    sensor.label = "sensor";
    sensor.points = {{-10, -5}, {-5, -5}, {-5, 0}};
    sensor.heading_rad = heading;
    plot.sensors.push_back(sensor);
    const std::string doc = Render(plot);
    ExpectWellFormed(doc);
    const std::vector<Pixel> track = Polylines(doc).at(0);
    const double scale = (track[1].first - track[0].first) / 30.0;
    const std::vector<std::vector<Pixel>> path = Polylines(doc, "<polyline class=\"sensor-path\"");
    ASSERT_EQ(path.size(), 1u);
    ASSERT_EQ(path[0].size(), 3u);
    EXPECT_NEAR(path[0][2].first - path[0][0].first, 5 * scale, 0.02);
    EXPECT_NEAR(path[0][2].second - path[0][0].second, -5 * scale, 0.02);  // y up
    const std::vector<std::vector<Pixel>> triangles = Polylines(doc, "<polygon class=\"heading\"");
    ASSERT_EQ(triangles.size(), 1u);
    ASSERT_EQ(triangles[0].size(), 3u);
    const auto [centre, tip] = CentreAndTip(triangles[0]);
    EXPECT_NEAR(centre.first, path[0][2].first, 0.02);
    EXPECT_NEAR(centre.second, path[0][2].second, 0.02);
    EXPECT_NEAR(tip.first, std::cos(heading), 1e-3);
    EXPECT_NEAR(tip.second, -std::sin(heading), 1e-3);  // screen y is down
    // A start mark where the sensor began; the legend names it.
    const std::vector<std::string> start =
        Elements(testing_util::Group(doc, "<g class=\"sensors\""), "<circle class=\"start\"");
    ASSERT_EQ(start.size(), 1u);
    EXPECT_NEAR(Number(Attribute(start[0], "cx")), path[0][0].first, 0.011);
    EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("track 1", "sensor"));
  }
}

TEST(XyPlotSvgTest, AFixedSensorHasNoPathAndOneWithoutHeadingIsADot) {
  XyPlot plot;
  SensorTrace fixed;
  fixed.label = "a";
  fixed.points = {{40, 40}, {40, 40}};
  fixed.heading_rad = 1.0;
  SensorTrace unknown;
  unknown.label = "b";
  unknown.points = {{0, 0}};
  plot.sensors = {fixed, unknown};
  const std::string doc = Render(plot, {.width_px = 500, .height_px = 500});
  ExpectWellFormed(doc);
  EXPECT_EQ(Count(doc, "<polyline"), 0);
  EXPECT_EQ(Elements(doc, "<polygon class=\"heading\"").size(), 1u);
  const std::vector<std::string> dots = Elements(doc, "<circle class=\"sensor-position\"");
  ASSERT_EQ(dots.size(), 1u);
  // The view holds both: (0, 0) and (40, 40) inside the image.
  for (const std::string& e : dots) {
    EXPECT_GT(Number(Attribute(e, "cx")), 0);
    EXPECT_GT(Number(Attribute(e, "cy")), 0);
    EXPECT_LT(Number(Attribute(e, "cy")), 500);
  }
  // Two sensors: each named beside its mark.
  EXPECT_THAT(TextsOfGroup(doc, "sensors"), ElementsAre("a", "b"));
}

TEST(XyPlotSvgTest, RejectsBadTimesHeadingsAndTimeSteps) {
  const auto invalid = [](const char* text) { return StatusIs(absl::StatusCode::kInvalidArgument, text); };
  XyPlot plot;
  plot.series.push_back(Timed("track 3", 3));
  EXPECT_THAT(RenderXyPlotSvg(plot), IsOk());
  plot.series[0].times_s.pop_back();
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("series \"track 3\": 3 times for 4 points"));
  plot.series[0].times_s = {0, 2, 1, 3};
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("series \"track 3\" point 2: time earlier"));
  plot.series[0].times_s = {0, 1, std::numeric_limits<double>::quiet_NaN(), 3};
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("series \"track 3\" point 2: non-finite time"));
  plot.series[0].times_s.clear();
  SensorTrace sensor;
  sensor.label = "sensor";
  sensor.points = {{0, 0}};
  sensor.heading_rad = std::numeric_limits<double>::infinity();
  plot.sensors.push_back(sensor);
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("sensor \"sensor\": infinite heading"));
  plot.sensors[0].heading_rad = 0;
  plot.sensors[0].points[0].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("sensor \"sensor\" point 0: non-finite coordinate"));
  plot.sensors.clear();
  plot.time_step_s = -1;
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("time_step_s = -1"));
  plot.time_step_s = std::numeric_limits<double>::infinity();
  EXPECT_THAT(RenderXyPlotSvg(plot), invalid("time_step_s"));
  // A step absurdly small for the span draws no ticks rather than millions.
  plot.time_step_s = 1e-9;
  plot.series[0] = Timed("track 3", 3);
  absl::StatusOr<std::string> svg = RenderXyPlotSvg(plot);
  ASSERT_THAT(svg, IsOk());
  EXPECT_LT(svg->size(), 20000u);
}

// CIELAB (D65) of an sRGB "#rrggbb", by the sRGB (IEC 61966-2-1) and CIE 1976
// formulas.
Eigen::Vector3d Lab(const std::string& hex) {
  Eigen::Vector3d rgb;
  for (int i = 0; i < 3; ++i) {
    const double c = std::stoi(hex.substr(1 + 2 * i, 2), nullptr, 16) / 255.0;
    rgb[i] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  }
  Eigen::Matrix3d to_xyz;
  to_xyz << 0.4124, 0.3576, 0.1805, 0.2126, 0.7152, 0.0722, 0.0193, 0.1192, 0.9505;
  Eigen::Vector3d xyz = to_xyz * rgb;
  xyz = xyz.cwiseQuotient(Eigen::Vector3d(0.95047, 1.0, 1.08883));
  auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; };
  return {116.0 * f(xyz.y()) - 16.0, 500.0 * (f(xyz.x()) - f(xyz.y())), 200.0 * (f(xyz.y()) - f(xyz.z()))};
}

double DeltaE76(const std::string& a, const std::string& b) { return (Lab(a) - Lab(b)).norm(); }

TEST(XyPlotSvgTest, TruthColoursAreApartFromEachOtherTracksAndGrey) {
  // The helper against published values: sRGB red is L* 53.24, a* 80.09, b* 67.20.
  EXPECT_NEAR((Lab("#ff0000") - Eigen::Vector3d(53.24, 80.09, 67.20)).norm(), 0.05, 0.05);
  EXPECT_NEAR(DeltaE76("#000000", "#ffffff"), 100.0, 0.01);
  std::vector<std::string> others = {"#7f7f7f", "#000000"};  // short-lived tracks, sensors
  for (int64_t i = 0; i < 18; ++i) others.push_back(PaletteColour(i));
  std::set<std::string> truth;
  for (int64_t i = 0; i < 6; ++i) {
    const std::string c = TruthColour(i);
    truth.insert(c);
    EXPECT_EQ(TruthColour(i + 6), c);
    EXPECT_EQ(TruthColour(i - 6), c);
    for (int64_t j = 0; j < i; ++j) EXPECT_GE(DeltaE76(c, TruthColour(j)), 24.0) << c << " " << TruthColour(j);
    for (const std::string& o : others) EXPECT_GE(DeltaE76(c, o), 24.0) << c << " " << o;
  }
  EXPECT_EQ(truth.size(), 6u);
}

// Everything at once, read by an XML parser (Python's) and rendered by
// librsvg (rsvg-convert, scripts/setup installs both): what a browser gets.
TEST(XyPlotSvgTest, AFullPlotParsesAsXmlAndRendersWithLibrsvg) {
  XyPlot plot;
  plot.title = "all <marks> & more";
  plot.series.push_back(Timed("truth 1", 30));
  plot.series.back().style = LineStyle::kDashed;
  plot.series.back().tick_labels = TickLabels::kRight;
  plot.series.push_back(Timed("track 1", 28, 1));
  plot.series.back().arrows = plot.series.back().start_mark = plot.series.back().end_mark = true;
  plot.series.back().end_label = "1";
  plot.series.push_back(Timed("short", 2, 4));
  plot.series.back().faded = plot.series.back().end_mark = true;
  for (LineStyle style : {LineStyle::kDotted, LineStyle::kDashDot}) {
    plot.series.push_back(Timed("styled", 10));
    plot.series.back().style = style;
  }
  SensorTrace sensor;
  sensor.label = "sensor";
  sensor.points = {{0, -5}, {5, -5}};
  sensor.times_s = {0, 30};
  sensor.heading_rad = 1;
  plot.sensors.push_back(sensor);
  plot.markers = {{2, 2}};
  plot.marker_label = "marker";
  plot.time_zero = "start";
  const std::string path = testing_util::WriteTempFile("plot.svg", Render(plot));
  EXPECT_EQ(std::system(absl::StrCat("/usr/bin/python3 -c 'import sys, xml.etree.ElementTree as E; "
                                     "E.parse(sys.argv[1])' ",
                                     path)
                            .c_str()),
            0);
  EXPECT_EQ(std::system(absl::StrCat("rsvg-convert -o ", path, ".png ", path).c_str()), 0);
  std::ifstream png(path + ".png", std::ios::binary);
  std::string magic(8, '\0');
  png.read(magic.data(), 8);
  EXPECT_EQ(magic, "\x89PNG\r\n\x1a\n");
}

}  // namespace
}  // namespace uavtrack::report
