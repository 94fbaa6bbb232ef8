// The report's text from small hand-made runs whose figures are worked out by
// hand: tables are read back cell by cell, findings by their verdicts.
#include "lib/experiment/paper_report.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/eval/detection_metrics.h"
#include "lib/eval/detector_replay.h"
#include "lib/eval/mot_metrics.h"
#include "lib/experiment/scenario_run.h"
#include "tests/testing/markdown_cells.h"

namespace uavtrack::experiment {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::SizeIs;
using ::testing::StartsWith;

using Row = std::vector<std::string>;

// --- Reading tables back -----------------------------------------------------

// The trimmed cells of a markdown table line (escaped "\|" kept in a cell).
Row Cells(absl::string_view line) { return testing_util::MarkdownCells(line); }

// Every table line of `text` (starting with '|'), separators left out.
std::vector<Row> TableLines(const std::string& text) {
  std::vector<Row> rows;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (!absl::StartsWith(line, "|") || absl::StartsWith(line, "|--")) continue;
    rows.push_back(Cells(line));
  }
  return rows;
}

// The rows whose first cells are `key` (one or two cells).
std::vector<Row> RowsStartingWith(const std::vector<Row>& rows, const Row& key) {
  std::vector<Row> out;
  for (const Row& row : rows) {
    if (row.size() < key.size()) continue;
    if (std::equal(key.begin(), key.end(), row.begin())) out.push_back(row);
  }
  return out;
}

// The one row starting with `key`, without it.
Row OnlyRow(const std::vector<Row>& rows, const Row& key) {
  const std::vector<Row> found = RowsStartingWith(rows, key);
  EXPECT_THAT(found, SizeIs(1)) << absl::StrJoin(key, " | ");
  if (found.size() != 1) return {};
  return Row(found[0].begin() + static_cast<std::ptrdiff_t>(key.size()), found[0].end());
}

// The line of `text` that contains `needle`.
std::string LineWith(const std::string& text, absl::string_view needle) {
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    if (absl::StrContains(line, needle)) return std::string(line);
  }
  ADD_FAILURE() << "no line with \"" << needle << "\" in:\n" << text;
  return "";
}

// --- Hand-made runs ----------------------------------------------------------

eval::DetectorReplay DetectorResult(int64_t tp, int64_t fp, int64_t fn, double rmse = 0.0, int64_t visible_frames = 0,
                               int64_t detected_frames = 0) {
  eval::DetectorReplay replay;
  replay.metrics.tp = tp;
  replay.metrics.fp = fp;
  replay.metrics.fn = fn;
  replay.metrics.sum_squared_error = rmse * rmse * static_cast<double>(tp);
  replay.metrics.visible_frames = visible_frames;
  replay.metrics.detected_frames = detected_frames;
  return replay;
}

ScenarioRun Flight(std::vector<std::pair<std::string, eval::DetectorReplay>> detectors) {
  ScenarioRun run;
  run.name = "flight";
  run.num_scans = 100;
  for (auto& [name, replay] : detectors) {
    run.detector_names.push_back(name);
    run.detection.push_back(std::move(replay));
  }
  return run;
}

struct Mot {
  double mota, rmse;
  int64_t idsw;
};

TrackingRun Tracking(const std::string& detector, v1::AssociationMethod association, const Mot& m) {
  TrackingRun t;
  t.detector = detector;
  t.association = association;
  t.mot.mota = m.mota;
  t.mot.rmse_m = m.rmse;
  t.mot.id_switches = m.idsw;
  return t;
}

// A tracking scenario with detectors A_s, B_s, C_s, detector-major then
// association as RunScenario orders them; hungarian[d] and jpda[d] per
// detector.
ScenarioRun Scenario(const std::string& name, const std::vector<Mot>& hungarian, const std::vector<Mot>& jpda) {
  EXPECT_EQ(hungarian.size(), jpda.size());
  static const char* const kDetectors[] = {"A_s", "B_s", "C_s"};
  ScenarioRun run;
  run.name = name;
  run.num_scans = 50;
  for (size_t d = 0; d < hungarian.size(); ++d) {
    run.detector_names.push_back(kDetectors[d]);
    run.detection.emplace_back();
    run.tracking.push_back(Tracking(kDetectors[d], v1::ASSOCIATION_HUNGARIAN, hungarian[d]));
    run.tracking.push_back(Tracking(kDetectors[d], v1::ASSOCIATION_JPDA, jpda[d]));
  }
  return run;
}

