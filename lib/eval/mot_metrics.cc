#include "lib/eval/mot_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/assign/linear_assignment.h"

namespace uavtrack::eval {
namespace {

// The rows of one frame, each sorted by id, so that the result does not
// depend on the order of the input.
struct Frame {
  std::vector<const TargetTruth*> truth;
  std::vector<const TrackEstimate*> tracks;
};

// What one target did over the sequence, for MT/PT/ML and fragmentations.
struct TargetTally {
  int64_t present = 0;
  int64_t matched = 0;
  bool ever_matched = false;
  bool unmatched_since_match = false;  // an open run that may become a fragmentation
};

bool CountsTrack(const TrackEstimate& t, const MotOptions& options) {
  switch (t.status) {
    case TrackStatus::kConfirmed: return true;
    case TrackStatus::kTentative: return options.count_tentative;
    case TrackStatus::kDormant: return options.count_dormant;
  }
  return false;
}

// Finite positions and unique (time, id) on every row: the same rules the
// files enforce, for callers that build rows in memory.
template <typename Row, typename IdOf>
absl::Status CheckRows(const std::vector<Row>& rows, absl::string_view kind, IdOf id_of) {
  std::vector<std::pair<int64_t, int64_t>> keys;
  keys.reserve(rows.size());
  for (const Row& r : rows) {
    if (!r.position.allFinite()) {
      return absl::InvalidArgumentError(
          absl::StrCat(kind, " ", id_of(r), " at t_ns ", r.t_ns, ": position is not finite"));
    }
    keys.emplace_back(r.t_ns, id_of(r));
  }
  std::sort(keys.begin(), keys.end());
  const auto twice = std::adjacent_find(keys.begin(), keys.end());
  if (twice != keys.end()) {
    return absl::InvalidArgumentError(
        absl::StrCat(kind, " ", twice->second, " appears twice at t_ns ", twice->first));
  }
  return absl::OkStatus();
}

// The frames' rows, grouped by time and sorted by id. Every truth time is a
// frame, counted rows or not: the truth lists the scans that were evaluated,
// even those in which nothing counts.
std::map<int64_t, Frame> GroupFrames(const std::vector<TargetTruth>& truth,
                                     const std::vector<TrackEstimate>& tracks, const MotOptions& options) {
  std::map<int64_t, Frame> frames;
  for (const TargetTruth& r : truth) {
    Frame& f = frames[r.t_ns];
    if (r.visible || options.count_invisible_truth) f.truth.push_back(&r);
  }
  for (const TrackEstimate& r : tracks) {
    if (CountsTrack(r, options)) frames[r.t_ns].tracks.push_back(&r);
  }
  for (auto& [t_ns, frame] : frames) {
    std::sort(frame.truth.begin(), frame.truth.end(),
              [](const TargetTruth* a, const TargetTruth* b) { return a->target_id < b->target_id; });
    std::sort(frame.tracks.begin(), frame.tracks.end(),
              [](const TrackEstimate* a, const TrackEstimate* b) { return a->track_id < b->track_id; });
  }
  return frames;
}

// What the frames add up to: the CLEAR MOT counts and sums, what each target
// did so far, and the overlaps the identity metrics need.
struct Accumulator {
  MotMetrics metrics;
  double distance_sum = 0.0;
  double squared_sum = 0.0;
  int64_t track_rows = 0;
  std::map<int64_t, int64_t> last_track;  // target -> the track it was last matched to, ever
  // M(t-1): target -> track for the pairs matched in the previous frame.
  std::map<int64_t, int64_t> previous_mapping;
  std::map<int64_t, TargetTally> tallies;
  // (target, track) -> frames in which both are present and within the
  // threshold: the IDTP each pair would bring if the mapping paired them.
  std::map<std::pair<int64_t, int64_t>, int64_t> overlap;
};

// One frame's matching: track_of[i] is the index of target i's track,
// target_of[j] that of track j's target, or assign::kUnassigned.
struct FrameMatching {
  std::vector<int> track_of, target_of;
};

// Target-to-track distances of one frame, counting the pairs within the
// threshold into `overlap`.
Eigen::MatrixXd FrameDistances(const Frame& frame, double threshold,
                               std::map<std::pair<int64_t, int64_t>, int64_t>& overlap) {
  const int n = static_cast<int>(frame.truth.size());
  const int k = static_cast<int>(frame.tracks.size());
  Eigen::MatrixXd distance(n, k);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k; ++j) {
      distance(i, j) = (frame.truth[i]->position - frame.tracks[j]->position).norm();
      if (distance(i, j) <= threshold) {
        ++overlap[{frame.truth[i]->target_id, frame.tracks[j]->track_id}];
      }
    }
  }
  return distance;
}

