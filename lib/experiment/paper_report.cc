#include "lib/experiment/paper_report.h"

#include <cmath>
#include <algorithm>
#include <map>
#include <optional>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "lib/experiment/paper_reference.h"
#include "lib/report/markdown_table.h"
#include "lib/sim/scenario_presets.h"

namespace uavtrack::experiment {
namespace {

using report::MarkdownTable;

constexpr const char* kAssociations[] = {"hungarian", "jpda"};

std::string Fixed(double value, int decimals) {
  if (std::isnan(value)) return "-";
  return absl::StrFormat("%.*f", decimals, value);
}

// The paper's name of a scenario, as in its Table III.
std::string PaperName(const std::string& scenario) {
  static const std::map<std::string, std::string> kNames = {{"sc1-occlusion", "Sc-I (occlusion)"},
                                                           {"sc2-crossings", "Sc-II (crossings)"},
                                                           {"sc3-separated", "Sc-III (separated)"},
                                                           {"sc4-moderate", "Sc-IV (moderate)"}};
  const auto it = kNames.find(scenario);
  return it == kNames.end() ? scenario : it->second;
}

const eval::DetectorReplay* FindDetection(const ScenarioRun& run, const std::string& name) {
  for (size_t i = 0; i < run.detector_names.size(); ++i) {
    if (run.detector_names[i] == name) return &run.detection[i];
  }
  return nullptr;
}

const TrackingRun* FindTracking(const ScenarioRun& run, const std::string& detector, const std::string& association) {
  for (const TrackingRun& t : run.tracking) {
    if (t.detector == detector && association == config::AssociationMethodName(t.association)) return &t;
  }
  return nullptr;
}

// The detector names of the tracking runs, in their order.
std::vector<std::string> TrackingDetectors(const std::vector<ScenarioRun>& runs) {
  std::vector<std::string> names;
  if (runs.empty()) return names;
  for (const TrackingRun& t : runs.front().tracking) {
    if (names.empty() || names.back() != t.detector) names.push_back(t.detector);
  }
  return names;
}

std::string Histogram(const std::map<int, int64_t>& histogram) {
  int64_t total = 0;
  for (const auto& [n, count] : histogram) total += count;
  std::vector<std::string> parts;
  for (const auto& [n, count] : histogram) {
    parts.push_back(absl::StrFormat("%d: %d (%.1f%%)", n, count, total ? 100.0 * count / total : 0.0));
  }
  return absl::StrJoin(parts, ", ");
}

struct Means {
  double mota = 0.0, rmse = 0.0, idsw = 0.0;
  int cells = 0;
  void Add(double m, double r, double i) {
    mota += m;
    rmse += r;
    idsw += i;
    ++cells;
  }
  std::vector<std::string> Cells() const {
    if (cells == 0) return {"-", "-", "-"};
    return {Fixed(mota / cells, 3), Fixed(rmse / cells, 3), Fixed(idsw / cells, 1)};
  }
};

// Ours: mean over the tracking runs of `association` in the given scenarios.
Means OurMeans(const std::vector<ScenarioRun>& runs, const std::string& association,
               const std::vector<std::string>& scenarios) {
  Means means;
  for (const ScenarioRun& run : runs) {
    if (std::find(scenarios.begin(), scenarios.end(), run.name) == scenarios.end()) continue;
    for (const TrackingRun& t : run.tracking) {
      if (association != config::AssociationMethodName(t.association)) continue;
      means.Add(t.mot.mota, t.mot.rmse_m, static_cast<double>(t.mot.id_switches));
    }
  }
  return means;
}

Means PaperMeans(const std::string& association, const std::vector<std::string>& scenarios) {
  Means means;
  for (const PaperTrackingCell& cell : PaperTableIII()) {
    if (cell.association != association) continue;
    if (std::find(scenarios.begin(), scenarios.end(), cell.scenario) == scenarios.end()) continue;
    means.Add(cell.mota, cell.rmse_m, cell.id_switches);
  }
  return means;
}

// The paper's four scenarios, in its order.
const std::vector<std::string>& AllFour() { return sim::TrackingScenarioNames(); }

const std::vector<std::string>& WithoutSeparated() {
  static const auto* names = new std::vector<std::string>{"sc1-occlusion", "sc2-crossings", "sc4-moderate"};
  return *names;
}

std::string FindingVerdict(bool holds) { return holds ? "**holds**" : "**does not hold**"; }

}  // namespace

std::string FormatScenarioFacts(const ExperimentResults& results) {
  std::vector<std::vector<std::string>> rows;
  std::vector<const ScenarioRun*> runs = {&results.flight};
  for (const ScenarioRun& run : results.tracking) runs.push_back(&run);
  for (const ScenarioRun* run : runs) {
    const sim::SeparationStats& s = run->stats.separation();
    for (const sim::TargetStats& t : run->stats.targets()) {
      std::string gaps = "-";
      if (!t.gap_lengths_scans.empty()) {
        gaps = absl::StrFormat("%d, %.1f-%.1f s", t.gap_lengths_scans.size(), t.shortest_gap_s(), t.longest_gap_s());
      }
      std::string separation = "-";
      if (s.scans > 0) {
        separation = absl::StrFormat("%.1f-%.1f m, <3 m %.0f%%, >5 m %.0f%%", s.min_m, s.max_m,
                                     100.0 * s.scans_below_3m / s.scans, 100.0 * s.scans_above_5m / s.scans);
      }
      rows.push_back({run->name, absl::StrCat(run->num_scans), absl::StrCat(t.target_id),
                      absl::StrFormat("%.1f%%", t.scans ? 100.0 * t.visible_scans / t.scans : 0.0),
                      t.visible_scans ? absl::StrFormat("%.1f-%.1f", t.min_range_m, t.max_range_m) : "-",
                      Fixed(t.mean_returns(), 2), gaps, separation});
    }
  }
  return MarkdownTable({"scenario", "scans", "target", "visible", "range m", "returns/scan", "visibility gaps",
                        "separation"},
                       rows);
}

std::string FormatTableI(const ScenarioRun& flight) {
  std::vector<std::vector<std::string>> rows;
  for (const PaperDetectionRow& paper : PaperTableI()) {
    const eval::DetectorReplay* ours = FindDetection(flight, paper.config);
    if (ours == nullptr) continue;
    const eval::DetectionMetrics& m = ours->metrics;
    rows.push_back({paper.config, absl::StrCat(m.tp), absl::StrCat(m.fp), absl::StrCat(m.fn),
                    Fixed(m.precision(), 3), Fixed(m.recall(), 3), Fixed(m.f1(), 3),
                    Fixed(100.0 * m.detection_rate(), 1), Fixed(m.rmse(), 3),
                    absl::StrFormat("%d / %d / %d", paper.tp, paper.fp, paper.fn), Fixed(paper.precision, 3),
                    Fixed(paper.recall, 3), Fixed(paper.detection_percent, 1), Fixed(paper.rmse_m, 2)});
  }
  std::string out = MarkdownTable({"cfg", "TP", "FP", "FN", "Prec", "Rec", "F1", "Det%", "RMSE m",
                                   "paper TP/FP/FN", "paper Prec", "paper Rec", "paper Det%", "paper RMSE m"},
                                  rows);
  if (const eval::DetectorReplay* any = flight.detection.empty() ? nullptr : &flight.detection.front()) {
    absl::StrAppend(&out, "\nReturns per scan on the visible target (exact, from the ray caster; ",
                    any->metrics.visible_targets, " visible target-scans): ",
                    Histogram(any->metrics.returns_histogram), ".\n");
  }
  return out;
}

std::string FormatMinPtsSweep(const ScenarioRun& flight) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < flight.detector_names.size(); ++i) {
    if (!absl::StartsWith(flight.detector_names[i], "MR min_pts")) continue;
    const eval::DetectionMetrics& m = flight.detection[i].metrics;
    rows.push_back({flight.detector_names[i], absl::StrCat(m.tp), absl::StrCat(m.fp), Fixed(m.precision(), 3),
                    Fixed(m.recall(), 3), Fixed(m.f1(), 3), Fixed(100.0 * m.detection_rate(), 1),
                    Fixed(m.rmse(), 3)});
  }
  return MarkdownTable({"config", "TP", "FP", "Prec", "Rec", "F1", "Det%", "RMSE m"}, rows);
}

