// The command-line tools as a user runs them: --help, errors and exit codes,
// and a small simulate -> detect run end to end.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/detection_file.h"
#include "lib/io/recorded_log.h"
#include "lib/io/text_file.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing_util::RunCommand;
using Result = testing_util::CommandResult;

const std::string kDetect = UAVTRACK_DETECT_BIN;
const std::string kSimulate = UAVTRACK_SIMULATE_BIN;

TEST(ToolsTest, HelpListsTheFlagsAndExitsZero) {
  for (const auto& [tool, flag] : {std::pair{kDetect, "--log"}, std::pair{kSimulate, "--scenario"}}) {
    for (const char* help : {"--help", "-h"}) {
      const Result r = RunCommand(tool + " " + help);
      EXPECT_EQ(r.exit_code, 0) << tool;
      EXPECT_THAT(r.output, HasSubstr(flag)) << tool;
      EXPECT_THAT(r.output, HasSubstr("default:")) << tool;
      EXPECT_THAT(r.output, Not(HasSubstr("--flagfile"))) << "abseil's own flags are not listed";
    }
  }
}

TEST(ToolsTest, UsageErrorsExitOneWithAMessage) {
  EXPECT_EQ(RunCommand(kDetect).exit_code, 1);
  EXPECT_THAT(RunCommand(kDetect).output, HasSubstr("--log is required"));
  EXPECT_THAT(RunCommand(kDetect + " --log /nonexistent").output, HasSubstr("/nonexistent: no such file or directory"));
  EXPECT_EQ(RunCommand(kDetect + " --bogus").exit_code, 1);
  EXPECT_EQ(RunCommand(kDetect + " stray").exit_code, 1);
  EXPECT_THAT(RunCommand(kDetect + " --log /tmp --preset XL").output, HasSubstr("known presets"));
  EXPECT_THAT(RunCommand(kDetect + " --log /tmp --match_distance nan").output, HasSubstr("--match_distance"));
  EXPECT_THAT(RunCommand(kDetect + " --log /tmp --target_radius -1").output, HasSubstr("must be a finite number > 0"));
  EXPECT_THAT(RunCommand(kSimulate).output, HasSubstr("--out is required"));
  EXPECT_THAT(RunCommand(kSimulate + " --out /tmp/x --scenario moon").output, HasSubstr("known scenarios"));
}

TEST(ToolsTest, SimulateThenDetectEndToEnd) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string log = dir + "/flight";
  const Result sim = RunCommand(kSimulate + " --out " + log + " --scans 40");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_THAT(sim.output, HasSubstr("40 scans"));
  EXPECT_EQ(io::RecordedLog::Open(log)->size(), 40u);
  // A second run refuses to overwrite without --overwrite.
  EXPECT_EQ(RunCommand(kSimulate + " --out " + log + " --scans 40").exit_code, 1);

  const Result det = RunCommand(kDetect + " --log " + log + " --preset S1,MR --out " + dir + "/det.csv --candidates " +
                         dir + "/cand.csv");
  ASSERT_EQ(det.exit_code, 0) << det.output;
  EXPECT_THAT(det.output, HasSubstr("== preset S1 =="));
  EXPECT_THAT(det.output, HasSubstr("precision"));
  EXPECT_THAT(det.output, HasSubstr("cfg   eps0"));  // the Table I layout
  auto s1 = io::ReadDetectionFile(dir + "/det_S1.csv");
  ASSERT_TRUE(s1.ok()) << s1.status();
  EXPECT_TRUE(io::ReadDetectionFile(dir + "/det_MR.csv").ok());
  const std::string candidates = *io::ReadTextFile(dir + "/cand.csv");
  EXPECT_THAT(candidates, HasSubstr("config,t_ns,x,y,z,points,extent_max,range,verdict"));
  EXPECT_THAT(candidates, HasSubstr(",layer1_geometry"));

  // A config file gives the same result as the preset it names.
  const std::string config = dir + "/s1.txtpb";
  ASSERT_TRUE(io::WriteTextFileAtomically(config, "preset: \"S1\"\n").ok());
  const Result from_file = RunCommand(kDetect + " --log " + log + " --config " + config + " --out " + dir + "/file.csv");
  ASSERT_EQ(from_file.exit_code, 0) << from_file.output;
  EXPECT_EQ(*io::ReadTextFile(dir + "/file.csv"), *io::ReadTextFile(dir + "/det_S1.csv"));
}

}  // namespace
}  // namespace uavtrack
