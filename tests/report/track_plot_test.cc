// MakeTrackPlot's series and sensors, and what they render to, read back as
// text (tests/testing/svg_reading.h).
#include "lib/report/track_plot.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/report/xy_plot_svg.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/svg_reading.h"

namespace uavtrack::report {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_util::Attribute;
using testing_util::Count;
using testing_util::Elements;
using testing_util::ExpectWellFormed;
using testing_util::IsOk;
using testing_util::Number;
using testing_util::Pixel;
using testing_util::Polylines;
using testing_util::TextsOfGroup;

// Plots where every track lives long enough to keep its colour.
constexpr TrackPlotOptions kNoneShortLived = {.short_lived_s = 0.0};

std::string RenderPlot(const XyPlot& plot) {
  absl::StatusOr<std::string> svg = RenderXyPlotSvg(plot);
  EXPECT_THAT(svg, IsOk());
  return svg.ok() ? *svg : std::string();
}

TargetTruth Truth(double t_s, int64_t id, double x, double y, bool visible = true) {
  TargetTruth r;
  r.t_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  r.target_id = id;
  r.position = Eigen::Vector3d(x, y, 5);
  r.visible = visible;
  return r;
}

TrackEstimate Track(double t_s, int64_t id, double x, double y, TrackStatus status = TrackStatus::kConfirmed) {
  TrackEstimate r;
  r.t_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  r.track_id = id;
  r.position = Eigen::Vector3d(x, y, 5);
  r.status = status;
  return r;
}

// A track of `id` from t0 for `duration_s`, a row every 0.1 s, 1 m/s along x.
std::vector<TrackEstimate> Lived(int64_t id, double t0, double duration_s, double y = 0) {
  std::vector<TrackEstimate> rows;
  for (int i = 0; i * 0.1 <= duration_s + 1e-9; ++i) rows.push_back(Track(t0 + i * 0.1, id, i * 0.1, y));
  return rows;
}

std::vector<double> Xs(const std::vector<Eigen::Vector2d>& points) {
  std::vector<double> out;
  for (const Eigen::Vector2d& p : points) out.push_back(p.x());
  return out;
}
std::vector<double> Xs(const XySeries& s) { return Xs(s.points); }

StampedPose PoseAt(double t_s, double x, double y, double yaw_rad, double pitch_rad = 0) {
  StampedPose p;
  p.t_ns = static_cast<int64_t>(std::llround(t_s * 1e9));
  p.pose.position = Eigen::Vector3d(x, y, 10);
  p.pose.orientation =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY());
  return p;
}

// `labels` are some of `all` (at least `at_least` of them), in its order.
void ExpectInOrderAmong(const std::vector<std::string>& labels, const std::vector<std::string>& all, size_t at_least) {
  EXPECT_GE(labels.size(), at_least) << ::testing::PrintToString(labels);
  size_t next = 0;
  for (const std::string& label : labels) {
    while (next < all.size() && all[next] != label) ++next;
    EXPECT_LT(next, all.size()) << label << " out of order or unknown in " << ::testing::PrintToString(labels);
    ++next;
  }
}

TEST(TrackPlotTest, OneDashedTruthSeriesPerTargetWithAllItsRowsInTimeOrder) {
  const std::vector<TargetTruth> truth = {
      Truth(0.2, 2, 12, 0), Truth(0.1, 1, 1, 0),         Truth(0.0, 2, 10, 0),
      Truth(0.0, 1, 0, 0),  Truth(0.1, 2, 11, 0, false), Truth(5.0, 1, 2, 3, false),
  };
  const XyPlot plot = MakeTrackPlot("s", truth, {});
  EXPECT_EQ(plot.title, "s");
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_EQ(plot.series[0].label, "truth 1");
  EXPECT_EQ(plot.series[0].style, LineStyle::kDashed);
  EXPECT_EQ(plot.series[0].colour, TruthColour(0));
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2));  // not split at the 4.9 s gap
  EXPECT_THAT(plot.series[0].times_s, ElementsAre(0, DoubleNear(0.1, 1e-12), 5));
  EXPECT_EQ(plot.series[0].points[2], Eigen::Vector2d(2, 3));
  EXPECT_TRUE(plot.series[0].start_mark);
  EXPECT_TRUE(plot.series[0].end_mark);
  EXPECT_EQ(plot.series[0].end_label, "T1");
  EXPECT_EQ(plot.series[0].tick_labels, TickLabels::kRight);
  EXPECT_FALSE(plot.series[0].faded);
  EXPECT_EQ(plot.series[1].label, "truth 2");
  EXPECT_EQ(plot.series[1].colour, TruthColour(1));
  EXPECT_THAT(Xs(plot.series[1]), ElementsAre(10, 11, 12));  // the invisible row too
}