// Keeps the pairs of the previous frame's mapping M(t-1) that are still
// valid: the track is present and within the threshold (Bernardin &
// Stiefelhagen 2008, the mapping procedure's first step). Only M(t-1) is
// carried over: a target unmatched in the previous frame (missed, or absent)
// is matched afresh with the other free targets and tracks. M(t-1) is one to
// one, so no two targets claim one track.
void KeepCorrespondences(const Frame& frame, const Eigen::MatrixXd& distance, double threshold,
                         const std::map<int64_t, int64_t>& previous_mapping, FrameMatching& matching) {
  for (int i = 0; i < static_cast<int>(frame.truth.size()); ++i) {
    const auto kept = previous_mapping.find(frame.truth[i]->target_id);
    if (kept == previous_mapping.end()) continue;
    const auto it = std::lower_bound(
        frame.tracks.begin(), frame.tracks.end(), kept->second,
        [](const TrackEstimate* t, int64_t id) { return t->track_id < id; });
    if (it == frame.tracks.end() || (*it)->track_id != kept->second) continue;
    const int j = static_cast<int>(it - frame.tracks.begin());
    if (distance(i, j) > threshold) continue;
    matching.track_of[i] = j;
    matching.target_of[j] = i;
  }
}

// Matches the targets and tracks still free: most pairs within the
// threshold, then least distance.
void MatchTheRest(const Eigen::MatrixXd& distance, double threshold, FrameMatching& matching) {
  std::vector<int> rows, cols;
  for (int i = 0; i < static_cast<int>(matching.track_of.size()); ++i) {
    if (matching.track_of[i] == assign::kUnassigned) rows.push_back(i);
  }
  for (int j = 0; j < static_cast<int>(matching.target_of.size()); ++j) {
    if (matching.target_of[j] == assign::kUnassigned) cols.push_back(j);
  }
  if (rows.empty() || cols.empty()) return;
  Eigen::MatrixXd cost(rows.size(), cols.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < cols.size(); ++c) {
      const double d = distance(rows[r], cols[c]);
      cost(r, c) = d <= threshold ? d : std::numeric_limits<double>::infinity();
    }
  }
  const assign::Assignment a = assign::SolveAssignment(cost);
  for (size_t r = 0; r < rows.size(); ++r) {
    if (a.col_of_row[r] == assign::kUnassigned) continue;
    matching.track_of[rows[r]] = cols[a.col_of_row[r]];
    matching.target_of[cols[a.col_of_row[r]]] = rows[r];
  }
}

// Adds the frame's matches, misses, false positives, switches and
// fragmentations, and records each matched target's track: the frame's
// mapping, which the next frame carries over, and the last track ever, which
// a switch is counted against: a mismatch is a target matched to a track
// other than its last one, however many frames ago (as py-motmetrics counts
// them).
void ScoreFrame(const Frame& frame, const Eigen::MatrixXd& distance, const FrameMatching& matching,
                Accumulator& acc) {
  MotMetrics& m = acc.metrics;
  const int64_t n = static_cast<int64_t>(frame.truth.size());
  const int64_t k = static_cast<int64_t>(frame.tracks.size());
  acc.previous_mapping.clear();
  int64_t matched_here = 0;
  for (int i = 0; i < n; ++i) {
    const int64_t target = frame.truth[i]->target_id;
    TargetTally& tally = acc.tallies[target];
    ++tally.present;
    if (matching.track_of[i] == assign::kUnassigned) {
      ++m.misses;
      if (tally.ever_matched) tally.unmatched_since_match = true;
      continue;
    }
    const int64_t track = frame.tracks[matching.track_of[i]]->track_id;
    const double d = distance(i, matching.track_of[i]);
    ++matched_here;
    ++tally.matched;
    acc.distance_sum += d;
    acc.squared_sum += d * d;
    if (tally.unmatched_since_match) ++m.fragmentations;
    tally.unmatched_since_match = false;
    tally.ever_matched = true;
    const auto last = acc.last_track.find(target);
    if (last != acc.last_track.end() && last->second != track) ++m.id_switches;
    acc.last_track[target] = track;
    acc.previous_mapping[target] = track;
  }
  m.gt += n;
  m.matches += matched_here;
  m.false_positives += k - matched_here;
  acc.track_rows += k;
}

// MOTA, MOTP, RMSE and the MT/PT/ML counts from the frames' sums.
void FinishClearMot(Accumulator& acc) {
  MotMetrics& m = acc.metrics;
  if (m.gt > 0) {
    m.mota = 1.0 - static_cast<double>(m.misses + m.false_positives + m.id_switches) /
                       static_cast<double>(m.gt);
  }
  if (m.matches > 0) {
    m.motp_m = acc.distance_sum / static_cast<double>(m.matches);
    m.rmse_m = std::sqrt(acc.squared_sum / static_cast<double>(m.matches));
  }
  m.targets = static_cast<int64_t>(acc.tallies.size());
  for (const auto& [target, tally] : acc.tallies) {
    // Integer comparisons, so that exactly 80 % and 20 % fall on the side the
    // definitions put them (py-motmetrics: MT >= 80 %, ML < 20 %).
    if (5 * tally.matched >= 4 * tally.present) {
      ++m.mostly_tracked;
    } else if (5 * tally.matched < tally.present) {
      ++m.mostly_lost;
    } else {
      ++m.partly_tracked;
    }
  }
}

