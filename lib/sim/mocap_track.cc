#include "lib/sim/mocap_track.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"

namespace uavtrack::sim {
namespace {

constexpr absl::string_view kHeader = "t_ns,x,y,z";
constexpr absl::string_view kAxisNames[] = {"x", "y", "z"};

struct Sample {
  int64_t t_ns = 0;
  Eigen::Vector3d position;
};

absl::StatusOr<Sample> ParseRow(absl::string_view row) {
  const std::vector<absl::string_view> fields = absl::StrSplit(row, ',');
  if (fields.size() != 4) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected 4 comma-separated fields (", kHeader, "), got ",
                     fields.size()));
  }
  Sample sample;
  if (!absl::SimpleAtoi(fields[0], &sample.t_ns)) {
    return absl::InvalidArgumentError(
        absl::StrCat("t_ns '", fields[0], "' is not an integer"));
  }
  for (int i = 0; i < 3; ++i) {
    const absl::string_view field = fields[i + 1];
    if (!absl::SimpleAtod(field, &sample.position[i]) ||
        !std::isfinite(sample.position[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(kAxisNames[i], " '", field, "' is not a finite number"));
    }
  }
  return sample;
}

}  // namespace

absl::StatusOr<MocapTrack> MocapTrack::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  std::string line;
  if (!std::getline(in, line) || absl::StripAsciiWhitespace(line) != kHeader) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ":1: expected the header ", kHeader));
  }
  std::vector<int64_t> times;
  std::vector<Eigen::Vector3d> positions;
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    const absl::string_view row = absl::StripAsciiWhitespace(line);
    if (row.empty()) continue;
    absl::StatusOr<Sample> sample = ParseRow(row);
    if (!sample.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ":", line_number, ": ", sample.status().message()));
    }
    if (!times.empty() && sample->t_ns <= times.back()) continue;
    times.push_back(sample->t_ns);
    positions.push_back(sample->position);
  }
  if (in.bad()) {
    return absl::DataLossError(absl::StrCat(path, ": read error"));
  }
  if (times.size() < 2) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": needs at least two rows with increasing times, has ",
        times.size()));
  }
  return MocapTrack(std::move(times), std::move(positions));
}

absl::StatusOr<Eigen::Vector3d> MocapTrack::PositionAt(int64_t t_ns) const {
  if (t_ns < start_ns() || t_ns > end_ns()) {
    return absl::OutOfRangeError(
        absl::StrCat("t = ", t_ns, " ns is outside the track [", start_ns(),
                     ", ", end_ns(), "] ns"));
  }
  return Interpolate(t_ns);
}

Eigen::Vector3d MocapTrack::PositionAtMirrored(int64_t t_ns) const {
  // Forwards then backwards is periodic with twice the track's duration.
  const int64_t duration = end_ns() - start_ns();
  const int64_t period = 2 * duration;
  int64_t into_period = (t_ns - start_ns()) % period;
  if (into_period < 0) into_period += period;
  const int64_t into_track =
      into_period <= duration ? into_period : period - into_period;
  return Interpolate(start_ns() + into_track);
}

MocapTrack MocapTrack::Shifted(int64_t dt_ns,
                               const Eigen::Vector3d& offset) const {
  MocapTrack shifted = *this;
  for (int64_t& t : shifted.t_ns_) t += dt_ns;
  for (Eigen::Vector3d& p : shifted.positions_) p += offset;
  return shifted;
}

Eigen::Vector3d MocapTrack::Interpolate(int64_t t_ns) const {
  // The first sample later than t_ns, kept inside the track so that the end
  // time uses the last segment.
  const auto after =
      std::min(std::upper_bound(t_ns_.begin(), t_ns_.end(), t_ns),
               std::prev(t_ns_.end()));
  const size_t i = static_cast<size_t>(after - t_ns_.begin());
  const double w = static_cast<double>(t_ns - t_ns_[i - 1]) /
                   static_cast<double>(t_ns_[i] - t_ns_[i - 1]);
  return (1.0 - w) * positions_[i - 1] + w * positions_[i];
}

}  // namespace uavtrack::sim