TEST(TrackPlotTest, TruthColoursDifferFromEachOtherAndFromEveryTrackColour) {
  // Ids as a long run gives them: 3, 13, 23, ... would share one colour if
  // colours came from the id modulo the palette.
  std::vector<TrackEstimate> tracks;
  for (int64_t k = 0; k < 18; ++k) tracks.push_back(Track(0.1 * k, 3 + 10 * k, static_cast<double>(k), 0));
  std::vector<TargetTruth> truth;
  for (const int64_t id : {1, 2, 13}) {
    for (double t : {0.0, 1.0}) truth.push_back(Truth(t, id, static_cast<double>(id), t));
  }
  const XyPlot plot = MakeTrackPlot("", truth, tracks, kNoneShortLived);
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
  // In the SVG: the dashed lines' colours are the truth's, pairwise distinct.
  const std::string doc = RenderPlot(plot);
  std::set<std::string> dashed;
  for (const std::string& e : Elements(doc, "<polyline")) {
    if (Attribute(e, "stroke-dasharray") == "6 4") dashed.insert(Attribute(e, "stroke"));
  }
  EXPECT_EQ(dashed, truth_colours);
}

TEST(TrackPlotTest, TracksBeyondThePaletteChangeTheirLineStyle) {
  std::vector<TrackEstimate> tracks;
  for (int64_t id = 1; id <= 60; ++id) {
    for (TrackEstimate& row : Lived(id, 0, 3, static_cast<double>(id))) tracks.push_back(row);
  }
  const XyPlot plot = MakeTrackPlot("", {}, tracks);
  ASSERT_EQ(plot.series.size(), 60u);
  std::set<std::pair<std::string, LineStyle>> looks;
  for (size_t k = 0; k < 54; ++k) looks.insert({plot.series[k].colour, plot.series[k].style});
  EXPECT_EQ(looks.size(), 54u);  // the first 54 tracks all look different
  EXPECT_EQ(plot.series[0].style, LineStyle::kSolid);
  EXPECT_EQ(plot.series[18].style, LineStyle::kDotted);
  EXPECT_EQ(plot.series[18].colour, plot.series[0].colour);
  EXPECT_EQ(plot.series[36].style, LineStyle::kDashDot);
  EXPECT_EQ(plot.series[54].style, LineStyle::kSolid);  // then solid again, each with its id at its end
  EXPECT_EQ(plot.series[54].end_label, "55");
  for (int64_t k = 0; k < 60; ++k) EXPECT_EQ(TrackLineStyle(k), plot.series[static_cast<size_t>(k)].style);
}

TEST(TrackPlotTest, KeepsConfirmedRowsAndOthersOnlyWhenAsked) {
  const std::vector<TrackEstimate> tracks = {
      Track(0.0, 1, 0, 0, TrackStatus::kTentative), Track(0.1, 1, 1, 0, TrackStatus::kConfirmed),
      Track(0.2, 1, 2, 0, TrackStatus::kConfirmed), Track(0.3, 1, 3, 0, TrackStatus::kDormant),
      Track(0.0, 4, 9, 9, TrackStatus::kTentative),  // never confirmed
  };
  XyPlot plot = MakeTrackPlot("", {}, tracks, kNoneShortLived);
  ASSERT_EQ(plot.series.size(), 1u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(1, 2));

  plot = MakeTrackPlot("", {}, tracks, {.include_tentative = true, .short_lived_s = 0});
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2));
  EXPECT_EQ(plot.series[1].label, "track 4");

  plot = MakeTrackPlot("", {}, tracks, {.include_dormant = true, .short_lived_s = 0});
  ASSERT_EQ(plot.series.size(), 1u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(1, 2, 3));

  plot = MakeTrackPlot("", {}, tracks, {.include_tentative = true, .include_dormant = true, .short_lived_s = 0});
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_THAT(Xs(plot.series[0]), ElementsAre(0, 1, 2, 3));
}