std::string FormatTrackingDetection(const std::vector<ScenarioRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const ScenarioRun& run : runs) {
    for (size_t i = 0; i < run.detection.size(); ++i) {
      const eval::DetectionMetrics& m = run.detection[i].metrics;
      rows.push_back({PaperName(run.name), run.detector_names[i], absl::StrCat(m.tp), absl::StrCat(m.fp),
                      absl::StrCat(m.fn), Fixed(m.precision(), 3), Fixed(m.recall(), 3),
                      Fixed(100.0 * m.detection_rate(), 1), Fixed(m.rmse(), 3)});
    }
  }
  return MarkdownTable({"scenario", "det", "TP", "FP", "FN", "Prec", "Rec", "Det%", "RMSE m"}, rows);
}

std::string FormatTableIII(const std::vector<ScenarioRun>& runs) {
  std::vector<std::string> header = {"det", "assoc"};
  for (const ScenarioRun& run : runs) {
    for (const char* metric : {"MOTA", "RMSE", "ID", "MOTP", "IDF1"}) {
      header.push_back(absl::StrCat(PaperName(run.name).substr(0, PaperName(run.name).find(' ')), " ", metric));
    }
  }
  std::vector<std::vector<std::string>> rows;
  for (const std::string& detector : TrackingDetectors(runs)) {
    for (const char* association : kAssociations) {
      std::vector<std::string> row = {detector, association};
      for (const ScenarioRun& run : runs) {
        const TrackingRun* t = FindTracking(run, detector, association);
        if (t == nullptr) {
          row.insert(row.end(), {"-", "-", "-", "-", "-"});
          continue;
        }
        row.insert(row.end(), {Fixed(t->mot.mota, 3), Fixed(t->mot.rmse_m, 3), absl::StrCat(t->mot.id_switches),
                               Fixed(t->mot.motp_m, 3), Fixed(t->mot.idf1, 3)});
      }
      rows.push_back(std::move(row));
    }
  }
  return MarkdownTable(header, rows);
}

