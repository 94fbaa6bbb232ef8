// The SVG is read back as text: element counts, attributes and the pixel
// coordinates of the polylines, so the tests check what a viewer would draw
// without an XML parser.
#include "lib/report/xy_plot_svg.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::report {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using testing_util::IsOk;
using testing_util::StatusIs;

using Pixel = std::pair<double, double>;

int Count(absl::string_view text, absl::string_view needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != absl::string_view::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Every element with `tag` ("<polyline"), from its "<" to the next ">".
std::vector<std::string> Elements(const std::string& doc, const std::string& tag) {
  std::vector<std::string> out;
  for (size_t at = doc.find(tag); at != std::string::npos; at = doc.find(tag, at + 1)) {
    out.push_back(doc.substr(at, doc.find('>', at) - at + 1));
  }
  return out;
}

std::string Attribute(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = element.find(key);
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size();
  return element.substr(begin, element.find('"', begin) - begin);
}

double Number(absl::string_view text) {
  double v = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(absl::SimpleAtod(text, &v)) << text;
  return v;
}

// The pixel points of every polyline, in document order.
std::vector<std::vector<Pixel>> Polylines(const std::string& doc) {
  std::vector<std::vector<Pixel>> out;
  for (const std::string& e : Elements(doc, "<polyline")) {
    std::vector<Pixel> points;
    for (absl::string_view pair : absl::StrSplit(Attribute(e, "points"), ' ')) {
      const std::vector<absl::string_view> xy = absl::StrSplit(pair, ',');
      EXPECT_EQ(xy.size(), 2u) << pair;
      if (xy.size() == 2) points.emplace_back(Number(xy[0]), Number(xy[1]));
    }
    out.push_back(points);
  }
  return out;
}

// The contents of the <text> elements of the group with this class.
std::vector<std::string> TextsOfGroup(const std::string& doc, const std::string& group_class) {
  const size_t begin = doc.find("<g class=\"" + group_class + "\"");
  if (begin == std::string::npos) return {};
  const size_t end = doc.find("</g>", begin);
  std::vector<std::string> out;
  for (size_t at = doc.find("<text", begin); at < end; at = doc.find("<text", at + 1)) {
    const size_t open_end = doc.find('>', at) + 1;
    out.push_back(doc.substr(open_end, doc.find("</text>", open_end) - open_end));
  }
  return out;
}

std::vector<double> TickValues(const std::string& doc, const std::string& axis) {
  std::vector<double> out;
  for (const std::string& t : TextsOfGroup(doc, axis + "-ticks")) out.push_back(Number(t));
  return out;
}

// Well-formed as far as counting can tell: the prolog, one root, and as many
// ends (closing tags or "/>") as starts.
void ExpectWellFormed(const std::string& doc) {
  ASSERT_EQ(doc.rfind("<?xml", 0), 0u);
  EXPECT_EQ(Count(doc, "<svg "), 1);
  EXPECT_EQ(Count(doc, "</svg>"), 1);
  EXPECT_EQ(doc.substr(doc.size() - 7), "</svg>\n");
  EXPECT_EQ(Count(doc, "<g "), Count(doc, "</g>"));
  EXPECT_EQ(Count(doc, "<text "), Count(doc, "</text>"));
  EXPECT_EQ(Count(doc, "<title>"), Count(doc, "</title>"));
  const int starts = Count(doc, "<") - Count(doc, "</") - Count(doc, "<?");
  EXPECT_EQ(starts, Count(doc, "/>") + Count(doc, "</"));
  EXPECT_EQ(Count(doc, "<"), Count(doc, ">"));  // no stray brackets in text
}

XySeries Series(std::string label, std::vector<Eigen::Vector2d> points,
                LineStyle style = LineStyle::kSolid, std::string colour = "#1f77b4") {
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
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
              std::abs(mantissa - 5) < 1e-6)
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

TEST(XyPlotSvgTest, PaletteCyclesAndIsStable) {
  std::set<std::string> distinct;
  for (int64_t i = 0; i < 18; ++i) {
    const std::string c = PaletteColour(i);
    ASSERT_EQ(c.size(), 7u);
    EXPECT_EQ(c[0], '#');
    EXPECT_NE(c, "#7f7f7f");  // no greys: they would read as truth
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

TargetTruth Truth(double t_s, int64_t id, double x, double y, bool visible = true) {
  TargetTruth r;
  r.t_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  r.target_id = id;
  r.position = Eigen::Vector3d(x, y, 5);
  r.visible = visible;
  return r;
}

TrackEstimate Track(double t_s, int64_t id, double x, double y,
                    TrackStatus status = TrackStatus::kConfirmed) {
  TrackEstimate r;
  r.t_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  r.track_id = id;
  r.position = Eigen::Vector3d(x, y, 5);
  r.status = status;
  return r;
}

std::vector<double> Xs(const XySeries& s) {
  std::vector<double> out;
  for (const Eigen::Vector2d& p : s.points) out.push_back(p.x());
  return out;
}

TEST(TrackPlotTest, OneDashedTruthSeriesPerTargetWithAllItsRowsInTimeOrder) {
  const std::vector<TargetTruth> truth = {
      Truth(0.2, 2, 12, 0), Truth(0.1, 1, 1, 0),  Truth(0.0, 2, 10, 0),
      Truth(0.0, 1, 0, 0),  Truth(0.1, 2, 11, 0, false), Truth(5.0, 1, 2, 3, false),
  };
  const XyPlot plot = MakeTrackPlot("s", truth, {});
  EXPECT_EQ(plot.title, "s");
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_EQ(plot.series[0].label, "truth 1");
  EXPECT_EQ(plot.series[0].style, LineStyle::kDashed);
  EXPECT_EQ(plot.series[0].colour, "#000000");
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2));  // not split at the 4.9 s gap
  EXPECT_EQ(plot.series[0].points[2], Eigen::Vector2d(2, 3));
  EXPECT_EQ(plot.series[1].label, "truth 2");
  EXPECT_EQ(plot.series[1].colour, "#555555");
  EXPECT_THAT(Xs(plot.series[1]), ElementsAre(10, 11, 12));  // the invisible row too
}

TEST(TrackPlotTest, EveryTrackOfAPlotHasItsOwnColourAndTruthNoneOfThem) {
  // Ids as a long run gives them: 3, 13, 23, ... would share one colour if
  // colours came from the id modulo the palette.
  std::vector<TrackEstimate> tracks;
  for (int64_t k = 0; k < 18; ++k) tracks.push_back(Track(0.1 * k, 3 + 10 * k, static_cast<double>(k), 0));
  const std::vector<TargetTruth> truth = {Truth(0, 1, 0, 0), Truth(0, 2, 5, 0), Truth(0, 13, 9, 0)};
  const XyPlot plot = MakeTrackPlot("", truth, tracks);
  ASSERT_EQ(plot.series.size(), 21u);
  std::set<std::string> truth_colours, track_colours;
  for (const XySeries& s : plot.series) {
    (s.style == LineStyle::kDashed ? truth_colours : track_colours).insert(s.colour);
  }
  EXPECT_EQ(track_colours.size(), 18u);
  EXPECT_EQ(truth_colours.size(), 3u);
  for (const std::string& c : truth_colours) EXPECT_EQ(track_colours.count(c), 0u) << c;
  // The k-th track by id gets colour k, whatever its id.
  EXPECT_EQ(plot.series[3].label, "track 3");
  EXPECT_EQ(plot.series[3].colour, PaletteColour(0));
  EXPECT_EQ(plot.series[4].label, "track 13");
  EXPECT_EQ(plot.series[4].colour, PaletteColour(1));
}

TEST(TrackPlotTest, KeepsConfirmedRowsAndOthersOnlyWhenAsked) {
  const std::vector<TrackEstimate> tracks = {
      Track(0.0, 1, 0, 0, TrackStatus::kTentative), Track(0.1, 1, 1, 0, TrackStatus::kConfirmed),
      Track(0.2, 1, 2, 0, TrackStatus::kConfirmed), Track(0.3, 1, 3, 0, TrackStatus::kDormant),
      Track(0.0, 4, 9, 9, TrackStatus::kTentative),  // never confirmed
  };
  XyPlot plot = MakeTrackPlot("", {}, tracks);
  ASSERT_EQ(plot.series.size(), 1u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(1, 2));

  plot = MakeTrackPlot("", {}, tracks, {.include_tentative = true});
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2));
  EXPECT_EQ(plot.series[1].label, "track 4");

  plot = MakeTrackPlot("", {}, tracks, {.include_dormant = true});
  ASSERT_EQ(plot.series.size(), 1u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(1, 2, 3));

  plot = MakeTrackPlot("", {}, tracks, {.include_tentative = true, .include_dormant = true});
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2, 3));
}

