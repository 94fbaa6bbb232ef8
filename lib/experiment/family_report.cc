#include "lib/experiment/family_report.h"

#include <algorithm>
#include <array>
#include <map>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "lib/config/tracker_config.h"
#include "lib/report/markdown_table.h"

namespace uavtrack::experiment {
namespace {

constexpr char kAllFamilies[] = "all families";

// The bars of the sparse regime, on the report seeds.
constexpr double kMinPrecision = 0.9;
constexpr double kMinRecallOfCeiling = 0.85;
constexpr double kMinMeanTracking = 0.75;     // MOTA and IDF1, mean over the report scenarios
constexpr double kMinFamilyTracking = 0.6;    // no family's mean below
constexpr double kMaxFalseTracksPerMinute = 1.0;
// A hover this long or longer is held when one track id covers it.
constexpr double kLongHoverS = 50.0;
constexpr double kHoverCovered = 0.95;

double Ratio(double a, double b) { return b > 0 ? a / b : 0.0; }

const char* SetName(SeedSet set) { return set == SeedSet::kTuning ? "tuning" : "report"; }

std::string F3(double v) { return absl::StrFormat("%.3f", v); }

// Adds one scenario's figures for detector `d` to `score`.
void AddScenario(const FamilyRun& run, size_t d, FamilyScore& score) {
  const FamilyDetection& det = run.detection[d];
  ++score.scenarios;
  score.tp += det.metrics.tp;
  score.fp += det.metrics.fp;
  score.visible += det.metrics.visible_targets;
  score.with_return += det.target_scans_with_return;
  score.scans += det.metrics.frames;
  score.early_fp += det.early_false_positives;
  score.early_scans += det.early_scans;
  for (const FamilyTracking& t : run.tracking) {
    if (t.detector != det.detector) continue;
    auto it = std::find_if(score.tracking.begin(), score.tracking.end(),
                           [&t](const FamilyTrackingScore& s) { return s.association == t.association; });
    if (it == score.tracking.end()) {
      score.tracking.push_back({});
      score.tracking.back().association = t.association;
      it = score.tracking.end() - 1;
    }
    FamilyTrackingScore& s = *it;
    ++s.runs;
    s.mota += t.mot.mota;
    s.idf1 += t.mot.idf1;
    s.id_switches += t.mot.id_switches;
    s.false_tracks += t.false_tracks;
    s.minutes += run.duration_s / 60.0;
  }
}

void FinishMeans(FamilyScore& score) {
  for (FamilyTrackingScore& s : score.tracking) {
    s.mota /= s.runs;
    s.idf1 /= s.runs;
  }
}

// Short names for table columns: H, J, JI, JI*.
std::string Abbreviation(v1::AssociationMethod method) {
  switch (method) {
    case v1::ASSOCIATION_HUNGARIAN: return "H";
    case v1::ASSOCIATION_JPDA: return "J";
    case v1::ASSOCIATION_JIPDA: return "JI";
    case v1::ASSOCIATION_JIPDA_STAR: return "JI*";
  }
  return std::string(config::AssociationMethodName(method));
}

std::string DisplayName(v1::AssociationMethod method) {
  switch (method) {
    case v1::ASSOCIATION_HUNGARIAN: return "Hungarian";
    case v1::ASSOCIATION_JPDA: return "JPDA";
    case v1::ASSOCIATION_JIPDA: return "JIPDA";
    case v1::ASSOCIATION_JIPDA_STAR: return "JIPDA*";
  }
  return std::string(config::AssociationMethodName(method));
}

// Scores per (group, set, detector) of the scenarios `include` accepts,
// grouped under `group_of(scenario)`.
template <typename Include, typename GroupOf>
std::vector<FamilyScore> Score(const FamilyExperimentResults& results, Include include, GroupOf group_of) {
  std::vector<FamilyScore> scores;
  std::map<std::tuple<std::string, int, std::string>, size_t> index;
  for (const FamilyScenarioResult& s : results.scenarios) {
    if (!include(s)) continue;
    for (size_t d = 0; d < s.run.detection.size(); ++d) {
      const auto key = std::make_tuple(group_of(s), static_cast<int>(s.set), s.run.detection[d].detector);
      auto [it, inserted] = index.try_emplace(key, scores.size());
      if (inserted) {
        FamilyScore& score = scores.emplace_back();
        score.group = group_of(s);
        score.set = s.set;
        score.detector = s.run.detection[d].detector;
      }
      AddScenario(s.run, d, scores[it->second]);
    }
  }
  for (FamilyScore& score : scores) FinishMeans(score);
  std::stable_sort(scores.begin(), scores.end(),
                   [](const FamilyScore& a, const FamilyScore& b) { return a.set < b.set; });
  return scores;
}

std::string DetectionTable(const std::vector<FamilyScore>& scores, SeedSet set) {
  std::vector<std::vector<std::string>> rows;
  for (const FamilyScore& s : scores) {
    if (s.set != set) continue;
    rows.push_back({s.group, s.detector, absl::StrCat(s.scenarios), F3(s.precision()), F3(s.recall()),
                    F3(s.ceiling()), F3(s.recall_of_ceiling()), F3(s.false_positives_per_scan()),
                    absl::StrFormat("%.3f", Ratio(s.early_fp, s.early_scans))});
  }
  return report::MarkdownTable({"group", "detector", "logs", "precision", "recall", "ceiling", "recall / ceiling",
                                "false det. / scan", "false det. / scan, first 10 s"},
                               rows);
}

std::string TrackingTable(const std::vector<FamilyScore>& scores, SeedSet set) {
  std::vector<std::vector<std::string>> rows;
  for (const FamilyScore& s : scores) {
    if (s.set != set) continue;
    std::vector<std::string> row = {s.group, s.detector};
    for (const FamilyTrackingScore& t : s.tracking) {
      row.insert(row.end(), {F3(t.mota), F3(t.idf1), absl::StrCat(t.id_switches),
                             absl::StrFormat("%.2f", t.false_tracks_per_minute())});
    }
    rows.push_back(std::move(row));
  }
  std::vector<std::string> header = {"group", "detector"};
  for (const FamilyScore& s : scores) {
    if (s.set != set || s.tracking.empty()) continue;
    for (const FamilyTrackingScore& t : s.tracking) {
      const std::string a = Abbreviation(t.association);
      header.insert(header.end(), {"MOTA " + a, "IDF1 " + a, "IDSW " + a, "false tracks / min " + a});
    }
    break;
  }
  return report::MarkdownTable(header, rows);
}


// Returns per visible target-scan, binned 0, 1, 2, 3, 4, 5+, summed over
// the targets of `run`.
std::array<int64_t, 6> Binned(const FamilyRun& run) {
  std::array<int64_t, 6> bins{};
  for (const sim::TargetStats& t : run.stats.targets()) {
    const std::array<int64_t, 6> b = t.binned_returns();
    for (int i = 0; i < 6; ++i) bins[i] += b[i];
  }
  return bins;
}

std::string BinnedText(const std::array<int64_t, 6>& bins) {
  int64_t all = 0;
  for (int64_t b : bins) all += b;
  std::vector<std::string> parts;
  for (int i = 0; i < 6; ++i) {
    parts.push_back(absl::StrFormat("%s: %.1f%%", i < 5 ? absl::StrCat(i) : "5+", 100.0 * Ratio(bins[i], all)));
  }
  return absl::StrJoin(parts, ", ");
}

// Per group and seed set: how sparse the logs were.
std::string SparsityTable(const FamilyExperimentResults& results) {
  std::map<std::pair<std::string, int>, std::array<int64_t, 6>> bins;
  std::vector<std::pair<std::string, int>> order;
  for (const FamilyScenarioResult& s : results.scenarios) {
    const auto key = std::make_pair(s.group, static_cast<int>(s.set));
    if (bins.find(key) == bins.end()) order.push_back(key);
    const std::array<int64_t, 6> b = Binned(s.run);
    for (int i = 0; i < 6; ++i) bins[key][i] += b[i];
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& key : order) {
    const std::array<int64_t, 6>& b = bins[key];
    int64_t all = 0, returns = 0;
    for (int i = 0; i < 6; ++i) all += b[i];
    for (int i = 1; i < 6; ++i) returns += b[i];
    rows.push_back({key.first, SetName(static_cast<SeedSet>(key.second)), absl::StrCat(all),
                    absl::StrFormat("%.1f%%", 100.0 * Ratio(returns, all)), BinnedText(b)});
  }
  return report::MarkdownTable({"group", "seeds", "visible target-scans", "with >= 1 return",
                                "returns per visible target-scan"},
                               rows);
}

std::string PerLogHistograms(const FamilyExperimentResults& results) {
  std::string out;
  for (const FamilyScenarioResult& s : results.scenarios) {
    absl::StrAppendFormat(&out, "- `%s` (%s seed): %s. %s\n", s.run.name, SetName(s.set), s.run.description,
                          BinnedText(Binned(s.run)));
  }
  return out;
}

const FamilyScore* Find(const std::vector<FamilyScore>& scores, const std::string& group, SeedSet set,
                        const std::string& detector) {
  for (const FamilyScore& s : scores) {
    if (s.group == group && s.set == set && s.detector == detector) return &s;
  }
  return nullptr;
}

std::string BarVerdict(bool met) { return met ? "**met**" : "**not met**"; }

// The detection bars: per family, on the report seeds.
std::string DetectionBars(const std::vector<FamilyScore>& scores, const std::string& detector) {
  std::string out;
  for (const FamilyScore& s : scores) {
    if (s.set != SeedSet::kReport || s.detector != detector || s.group == kPaperScenarioGroup) continue;
    absl::StrAppendFormat(&out, "- %s: precision %.3f (bar %.2f) %s; recall %.3f of the ceiling (bar %.2f) %s\n",
                          s.group, s.precision(), kMinPrecision, BarVerdict(s.precision() >= kMinPrecision),
                          s.recall_of_ceiling(), kMinRecallOfCeiling,
                          BarVerdict(s.recall_of_ceiling() >= kMinRecallOfCeiling));
  }
  return out;
}

// The tracking bars: the mean over every family's report scenarios, and no
// family's mean below the floor.
std::string TrackingBars(const std::vector<FamilyScore>& scores, const std::vector<FamilyScore>& all,
                         const std::string& detector) {
  std::string out;
  const FamilyScore* pooled = Find(all, kAllFamilies, SeedSet::kReport, detector);
  if (pooled == nullptr) return out;
  for (size_t k = 0; k < pooled->tracking.size(); ++k) {
    const FamilyTrackingScore& t = pooled->tracking[k];
    const std::string name = DisplayName(t.association);
    double worst_mota = 1.0, worst_idf1 = 1.0;
    std::string worst_family;
    for (const FamilyScore& s : scores) {
      if (s.set != SeedSet::kReport || s.detector != detector || s.group == kPaperScenarioGroup) continue;
      if (k >= s.tracking.size()) continue;
      if (s.tracking[k].mota < worst_mota) worst_family = s.group;
      worst_mota = std::min(worst_mota, s.tracking[k].mota);
      worst_idf1 = std::min(worst_idf1, s.tracking[k].idf1);
    }
    absl::StrAppendFormat(&out,
                          "- %s: mean MOTA %.3f %s, mean IDF1 %.3f %s (bars %.2f); lowest family MOTA %.3f (%s), "
                          "lowest family IDF1 %.3f (bar %.2f) %s; %.2f confirmed false tracks per sensor-minute "
                          "(bar %.1f) %s\n",
                          name, t.mota, BarVerdict(t.mota >= kMinMeanTracking), t.idf1,
                          BarVerdict(t.idf1 >= kMinMeanTracking), kMinMeanTracking, worst_mota, worst_family, worst_idf1,
                          kMinFamilyTracking, BarVerdict(worst_mota >= kMinFamilyTracking && worst_idf1 >= kMinFamilyTracking),
                          t.false_tracks_per_minute(), kMaxFalseTracksPerMinute,
                          BarVerdict(t.false_tracks_per_minute() <= kMaxFalseTracksPerMinute));
  }
  return out;
}

// Every hover of kLongHoverS or more in the report seeds' families, as the
// default detector's tracks held it.
std::string HoverLines(const FamilyExperimentResults& results, const std::string& detector) {
  std::string out;
  int held = 0, all = 0;
  for (const FamilyScenarioResult& s : results.scenarios) {
    if (s.set != SeedSet::kReport) continue;
    for (const FamilyTracking& t : s.run.tracking) {
      if (t.detector != detector) continue;
      for (const HoverOutcome& h : t.hovers) {
        if (h.hover.duration_s < kLongHoverS) continue;
        const bool kept = h.track_ids == 1 && h.covered >= kHoverCovered;
        held += kept;
        ++all;
        absl::StrAppendFormat(&out, "  - %s target %d, %.0f s from %.0f s, %s: %d track id(s), covered %.1f%%%s\n",
                              s.run.name, h.hover.target_id, h.hover.duration_s, h.hover.start_s,
                              config::AssociationMethodName(t.association), h.track_ids, 100.0 * h.covered,
                              kept ? "" : " (not held)");
      }
    }
  }
  return absl::StrFormat("- hovers of %.0f s or more held by one track id over %.0f%% of their scans: %d of %d %s\n",
                         kLongHoverS, 100.0 * kHoverCovered, held, all, BarVerdict(all > 0 && held == all)) +
         out;
}
}  // namespace

double FamilyScore::precision() const { return Ratio(tp, tp + fp); }
double FamilyScore::recall() const { return Ratio(tp, visible); }
double FamilyScore::ceiling() const { return Ratio(with_return, visible); }
double FamilyScore::recall_of_ceiling() const { return Ratio(tp, with_return); }
double FamilyScore::false_positives_per_scan() const { return Ratio(fp, scans); }

std::vector<FamilyScore> ScoreFamilies(const FamilyExperimentResults& results) {
  return Score(results, [](const FamilyScenarioResult&) { return true; },
               [](const FamilyScenarioResult& s) { return s.group; });
}

std::vector<FamilyScore> ScoreAllFamilies(const FamilyExperimentResults& results) {
  return Score(results, [](const FamilyScenarioResult& s) { return s.group != kPaperScenarioGroup; },
               [](const FamilyScenarioResult&) { return std::string(kAllFamilies); });
}

std::string FamilyRunsCsv(const FamilyExperimentResults& results) {
  std::string csv =
      "group,seed,set,scenario,detector,association,scans,tp,fp,visible_target_scans,target_scans_with_return,"
      "early_scans,early_false_positives,mota,idf1,id_switches,false_tracks,confirmed_tracks,minutes,map_peak_bytes\n";
  for (const FamilyScenarioResult& s : results.scenarios) {
    for (const FamilyDetection& d : s.run.detection) {
      for (const FamilyTracking& t : s.run.tracking) {
        if (t.detector != d.detector) continue;
        absl::StrAppendFormat(&csv, "%s,%d,%s,%s,%s,%s,%d,%d,%d,%d,%d,%d,%d,%.6f,%.6f,%d,%d,%d,%.4f,%d\n", s.group,
                              s.seed, SetName(s.set), s.run.name, d.detector,
                              config::AssociationMethodName(t.association), d.metrics.frames, d.metrics.tp,
                              d.metrics.fp, d.metrics.visible_targets, d.target_scans_with_return, d.early_scans,
                              d.early_false_positives, t.mot.mota, t.mot.idf1, t.mot.id_switches, t.false_tracks,
                              t.confirmed_tracks, s.run.duration_s / 60.0, d.peak_map_bytes);
      }
    }
  }
  return csv;
}

}  // namespace uavtrack::experiment