std::string FormatPaperTableIII() {
  std::vector<std::string> header = {"det", "assoc"};
  for (const std::string& scenario : AllFour()) {
    const std::string short_name = PaperName(scenario).substr(0, PaperName(scenario).find(' '));
    for (const char* metric : {"MOTA", "RMSE", "ID"}) header.push_back(absl::StrCat(short_name, " ", metric));
  }
  std::vector<std::vector<std::string>> rows;
  for (const char* detector : {"A_s", "B_s", "C_s"}) {
    for (const char* association : kAssociations) {
      std::vector<std::string> row = {detector, association};
      for (const std::string& scenario : AllFour()) {
        const std::optional<PaperTrackingCell> cell = FindPaperTrackingCell(detector, association, scenario);
        row.insert(row.end(), {Fixed(cell->mota, 3), Fixed(cell->rmse_m, 3), absl::StrCat(cell->id_switches)});
      }
      rows.push_back(std::move(row));
    }
  }
  return MarkdownTable(header, rows);
}

std::string FormatAggregates(const std::vector<ScenarioRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const ScenarioRun& run : runs) {
    for (const char* association : kAssociations) {
      std::vector<std::string> row = {PaperName(run.name), association};
      for (const std::string& cell : OurMeans(runs, association, {run.name}).Cells()) row.push_back(cell);
      for (const std::string& cell : PaperMeans(association, {run.name}).Cells()) row.push_back(cell);
      rows.push_back(std::move(row));
    }
  }
  for (const auto& [label, scenarios] :
       {std::pair<std::string, const std::vector<std::string>*>{"all four scenarios", &AllFour()},
        std::pair<std::string, const std::vector<std::string>*>{"Sc-I, Sc-II, Sc-IV", &WithoutSeparated()}}) {
    for (const char* association : kAssociations) {
      std::vector<std::string> row = {absl::StrCat("**mean over ", label, "**"), association};
      for (const std::string& cell : OurMeans(runs, association, *scenarios).Cells()) row.push_back(cell);
      for (const std::string& cell : PaperMeans(association, *scenarios).Cells()) row.push_back(cell);
      rows.push_back(std::move(row));
    }
  }
  return MarkdownTable({"scope (means over the detection configs)", "assoc", "MOTA", "RMSE m", "ID", "paper MOTA",
                        "paper RMSE m", "paper ID"},
                       rows) +
         "\nThe paper's note \"JPDA reduces switches by 64% (mean 4.4 to 1.6 across Sc-I, Sc-II, Sc-IV)\" matches "
         "its table only as the mean over all four scenarios (12 cells per method, Sc-III's zeros included): "
         "over Sc-I, Sc-II, Sc-IV alone its table gives 5.9 and 2.1, as the last rows show. Its \"MOTA cost of "
         "0.003 (0.573 to 0.570)\" and RMSE \"0.676 m to 0.686 m\" are likewise the means over all four (over "
         "Sc-I, Sc-II, Sc-IV: MOTA 0.588 to 0.585, RMSE 0.651 to 0.663).\n";
}