// Only the identity switches matter: per detector.
ScenarioRun Switches(const std::string& name, const std::vector<int64_t>& hungarian,
                     const std::vector<int64_t>& jpda) {
  std::vector<Mot> h, j;
  for (const int64_t n : hungarian) h.push_back({0.5, 0.3, n});
  for (const int64_t n : jpda) j.push_back({0.5, 0.3, n});
  return Scenario(name, h, j);
}

// --- Table I -----------------------------------------------------------------

TEST(FormatTableITest, OursBesideThePapersForEachConfigFoundInTheirOrder) {
  eval::DetectorReplay mr = DetectorResult(10, 2, 5, 0.5, 20, 8);
  mr.metrics.visible_targets = 4;
  mr.metrics.returns_histogram = {{1, 3}, {2, 1}};
  // MR first, a sweep entry and an unknown name: the table follows the
  // paper's order and has only the paper's configs.
  const ScenarioRun flight = Flight({{"MR", mr},
                                     {"MR min_pts 1 L3 on", DetectorResult(1, 1, 1)},
                                     {"O", DetectorResult(3, 0, 12, 0.25, 20, 3)},
                                     {"X", DetectorResult(7, 7, 7)}});
  const std::string text = FormatTableI(flight);
  const std::vector<Row> rows = TableLines(text);
  ASSERT_THAT(rows, SizeIs(3)) << text;
  EXPECT_THAT(rows[0], ElementsAre("cfg", "TP", "FP", "FN", "Prec", "Rec", "F1", "Det%", "RMSE m", "paper TP/FP/FN",
                                   "paper Prec", "paper Rec", "paper Det%", "paper RMSE m"));
  // O: precision 3/3, recall 3/15, F1 6/18, 3 of 20 visible frames; the paper
  // gives no RMSE for O.
  EXPECT_THAT(rows[1], ElementsAre("O", "3", "0", "12", "1.000", "0.200", "0.333", "15.0", "0.250", "46 / 1 / 582",
                                   "0.979", "0.073", "7.5", "-"));
  // MR: 10/12, 10/15, 20/27, 8 of 20.
  EXPECT_THAT(rows[2], ElementsAre("MR", "10", "2", "5", "0.833", "0.667", "0.741", "40.0", "0.500",
                                   "318 / 36 / 310", "0.891", "0.804", "69.9", "0.63"));
  // The histogram of the first detector's metrics.
  EXPECT_THAT(text, HasSubstr("4 visible target-scans): 1: 3 (75.0%), 2: 1 (25.0%)."));
}

TEST(FormatTableITest, NoPaperConfigNoRowsAndNoDetectionNoHistogram) {
  const std::vector<Row> rows = TableLines(FormatTableI(Flight({{"X", DetectorResult(1, 0, 0)}})));
  EXPECT_THAT(rows, SizeIs(1));  // the header only
  const std::string empty = FormatTableI(Flight({}));
  EXPECT_THAT(TableLines(empty), SizeIs(1));
  EXPECT_THAT(empty, Not(HasSubstr("Returns per scan")));
}

TEST(FormatMinPtsSweepTest, OnlyTheSweepRows) {
  const ScenarioRun flight = Flight({{"MR", DetectorResult(9, 9, 9)},
                                     {"MR min_pts 1 L3 on", DetectorResult(4, 1, 6, 0.2, 10, 4)},
                                     {"MR min_pts 1 L3 off", DetectorResult(6, 6, 4, 0.3, 10, 5)}});
  const std::vector<Row> rows = TableLines(FormatMinPtsSweep(flight));
  ASSERT_THAT(rows, SizeIs(3));
  EXPECT_THAT(rows[1], ElementsAre("MR min_pts 1 L3 on", "4", "1", "0.800", "0.400", "0.533", "40.0", "0.200"));
  EXPECT_THAT(rows[2], ElementsAre("MR min_pts 1 L3 off", "6", "6", "0.500", "0.600", "0.545", "50.0", "0.300"));
}

// --- Table III ---------------------------------------------------------------

