#include "client/station/svg_output.h"

#include <map>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/mcap_recording.h"
#include "lib/core/trajectory.h"
#include "lib/io/durable_file.h"
#include "lib/report/xy_plot_svg.h"

namespace uavtrack::client {
namespace {

// From 2001-09-09 on, a time in ns is taken for UNIX time: a sensor clock
// counting from its power-on stays far below (31 years).
constexpr int64_t kEarliestUnixNs = 1'000'000'000'000'000'000;

// What time 0 of the map is, for its legend.
std::string TimeZeroText(int64_t t_ns) {
  if (t_ns < kEarliestUnixNs) return absl::StrCat("t_ns ", t_ns);
  return absl::FormatTime("%Y-%m-%d %H:%M:%E1S UTC", absl::FromUnixNanos(t_ns), absl::UTCTimeZone());
}

class SvgOutput : public FrameSink {
 public:
  SvgOutput(std::string path, SvgOutputOptions options) : path_(std::move(path)), options_(std::move(options)) {}

  absl::Status Received(const std::string& session, const v1::TrackFrame& frame) override {
    if (!frame.has_sensor_pose()) return absl::OkStatus();
    std::vector<StampedPose>& poses = poses_[{session, frame.sensor_id()}];
    if (!poses.empty() && frame.t_ns() <= poses.back().t_ns) return absl::OkStatus();
    // The wire's quaternion (w, x, y, z) as sent; the map normalises it for the heading.
    poses.push_back({frame.t_ns(), PerceptionFrameOf(frame).sensor_pose});
    changed_ = true;
    return absl::OkStatus();
  }
  absl::Status Took(const std::string&, const v1::TrackFrame&, const TrackBoard&) override {
    changed_ = true;
    return absl::OkStatus();
  }
  absl::Status Tick(const TrackBoard& board, absl::Time now) override {
    if (!changed_ || (written_ && now - last_written_ < options_.period)) return absl::OkStatus();
    last_written_ = now;
    written_ = true;
    return Write(board);
  }
  absl::Status Flush(const TrackBoard& board) override { return Write(board); }
  absl::Status Close(const TrackBoard& board) override { return Write(board); }

 private:
  absl::Status Write(const TrackBoard& board) {
    changed_ = false;
    std::vector<TrackEstimate> rows;
    for (const std::string& s : board.sessions()) rows.insert(rows.end(), board.rows(s).begin(), board.rows(s).end());
    std::vector<report::SensorPoses> sensors;
    const bool several_sessions = board.sessions().size() > 1;
    for (const auto& [key, poses] : poses_) {
      const auto& [session, sensor_id] = key;
      sensors.push_back({several_sessions ? absl::StrCat(sensor_id, " (", session, ")") : sensor_id, poses});
    }
    report::XyPlot plot = report::MakeTrackPlot("ground station: tracks and sensors", {}, rows, sensors, options_.plot);
    if (!rows.empty() || !sensors.empty()) plot.time_zero = TimeZeroText(plot.time_zero_ns);
    absl::StatusOr<std::string> svg = report::RenderXyPlotSvg(plot);
    if (!svg.ok()) return svg.status();
    return io::ReplaceFileDurably(path_, *svg);
  }

  const std::string path_;
  const SvgOutputOptions options_;
  // By session and sensor id, in time order.
  std::map<std::pair<std::string, std::string>, std::vector<StampedPose>> poses_;
  bool changed_ = false;
  bool written_ = false;
  absl::Time last_written_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeSvgOutput(std::string path, SvgOutputOptions options) {
  return std::make_unique<SvgOutput>(std::move(path), std::move(options));
}

}  // namespace uavtrack::client