namespace uavtrack::experiment {

std::string FormatFamilyReport(const FamilyExperimentResults& results, const std::string& default_detector,
                               const std::string& command, double seconds) {
  const FamilyExperimentOptions& o = results.options;
  std::vector<FamilyScore> scores = ScoreFamilies(results);
  const std::vector<FamilyScore> all = ScoreAllFamilies(results);
  std::vector<FamilyScore> table = scores;
  table.insert(table.end(), all.begin(), all.end());
  std::string out = "# The scenario families: detection and tracking in the sparse regime\n\n";
  absl::StrAppendFormat(&out, "Command: `%s` (%.0f s). Scans per scenario: %s.\n\n", command, seconds,
                        o.num_scans > 0 ? absl::StrCat(o.num_scans) : "each scenario's own (families: 1,200)");
  absl::StrAppendFormat(&out,
                        "**Tuning seeds** (every default of the sparse-regime presets was chosen on these, and "
                        "only these): %s. **Report seeds** (never run while tuning): %s. Each seed draws a "
                        "family's scene and seeds the sensor noise; the paper's five scenarios run with seed %s.\n\n",
                        absl::StrJoin(o.tuning_seeds, ", "), absl::StrJoin(o.report_seeds, ", "),
                        o.report_seeds.empty() ? "-" : absl::StrCat(o.report_seeds.front()));
  out += "Pooling: docs/scenario_families.md and the header of lib/experiment/family_report.h.\n\n";
  out += "## How sparse the logs were\n\n" + SparsityTable(results) + "\n";
  absl::StrAppendFormat(&out, "## Bars (default detector %s, report seeds)\n\n", default_detector);
  out += DetectionBars(scores, default_detector) + TrackingBars(scores, all, default_detector) +
         HoverLines(results, default_detector) + "\n";
  for (SeedSet set : {SeedSet::kReport, SeedSet::kTuning}) {
    absl::StrAppendFormat(&out, "## Detection, %s seeds\n\n%s\n", SetName(set), DetectionTable(table, set));
    absl::StrAppendFormat(&out, "## Tracking, %s seeds (H: Hungarian, J: JPDA, JI: JIPDA, JI*: JIPDA*)\n\n%s\n", SetName(set),
                          TrackingTable(table, set));
  }
  out += "## Every log and its returns per visible target-scan\n\n" + PerLogHistograms(results);
  return out;
}

}  // namespace uavtrack::experiment
