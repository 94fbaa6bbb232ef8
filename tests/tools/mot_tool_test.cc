// uavtrack_mot as a user runs it: the metrics of a small hand-checked case,
// the flags, --help, and the errors a user can act on.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing_util::RunCommand;
using Result = testing_util::CommandResult;

const std::string kMot = UAVTRACK_MOT_BIN;

std::string WriteFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  EXPECT_TRUE(io::WriteTextFileAtomically(path, text).ok()) << path;
  return path;
}

// Target 1 at the origin in frames 1-4, visible in 1-3 and invisible in 4.
// Track 5 (confirmed) 0.5 m from it in frames 1-2; frame 3 is track 6
// (confirmed, 0.5 m away) and frame 4 track 6 again. Track 7 (tentative) 30 m
// away in frame 1.
//   Default: GT 4, matches 4, FP 0 (track 7 tentative), IDSW 1 (5 -> 6 in
//   frame 3), MOTA = 1 - 1/4 = 0.75, MOTP = RMSE = 0.5. Overlaps (1,5) 2,
//   (1,6) 2: IDTP 2, IDFP = 4 - 2 = 2, IDFN = 4 - 2 = 2, IDF1 = 4/8 = 0.5.
constexpr char kTruth[] =
    "t_ns,target_id,x,y,z,visible\n"
    "1,1,0,0,0,1\n"
    "2,1,0,0,0,1\n"
    "3,1,0,0,0,1\n"
    "4,1,0,0,0,0\n";
constexpr char kTracks[] =
    "t_ns,track_id,x,y,z,vx,vy,vz,status\n"
    "1,5,0.5,0,0,0,0,0,confirmed\n"
    "1,7,30,0,0,0,0,0,tentative\n"
    "2,5,0,0.5,0,0,0,0,confirmed\n"
    "3,6,0,0,0.5,0,0,0,confirmed\n"
    "4,6,0,0,-0.5,0,0,0,confirmed\n";

TEST(MotToolTest, PrintsTheMetricsOfASmallCase) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string truth = WriteFile(dir, "ground_truth.csv", kTruth);
  const std::string tracks = WriteFile(dir, "tracks.csv", kTracks);
  const Result r = RunCommand(kMot + " --truth " + truth + " --tracks " + tracks);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output,
            "frames 4\n"
            "gt 4\n"
            "matches 4\n"
            "false_positives 0\n"
            "misses 0\n"
            "id_switches 1\n"
            "fragmentations 0\n"
            "mota 0.750000\n"
            "motp_m 0.500000\n"
            "rmse_m 0.500000\n"
            "targets 1\n"
            "mostly_tracked 1\n"
            "partly_tracked 0\n"
            "mostly_lost 0\n"
            "idtp 2\n"
            "idfp 2\n"
            "idfn 2\n"
            "idf1 0.500000\n");
}

TEST(MotToolTest, FlagsChangeWhatCounts) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string args =
      " --truth " + WriteFile(dir, "gt.csv", kTruth) + " --tracks " + WriteFile(dir, "tracks.csv", kTracks);
  // --count_tentative: track 7 is an FP: MOTA = 1 - (1 + 1)/4 = 0.5.
  Result r = RunCommand(kMot + args + " --count_tentative");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("false_positives 1\n"));
  EXPECT_THAT(r.output, HasSubstr("mota 0.500000\n"));
  // --visible_only: frame 4 has no target, track 6 there is an FP: GT 3,
  // MOTA = 1 - (1 FP + 1 IDSW)/3.
  r = RunCommand(kMot + args + " --visible_only");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gt 3\n"));
  EXPECT_THAT(r.output, HasSubstr("false_positives 1\n"));
  EXPECT_THAT(r.output, HasSubstr("mota 0.333333\n"));
  // --threshold_m 0.4: every track is 0.5 m away: no match, GT 4 misses and
  // 4 FPs, MOTA = 1 - 8/4 = -1.
  r = RunCommand(kMot + args + " --threshold_m 0.4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("matches 0\n"));
  EXPECT_THAT(r.output, HasSubstr("mota -1.000000\n"));
}

TEST(MotToolTest, AcceptsPlainFiveColumnTruth) {
  // The same truth without the visible column: every row visible, so
  // --visible_only changes nothing and frame 4 is still a match.
  const std::string dir = testing_util::MakeTempDir();
  const std::string truth =
      WriteFile(dir, "truth.csv", "t_ns,target_id,x,y,z\n1,1,0,0,0\n2,1,0,0,0\n3,1,0,0,0\n4,1,0,0,0\n");
  const std::string tracks = WriteFile(dir, "tracks.csv", kTracks);
  for (const char* extra : {"", " --visible_only"}) {
    const Result r = RunCommand(kMot + " --truth " + truth + " --tracks " + tracks + extra);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr("gt 4\nmatches 4\n")) << extra;
    EXPECT_THAT(r.output, HasSubstr("mota 0.750000\n")) << extra;
  }
}

TEST(MotToolTest, HelpListsTheFlagsAndExitsZero) {
  for (const char* help : {"--help", "-h"}) {
    const Result r = RunCommand(kMot + " " + help);
    EXPECT_EQ(r.exit_code, 0);
    for (const char* flag : {"--truth", "--tracks", "--threshold_m", "--count_tentative", "--count_dormant",
                             "--visible_only"}) {
      EXPECT_THAT(r.output, HasSubstr(flag));
    }
    EXPECT_THAT(r.output, HasSubstr("default: \"2\""));
    EXPECT_THAT(r.output, Not(HasSubstr("--flagfile"))) << "abseil's own flags are not listed";
  }
}

TEST(MotToolTest, ErrorsNameTheProblemAndExitOne) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string truth = WriteFile(dir, "gt.csv", kTruth);
  const std::string tracks = WriteFile(dir, "tracks.csv", kTracks);
  const std::string missing = dir + "/no_such_tracks.csv";

  Result r = RunCommand(kMot + " --truth " + truth + " --tracks " + missing);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("error: " + missing + ": cannot open"));
  r = RunCommand(kMot + " --truth " + dir + "/no_truth.csv --tracks " + tracks);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(dir + "/no_truth.csv: cannot open"));

  // Bad content: the file and line.
  const std::string bad = WriteFile(dir, "bad.csv", "t_ns,track_id,x,y,z,vx,vy,vz,status\n1,5,0,0,0,0,0,0,lost\n");
  r = RunCommand(kMot + " --truth " + truth + " --tracks " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(bad + ":2: status"));
  EXPECT_THAT(r.output, Not(HasSubstr("frames ")));

  // Usage errors, exit 1 like the other tools.
  r = RunCommand(kMot + " --tracks " + tracks);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--truth is required"));
  r = RunCommand(kMot + " --truth " + truth);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--tracks is required"));
  for (const char* value : {"0", "-2", "nan", "inf"}) {
    r = RunCommand(kMot + " --truth " + truth + " --tracks " + tracks + " --threshold_m " + value);
    EXPECT_EQ(r.exit_code, 1) << value;
    EXPECT_THAT(r.output, HasSubstr("--threshold_m")) << value;
    EXPECT_THAT(r.output, HasSubstr("must be a finite number > 0")) << value;
  }
  EXPECT_EQ(RunCommand(kMot + " --bogus").exit_code, 1);
  EXPECT_EQ(RunCommand(kMot + " --truth " + truth + " --tracks " + tracks + " stray").exit_code, 1);
}

}  // namespace
}  // namespace uavtrack