TEST(FormatTableIIITest, RowsPerDetectorAndAssociationColumnsPerScenario) {
  const std::vector<ScenarioRun> runs = {
      Scenario("sc1-occlusion", {{0.61, 0.21, 3}, {0.62, 0.22, 4}}, {{0.71, 0.31, 1}, {0.72, 0.32, 2}}),
      Scenario("sc4-moderate", {{0.41, 0.11, 5}, {0.42, 0.12, 6}}, {{0.51, 0.13, 0}, {0.52, 0.14, 7}})};
  const std::vector<Row> rows = TableLines(FormatTableIII(runs));
  ASSERT_THAT(rows, SizeIs(5));
  EXPECT_THAT(rows[0], ElementsAre("det", "assoc", "Sc-I MOTA", "Sc-I RMSE", "Sc-I ID", "Sc-I MOTP", "Sc-I IDF1",
                                   "Sc-IV MOTA", "Sc-IV RMSE", "Sc-IV ID", "Sc-IV MOTP", "Sc-IV IDF1"));
  EXPECT_THAT(rows[4], ElementsAre("B_s", "jpda", "0.720", "0.320", "2", "0.000", "0.000", "0.520", "0.140", "7",
                                   "0.000", "0.000"));
  EXPECT_THAT(rows[1], ElementsAre("A_s", "hungarian", "0.610", "0.210", "3", "0.000", "0.000", "0.410", "0.110",
                                   "5", "0.000", "0.000"));
}

TEST(FormatPaperTableIIITest, ThePapersCells) {
  const std::vector<Row> rows = TableLines(FormatPaperTableIII());
  ASSERT_THAT(rows, SizeIs(7));
  EXPECT_THAT(OnlyRow(rows, {"A_s", "hungarian"}),
              ElementsAre("0.628", "0.624", "4", "0.644", "0.760", "10", "0.556", "0.832", "0", "0.508", "0.500", "1"));
  EXPECT_THAT(OnlyRow(rows, {"C_s", "jpda"}),
              ElementsAre("0.612", "0.716", "0", "0.606", "0.740", "7", "0.544", "0.841", "0", "0.544", "0.600", "0"));
}

// --- Aggregates --------------------------------------------------------------

// Three detectors x two associations in each of the four scenarios; every
// mean below is worked out by hand from these.
std::vector<ScenarioRun> FourScenarios() {
  return {
      Scenario("sc1-occlusion", {{0.60, 0.2, 3}, {0.70, 0.3, 4}, {0.80, 0.4, 8}},
               {{0.65, 0.1, 0}, {0.75, 0.2, 1}, {0.85, 0.3, 0}}),
      Scenario("sc2-crossings", {{0.50, 0.3, 10}, {0.55, 0.3, 11}, {0.60, 0.6, 12}},
               {{0.60, 0.2, 5}, {0.60, 0.2, 6}, {0.63, 0.2, 4}}),
      Scenario("sc3-separated", {{0.90, 0.1, 0}, {0.90, 0.1, 0}, {0.93, 0.16, 0}},
               {{0.90, 0.1, 0}, {0.90, 0.1, 0}, {0.90, 0.1, 0}}),
      Scenario("sc4-moderate", {{0.40, 0.5, 1}, {0.50, 0.5, 2}, {0.30, 0.5, 1}},
               {{0.45, 0.3, 0}, {0.45, 0.3, 0}, {0.48, 0.3, 1}}),
  };
}

constexpr const char* kAllFour = "**mean over all four scenarios**";
constexpr const char* kThree = "**mean over Sc-I, Sc-II, Sc-IV**";