TEST(TrackPlotTest, SplitsATrackWhereItsRowsAreFurtherApartThanMaxGap) {
  const std::vector<TrackEstimate> tracks = {
      Track(0.0, 7, 0, 0), Track(0.1, 7, 1, 0), Track(0.6, 7, 2, 0),  // 0.5 s: not more than the gap
      Track(1.2, 7, 3, 0), Track(1.3, 7, 4, 0),                       // 0.6 s: split
      Track(5.0, 7, 5, 0),                                            // alone after the gap
  };
  XyPlot plot = MakeTrackPlot("", {}, tracks, {.max_gap_s = 0.5});
  ASSERT_EQ(plot.series.size(), 3u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2));
  EXPECT_THAT(Xs(plot.series[1]), ElementsAre(3, 4));
  EXPECT_THAT(Xs(plot.series[2]), ElementsAre(5));
  for (const XySeries& s : plot.series) {
    EXPECT_EQ(s.label, "track 7");
    EXPECT_EQ(s.colour, PaletteColour(0));  // the plot's first track
    EXPECT_EQ(s.style, LineStyle::kSolid);
  }
  plot = MakeTrackPlot("", {}, tracks, {.max_gap_s = 10});
  ASSERT_EQ(plot.series.size(), 1u);
  EXPECT_EQ(plot.series[0].points.size(), 6u);

  // Rows dropped by the status filter open a gap too.
  const std::vector<TrackEstimate> dormant_between = {
      Track(0.0, 2, 0, 0), Track(0.1, 2, 1, 0, TrackStatus::kDormant),
      Track(0.5, 2, 1, 0, TrackStatus::kDormant), Track(0.8, 2, 1, 0, TrackStatus::kDormant),
      Track(0.9, 2, 2, 0)};
  EXPECT_EQ(MakeTrackPlot("", {}, dormant_between).series.size(), 2u);
  EXPECT_EQ(MakeTrackPlot("", {}, dormant_between, {.include_dormant = true}).series.size(), 1u);
}

