// The scenario families' experiment as figures: per group (family) and
// detector configuration, detection and tracking pooled over the group's
// scenarios of one seed set, the bars of the sparse regime checked on the
// report seeds, and every scenario's own numbers as CSV.
//
// How each figure is pooled, so that a row can be recomputed from the CSV:
// precision = sum TP / sum (TP + FP); recall = sum TP / sum visible
// target-scans; the ceiling = sum target-scans with at least one return /
// sum visible target-scans; recall of the ceiling = sum TP / sum
// target-scans with a return; false detections per scan = sum FP / sum
// scans; MOTA and IDF1 are means over the scenarios; identity switches
// summed; false tracks (confirmed tracks of which fewer than half the rows
// lie within 2 m of a target) per sensor-minute = sum false tracks / sum
// minutes, one sensor per scenario.
#ifndef UAVTRACK_EXPERIMENT_FAMILY_REPORT_H_
#define UAVTRACK_EXPERIMENT_FAMILY_REPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "lib/experiment/family_experiment.h"

namespace uavtrack::experiment {

struct FamilyTrackingScore {
  v1::AssociationMethod association = v1::ASSOCIATION_HUNGARIAN;
  int runs = 0;
  double mota = 0.0;  // mean over the scenarios
  double idf1 = 0.0;
  int64_t id_switches = 0;
  int64_t false_tracks = 0;
  double minutes = 0.0;
  double false_tracks_per_minute() const { return minutes > 0 ? false_tracks / minutes : 0.0; }
};

struct FamilyScore {
  std::string group;
  SeedSet set = SeedSet::kReport;
  std::string detector;
  int scenarios = 0;
  int64_t tp = 0, fp = 0, visible = 0, with_return = 0, scans = 0;
  int64_t early_fp = 0, early_scans = 0;
  // One per association run, in the experiment's order.
  std::vector<FamilyTrackingScore> tracking;

  double precision() const;
  double recall() const;
  double ceiling() const;
  double recall_of_ceiling() const;
  double false_positives_per_scan() const;
};

// Every (group, seed set, detector) that has scenarios, groups in the
// results' order, the tuning set before the report set.
std::vector<FamilyScore> ScoreFamilies(const FamilyExperimentResults& results);

// The same pooled over every family (not the paper's group), per seed set
// and detector: group "all families".
std::vector<FamilyScore> ScoreAllFamilies(const FamilyExperimentResults& results);

// The markdown report: what was run and on which seeds, the sparsity of
// the logs, the detection and tracking tables per seed set, the bars for
// `default_detector` on the report seeds (met or the number reached), the
// hovers, and every log's returns histogram. `command` and `seconds` as
// run.
std::string FormatFamilyReport(const FamilyExperimentResults& results, const std::string& default_detector,
                               const std::string& command, double seconds);

// One row per scenario, detector and association: the scenario's own
// counts and metrics (header first).
std::string FamilyRunsCsv(const FamilyExperimentResults& results);

}  // namespace uavtrack::experiment

#endif  // UAVTRACK_EXPERIMENT_FAMILY_REPORT_H_