TEST(FormatAggregatesTest, PerScenarioMeansOursAndThePapers) {
  const std::string text = FormatAggregates(FourScenarios());
  const std::vector<Row> rows = TableLines(text);
  ASSERT_THAT(rows, SizeIs(1 + 8 + 4)) << text;
  EXPECT_THAT(rows[0], ElementsAre("scope (means over the detection configs)", "assoc", "MOTA", "RMSE m", "ID",
                                   "paper MOTA", "paper RMSE m", "paper ID"));
  // Ours: means over the three detectors. The paper's: its aggregate rows.
  EXPECT_THAT(OnlyRow(rows, {"Sc-I (occlusion)", "hungarian"}),
              ElementsAre("0.700", "0.300", "5.0", "0.627", "0.664", "5.3"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-I (occlusion)", "jpda"}),
              ElementsAre("0.750", "0.200", "0.3", "0.610", "0.702", "0.0"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-II (crossings)", "hungarian"}),
              ElementsAre("0.550", "0.400", "11.0", "0.629", "0.777", "11.3"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-II (crossings)", "jpda"}),
              ElementsAre("0.610", "0.200", "5.0", "0.605", "0.732", "6.3"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-III (separated)", "hungarian"}),
              ElementsAre("0.910", "0.120", "0.0", "0.528", "0.752", "0.0"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-III (separated)", "jpda"}),
              ElementsAre("0.900", "0.100", "0.0", "0.527", "0.755", "0.0"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-IV (moderate)", "hungarian"}),
              ElementsAre("0.400", "0.500", "1.3", "0.507", "0.510", "1.0"));
  EXPECT_THAT(OnlyRow(rows, {"Sc-IV (moderate)", "jpda"}),
              ElementsAre("0.460", "0.300", "0.3", "0.539", "0.555", "0.0"));
}

TEST(FormatAggregatesTest, OverallMeansOverFourAndOverThreeScenarios) {
  const std::vector<Row> rows = TableLines(FormatAggregates(FourScenarios()));
  // All four, Hungarian: MOTA 7.68/12, RMSE 3.96/12, ID 52/12; the paper's
  // ID 53/12 = 4.4.
  EXPECT_THAT(OnlyRow(rows, {kAllFour, "hungarian"}), ElementsAre("0.640", "0.330", "4.3", "0.573", "0.676", "4.4"));
  // JPDA: 8.16/12, 2.4/12, 17/12; the paper's 19/12 = 1.6.
  EXPECT_THAT(OnlyRow(rows, {kAllFour, "jpda"}), ElementsAre("0.680", "0.200", "1.4", "0.570", "0.686", "1.6"));
  // Sc-I, II, IV, Hungarian: 4.95/9, 3.6/9, 52/9; the paper's 53/9 = 5.9.
  EXPECT_THAT(OnlyRow(rows, {kThree, "hungarian"}), ElementsAre("0.550", "0.400", "5.8", "0.588", "0.651", "5.9"));
  // JPDA: 5.46/9, 2.1/9, 17/9; the paper's 19/9 = 2.1.
  EXPECT_THAT(OnlyRow(rows, {kThree, "jpda"}), ElementsAre("0.607", "0.233", "1.9", "0.585", "0.663", "2.1"));
}

TEST(FormatAggregatesTest, ThePapersNoteIsExplained) {
  const std::string text = FormatAggregates(FourScenarios());
  EXPECT_THAT(text, HasSubstr("mean 4.4 to 1.6"));
  EXPECT_THAT(text, HasSubstr("5.9 and 2.1"));
}

TEST(FormatAggregatesTest, ScenariosMissingFromTheRunsGiveNoOursButThePapers) {
  // Only Sc-III run: the three-scenario mean has none of ours.
  const std::vector<ScenarioRun> runs = {FourScenarios()[2]};
  const std::vector<Row> rows = TableLines(FormatAggregates(runs));
  ASSERT_THAT(rows, SizeIs(1 + 2 + 4));
  EXPECT_THAT(OnlyRow(rows, {kThree, "jpda"}), ElementsAre("-", "-", "-", "0.585", "0.663", "2.1"));
  EXPECT_THAT(OnlyRow(rows, {kAllFour, "hungarian"}), ElementsAre("0.910", "0.120", "0.0", "0.573", "0.676", "4.4"));
  // An unknown scenario has ours but no paper figures.
  const std::vector<Row> other = TableLines(FormatAggregates({Switches("sc9-other", {2}, {1})}));
  EXPECT_THAT(OnlyRow(other, {"sc9-other", "jpda"}), ElementsAre("0.500", "0.300", "1.0", "-", "-", "-"));
}

// --- Findings ----------------------------------------------------------------

constexpr const char* kLayer3 = "*Layer 3 raises recall";
constexpr const char* kPermissive = "*The permissive config B";
constexpr const char* kSwitches = "*JPDA has fewer identity switches";
constexpr const char* kHolds = "**holds**";
constexpr const char* kDoesNotHold = "**does not hold**";

// Recall O 0.05, A 0.03, C 0.04, D 0.10 (the best without Layer 3), S1 0.30,
// MR 0.80 at precision 80/90; RMSE B 1.8 m, the others at most 0.5 m.
std::vector<std::pair<std::string, eval::DetectorReplay>> FlightDetectors() {
  return {{"O", DetectorResult(5, 0, 95, 0.3)},     {"A", DetectorResult(3, 0, 97, 0.2)},
          {"B", DetectorResult(20, 50, 80, 1.8)},   {"C", DetectorResult(4, 0, 96, 0.4)},
          {"D", DetectorResult(10, 1, 90, 0.5)},    {"S1", DetectorResult(30, 10, 70, 0.45)},
          {"MR", DetectorResult(80, 10, 20, 0.35)},
          // The sweep: recall 0.5 -> 0.6 and precision 0.5 -> 0.8 at min_pts 1;
          // recall 0.3 -> 0.4, precision 0.6 -> 0.889 at min_pts 2.
          {"MR min_pts 1 L3 on", DetectorResult(60, 15, 40)}, {"MR min_pts 1 L3 off", DetectorResult(50, 50, 50)},
          {"MR min_pts 2 L3 on", DetectorResult(40, 5, 60)},  {"MR min_pts 2 L3 off", DetectorResult(30, 20, 70)}};
}

ScenarioRun FlightWith(const std::string& name, const eval::DetectorReplay& replay) {
  auto detectors = FlightDetectors();
  for (auto& [n, r] : detectors) {
    if (n == name) r = replay;
  }
  return Flight(detectors);
}

std::vector<ScenarioRun> SwitchRuns(std::vector<std::pair<int64_t, int64_t>> hungarian_jpda) {
  static const char* const kNames[] = {"sc1-occlusion", "sc2-crossings", "sc3-separated", "sc4-moderate"};
  std::vector<ScenarioRun> runs;
  for (size_t s = 0; s < hungarian_jpda.size(); ++s) {
    // Split over three detectors so that the finding must sum them.
    const auto [h, j] = hungarian_jpda[s];
    runs.push_back(Switches(kNames[s], {h / 2, h - h / 2, 0}, {0, j, 0}));
  }
  return runs;
}

TEST(FormatTrackingDetectionTest, OneRowPerScenarioAndDetector) {
  ScenarioRun run;
  run.name = "sc2-crossings";
  run.detector_names = {"A_s", "B_s"};
  run.detection.resize(2);
  run.detection[0].metrics.tp = 30;
  run.detection[0].metrics.fp = 10;
  run.detection[0].metrics.fn = 70;
  run.detection[1].metrics.tp = 60;
  run.detection[1].metrics.fn = 40;
  const std::string table = FormatTrackingDetection({run});
  std::vector<Row> rows;
  for (absl::string_view line : absl::StrSplit(table, '\n', absl::SkipEmpty())) rows.push_back(Cells(line));
  ASSERT_EQ(rows.size(), 4u);  // header, separator, two rows
  EXPECT_EQ(rows[2][0], "Sc-II (crossings)");
  EXPECT_EQ(rows[2][1], "A_s");
  EXPECT_EQ(rows[2][5], "0.750");  // precision 30 / 40
  EXPECT_EQ(rows[2][6], "0.300");  // recall 30 / 100
  EXPECT_EQ(rows[3][1], "B_s");
  EXPECT_EQ(rows[3][6], "0.600");
}

TEST(FormatFindingsTest, Layer3FindingHoldsAndFlips) {
  const std::vector<ScenarioRun> none;
  const std::string holds = LineWith(FormatFindings(Flight(FlightDetectors()), none), kLayer3);
  EXPECT_THAT(holds, HasSubstr(kHolds));
  EXPECT_THAT(holds, HasSubstr("At min_pts 1, Layer 3 takes recall 0.500 -> 0.600 and precision 0.500 -> 0.800"));
  EXPECT_THAT(holds, HasSubstr("at min_pts 2, Layer 3 takes recall 0.300 -> 0.400 and precision 0.600 -> 0.889"));
  // The paper's cross-configuration comparison, as context.
  EXPECT_THAT(holds, HasSubstr("S1 (min_pts 1, Layer 3) recall 0.300 at precision 0.750; the best without "
                               "Layer 3, B, recall 0.200 at precision 0.286."));

  // Layer 3 costing recall at min_pts 2 (0.3 -> 0.25): does not hold.
  const std::string costs =
      LineWith(FormatFindings(FlightWith("MR min_pts 2 L3 on", DetectorResult(25, 1, 75)), none), kLayer3);
  EXPECT_THAT(costs, HasSubstr(kDoesNotHold));
  // Equal recall is not a rise either.
  const std::string equal =
      LineWith(FormatFindings(FlightWith("MR min_pts 1 L3 on", DetectorResult(50, 10, 50)), none), kLayer3);
  EXPECT_THAT(equal, HasSubstr(kDoesNotHold));
  // Recall up but precision down by more than 0.05 (0.5 -> 0.4): wrecked.
  const std::string wrecked =
      LineWith(FormatFindings(FlightWith("MR min_pts 1 L3 on", DetectorResult(60, 90, 40)), none), kLayer3);
  EXPECT_THAT(wrecked, HasSubstr(kDoesNotHold));
  // Precision down by exactly the 0.05 allowed (0.5 -> 0.45 is within it).
  const std::string within =
      LineWith(FormatFindings(FlightWith("MR min_pts 1 L3 on", DetectorResult(54, 66, 46)), none), kLayer3);
  EXPECT_THAT(within, HasSubstr(kHolds));
}

TEST(FormatFindingsTest, Layer3FindingNeedsBothSweepPairs) {
  auto detectors = FlightDetectors();
  detectors.pop_back();  // no "MR min_pts 2 L3 off"
  const std::string text = FormatFindings(Flight(detectors), {});
  EXPECT_THAT(LineWith(text, kLayer3), HasSubstr("precision*: not evaluated"));
  EXPECT_THAT(LineWith(text, kLayer3), Not(HasSubstr(kHolds)));
}

TEST(FormatFindingsTest, PermissiveBFindingHoldsAndFlips) {
  const std::string holds = LineWith(FormatFindings(Flight(FlightDetectors()), {}), kPermissive);
  EXPECT_THAT(holds, HasSubstr(kHolds));
  EXPECT_THAT(holds, HasSubstr("B 1.800 m, worst other 0.500 m"));
  EXPECT_THAT(holds, HasSubstr("50 false positives"));

  // 0.74 m is not above 1.5 x 0.5 m.
  const std::string close = LineWith(FormatFindings(FlightWith("B", DetectorResult(20, 50, 80, 0.74)), {}), kPermissive);
  EXPECT_THAT(close, HasSubstr(kDoesNotHold));
  // Just above.
  const std::string above = LineWith(FormatFindings(FlightWith("B", DetectorResult(20, 50, 80, 0.76)), {}), kPermissive);
  EXPECT_THAT(above, HasSubstr(kHolds));
  // Without B, no such finding.
  EXPECT_THAT(FormatFindings(Flight({{"MR", DetectorResult(1, 1, 1)}}), {}),
              HasSubstr("worst RMSE*: not evaluated"));
  // B alone, nothing to compare it with: not "holds" by default.
  EXPECT_THAT(FormatFindings(Flight({{"B", DetectorResult(20, 50, 80, 1.8)}}), {}),
              HasSubstr("worst RMSE*: not evaluated"));
}

TEST(FormatFindingsTest, SwitchFindingHoldsWhenJpdaFewerInI_II_IVAndEqualInIII) {
  const std::string line = LineWith(FormatFindings(Flight({}), SwitchRuns({{5, 2}, {10, 4}, {0, 0}, {2, 1}})),
                                    kSwitches);
  EXPECT_THAT(line, HasSubstr(kHolds));
  EXPECT_THAT(line, HasSubstr("Sc-I (occlusion) Hungarian 5, JPDA 2; Sc-II (crossings) Hungarian 10, JPDA 4; "
                              "Sc-III (separated) Hungarian 0, JPDA 0; Sc-IV (moderate) Hungarian 2, JPDA 1."));
  // Equal but non-zero in Sc-III is still "equal".
  EXPECT_THAT(LineWith(FormatFindings(Flight({}), SwitchRuns({{5, 2}, {10, 4}, {3, 3}, {2, 1}})), kSwitches),
              HasSubstr(kHolds));
}

TEST(FormatFindingsTest, SwitchFindingFailsOnAnyScenario) {
  const std::vector<std::vector<std::pair<int64_t, int64_t>>> failing = {
      {{5, 5}, {10, 4}, {0, 0}, {2, 1}},  // Sc-I equal
      {{5, 2}, {4, 10}, {0, 0}, {2, 1}},  // Sc-II more
      {{5, 2}, {10, 4}, {0, 1}, {2, 1}},  // Sc-III not equal
      {{5, 2}, {10, 4}, {1, 0}, {2, 1}},  // Sc-III fewer is not equal either
      {{5, 2}, {10, 4}, {0, 0}, {0, 0}},  // Sc-IV equal
  };
  for (const auto& switches : failing) {
    const std::string line = LineWith(FormatFindings(Flight({}), SwitchRuns(switches)), kSwitches);
    EXPECT_THAT(line, HasSubstr(kDoesNotHold)) << line;
    EXPECT_THAT(line, Not(HasSubstr(kHolds))) << line;
  }
  // No tracking runs: no such finding.
  EXPECT_THAT(FormatFindings(Flight({}), {}), Not(HasSubstr(kSwitches)));
}

// --- The whole report --------------------------------------------------------

ExperimentResults Results(bool quick) {
  ExperimentResults results;
  results.command = "uavtrack_experiment --out=/tmp/x";
  results.quick = quick;
  results.seed = 42;
  results.seconds = 12.4;
  results.flight = Flight(FlightDetectors());
  results.tracking = {FourScenarios()[0], FourScenarios()[3]};
  results.figures = {{"figures/sc1-occlusion_hungarian.svg", "figures/sc1-occlusion_jpda.svg"},
                     {"figures/sc4-moderate_hungarian.svg", "figures/sc4-moderate_jpda.svg"}};
  return results;
}

TEST(FormatReportTest, HasEverySectionInOrder) {
  const ExperimentResults results = Results(false);
  const std::string report = FormatReport(results);
  EXPECT_THAT(report, StartsWith("# The paper's experiments, regenerated\n"));
  size_t at = 0;
  for (const char* heading :
       {"## The scenarios as simulated", "## Table I: detection on the flight", "### minPts sweep",
        "## Table III: tracking (ours)", "### The paper's Table III", "### Aggregates, ours beside the paper's",
        "## The paper's findings, checked", "## XY trajectories", "## Why our numbers differ from the paper's"}) {
    const size_t found = report.find(absl::StrCat("\n", heading), at);
    ASSERT_NE(found, std::string::npos) << heading;
    at = found + 1;
  }
  // Each section is the formatter's text.
  for (const std::string& part :
       {FormatScenarioFacts(results), FormatTableI(results.flight), FormatMinPtsSweep(results.flight),
        FormatTableIII(results.tracking), FormatPaperTableIII(), FormatAggregates(results.tracking),
        FormatFindings(results.flight, results.tracking)}) {
    EXPECT_THAT(report, HasSubstr(part));
  }
  EXPECT_THAT(report, HasSubstr("Command: `uavtrack_experiment --out=/tmp/x`. Seed 42. Wall time 12 s."));
  EXPECT_THAT(report, Not(HasSubstr("quick mode")));
}

TEST(FormatReportTest, LinksEveryFigureUnderItsScenario) {
  const ExperimentResults results = Results(false);
  const std::string report = FormatReport(results);
  const size_t sc1 = report.find("### Sc-I (occlusion)\n");
  const size_t sc4 = report.find("### Sc-IV (moderate)\n");
  ASSERT_NE(sc1, std::string::npos);
  ASSERT_NE(sc4, std::string::npos);
  EXPECT_LT(sc1, sc4);
  for (size_t i = 0; i < results.figures.size(); ++i) {
    for (const std::string& figure : results.figures[i]) {
      const size_t link = report.find(absl::StrCat("![", figure, "](", figure, ")\n"));
      ASSERT_NE(link, std::string::npos) << figure;
      if (i == 0) {
        EXPECT_GT(link, sc1);
        EXPECT_LT(link, sc4);
      } else {
        EXPECT_GT(link, sc4);
      }
    }
  }
}

TEST(FormatReportTest, MarksQuickMode) {
  const std::string report = FormatReport(Results(true));
  EXPECT_THAT(LineWith(report, "Command:"), HasSubstr("(**quick mode**"));
  EXPECT_THAT(report, HasSubstr("not comparable with the paper's"));
}

TEST(FormatReportTest, EmptyResultsStillHaveEverySection) {
  const std::string report = FormatReport(ExperimentResults{});
  for (const char* heading : {"## Table I", "## Table III", "### Aggregates", "## The paper's findings, checked",
                              "## XY trajectories"}) {
    EXPECT_THAT(report, HasSubstr(heading));
  }
  EXPECT_THAT(report, Not(HasSubstr("![")));
}

}  // namespace
}  // namespace uavtrack::experiment