TEST(TrackPlotTest, SplitsATrackWhereItsRowsAreFurtherApartThanMaxGapMarkingItsEndsOnce) {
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
  EXPECT_THAT(plot.series[1].times_s, ElementsAre(DoubleNear(1.2, 1e-12), DoubleNear(1.3, 1e-12)));
  for (const XySeries& s : plot.series) {
    EXPECT_EQ(s.label, "track 7");
    EXPECT_EQ(s.colour, PaletteColour(0));  // the plot's first track
    EXPECT_EQ(s.style, LineStyle::kSolid);
    EXPECT_FALSE(s.faded);  // confirmed for 5 s
    EXPECT_TRUE(s.arrows);
  }
  EXPECT_TRUE(plot.series[0].start_mark);
  EXPECT_FALSE(plot.series[0].end_mark);
  EXPECT_FALSE(plot.series[1].start_mark);
  EXPECT_FALSE(plot.series[1].end_mark);
  EXPECT_TRUE(plot.series[2].end_mark);
  EXPECT_EQ(plot.series[2].end_label, "7");
  plot = MakeTrackPlot("", {}, tracks, {.max_gap_s = 10});
  ASSERT_EQ(plot.series.size(), 1u);
  EXPECT_EQ(plot.series[0].points.size(), 6u);

  // Rows dropped by the status filter open a gap too.
  const std::vector<TrackEstimate> dormant_between = {Track(0.0, 2, 0, 0), Track(0.1, 2, 1, 0, TrackStatus::kDormant),
                                                      Track(0.5, 2, 1, 0, TrackStatus::kDormant),
                                                      Track(0.8, 2, 1, 0, TrackStatus::kDormant), Track(0.9, 2, 2, 0)};
  EXPECT_EQ(MakeTrackPlot("", {}, dormant_between).series.size(), 2u);
  EXPECT_EQ(MakeTrackPlot("", {}, dormant_between, {.include_dormant = true}).series.size(), 1u);
}

TEST(TrackPlotTest, GroupsIdsAndOrdersTruthThenTracksByIdThenTime) {
  const std::vector<TrackEstimate> tracks = {
      Track(2.0, 5, 52, 0), Track(0.1, 3, 31, 0), Track(0.0, 5, 50, 0),
      Track(0.0, 3, 30, 0), Track(0.1, 5, 51, 0), Track(2.3, 5, 53, 0),
  };
  const std::vector<TargetTruth> truth = {Truth(0.0, 9, 90, 0), Truth(0.0, 0, 0, 0)};
  const XyPlot plot = MakeTrackPlot("", truth, tracks, kNoneShortLived);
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
  EXPECT_TRUE(plot.sensors.empty());
}