TEST(TrackPlotTest, GroupsIdsAndOrdersTruthThenTracksByIdThenTime) {
  const std::vector<TrackEstimate> tracks = {
      Track(2.0, 5, 52, 0), Track(0.1, 3, 31, 0), Track(0.0, 5, 50, 0), Track(0.0, 3, 30, 0),
      Track(0.1, 5, 51, 0), Track(2.3, 5, 53, 0),
  };
  const std::vector<TargetTruth> truth = {Truth(0.0, 9, 90, 0), Truth(0.0, 0, 0, 0)};
  const XyPlot plot = MakeTrackPlot("", truth, tracks);
  std::vector<std::string> labels;
  for (const XySeries& s : plot.series) labels.push_back(s.label);
  EXPECT_THAT(labels, ElementsAre("truth 0", "truth 9", "track 3", "track 5", "track 5"));
  EXPECT_THAT(Xs(plot.series[2]), ElementsAre(30, 31));
  EXPECT_THAT(Xs(plot.series[3]), ElementsAre(50, 51));
  EXPECT_THAT(Xs(plot.series[4]), ElementsAre(52, 53));
  EXPECT_EQ(plot.series[2].colour, PaletteColour(0));
  EXPECT_EQ(plot.series[3].colour, PaletteColour(1));
  EXPECT_EQ(plot.series[4].colour, PaletteColour(1));  // track 5 after its gap
  EXPECT_TRUE(plot.markers.empty());
}

TEST(TrackPlotTest, RendersWithOneLegendEntryPerTrack) {
  const std::vector<TargetTruth> truth = {Truth(0, 1, 0, 0), Truth(1, 1, 10, 0), Truth(2, 1, 20, 5)};
  const std::vector<TrackEstimate> tracks = {Track(0, 4, 0.5, 0), Track(0.1, 4, 1, 0), Track(1.5, 4, 15, 2),
                                             Track(1.6, 4, 16, 2.5)};
  const XyPlot plot = MakeTrackPlot("scenario <1>", truth, tracks);
  ASSERT_EQ(plot.series.size(), 3u);
  const std::string doc = Render(plot);
  ExpectWellFormed(doc);
  EXPECT_EQ(Count(doc, "<polyline"), 3);
  EXPECT_EQ(Count(doc, "stroke-dasharray"), 2);  // the truth line and its legend sample
  EXPECT_THAT(TextsOfGroup(doc, "legend"), ElementsAre("truth 1", "track 4"));
  EXPECT_THAT(doc, HasSubstr("scenario &lt;1&gt;"));
}

}  // namespace
}  // namespace uavtrack::report
