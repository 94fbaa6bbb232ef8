// The transcribed tables are checked against the paper's LaTeX source itself:
// the tests parse Table I, Table II and Table III (and the RMSE values given
// only in the text) out of paper.tex and compare every number with
// PaperTableI() / PaperTableIII() and the presets, so a typo in either the
// transcription or a preset fails here.
#include "lib/experiment/paper_reference.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/config/detector_config.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::experiment {
namespace {

using ::testing::ElementsAre;
using ::testing::SizeIs;
using testing_util::IsOk;

// --- Reading the paper -------------------------------------------------------

// The repository root: UAVTRACK_SOURCE_DIR (set by ctest), else derived from
// this file's path so that the binary run by hand finds the paper too.
std::string SourceDir() {
  if (const char* dir = std::getenv("UAVTRACK_SOURCE_DIR"); dir != nullptr && *dir != '\0') return dir;
  absl::string_view file = __FILE__;
  if (absl::ConsumeSuffix(&file, "/tests/experiment/paper_reference_test.cc")) return std::string(file);
  return ".";
}

std::string PaperPath() { return SourceDir() + "/docs/paper/paper.tex"; }

// The environment `tabular` after `label`, from its first \midrule to
// \bottomrule (the body; `head` gets what precedes the first \midrule).
std::string TabularBody(const std::string& tex, const std::string& label, std::string* head = nullptr) {
  const size_t at = tex.find(label);
  EXPECT_NE(at, std::string::npos) << label;
  if (at == std::string::npos) return "";
  const size_t begin = tex.find("\\begin{tabular}", at);
  const size_t end = tex.find("\\end{tabular}", begin);
  EXPECT_NE(begin, std::string::npos) << label;
  EXPECT_NE(end, std::string::npos) << label;
  if (begin == std::string::npos || end == std::string::npos) return "";
  const std::string tabular = tex.substr(begin, end - begin);
  const size_t mid = tabular.find("\\midrule");
  const size_t bottom = tabular.rfind("\\bottomrule");
  EXPECT_NE(mid, std::string::npos) << label;
  EXPECT_NE(bottom, std::string::npos) << label;
  if (mid == std::string::npos || bottom == std::string::npos) return "";
  if (head != nullptr) *head = tabular.substr(0, mid);
  return tabular.substr(mid, bottom - mid);
}

// The rows of a tabular body, each a list of trimmed cells with the
// formatting removed: \rowcolor{..} and \cellcolor{..} dropped, \textbf{x}
// -> x, \textsubscript{s} -> _s, \midrule dropped. Rows may span lines; they
// end at "\\". Rows of one cell (\multicolumn captions) are left out.
std::vector<std::vector<std::string>> Rows(std::string body) {
  body = std::regex_replace(body, std::regex(R"(\\(rowcolor|cellcolor)\{[^}]*\})"), "");
  body = std::regex_replace(body, std::regex(R"(\\textbf\{([^}]*)\})"), "$1");
  body = std::regex_replace(body, std::regex(R"(\\textsubscript\{([^}]*)\})"), "_$1");
  body = std::regex_replace(body, std::regex(R"(\\midrule)"), "");
  std::vector<std::vector<std::string>> rows;
  for (absl::string_view row : absl::StrSplit(body, "\\\\")) {
    std::vector<std::string> cells;
    for (absl::string_view cell : absl::StrSplit(row, '&')) {
      cells.push_back(std::string(absl::StripAsciiWhitespace(cell)));
    }
    if (cells.size() > 1) rows.push_back(std::move(cells));
  }
  return rows;
}

double Number(const std::string& text) {
  double value = NAN;
  EXPECT_TRUE(absl::SimpleAtod(text, &value)) << "not a number: \"" << text << "\"";
  return value;
}

int Integer(const std::string& text) {
  int value = -1;
  EXPECT_TRUE(absl::SimpleAtoi(text, &value)) << "not an integer: \"" << text << "\"";
  return value;
}

// The paragraph of the results text that starts with `start`, up to the next
// \textit{ (the next paragraph's lead).
std::string Paragraph(const std::string& tex, const std::string& start) {
  const size_t at = tex.find(start);
  EXPECT_NE(at, std::string::npos) << start;
  if (at == std::string::npos) return "";
  const size_t next = tex.find("\\textit{", at + start.size());
  return tex.substr(at, next == std::string::npos ? std::string::npos : next - at);
}

// The RMSE a sentence gives: "RMSE 0.63\,m", "RMSE of 2.30\,m" or
// "0.77\,m RMSE"; NaN when there is none.
double RmseInText(const std::string& text) {
  static const std::regex kRmse(R"(RMSE (?:of )?([0-9]+\.[0-9]+)\\,m|([0-9]+\.[0-9]+)\\,m RMSE)");
  std::smatch match;
  if (!std::regex_search(text, match, kRmse)) return NAN;
  return Number(match[1].matched ? match[1].str() : match[2].str());
}

class PaperTexTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream in(PaperPath());
    if (!in) GTEST_SKIP() << "paper not found at " << PaperPath() << "; cannot check the transcription";
    std::stringstream text;
    text << in.rdbuf();
    tex_ = text.str();
    ASSERT_FALSE(tex_.empty());
  }

  std::string tex_;
};