TEST(TrackPlotTest, ShortLivedTracksAreFadedGreyUnderOneLegendEntry) {
  std::vector<TrackEstimate> tracks = Lived(1, 0, 5);                    // 5 s: real
  for (const TrackEstimate& r : Lived(2, 1, 1, 3)) tracks.push_back(r);  // 1 s
  // Tentative for 10 s, then confirmed for 1.9 s: the confirmed part counts.
  for (int i = 0; i <= 100; ++i) tracks.push_back(Track(i * 0.1, 3, 0, 6, TrackStatus::kTentative));
  for (const TrackEstimate& r : Lived(3, 10.1, 1.9, 6)) tracks.push_back(r);
  const XyPlot plot = MakeTrackPlot("", {}, tracks, {.include_tentative = true});
  ASSERT_EQ(plot.series.size(), 3u);
  EXPECT_FALSE(plot.series[0].faded);
  EXPECT_EQ(plot.series[0].label, "track 1");
  EXPECT_EQ(plot.series[0].colour, PaletteColour(0));
  for (size_t i : {1, 2}) {
    EXPECT_TRUE(plot.series[i].faded) << i;
    EXPECT_EQ(plot.series[i].label, "short-lived, < 2 s: 2 tracks");
    EXPECT_EQ(plot.series[i].colour, "#7f7f7f");
    EXPECT_FALSE(plot.series[i].arrows);
    EXPECT_TRUE(plot.series[i].end_mark);
  }
  EXPECT_EQ(plot.series[2].end_label, "3");
  const std::string doc = RenderPlot(plot);
  ExpectWellFormed(doc);
  const std::vector<std::string> lines = Elements(doc, "<polyline");
  ASSERT_EQ(lines.size(), 3u);
  // Faded ones first (beneath), then track 1 in full.
  EXPECT_EQ(Attribute(lines[0], "class"), "faded");
  EXPECT_EQ(Attribute(lines[1], "class"), "faded");
  EXPECT_LT(Number(Attribute(lines[0], "opacity")), 0.5);
  EXPECT_EQ(Attribute(lines[2], "class"), "");
  EXPECT_EQ(Attribute(lines[2], "opacity"), "");
  EXPECT_EQ(Attribute(lines[2], "stroke"), PaletteColour(0));
  const std::vector<std::string> legend = TextsOfGroup(doc, "legend");
  ASSERT_GE(legend.size(), 2u);
  EXPECT_EQ(legend[0], "track 1");
  EXPECT_EQ(legend[1], "short-lived, &lt; 2 s: 2 tracks");  // as XML writes "<"

  // The threshold is an option; 0 fades nothing and 1.5 s keeps track 3.
  EXPECT_EQ(Count(RenderPlot(MakeTrackPlot("", {}, tracks, {.include_tentative = true, .short_lived_s = 0})),
                  "class=\"faded\""),
            0);
  const XyPlot one = MakeTrackPlot("", {}, tracks, {.include_tentative = true, .short_lived_s = 1.5});
  EXPECT_TRUE(one.series[1].faded);
  EXPECT_EQ(one.series[1].label, "short-lived, < 1.5 s: 1 track");
  EXPECT_FALSE(one.series[2].faded);
  EXPECT_EQ(one.series[2].colour, PaletteColour(1));  // the second long-lived track
}

TEST(TrackPlotTest, TimesCountFromTheEarliestRowOrPose) {
  const int64_t base = 1'700'000'000'000'000'000;  // UNIX time, as a station gets it
  TrackEstimate row = Track(0, 1, 0, 0);
  row.t_ns = base + 3'000'000'000;
  TargetTruth truth = Truth(0, 1, 0, 0);
  truth.t_ns = base + 2'000'000'000;
  SensorPoses sensor{"a", {PoseAt(0, 0, 0, 0)}};
  sensor.poses[0].t_ns = base + 500'000'000;
  const XyPlot plot = MakeTrackPlot("", {truth}, {row}, {sensor}, kNoneShortLived);
  EXPECT_EQ(plot.time_zero_ns, base + 500'000'000);
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_THAT(plot.series[0].times_s, ElementsAre(DoubleNear(1.5, 1e-6)));
  EXPECT_THAT(plot.series[1].times_s, ElementsAre(DoubleNear(2.5, 1e-6)));
  ASSERT_EQ(plot.sensors.size(), 1u);
  EXPECT_THAT(plot.sensors[0].times_s, ElementsAre(0));
  EXPECT_EQ(MakeTrackPlot("", {}, {}).time_zero_ns, 0);
}

