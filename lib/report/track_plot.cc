#include "lib/report/track_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace uavtrack::report {
namespace {

// Short-lived tracks: grey, which no palette colour is (xy_plot_svg.cc).
constexpr char kShortLivedColour[] = "#7f7f7f";
constexpr int64_t kPaletteSize = 18;
// sin(0.1 degree): L's x axis closer than this to vertical has no heading.
constexpr double kMinHorizontal = 1.7453283658983088e-3;

double SecondsBetween(int64_t from_ns, int64_t to_ns) {
  // In double: the difference of two int64 times may not fit an int64.
  return (static_cast<double>(to_ns) - static_cast<double>(from_ns)) * 1e-9;
}

// The earliest time of everything drawn; 0 when nothing is.
int64_t TimeZero(absl::Span<const TargetTruth> truth,
                 const std::map<int64_t, std::vector<const TrackEstimate*>>& tracks,
                 absl::Span<const SensorPoses> sensors) {
  int64_t t0 = std::numeric_limits<int64_t>::max();
  for (const TargetTruth& row : truth) t0 = std::min(t0, row.t_ns);
  for (const auto& [id, rows] : tracks) {
    for (const TrackEstimate* row : rows) t0 = std::min(t0, row->t_ns);
  }
  for (const SensorPoses& s : sensors) {
    for (const StampedPose& p : s.poses) t0 = std::min(t0, p.t_ns);
  }
  return t0 == std::numeric_limits<int64_t>::max() ? 0 : t0;
}

void AddTruth(absl::Span<const TargetTruth> truth, int64_t t0, XyPlot& plot) {
  // std::map orders the ids; stable sorts keep the input order of rows at
  // equal times, so the result depends on nothing but the rows.
  std::map<int64_t, std::vector<const TargetTruth*>> by_id;
  for (const TargetTruth& row : truth) by_id[row.target_id].push_back(&row);
  int64_t rank = 0;
  for (auto& [id, rows] : by_id) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const TargetTruth* a, const TargetTruth* b) { return a->t_ns < b->t_ns; });
    XySeries series;
    series.label = absl::StrCat("truth ", id);
    series.style = LineStyle::kDashed;
    series.colour = TruthColour(rank++);
    series.tick_labels = TickLabels::kRight;
    series.start_mark = series.end_mark = true;
    series.end_label = absl::StrCat("T", id);
    for (const TargetTruth* row : rows) {
      series.points.emplace_back(row->position.x(), row->position.y());
      series.times_s.push_back(SecondsBetween(t0, row->t_ns));
    }
    plot.series.push_back(std::move(series));
  }
}

// Its last confirmed row's time minus its first's, in s; 0 for a track never confirmed.
double ConfirmedLifetime(const std::vector<const TrackEstimate*>& rows) {
  int64_t first = 0, last = 0;
  bool any = false;
  for (const TrackEstimate* row : rows) {
    if (row->status != TrackStatus::kConfirmed) continue;
    first = any ? std::min(first, row->t_ns) : row->t_ns;
    last = any ? std::max(last, row->t_ns) : row->t_ns;
    any = true;
  }
  return any ? SecondsBetween(first, last) : 0.0;
}

// One track's series, split where its rows are further apart than max_gap_s:
// the start mark on the first piece, the end mark on the last.
void AddTrack(int64_t id, const std::vector<const TrackEstimate*>& rows, const XySeries& style, int64_t t0,
              double max_gap_s, XyPlot& plot) {
  XySeries series = style;
  series.start_mark = true;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && SecondsBetween(rows[i - 1]->t_ns, rows[i]->t_ns) > max_gap_s) {
      plot.series.push_back(series);
      series.points.clear();
      series.times_s.clear();
      series.start_mark = false;
    }
    series.points.emplace_back(rows[i]->position.x(), rows[i]->position.y());
    series.times_s.push_back(SecondsBetween(t0, rows[i]->t_ns));
  }
  series.end_mark = true;
  series.end_label = absl::StrCat(id);
  plot.series.push_back(std::move(series));
}

std::string SecondsText(double s) { return absl::StrFormat("%g", s); }