namespace {

// Across Table I's configurations, as the paper compares them: S1 beside the
// best config without Layer 3. Empty when either did not run.
std::string Layer3AcrossConfigs(const ScenarioRun& flight) {
  const eval::DetectorReplay* s1 = FindDetection(flight, "S1");
  double best_plain_recall = -1.0;
  std::string best_plain;
  for (const char* name : {"O", "A", "B", "C", "D"}) {
    const eval::DetectorReplay* r = FindDetection(flight, name);
    if (r != nullptr && r->metrics.recall() > best_plain_recall) {
      best_plain_recall = r->metrics.recall();
      best_plain = name;
    }
  }
  if (s1 == nullptr || best_plain.empty()) return "";
  return absl::StrFormat(
      " Across Table I's configurations, as the paper compares them (min_pts and eps0 "
      "differ too): S1 (min_pts 1, Layer 3) recall %.3f at precision %.3f; the best "
      "without Layer 3, %s, recall %.3f at precision %.3f.",
      s1->metrics.recall(), s1->metrics.precision(), best_plain, best_plain_recall,
      FindDetection(flight, best_plain)->metrics.precision());
}

// Finding 1: Layer 3 at min_pts 1-2, from the sweep, where it is the only
// change (Table I's configs differ in eps0, voxel and min_pts as well).
std::string Layer3Finding(const ScenarioRun& flight) {
  std::vector<std::string> pairs;
  bool layer3_holds = true;
  for (const int min_pts : {1, 2}) {
    const eval::DetectorReplay* on = FindDetection(flight, absl::StrCat("MR min_pts ", min_pts, " L3 on"));
    const eval::DetectorReplay* off = FindDetection(flight, absl::StrCat("MR min_pts ", min_pts, " L3 off"));
    if (on == nullptr || off == nullptr) continue;
    layer3_holds = layer3_holds && on->metrics.recall() > off->metrics.recall() &&
                   on->metrics.precision() >= off->metrics.precision() - 0.05;
    pairs.push_back(absl::StrFormat("%s min_pts %d, Layer 3 takes recall %.3f -> %.3f and precision %.3f -> %.3f",
                                    pairs.empty() ? "At" : "at", min_pts, off->metrics.recall(), on->metrics.recall(),
                                    off->metrics.precision(), on->metrics.precision()));
  }
  if (pairs.size() != 2) {
    return "- *Layer 3 raises recall at minPts 1-2 without wrecking precision*: not evaluated (the min_pts 1 and 2 "
           "sweep pairs did not run).\n";
  }
  return absl::StrFormat(
             "- *Layer 3 raises recall at minPts 1-2 without wrecking precision* (rule, from the "
             "sweep, where Layer 3 is the only change: at min_pts 1 and at min_pts 2, a higher "
             "recall with Layer 3 than without, at a precision lower by at most 0.05): %s. %s.",
             FindingVerdict(layer3_holds), absl::StrJoin(pairs, "; ")) +
         Layer3AcrossConfigs(flight) + "\n";
}

// Finding 2: B's RMSE against every other Table I config's.
std::string PermissiveBFinding(const ScenarioRun& flight) {
  const eval::DetectorReplay* b = FindDetection(flight, "B");
  double worst_other = 0.0;
  int others = 0;
  for (const PaperDetectionRow& row : PaperTableI()) {
    const eval::DetectorReplay* r = FindDetection(flight, row.config);
    if (r == nullptr || row.config == "B") continue;
    worst_other = std::max(worst_other, r->metrics.rmse());
    ++others;
  }
  if (b == nullptr || others == 0) {
    return "- *The permissive config B has by far the worst RMSE*: not evaluated (B or the other Table I configs "
           "did not run).\n";
  }
  return absl::StrFormat(
      "- *The permissive config B has by far the worst RMSE* (rule: B's RMSE > 1.5 x every "
      "other config's): %s. B %.3f m, worst other %.3f m (paper: 2.30 m vs <= 0.77 m). Our "
      "RMSE is over true positives within the 2 m match distance, so it cannot reach the "
      "paper's 2.30 m; B's failure shows here as %d false positives instead.\n",
      FindingVerdict(b->metrics.rmse() > 1.5 * worst_other), b->metrics.rmse(), worst_other, b->metrics.fp);
}

// Finding 3: identity switches per scenario, summed over the detection
// configs. Empty without tracking runs.
std::string SwitchFinding(const std::vector<ScenarioRun>& runs) {
  if (runs.empty()) return "";
  std::vector<std::string> parts;
  bool holds = true;
  for (const ScenarioRun& run : runs) {
    int64_t hungarian = 0, jpda = 0;
    for (const TrackingRun& t : run.tracking) {
      if (t.association == v1::ASSOCIATION_HUNGARIAN) hungarian += t.mot.id_switches;
      if (t.association == v1::ASSOCIATION_JPDA) jpda += t.mot.id_switches;
    }
    const bool separated = run.name == "sc3-separated";
    holds = holds && (separated ? jpda == hungarian : jpda < hungarian);
    parts.push_back(absl::StrFormat("%s Hungarian %d, JPDA %d", PaperName(run.name), hungarian, jpda));
  }
  return absl::StrFormat(
      "- *JPDA has fewer identity switches than Hungarian in Sc-I/II/IV and equal in Sc-III* "
      "(rule: sums over the detection configs, strictly fewer in each of Sc-I, II, IV, equal "
      "in Sc-III): %s. %s.\n",
      FindingVerdict(holds), absl::StrJoin(parts, "; "));
}

}  // namespace

