#include "lib/sim/mocap_track.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "lib/core/status_macros.h"
#include "lib/io/text_file.h"

namespace uavtrack::sim {
namespace {

constexpr absl::string_view kHeader = "t_ns,x,y,z";
constexpr absl::string_view kAxisNames[] = {"x", "y", "z"};

struct Sample {
  int64_t t_ns = 0;
  Eigen::Vector3d position;
};

// The row's fields; the error is the message for io::LineError.
absl::StatusOr<Sample> ParseRow(absl::string_view row) {
  const std::vector<absl::string_view> fields = absl::StrSplit(row, ',');
  if (fields.size() != 4) {
    return absl::InvalidArgumentError(absl::StrCat(
        "expected 4 fields (", kHeader, "), got ", fields.size()));
  }
  Sample sample;
  UAVTRACK_ASSIGN_OR_RETURN(sample.t_ns, io::ParseInt64("t_ns", fields[0]));
  for (int i = 0; i < 3; ++i) {
    const absl::string_view field = fields[i + 1];
    UAVTRACK_ASSIGN_OR_RETURN(sample.position[i],
                              io::ParseDouble(kAxisNames[i], field));
    if (!std::isfinite(sample.position[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(kAxisNames[i], ": not finite: '", field, "'"));
    }
  }
  return sample;
}

// later - earlier for later >= earlier, exact even where the signed
// difference would overflow.
uint64_t SpanNs(int64_t earlier, int64_t later) {
  return static_cast<uint64_t>(later) - static_cast<uint64_t>(earlier);
}

}  // namespace

absl::StatusOr<MocapTrack> MocapTrack::Load(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(const std::string text, io::ReadTextFile(path));
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<io::TextLine> rows,
                            io::CsvRows(path, text, kHeader));
  std::vector<int64_t> times;
  std::vector<Eigen::Vector3d> positions;
  for (const io::TextLine& row : rows) {
    const absl::StatusOr<Sample> sample = ParseRow(row.text);
    if (!sample.ok()) {
      return io::LineError(path, row.number, sample.status().message());
    }
    if (!times.empty()) {
      if (sample->t_ns < times.back()) {
        return io::LineError(
            path, row.number,
            absl::StrCat("t_ns ", sample->t_ns,
                         " is before the previous row's ", times.back(),
                         ": times must not decrease"));
      }
      // A repeated time: recorders sometimes write a sample twice. The first
      // is kept, as replay needs strictly increasing times.
      if (sample->t_ns == times.back()) continue;
      if (SpanNs(times.front(), sample->t_ns) > kMaxMocapSpanNs) {
        return io::LineError(
            path, row.number,
            absl::StrCat("t_ns ", sample->t_ns, " is more than 2^61 ns (",
                         kMaxMocapSpanNs, ", 73 years) after the first row's ",
                         times.front()));
      }
    }
    times.push_back(sample->t_ns);
    positions.push_back(sample->position);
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
  // Forwards then backwards is periodic with twice the track's duration,
  // which fits int64 because the duration is at most kMaxMocapSpanNs.
  const int64_t duration = end_ns() - start_ns();
  const int64_t period = 2 * duration;
  // (t_ns - start) mod period, reducing each term first: t_ns - start itself
  // overflows for a t_ns far enough from the track.
  int64_t into_period = (t_ns % period - start_ns() % period) % period;
  if (into_period < 0) into_period += period;
  const int64_t into_track =
      into_period <= duration ? into_period : period - into_period;
  return Interpolate(start_ns() + into_track);
}

absl::StatusOr<MocapTrack> MocapTrack::StartingAt(
    int64_t new_start_ns, const Eigen::Vector3d& offset) const {
  // Each time's distance from the start is at most kMaxMocapSpanNs; only
  // adding it to new_start_ns can overflow, and the end would overflow first.
  const int64_t duration = end_ns() - start_ns();
  if (new_start_ns > std::numeric_limits<int64_t>::max() - duration) {
    return absl::InvalidArgumentError(absl::StrCat(
        "start_ns = ", new_start_ns, ": the track's ", duration,
        " ns would end past the largest int64 time"));
  }
  MocapTrack moved = *this;
  for (int64_t& t : moved.t_ns_) t = new_start_ns + (t - start_ns());
  for (Eigen::Vector3d& p : moved.positions_) p += offset;
  return moved;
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
