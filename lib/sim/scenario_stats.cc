#include "lib/sim/scenario_stats.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/sim/mid360_pattern.h"

namespace uavtrack::sim {
namespace {

constexpr double kScanPeriodS = kMid360FramePeriodNs * 1e-9;

}  // namespace

double TargetStats::mean_returns() const {
  if (visible_scans == 0) return 0.0;
  int64_t returns = 0;
  for (const auto& [n, count] : returns_histogram) returns += n * count;
  return static_cast<double>(returns) / visible_scans;
}

std::array<int64_t, 6> TargetStats::binned_returns() const {
  std::array<int64_t, 6> bins{};
  for (const auto& [n, count] : returns_histogram) bins[std::clamp(n, 0, 5)] += count;
  return bins;
}

double TargetStats::hit_fraction() const {
  if (visible_scans == 0) return 0.0;
  return 1.0 - static_cast<double>(binned_returns()[0]) / visible_scans;
}

double TargetStats::shortest_gap_s() const {
  if (gap_lengths_scans.empty()) return 0.0;
  return *std::min_element(gap_lengths_scans.begin(), gap_lengths_scans.end()) * kScanPeriodS;
}

double TargetStats::longest_gap_s() const {
  if (gap_lengths_scans.empty()) return 0.0;
  return *std::max_element(gap_lengths_scans.begin(), gap_lengths_scans.end()) * kScanPeriodS;
}

void ScenarioStats::Add(const SimFrame& frame) {
  if (targets_.empty()) {
    for (const TargetTruth& truth : frame.truth) {
      TargetStats stats;
      stats.target_id = truth.target_id;
      stats.min_range_m = std::numeric_limits<double>::infinity();
      targets_.push_back(stats);
    }
    current_gap_.assign(targets_.size(), -1);
  }
  const size_t n = std::min(targets_.size(), frame.truth.size());
  for (size_t i = 0; i < n; ++i) {
    TargetStats& stats = targets_[i];
    ++stats.scans;
    if (!frame.truth[i].visible) {
      if (current_gap_[i] >= 0) ++current_gap_[i];
      continue;
    }
    if (current_gap_[i] > 0) stats.gap_lengths_scans.push_back(current_gap_[i]);
    current_gap_[i] = 0;
    ++stats.visible_scans;
    ++stats.returns_histogram[i < frame.returns_per_target.size() ? frame.returns_per_target[i] : 0];
    const double range = (frame.truth[i].position - frame.true_sensor_pose.position).norm();
    stats.min_range_m = std::min(stats.min_range_m, range);
    stats.max_range_m = std::max(stats.max_range_m, range);
  }
  if (frame.truth.size() < 2) return;
  double closest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < frame.truth.size(); ++i) {
    for (size_t j = i + 1; j < frame.truth.size(); ++j) {
      closest = std::min(closest, (frame.truth[i].position - frame.truth[j].position).norm());
    }
  }
  SeparationStats& s = separation_;
  s.min_m = s.scans == 0 ? closest : std::min(s.min_m, closest);
  s.max_m = s.scans == 0 ? closest : std::max(s.max_m, closest);
  ++s.scans;
  s.scans_below_3m += closest < 3.0;
  s.scans_above_5m += closest > 5.0;
  if (closest < 1.0 && !within_1m_) ++s.approaches_within_1m;
  within_1m_ = closest < 1.0;
}

namespace {

// "<label>: returns per visible scan 0/1/2/3/4/5+: ... (...%), >= 1 return
// in ...% of visible scans, mean ..., range ...-... m".
void AppendBinned(std::string& out, const std::string& label, const TargetStats& t) {
  const std::array<int64_t, 6> bins = t.binned_returns();
  absl::StrAppendFormat(&out, "%s: returns per visible scan 0/1/2/3/4/5+: %d/%d/%d/%d/%d/%d", label, bins[0], bins[1],
                        bins[2], bins[3], bins[4], bins[5]);
  if (t.visible_scans == 0) {
    out += " (never visible)\n";
    return;
  }
  const double v = static_cast<double>(t.visible_scans);
  absl::StrAppendFormat(&out,
                        " (%.1f/%.1f/%.1f/%.1f/%.1f/%.1f%%), >= 1 return in %.1f%% of %d visible scans, mean %.2f, "
                        "range %.1f-%.1f m\n",
                        100 * bins[0] / v, 100 * bins[1] / v, 100 * bins[2] / v, 100 * bins[3] / v, 100 * bins[4] / v,
                        100 * bins[5] / v, 100 * t.hit_fraction(), t.visible_scans, t.mean_returns(), t.min_range_m,
                        t.max_range_m);
}

}  // namespace

std::string ScenarioStats::Format() const {
  std::string out;
  for (const TargetStats& t : targets_) {
    absl::StrAppendFormat(&out, "target %d: visible in %d of %d scans (%.1f%%)", t.target_id, t.visible_scans,
                          t.scans, t.scans ? 100.0 * t.visible_scans / t.scans : 0.0);
    if (t.visible_scans > 0) {
      absl::StrAppendFormat(&out, ", range %.1f-%.1f m, mean %.2f returns per visible scan:", t.min_range_m,
                            t.max_range_m, t.mean_returns());
      for (const auto& [n, count] : t.returns_histogram) {
        absl::StrAppendFormat(&out, " %d: %d (%.1f%%)", n, count, 100.0 * count / t.visible_scans);
      }
    }
    if (!t.gap_lengths_scans.empty()) {
      absl::StrAppendFormat(&out, "; %d visibility gaps of %.1f-%.1f s", t.gap_lengths_scans.size(),
                            t.shortest_gap_s(), t.longest_gap_s());
    }
    out += "\n";
  }
  const SeparationStats& s = separation_;
  if (s.scans > 0) {
    absl::StrAppendFormat(&out,
                          "separation of the closest pair: %.2f-%.2f m; below 3 m in %.1f%% of scans, above 5 m in "
                          "%.1f%%; %d approaches within 1 m\n",
                          s.min_m, s.max_m, 100.0 * s.scans_below_3m / s.scans, 100.0 * s.scans_above_5m / s.scans,
                          s.approaches_within_1m);
  }
  TargetStats all;
  all.min_range_m = std::numeric_limits<double>::infinity();
  for (const TargetStats& t : targets_) {
    AppendBinned(out, absl::StrCat("target ", t.target_id), t);
    all.visible_scans += t.visible_scans;
    for (const auto& [n, count] : t.returns_histogram) all.returns_histogram[n] += count;
    if (t.visible_scans > 0) {
      all.min_range_m = std::min(all.min_range_m, t.min_range_m);
      all.max_range_m = std::max(all.max_range_m, t.max_range_m);
    }
  }
  if (targets_.size() > 1) AppendBinned(out, "all targets", all);
  return out;
}

}  // namespace uavtrack::sim