void AddTracks(const std::map<int64_t, std::vector<const TrackEstimate*>>& by_id, int64_t t0,
               const TrackPlotOptions& options, XyPlot& plot) {
  std::map<int64_t, bool> short_lived;
  int64_t short_count = 0;
  for (const auto& [id, rows] : by_id) {
    const bool is_short = ConfirmedLifetime(rows) < options.short_lived_s;
    short_lived[id] = is_short;
    if (is_short) ++short_count;
  }
  const std::string short_label = absl::StrCat("short-lived, < ", SecondsText(options.short_lived_s),
                                               " s: ", short_count, short_count == 1 ? " track" : " tracks");
  // The k-th long-lived track (by id, i.e. by creation) gets style k:
  // distinct for the first 18 of a plot whatever their ids.
  int64_t rank = 0;
  for (const auto& [id, rows] : by_id) {
    XySeries style;
    if (short_lived[id]) {
      style.label = short_label;
      style.colour = kShortLivedColour;
      style.faded = true;
      style.tick_labels = TickLabels::kNone;
    } else {
      style.label = absl::StrCat("track ", id);
      style.colour = PaletteColour(rank);
      style.style = TrackLineStyle(rank++);
      style.arrows = true;
    }
    AddTrack(id, rows, style, t0, options.max_gap_s, plot);
  }
}

void AddSensors(absl::Span<const SensorPoses> sensors, int64_t t0, XyPlot& plot) {
  for (const SensorPoses& sensor : sensors) {
    if (sensor.poses.empty()) continue;
    std::vector<const StampedPose*> poses;
    for (const StampedPose& p : sensor.poses) poses.push_back(&p);
    std::stable_sort(poses.begin(), poses.end(),
                     [](const StampedPose* a, const StampedPose* b) { return a->t_ns < b->t_ns; });
    SensorTrace trace;
    trace.label = sensor.name.empty() ? "sensor" : absl::StrCat("sensor ", sensor.name);
    for (const StampedPose* p : poses) {
      trace.points.emplace_back(p->pose.position.x(), p->pose.position.y());
      trace.times_s.push_back(SecondsBetween(t0, p->t_ns));
    }
    const std::optional<double> heading = HeadingInG(poses.back()->pose.orientation);
    trace.heading_rad = heading.value_or(std::numeric_limits<double>::quiet_NaN());
    plot.sensors.push_back(std::move(trace));
  }
}

}  // namespace

std::optional<double> HeadingInG(const Eigen::Quaterniond& orientation) {
  const double norm = orientation.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return std::nullopt;
  const Eigen::Vector3d x_axis = orientation.normalized() * Eigen::Vector3d::UnitX();
  if (std::hypot(x_axis.x(), x_axis.y()) < kMinHorizontal) return std::nullopt;
  return std::atan2(x_axis.y(), x_axis.x());
}

LineStyle TrackLineStyle(int64_t rank) {
  switch (rank < 0 ? 0 : rank / kPaletteSize) {
    case 1:
      return LineStyle::kDotted;
    case 2:
      return LineStyle::kDashDot;
    default:
      return LineStyle::kSolid;
  }
}

XyPlot MakeTrackPlot(std::string title, absl::Span<const TargetTruth> truth, absl::Span<const TrackEstimate> tracks,
                     absl::Span<const SensorPoses> sensors, const TrackPlotOptions& options) {
  XyPlot plot;
  plot.title = std::move(title);
  plot.time_step_s = options.time_step_s;
  std::map<int64_t, std::vector<const TrackEstimate*>> tracks_by_id;
  for (const TrackEstimate& row : tracks) {
    const bool drawn = row.status == TrackStatus::kConfirmed ||
                       (row.status == TrackStatus::kTentative && options.include_tentative) ||
                       (row.status == TrackStatus::kDormant && options.include_dormant);
    if (drawn) tracks_by_id[row.track_id].push_back(&row);
  }
  for (auto& [id, rows] : tracks_by_id) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const TrackEstimate* a, const TrackEstimate* b) { return a->t_ns < b->t_ns; });
  }
  plot.time_zero_ns = TimeZero(truth, tracks_by_id, sensors);
  AddTruth(truth, plot.time_zero_ns, plot);
  AddTracks(tracks_by_id, plot.time_zero_ns, options, plot);
  AddSensors(sensors, plot.time_zero_ns, plot);
  return plot;
}

XyPlot MakeTrackPlot(std::string title, absl::Span<const TargetTruth> truth, absl::Span<const TrackEstimate> tracks,
                     const TrackPlotOptions& options) {
  return MakeTrackPlot(std::move(title), truth, tracks, {}, options);
}

}  // namespace uavtrack::report
