// The paper's tables and checks, computed from our runs and set beside the
// paper's own figures: the text of the experiment's report (markdown) and of
// its console summary.
#ifndef UAVTRACK_EXPERIMENT_PAPER_REPORT_H_
#define UAVTRACK_EXPERIMENT_PAPER_REPORT_H_

#include <string>
#include <vector>

#include "lib/experiment/scenario_run.h"

namespace uavtrack::experiment {

struct ExperimentResults {
  std::string command;  // as run, quoted in the report
  bool quick = false;
  uint64_t seed = 1;
  ScenarioRun flight;  // detection only: Table I and the minPts sweep
  std::vector<ScenarioRun> tracking;  // the tracking scenarios, in order
  // Per tracking scenario, the XY plots written (paths relative to the
  // report), one per association.
  std::vector<std::vector<std::string>> figures;
  double seconds = 0.0;  // wall time of the whole run
};

// What the scenarios turned out to be (ScenarioStats per scenario).
std::string FormatScenarioFacts(const ExperimentResults& results);

// Table I: each configuration of the flight that the paper's Table I has,
// ours beside the paper's; then the returns-per-scan histogram of the
// visible target.
std::string FormatTableI(const ScenarioRun& flight);

// The sweep rows of the flight ("MR min_pts N L3 on/off").
std::string FormatMinPtsSweep(const ScenarioRun& flight);

// The detectors' own metrics on each tracking scenario: what the tracker
// is given.
std::string FormatTrackingDetection(const std::vector<ScenarioRun>& runs);

// Every association on the flight and the tracking scenarios side by side
// (MOTA, IDF1, identity switches per detector), then per association the
// identity switches summed per scenario and the mean MOTA over Sc-I, II, IV.
std::string FormatTrackerComparison(const ScenarioRun& flight, const std::vector<ScenarioRun>& tracking);

// Table III in the paper's layout (rows detector x association, columns
// scenario), with MOTP and IDF1 added; then the paper's Table III.
std::string FormatTableIII(const std::vector<ScenarioRun>& runs);
std::string FormatPaperTableIII();

// Means over the detection configurations per scenario (the paper's
// aggregate rows), and the overall means over all four scenarios and over
// Sc-I, Sc-II, Sc-IV, ours and the paper's, each saying what it covers.
std::string FormatAggregates(const std::vector<ScenarioRun>& runs);

// The paper's qualitative findings, each checked against our numbers by a
// stated rule: "holds" or "does not hold", with the figures.
std::string FormatFindings(const ScenarioRun& flight, const std::vector<ScenarioRun>& runs);

// The whole report: the sections above, the figures beside the paper's
// Fig. 3, and what differs from the paper and why.
std::string FormatReport(const ExperimentResults& results);

}  // namespace uavtrack::experiment

#endif  // UAVTRACK_EXPERIMENT_PAPER_REPORT_H_