std::string FormatFindings(const ScenarioRun& flight, const std::vector<ScenarioRun>& runs) {
  return Layer3Finding(flight) + PermissiveBFinding(flight) + SwitchFinding(runs);
}

std::string FormatTrackerComparison(const ScenarioRun& flight, const std::vector<ScenarioRun>& tracking) {
  std::vector<const ScenarioRun*> runs = {&flight};
  for (const ScenarioRun& run : tracking) runs.push_back(&run);
  // The associations in the order they ran.
  std::vector<v1::AssociationMethod> methods;
  for (const ScenarioRun* run : runs) {
    for (const TrackingRun& t : run->tracking) {
      if (std::find(methods.begin(), methods.end(), t.association) == methods.end()) methods.push_back(t.association);
    }
  }
  if (methods.empty()) return "No tracking runs.\n";
  std::vector<std::string> header = {"scenario", "det"};
  for (v1::AssociationMethod m : methods) {
    const std::string name(config::AssociationMethodName(m));
    header.insert(header.end(), {name + " MOTA", name + " IDF1", name + " ID"});
  }
  std::vector<std::vector<std::string>> rows;
  for (const ScenarioRun* run : runs) {
    std::vector<std::string> detectors;
    for (const TrackingRun& t : run->tracking) {
      if (std::find(detectors.begin(), detectors.end(), t.detector) == detectors.end()) detectors.push_back(t.detector);
    }
    for (const std::string& detector : detectors) {
      std::vector<std::string> row = {PaperName(run->name), detector};
      for (v1::AssociationMethod m : methods) {
        const TrackingRun* t = FindTracking(*run, detector, std::string(config::AssociationMethodName(m)));
        if (t == nullptr) {
          row.insert(row.end(), {"-", "-", "-"});
        } else {
          row.insert(row.end(), {absl::StrFormat("%.3f", t->mot.mota), absl::StrFormat("%.3f", t->mot.idf1),
                                 absl::StrCat(t->mot.id_switches)});
        }
      }
      rows.push_back(std::move(row));
    }
  }
  std::string out = report::MarkdownTable(header, rows);
  // The bars: identity switches summed over the detectors per scenario, and
  // the mean MOTA over Sc-I, Sc-II and Sc-IV.
  out += "\nSums over the detectors (identity switches) and means over Sc-I, Sc-II, Sc-IV (MOTA):\n\n";
  for (v1::AssociationMethod m : methods) {
    std::vector<std::string> parts;
    double mota = 0.0;
    int n = 0;
    for (const ScenarioRun& run : tracking) {
      if (run.name == "sc3-separated") continue;
      int64_t switches = 0;
      for (const TrackingRun& t : run.tracking) {
        if (t.association != m) continue;
        switches += t.mot.id_switches;
        mota += t.mot.mota;
        ++n;
      }
      parts.push_back(absl::StrFormat("%s %d", PaperName(run.name), switches));
    }
    absl::StrAppendFormat(&out, "- %s: identity switches %s; mean MOTA %.3f\n", config::AssociationMethodName(m),
                          absl::StrJoin(parts, ", "), n > 0 ? mota / n : 0.0);
  }
  return out;
}

