#include "client/station/svg_output.h"

#include <fstream>
#include <utility>
#include <vector>

#include "lib/report/xy_plot_svg.h"

namespace uavtrack::client {
namespace {

class SvgOutput : public FrameSink {
 public:
  explicit SvgOutput(std::string path) : path_(std::move(path)) {}

  absl::Status Flush(const TrackBoard& board) override { return Close(board); }
  absl::Status Close(const TrackBoard& board) override {
    std::vector<TrackEstimate> all;
    for (const std::string& s : board.sessions()) all.insert(all.end(), board.rows(s).begin(), board.rows(s).end());
    absl::StatusOr<std::string> svg = report::RenderXyPlotSvg(report::MakeTrackPlot("tracks", {}, all));
    if (!svg.ok()) return svg.status();
    std::ofstream out(path_, std::ios::trunc);
    out << *svg;
    if (!out) return absl::PermissionDeniedError("cannot write " + path_);
    return absl::OkStatus();
  }

 private:
  const std::string path_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeSvgOutput(std::string path) { return std::make_unique<SvgOutput>(std::move(path)); }

}  // namespace uavtrack::client