TEST(TrackPlotTest, HeadingIsTheSensorsXAxisProjectedOntoTheGroundPlane) {
  for (const double yaw : {0.0, 0.5, M_PI / 2, 2.5, -2.0}) {
    for (const double pitch : {0.0, 0.7, -1.2, 2.0}) {
      SCOPED_TRACE(testing::Message() << "yaw " << yaw << " pitch " << pitch);
      const Eigen::Quaterniond q = PoseAt(0, 0, 0, yaw, pitch).pose.orientation;
      // Pitched beyond 90 degrees the x axis points backwards: yaw + pi.
      const double expected = pitch > M_PI / 2 ? std::remainder(yaw + M_PI, 2 * M_PI) : yaw;
      ASSERT_TRUE(HeadingInG(q).has_value());
      EXPECT_NEAR(std::remainder(*HeadingInG(q) - expected, 2 * M_PI), 0.0, 1e-9);
      // Not normalised: the same heading.
      EXPECT_NEAR(std::remainder(*HeadingInG(Eigen::Quaterniond(q.coeffs() * 3.0)) - expected, 2 * M_PI), 0.0, 1e-9);
    }
  }
  // A roll leaves the x axis where it is.
  EXPECT_NEAR(*HeadingInG(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                             Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()))),
              0.3, 1e-12);
  // Looking straight down or up, or no rotation at all: no heading.
  EXPECT_FALSE(HeadingInG(PoseAt(0, 0, 0, 1.0, M_PI / 2).pose.orientation).has_value());
  EXPECT_FALSE(HeadingInG(PoseAt(0, 0, 0, 1.0, -M_PI / 2).pose.orientation).has_value());
  EXPECT_FALSE(HeadingInG(Eigen::Quaterniond(0, 0, 0, 0)).has_value());
}

TEST(TrackPlotTest, SensorsPathInTimeOrderWithTheLatestHeadingDrawnThere) {
  // Poses out of order; the latest (t = 3 s) at (20, 10) facing north-west.
  const SensorPoses sensor{
      "mid360", {PoseAt(2, 10, 0, 0), PoseAt(0, 0, 0, 0.2), PoseAt(3, 20, 10, 3 * M_PI / 4), PoseAt(1, 5, 0, 0.1)}};
  const SensorPoses looking_down{"", {PoseAt(0, -10, -10, 0, M_PI / 2)}};
  const std::vector<TrackEstimate> tracks = Lived(1, 0, 3);
  const XyPlot plot = MakeTrackPlot("", {}, tracks, {sensor, looking_down, SensorPoses{"empty", {}}});
  ASSERT_EQ(plot.sensors.size(), 2u);  // one without poses is left out
  EXPECT_EQ(plot.sensors[0].label, "sensor mid360");
  EXPECT_THAT(Xs(plot.sensors[0].points), ElementsAre(0, 5, 10, 20));
  EXPECT_THAT(plot.sensors[0].times_s, ElementsAre(0, 1, 2, 3));
  EXPECT_NEAR(plot.sensors[0].heading_rad, 3 * M_PI / 4, 1e-12);
  EXPECT_EQ(plot.sensors[1].label, "sensor");
  EXPECT_TRUE(std::isnan(plot.sensors[1].heading_rad));

  const std::string doc = RenderPlot(plot);
  ExpectWellFormed(doc);
  const std::vector<Pixel> track = Polylines(doc, "<polyline points").at(0);
  const double scale = (track.back().first - track.front().first) / 3.0;  // 3 m of track
  const std::vector<std::vector<Pixel>> path = Polylines(doc, "<polyline class=\"sensor-path\"");
  ASSERT_EQ(path.size(), 1u);
  ASSERT_EQ(path[0].size(), 4u);
  // The track starts at (0, 0), where the sensor did.
  EXPECT_NEAR(path[0][0].first, track.front().first, 0.011);
  // (The scale comes from a 3 m line rounded to 0.01 px: 0.1 px of slack.)
  EXPECT_NEAR(path[0][3].first - path[0][0].first, 20 * scale, 0.1);
  EXPECT_NEAR(path[0][0].second - path[0][3].second, 10 * scale, 0.1);
  const std::vector<std::vector<Pixel>> triangle = Polylines(doc, "<polygon class=\"heading\"");
  ASSERT_EQ(triangle.size(), 1u);
  const std::vector<Pixel>& t = triangle[0];
  const Pixel centre{(t[0].first + t[1].first + t[2].first) / 3, (t[0].second + t[1].second + t[2].second) / 3};
  EXPECT_NEAR(centre.first, path[0][3].first, 0.02);
  EXPECT_NEAR(centre.second, path[0][3].second, 0.02);
  // North-west on screen: left and up.
  EXPECT_NEAR(std::atan2(-(t[0].second - centre.second), t[0].first - centre.first), 3 * M_PI / 4, 1e-3);
  EXPECT_EQ(Elements(doc, "<circle class=\"sensor-position\"").size(), 1u);
  EXPECT_THAT(TextsOfGroup(doc, "sensors"), ElementsAre("sensor mid360", "sensor"));
  // The sensor's own time ticks: 3 s over at most 8 steps is 0.5 s; those
  // by its start and heading marks leave their labels out.
  const std::string ticks = testing_util::Group(doc, "<g class=\"time-ticks\" id=\"ticks-sensor-0\"");
  EXPECT_EQ(Count(testing_util::Group(ticks, "<path"), "M"), 7);
  ExpectInOrderAmong(testing_util::Texts(ticks), {"0.0 s", "0.5 s", "1.0 s", "1.5 s", "2.0 s", "2.5 s", "3.0 s"}, 2);
}

