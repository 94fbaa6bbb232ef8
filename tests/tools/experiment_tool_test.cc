// uavtrack_experiment as a user runs it: a short run writes every table,
// figure, log and report it promises, and bad flags fail with a message.
#include <filesystem>
#include <string>

#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/recorded_log.h"
#include "lib/io/text_file.h"
#include "tests/testing/file_text.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using testing_util::FileText;
using testing_util::RunCommand;

const std::string kExperiment = UAVTRACK_EXPERIMENT_BIN;

TEST(ExperimentToolTest, AShortRunWritesTheTablesFiguresLogsAndReport) {
  const std::string out = testing_util::MakeTempDir() + "/paper";
  // --quick: the families on one tuning and two report seeds, not 5 and 25.
  const auto result = RunCommand(kExperiment + " --quick --scans 40 --jobs 2 --out " + out + " 2>&1");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("== Table I (flight)"));
  EXPECT_THAT(result.output, HasSubstr("== Table III (ours)"));
  EXPECT_THAT(result.output, HasSubstr("sc4-moderate track 100%"));  // the progress line

  const std::string report = FileText(out + "/report.md");
  for (const char* section : {"## Table I", "### minPts sweep", "## Table III", "### The paper's Table III",
                              "### Aggregates", "## The paper's findings, checked", "## XY trajectories",
                              "## Why our numbers differ", "quick mode",
                              "## The trackers compared: M of N beside existence", "- jipda_star: identity switches"}) {
    EXPECT_THAT(report, HasSubstr(section));
  }
  // 3 detectors x 4 associations (--associations' default) x 4 scenarios,
  // plus the header.
  const std::vector<std::string> table3 = absl::StrSplit(FileText(out + "/table3.csv"), '\n', absl::SkipEmpty());
  EXPECT_EQ(table3.size(), 49u);
  // Table I's 8 configurations and the 8 of the sweep.
  const std::vector<std::string> table1 = absl::StrSplit(FileText(out + "/table1.csv"), '\n', absl::SkipEmpty());
  EXPECT_EQ(table1.size(), 17u);
  for (const char* scenario : {"sc1-occlusion", "sc2-crossings", "sc3-separated", "sc4-moderate"}) {
    for (const char* association : {"hungarian", "jpda", "jipda", "jipda_star"}) {
      const std::string figure = std::string("figures/") + scenario + "_" + association + ".svg";
      EXPECT_THAT(FileText(out + "/" + figure), HasSubstr("</svg>"));
      EXPECT_THAT(report, HasSubstr("](" + figure + ")"));
      EXPECT_TRUE(std::filesystem::exists(out + "/tracks/" + scenario + "/A_s_" + association + ".csv"));
    }
    // The logs behind the figures read back, with their ground truth.
    auto log = io::RecordedLog::Open(out + "/logs/" + scenario);
    ASSERT_TRUE(log.ok()) << log.status();
    EXPECT_EQ(log->size(), 40u);
    EXPECT_EQ(log->AllTruth().size(), 80u);
    EXPECT_TRUE(std::filesystem::exists(out + "/detections/" + scenario + "/B_s.csv"));
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/logs/flight/scans.csv"));
  const std::string families = FileText(out + "/families.md");
  for (const char* section : {"## Bars (default detector", "## Detection, tuning seeds", "## Tracking, report seeds"}) {
    EXPECT_THAT(families, HasSubstr(section));
  }
}

TEST(ExperimentToolTest, HelpAndBadFlags) {
  const auto help = RunCommand(kExperiment + " --help 2>&1");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--quick"));
  EXPECT_THAT(help.output, HasSubstr("--tracker_config"));
  const auto jobs = RunCommand(kExperiment + " --jobs -1 2>&1");
  EXPECT_EQ(jobs.exit_code, 1);
  EXPECT_THAT(jobs.output, HasSubstr("error: --jobs = -1"));
  const auto config = RunCommand(kExperiment + " --tracker_config /nonexistent.txtpb --scans 1 --out " +
                                 testing_util::MakeTempDir() + " 2>&1");
  EXPECT_EQ(config.exit_code, 1);
  EXPECT_THAT(config.output, HasSubstr("error:"));
  EXPECT_THAT(config.output, HasSubstr("/nonexistent.txtpb"));
}

}  // namespace
}  // namespace uavtrack