std::string FormatReport(const ExperimentResults& results) {
  std::string out = "# The paper's experiments, regenerated\n\n";
  absl::StrAppendFormat(&out,
                        "Command: `%s`%s. Seed %d. Wall time %.0f s. Every figure below comes from the logs in "
                        "`logs/` (the project's recorded-log format) and can be reproduced with "
                        "`uavtrack_detect` and `uavtrack_track` on them.\n\n",
                        results.command, results.quick ? " (**quick mode**: short prefixes of every scenario; "
                                                         "the numbers are not comparable with the paper's)"
                                                       : "",
                        results.seed, results.seconds);
  out += "## The scenarios as simulated\n\n";
  out += FormatScenarioFacts(results);
  out += "\n## Table I: detection on the flight (ours beside the paper's)\n\n";
  out += "Match distance 2 m; the paper's flight is real data with 628 visible scans, ours is the simulated "
         "stand-in.\n\n";
  out += FormatTableI(results.flight);
  out += "\n### minPts sweep: MR with min_pts 1-4, Layer 3 on and off\n\n";
  out += FormatMinPtsSweep(results.flight);
  out += "\n## Detection on the tracking scenarios (what the tracker is given)\n\n";
  out += "Per target-scan, 2 m match distance; occluded target-scans are not counted here.\n\n";
  out += FormatTrackingDetection(results.tracking);
  out += "\n## Table III: tracking (ours)\n\n";
  out += "Confirmed tracks scored with CLEAR MOT at 2 m against every target-scan, occluded ones included; RMSE "
         "and MOTP over the matches; ID = identity switches.\n\n";
  out += FormatTableIII(results.tracking);
  out += "\n### The paper's Table III\n\n";
  out += FormatPaperTableIII();
  out += "\n### Aggregates, ours beside the paper's\n\n";
  out += FormatAggregates(results.tracking);
  out += "\n## The trackers compared: M of N beside existence\n\n";
  out += "The paper's tracker (M-of-N confirmation and a dormancy clock; Hungarian and JPDA) beside track "
         "existence (JIPDA and JIPDA*: P_D by range and the clutter density learned online; docs/tracking.md), "
         "on the same detections, the flight included.\n\n";
  out += FormatTrackerComparison(results.flight, results.tracking);
  out += "\n## The paper's findings, checked\n\n";
  out += FormatFindings(results.flight, results.tracking);
  out += "\n## XY trajectories (the paper's Fig. 3)\n\n";
  out += "The paper shows one figure, Sc-IV with JPDA: \"Ground-truth paths (dashed) and JPDA track estimates "
         "(solid) are overlaid for both UAVs. JPDA successfully maintains correct track identities throughout "
         "intermittent proximity events\". Ours, for every scenario and both methods (detector A_s; confirmed "
         "tracks; one colour per track id, a new colour is a new identity):\n\n";
  for (size_t i = 0; i < results.tracking.size() && i < results.figures.size(); ++i) {
    absl::StrAppend(&out, "### ", PaperName(results.tracking[i].name), "\n\n");
    for (const std::string& figure : results.figures[i]) absl::StrAppend(&out, "![", figure, "](", figure, ")\n");
    out += "\n";
  }
  out += "## Why our numbers differ from the paper's\n\n";
  out += "- The paper's flight and its Gazebo scenarios are not public: our scenes, paths and sensor model are "
         "our own (README.md, \"Scenario presets\"), built to each scenario's stated purpose, not fitted to its "
         "numbers.\n"
         "- RMSE here is over matched pairs within the 2 m match distance (detections) or the 2 m MOT threshold "
         "(tracks), so it cannot exceed 2 m; the paper's RMSE definition is not stated and its B row (2.30 m) "
         "exceeds any match distance.\n"
         "- Our simulated centroids are exact up to the 2 cm range noise and the target's extent, so RMSE and "
         "MOTP come out well below the paper's 0.5-0.8 m.\n"
         "- Identity switches here include every re-acquisition under a new track id after a track was lost, "
         "which sparse detection makes common";
  double min_recall = 1.0, max_recall = 0.0;
  for (const ScenarioRun& run : results.tracking) {
    for (const eval::DetectorReplay& d : run.detection) {
      min_recall = std::min(min_recall, d.metrics.recall());
      max_recall = std::max(max_recall, d.metrics.recall());
    }
  }
  if (max_recall >= min_recall) {
    absl::StrAppendFormat(&out, " (recall %.2f-%.2f per target-scan in the tracking scenarios, above)", min_recall,
                          max_recall);
  }
  out += ".\n";
  return out;
}

}  // namespace uavtrack::experiment