// The identity mapping. Only ids in some overlapping pair can add to IDTP;
// the others stay unmapped at no loss. Every pair gets the finite cost
// -overlap, zero overlap included: the solver maximises the number of pairs
// before it minimises cost, so forbidding zero-overlap pairs (+inf) would
// let a mapping with more pairs but less overlap win. With all pairs
// allowed, a full-size mapping costs nothing extra and the least cost is the
// greatest total overlap.
void AddIdentityMetrics(const std::map<std::pair<int64_t, int64_t>, int64_t>& overlap, int64_t track_rows,
                        MotMetrics& m) {
  std::map<int64_t, int> target_index, track_index;
  for (const auto& [pair, frames_within] : overlap) {
    target_index.emplace(pair.first, 0);
    track_index.emplace(pair.second, 0);
  }
  int next = 0;
  for (auto& [id, index] : target_index) index = next++;
  next = 0;
  for (auto& [id, index] : track_index) index = next++;
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(target_index.size(), track_index.size());
  for (const auto& [pair, frames_within] : overlap) {
    cost(target_index[pair.first], track_index[pair.second]) = -static_cast<double>(frames_within);
  }
  const assign::Assignment mapping = assign::SolveAssignment(cost);
  for (int i = 0; i < static_cast<int>(mapping.col_of_row.size()); ++i) {
    if (mapping.col_of_row[i] == assign::kUnassigned) continue;
    // Summed from the integer counts, not read back from the solver's cost.
    m.idtp += static_cast<int64_t>(std::llround(-cost(i, mapping.col_of_row[i])));
  }
  m.idfn = m.gt - m.idtp;
  m.idfp = track_rows - m.idtp;
  if (m.gt + track_rows > 0) {
    m.idf1 = 2.0 * static_cast<double>(m.idtp) / static_cast<double>(2 * m.idtp + m.idfp + m.idfn);
  }
}

}  // namespace

absl::StatusOr<MotMetrics> EvaluateMot(const std::vector<TargetTruth>& truth,
                                       const std::vector<TrackEstimate>& tracks,
                                       const MotOptions& options,
                                       std::vector<MotCorrespondence>* correspondences) {
  if (correspondences != nullptr) correspondences->clear();
  const double threshold = options.threshold_m;
  if (!std::isfinite(threshold) || !(threshold > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("threshold_m = %g: must be a finite number > 0", threshold));
  }
  if (absl::Status s = CheckRows(truth, "target", [](const TargetTruth& r) { return r.target_id; });
      !s.ok()) {
    return s;
  }
  if (absl::Status s = CheckRows(tracks, "track", [](const TrackEstimate& r) { return r.track_id; });
      !s.ok()) {
    return s;
  }

  const std::map<int64_t, Frame> frames = GroupFrames(truth, tracks, options);
  Accumulator acc;
  acc.metrics.frames = static_cast<int64_t>(frames.size());
  for (const auto& [t_ns, frame] : frames) {
    const Eigen::MatrixXd distance = FrameDistances(frame, threshold, acc.overlap);
    FrameMatching matching{std::vector<int>(frame.truth.size(), assign::kUnassigned),
                           std::vector<int>(frame.tracks.size(), assign::kUnassigned)};
    KeepCorrespondences(frame, distance, threshold, acc.previous_mapping, matching);
    MatchTheRest(distance, threshold, matching);
    ScoreFrame(frame, distance, matching, acc);
    if (correspondences == nullptr) continue;
    for (size_t i = 0; i < frame.truth.size(); ++i) {
      if (matching.track_of[i] == assign::kUnassigned) continue;
      correspondences->push_back({t_ns, frame.truth[i]->target_id, frame.tracks[matching.track_of[i]]->track_id});
    }
  }
  FinishClearMot(acc);
  AddIdentityMetrics(acc.overlap, acc.track_rows, acc.metrics);
  return acc.metrics;
}

std::string FormatMotMetrics(const MotMetrics& m) {
  std::string out;
  auto count = [&](const char* key, int64_t value) { absl::StrAppendFormat(&out, "%s %d\n", key, value); };
  auto real = [&](const char* key, double value) { absl::StrAppendFormat(&out, "%s %.6f\n", key, value); };
  count("frames", m.frames);
  count("gt", m.gt);
  count("matches", m.matches);
  count("false_positives", m.false_positives);
  count("misses", m.misses);
  count("id_switches", m.id_switches);
  count("fragmentations", m.fragmentations);
  real("mota", m.mota);
  real("motp_m", m.motp_m);
  real("rmse_m", m.rmse_m);
  count("targets", m.targets);
  count("mostly_tracked", m.mostly_tracked);
  count("partly_tracked", m.partly_tracked);
  count("mostly_lost", m.mostly_lost);
  count("idtp", m.idtp);
  count("idfp", m.idfp);
  count("idfn", m.idfn);
  real("idf1", m.idf1);
  return out;
}

}  // namespace uavtrack::eval
