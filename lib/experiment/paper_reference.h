// The paper's published figures, as data: Table I (detection on the real
// flight) and Table III (tracking in the four simulated scenarios), so that
// the report can put each of our figures beside the paper's. Values are
// copied from docs/paper/paper.tex; NaN marks a value the paper does not
// give.
#ifndef UAVTRACK_EXPERIMENT_PAPER_REFERENCE_H_
#define UAVTRACK_EXPERIMENT_PAPER_REFERENCE_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "lib/experiment/scenario_run.h"

namespace uavtrack::experiment {

struct PaperDetectionRow {
  std::string config;  // O, A, B, C, D, S1, S4, MR
  int tp = 0, fp = 0, fn = 0;
  double precision = 0.0, recall = 0.0, detection_percent = 0.0;
  // Given for MR, S1 and B only (Sec. V-A); the others "below 0.65 m".
  double rmse_m = 0.0;
};

struct PaperTrackingCell {
  std::string detector;     // A_s, B_s, C_s
  std::string association;  // hungarian, jpda
  std::string scenario;     // sc1-occlusion ... sc4-moderate
  double mota = 0.0;
  double rmse_m = 0.0;
  int id_switches = 0;
};

// Table I, in the paper's row order.
const std::vector<PaperDetectionRow>& PaperTableI();

// Table III: 3 detectors x 2 associations x 4 scenarios.
const std::vector<PaperTrackingCell>& PaperTableIII();

std::optional<PaperDetectionRow> FindPaperDetectionRow(absl::string_view config);
std::optional<PaperTrackingCell> FindPaperTrackingCell(absl::string_view detector, absl::string_view association,
                                                      absl::string_view scenario);

// The detectors of each experiment, named as the tables name them.
// Table I's eight presets.
absl::StatusOr<std::vector<NamedDetector>> TableIDetectors();
// The minPts sweep: MR with min_pts 1-4, each with Layer 3 on and off
// ("MR min_pts 1 L3 on"), isolating what Layer 3 does at each min_pts.
absl::StatusOr<std::vector<NamedDetector>> MinPtsSweepDetectors();
// Table III's simulation presets A_s, B_s, C_s.
absl::StatusOr<std::vector<NamedDetector>> TableIIIDetectors();

}  // namespace uavtrack::experiment

#endif  // UAVTRACK_EXPERIMENT_PAPER_REFERENCE_H_