TEST(TrackPlotTest, RendersEveryMarkAndItsKeyInTheLegend) {
  std::vector<TargetTruth> truth;
  for (int i = 0; i <= 200; ++i) truth.push_back(Truth(0.1 * i, 1, 0.5 * i, 0));
  std::vector<TrackEstimate> tracks;
  for (int i = 5; i <= 200; ++i) tracks.push_back(Track(0.1 * i, 4, 0.5 * i, 0.3));
  for (const TrackEstimate& r : Lived(9, 3, 0.5, 8)) tracks.push_back(r);
  const XyPlot plot = MakeTrackPlot("scenario <1>", truth, tracks, {SensorPoses{"", {PoseAt(0, 50, -20, M_PI / 2)}}});
  const std::string doc = RenderPlot(plot);
  ExpectWellFormed(doc);
  EXPECT_THAT(doc, HasSubstr("scenario &lt;1&gt;"));
  EXPECT_EQ(Count(doc, "<polyline"), 3);
  // The truth line and its legend sample.
  EXPECT_EQ(Count(doc, "stroke-dasharray=\"6 4\""), 2);
  EXPECT_THAT(TextsOfGroup(doc, "legend"),
              ElementsAre("truth 1", "track 4", "short-lived, &lt; 2 s: 1 track", "sensor", "start", "end, with its id",
                          ::testing::MatchesRegex("direction, [0-9]+ m apart or more"), "tick every 5 s"));
  // Start and end marks: truth, track 4 and track 9.
  EXPECT_EQ(Elements(doc, "<circle class=\"start").size(), 3u);
  EXPECT_EQ(Elements(doc, "<rect class=\"end").size(), 3u);
  EXPECT_THAT(TextsOfGroup(doc, "ends"), ElementsAre("9", "T1", "4"));
  // Ticks every 5 s on the truth (0-20 s) and on track 4 (0.5-20 s); labels
  // that would hide an end mark or its id are left out.
  ExpectInOrderAmong(testing_util::Texts(testing_util::Group(doc, "<g class=\"time-ticks\" id=\"ticks-0\"")),
                     {"0 s", "5 s", "10 s", "15 s", "20 s"}, 3);
  ExpectInOrderAmong(testing_util::Texts(testing_util::Group(doc, "<g class=\"time-ticks\" id=\"ticks-1\"")),
                     {"5 s", "10 s", "15 s", "20 s"}, 3);
}

}  // namespace
}  // namespace uavtrack::report