// --- Table I -----------------------------------------------------------------

// Cfg, Name, eps0, minPts, v, (gap), TP, FP, FN, Prec, Rec, Det%.
constexpr size_t kTableICells = 12;

TEST_F(PaperTexTest, TableIEqualsThePaper) {
  const std::vector<std::vector<std::string>> rows = Rows(TabularBody(tex_, "\\label{tab:det_configs}"));
  ASSERT_THAT(rows, SizeIs(8));
  const std::vector<PaperDetectionRow>& ours = PaperTableI();
  ASSERT_THAT(ours, SizeIs(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::string>& cells = rows[i];
    ASSERT_THAT(cells, SizeIs(kTableICells)) << absl::StrJoin(cells, " | ");
    SCOPED_TRACE(cells[0]);
    EXPECT_EQ(ours[i].config, cells[0]) << "row " << i;
    EXPECT_EQ(ours[i].tp, Integer(cells[6]));
    EXPECT_EQ(ours[i].fp, Integer(cells[7]));
    EXPECT_EQ(ours[i].fn, Integer(cells[8]));
    EXPECT_DOUBLE_EQ(ours[i].precision, Number(cells[9]));
    EXPECT_DOUBLE_EQ(ours[i].recall, Number(cells[10]));
    EXPECT_DOUBLE_EQ(ours[i].detection_percent, Number(cells[11]));
    // The paper's own consistency: 628 visible frames = TP + FN.
    EXPECT_EQ(ours[i].tp + ours[i].fn, 628);
  }
}

TEST_F(PaperTexTest, TableIRmseIsTheTextsWhereGivenAndNanElsewhere) {
  const std::map<std::string, double> text_rmse = {
      {"MR", RmseInText(Paragraph(tex_, "\\textit{Config.~MR"))},
      {"S1", RmseInText(Paragraph(tex_, "\\textit{Config.~S1"))},
      {"B", RmseInText(Paragraph(tex_, "\\textit{Config.~B"))},
  };
  EXPECT_DOUBLE_EQ(text_rmse.at("MR"), 0.63);
  EXPECT_DOUBLE_EQ(text_rmse.at("S1"), 0.77);
  EXPECT_DOUBLE_EQ(text_rmse.at("B"), 2.30);
  // Table I's note gives B's too.
  const size_t note = tex_.find("Config~B:");
  ASSERT_NE(note, std::string::npos);
  EXPECT_DOUBLE_EQ(RmseInText(tex_.substr(note, 40)), text_rmse.at("B"));

  // The others are only "below 0.65 m": exactly the conservative list.
  const std::string conservative = Paragraph(tex_, "\\textit{Conservative configurations}");
  std::smatch list;
  ASSERT_TRUE(std::regex_search(conservative, list, std::regex(R"(\(([A-Z0-9, ]+)\))")));
  std::set<std::string> without_rmse;
  for (absl::string_view name : absl::StrSplit(list[1].str(), ',')) {
    without_rmse.insert(std::string(absl::StripAsciiWhitespace(name)));
  }
  EXPECT_EQ(without_rmse, (std::set<std::string>{"O", "A", "C", "D", "S4"}));
  EXPECT_TRUE(std::regex_search(conservative, std::regex(R"(RMSE\s+below\s+0\.65\\,m)"))) << conservative;

  for (const PaperDetectionRow& row : PaperTableI()) {
    SCOPED_TRACE(row.config);
    if (const auto it = text_rmse.find(row.config); it != text_rmse.end()) {
      EXPECT_DOUBLE_EQ(row.rmse_m, it->second);
    } else {
      EXPECT_TRUE(std::isnan(row.rmse_m)) << row.rmse_m;
      EXPECT_TRUE(without_rmse.count(row.config)) << "neither given nor called conservative";
    }
  }
}

TEST_F(PaperTexTest, TableIDetectorsHaveTheTablesParametersAndLayer3Flags) {
  const std::vector<std::vector<std::string>> rows = Rows(TabularBody(tex_, "\\label{tab:det_configs}"));
  ASSERT_THAT(rows, SizeIs(8));
  const absl::StatusOr<std::vector<NamedDetector>> detectors = TableIDetectors();
  ASSERT_THAT(detectors, IsOk());
  ASSERT_THAT(*detectors, SizeIs(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::string>& cells = rows[i];
    ASSERT_THAT(cells, SizeIs(kTableICells));
    const NamedDetector& d = (*detectors)[i];
    SCOPED_TRACE(d.name);
    EXPECT_EQ(d.name, cells[0]);
    EXPECT_DOUBLE_EQ(d.config.clustering().eps0(), Number(cells[2]));
    EXPECT_EQ(d.config.clustering().min_pts(), Integer(cells[3]));
    EXPECT_DOUBLE_EQ(d.config.clustering().voxel_size(), Number(cells[4]));
    EXPECT_DOUBLE_EQ(d.config.clustering().r_ref(), 10.0);  // the caption's r_ref
    // "$^*$Layer~3 enabled".
    EXPECT_EQ(d.config.consistency().enabled(), absl::StrContains(cells[1], "$^*$")) << cells[1];
  }
}

// --- Table II ----------------------------------------------------------------

TEST_F(PaperTexTest, TableIIIDetectorsHaveTableIIsParameters) {
  const std::vector<std::vector<std::string>> rows = Rows(TabularBody(tex_, "\\label{tab:sim_configs}"));
  ASSERT_THAT(rows, SizeIs(3));
  const absl::StatusOr<std::vector<NamedDetector>> detectors = TableIIIDetectors();
  ASSERT_THAT(detectors, IsOk());
  ASSERT_THAT(*detectors, SizeIs(3));
  for (size_t i = 0; i < rows.size(); ++i) {
    ASSERT_THAT(rows[i], SizeIs(5));
    const NamedDetector& d = (*detectors)[i];
    EXPECT_EQ(d.name, rows[i][0]);
    EXPECT_DOUBLE_EQ(d.config.clustering().eps0(), Number(rows[i][2])) << d.name;
    EXPECT_EQ(d.config.clustering().min_pts(), Integer(rows[i][3])) << d.name;
  }
}

// --- Table III ---------------------------------------------------------------

// Det, Assoc, then MOTA, RMSE, ID for each of the four scenarios.
constexpr size_t kTableIIICells = 14;
const char* const kScenarios[] = {"sc1-occlusion", "sc2-crossings", "sc3-separated", "sc4-moderate"};

std::string PaperDetector(const std::string& cell) { return cell + "_s"; }  // "A" -> "A_s"

std::string PaperAssociation(const std::string& cell) {
  if (cell == "Hung.") return "hungarian";
  if (cell == "JPDA") return "jpda";
  ADD_FAILURE() << "unknown association \"" << cell << "\"";
  return cell;
}

TEST_F(PaperTexTest, TableIIIEqualsThePaper) {
  std::string head;
  const std::vector<std::vector<std::string>> rows = Rows(TabularBody(tex_, "\\label{tab:mot_all}", &head));
  // The scenario columns are in the order the transcription assumes.
  size_t at = 0;
  for (const char* column : {"Sc-I:", "Sc-II:", "Sc-III:", "Sc-IV:"}) {
    const size_t found = head.find(column, at);
    ASSERT_NE(found, std::string::npos) << column;
    at = found + 1;
  }
  // Six rows, then the two aggregate rows ("--").
  ASSERT_THAT(rows, SizeIs(8));
  std::set<std::tuple<std::string, std::string, std::string>> checked;
  for (size_t r = 0; r < 6; ++r) {
    const std::vector<std::string>& cells = rows[r];
    ASSERT_THAT(cells, SizeIs(kTableIIICells)) << absl::StrJoin(cells, " | ");
    const std::string detector = PaperDetector(cells[0]);
    const std::string association = PaperAssociation(cells[1]);
    for (int s = 0; s < 4; ++s) {
      SCOPED_TRACE(absl::StrCat(detector, " ", association, " ", kScenarios[s]));
      const std::optional<PaperTrackingCell> cell = FindPaperTrackingCell(detector, association, kScenarios[s]);
      ASSERT_TRUE(cell.has_value());
      EXPECT_DOUBLE_EQ(cell->mota, Number(cells[2 + 3 * s]));
      EXPECT_DOUBLE_EQ(cell->rmse_m, Number(cells[3 + 3 * s]));
      EXPECT_EQ(cell->id_switches, Integer(cells[4 + 3 * s]));
      checked.insert({detector, association, kScenarios[s]});
    }
  }
  // Every transcribed cell was compared with one of the paper's.
  EXPECT_THAT(checked, SizeIs(24));
  EXPECT_THAT(PaperTableIII(), SizeIs(24));
}

// The paper's aggregate rows are the means of its own cells to the printed
// precision: a check of the transcription from a second direction.
TEST_F(PaperTexTest, TableIIIMeansRoundToThePapersAggregateRows) {
  const std::vector<std::vector<std::string>> rows = Rows(TabularBody(tex_, "\\label{tab:mot_all}"));
  ASSERT_THAT(rows, SizeIs(8));
  for (size_t r = 6; r < 8; ++r) {
    const std::vector<std::string>& cells = rows[r];
    ASSERT_THAT(cells, SizeIs(kTableIIICells));
    EXPECT_EQ(cells[0], "--");
    const std::string association = PaperAssociation(cells[1]);
    for (int s = 0; s < 4; ++s) {
      SCOPED_TRACE(absl::StrCat(association, " ", kScenarios[s]));
      double mota = 0.0, rmse = 0.0, idsw = 0.0;
      int n = 0;
      for (const PaperTrackingCell& cell : PaperTableIII()) {
        if (cell.association != association || cell.scenario != kScenarios[s]) continue;
        mota += cell.mota;
        rmse += cell.rmse_m;
        idsw += cell.id_switches;
        ++n;
      }
      ASSERT_EQ(n, 3);
      EXPECT_NEAR(mota / n, Number(cells[2 + 3 * s]), 0.0005 + 1e-9);
      EXPECT_NEAR(rmse / n, Number(cells[3 + 3 * s]), 0.0005 + 1e-9);
      EXPECT_NEAR(idsw / n, Number(cells[4 + 3 * s]), 0.05 + 1e-9);
    }
  }
}

// --- Lookups -----------------------------------------------------------------

TEST(PaperReferenceTest, FindPaperDetectionRow) {
  const std::optional<PaperDetectionRow> mr = FindPaperDetectionRow("MR");
  ASSERT_TRUE(mr.has_value());
  EXPECT_EQ(mr->config, "MR");
  EXPECT_EQ(mr->tp, 318);
  EXPECT_EQ(mr->fp, 36);
  EXPECT_EQ(mr->fn, 310);
  EXPECT_DOUBLE_EQ(mr->precision, 0.891);
  EXPECT_DOUBLE_EQ(mr->rmse_m, 0.63);
  const std::optional<PaperDetectionRow> a = FindPaperDetectionRow("A");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->tp, 21);
  EXPECT_TRUE(std::isnan(a->rmse_m));
  EXPECT_FALSE(FindPaperDetectionRow("mr").has_value());
  EXPECT_FALSE(FindPaperDetectionRow("A_s").has_value());  // a simulation preset, not in Table I
  EXPECT_FALSE(FindPaperDetectionRow("").has_value());
}

TEST(PaperReferenceTest, TableIIsInThePapersOrder) {
  std::vector<std::string> names;
  for (const PaperDetectionRow& row : PaperTableI()) names.push_back(row.config);
  EXPECT_THAT(names, ElementsAre("O", "A", "B", "C", "D", "S1", "S4", "MR"));
}

TEST(PaperReferenceTest, FindPaperTrackingCell) {
  const std::optional<PaperTrackingCell> cell = FindPaperTrackingCell("B_s", "jpda", "sc2-crossings");
  ASSERT_TRUE(cell.has_value());
  EXPECT_EQ(cell->detector, "B_s");
  EXPECT_EQ(cell->association, "jpda");
  EXPECT_EQ(cell->scenario, "sc2-crossings");
  EXPECT_DOUBLE_EQ(cell->mota, 0.601);
  EXPECT_DOUBLE_EQ(cell->rmse_m, 0.741);
  EXPECT_EQ(cell->id_switches, 7);
  const std::optional<PaperTrackingCell> worst = FindPaperTrackingCell("C_s", "hungarian", "sc2-crossings");
  ASSERT_TRUE(worst.has_value());
  EXPECT_EQ(worst->id_switches, 12);
  EXPECT_DOUBLE_EQ(worst->mota, 0.640);
  EXPECT_FALSE(FindPaperTrackingCell("A", "jpda", "sc2-crossings").has_value());
  EXPECT_FALSE(FindPaperTrackingCell("A_s", "JPDA", "sc2-crossings").has_value());
  EXPECT_FALSE(FindPaperTrackingCell("A_s", "jpda", "sc5").has_value());
}

TEST(PaperReferenceTest, TableIIIHasEveryCombinationOnce) {
  std::set<std::tuple<std::string, std::string, std::string>> keys;
  for (const PaperTrackingCell& cell : PaperTableIII()) keys.insert({cell.detector, cell.association, cell.scenario});
  EXPECT_THAT(keys, SizeIs(24));
  for (const char* detector : {"A_s", "B_s", "C_s"}) {
    for (const char* association : {"hungarian", "jpda"}) {
      for (const char* scenario : kScenarios) {
        EXPECT_TRUE(keys.count({detector, association, scenario})) << detector << " " << association << " " << scenario;
      }
    }
  }
  // The sums behind the paper's note (53 and 19 switches over 12 cells).
  int hungarian = 0, jpda = 0;
  for (const PaperTrackingCell& cell : PaperTableIII()) (cell.association == "hungarian" ? hungarian : jpda) += cell.id_switches;
  EXPECT_EQ(hungarian, 53);
  EXPECT_EQ(jpda, 19);
}

// --- Detector lists ----------------------------------------------------------

std::vector<std::string> Names(const std::vector<NamedDetector>& detectors) {
  std::vector<std::string> names;
  for (const NamedDetector& d : detectors) names.push_back(d.name);
  return names;
}

v1::DetectorConfig Preset(const std::string& name) {
  absl::StatusOr<v1::DetectorConfig> config = config::DetectorPreset(name);
  EXPECT_THAT(config, IsOk()) << name;
  return config.ok() ? *config : v1::DetectorConfig();
}

TEST(PaperReferenceTest, TableIDetectorsAreTheEightPresetsInOrder) {
  const absl::StatusOr<std::vector<NamedDetector>> detectors = TableIDetectors();
  ASSERT_THAT(detectors, IsOk());
  EXPECT_THAT(Names(*detectors), ElementsAre("O", "A", "B", "C", "D", "S1", "S4", "MR"));
  for (const NamedDetector& d : *detectors) EXPECT_EQ(d.config.DebugString(), Preset(d.name).DebugString()) << d.name;
}

TEST(PaperReferenceTest, TableIIIDetectorsAreTheSimulationPresets) {
  const absl::StatusOr<std::vector<NamedDetector>> detectors = TableIIIDetectors();
  ASSERT_THAT(detectors, IsOk());
  EXPECT_THAT(Names(*detectors), ElementsAre("A_s", "B_s", "C_s"));
  for (const NamedDetector& d : *detectors) EXPECT_EQ(d.config.DebugString(), Preset(d.name).DebugString()) << d.name;
}

TEST(PaperReferenceTest, MinPtsSweepIsMrWithMinPtsAndLayer3Varied) {
  const absl::StatusOr<std::vector<NamedDetector>> detectors = MinPtsSweepDetectors();
  ASSERT_THAT(detectors, IsOk());
  EXPECT_THAT(Names(*detectors),
              ElementsAre("MR min_pts 1 L3 on", "MR min_pts 1 L3 off", "MR min_pts 2 L3 on", "MR min_pts 2 L3 off",
                          "MR min_pts 3 L3 on", "MR min_pts 3 L3 off", "MR min_pts 4 L3 on", "MR min_pts 4 L3 off"));
  const v1::DetectorConfig mr = Preset("MR");
  ASSERT_TRUE(mr.consistency().enabled());
  ASSERT_EQ(mr.clustering().min_pts(), 2);
  for (size_t i = 0; i < detectors->size(); ++i) {
    const NamedDetector& d = (*detectors)[i];
    SCOPED_TRACE(d.name);
    EXPECT_EQ(d.config.clustering().min_pts(), static_cast<int>(i / 2) + 1);
    EXPECT_EQ(d.config.consistency().enabled(), i % 2 == 0);
    EXPECT_THAT(config::ValidateDetectorConfig(d.config), IsOk());
    // Nothing else differs from MR.
    v1::DetectorConfig rest = d.config;
    rest.mutable_clustering()->set_min_pts(mr.clustering().min_pts());
    rest.mutable_consistency()->set_enabled(mr.consistency().enabled());
    EXPECT_EQ(rest.DebugString(), mr.DebugString());
  }
  // The sweep's "min_pts 2 L3 on" is MR itself.
  EXPECT_EQ((*detectors)[2].config.DebugString(), mr.DebugString());
}

}  // namespace
}  // namespace uavtrack::experiment
