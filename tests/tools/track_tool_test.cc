// uavtrack_track as a user runs it: --help, errors, and simulate -> detect ->
// track end to end, with and without a detections file in between.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "lib/io/track_file.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using testing_util::RunCommand;

const std::string kTrack = UAVTRACK_TRACK_BIN;
const std::string kSimulateBin = UAVTRACK_SIMULATE_BIN;
const std::string kDetectBin = UAVTRACK_DETECT_BIN;

TEST(TrackToolTest, HelpListsTheFlagsAndExitsZero) {
  const auto r = RunCommand(kTrack + " --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--log", "--detections", "--tracker_config", "--association", "--out",
                           "--threshold_m", "--preset", "--detector_config"}) {
    EXPECT_THAT(r.output, HasSubstr(flag));
  }
}

TEST(TrackToolTest, ErrorsNameTheProblemAndExitOne) {
  auto r = RunCommand(kTrack);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--log is required"));
  r = RunCommand(kTrack + " --log /nonexistent/log");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("/nonexistent/log"));
  r = RunCommand(kTrack + " --log /tmp --association greedy");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("must be hungarian, jpda, jipda or jipda_star"));
  const std::string dir = testing_util::MakeTempDir();
  const std::string bad = dir + "/bad.txtpb";
  ASSERT_TRUE(io::WriteTextFileAtomically(bad, "motion { q_low: 0 }\n").ok());
  r = RunCommand(kTrack + " --log /tmp --tracker_config " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(bad + ": motion.q_low"));
}

TEST(TrackToolTest, SimulateDetectTrackEndToEnd) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string log = dir + "/flight";
  ASSERT_EQ(RunCommand(kSimulateBin + " --out " + log + " --scans 60").exit_code, 0);
  const auto detected = RunCommand(kDetectBin + " --log " + log + " --preset S1 --out " + dir + "/det.csv");
  ASSERT_EQ(detected.exit_code, 0) << detected.output;

  // From the detections file, then with the detector run inside: the same
  // tracks, to the last bit (the detections file keeps every bit).
  const auto from_file = RunCommand(kTrack + " --log " + log + " --detections " + dir +
                                    "/det.csv --association hungarian --out " + dir + "/a.csv");
  ASSERT_EQ(from_file.exit_code, 0) << from_file.output;
  EXPECT_THAT(from_file.output, HasSubstr("60 scans"));
  EXPECT_THAT(from_file.output, HasSubstr("association hungarian"));
  EXPECT_THAT(from_file.output, HasSubstr("MOT metrics"));
  EXPECT_THAT(from_file.output, HasSubstr("mota "));
  const auto inline_run = RunCommand(kTrack + " --log " + log +
                                     " --preset S1 --association hungarian --out " + dir + "/b.csv");
  ASSERT_EQ(inline_run.exit_code, 0) << inline_run.output;
  auto tracks = io::ReadTrackFile(dir + "/a.csv");
  auto inline_tracks = io::ReadTrackFile(dir + "/b.csv");
  ASSERT_TRUE(tracks.ok()) << tracks.status();
  ASSERT_TRUE(inline_tracks.ok()) << inline_tracks.status();
  EXPECT_FALSE(tracks->empty());
  ASSERT_EQ(tracks->size(), inline_tracks->size());
  for (size_t i = 0; i < tracks->size(); ++i) {
    const TrackEstimate& a = (*tracks)[i];
    const TrackEstimate& b = (*inline_tracks)[i];
    EXPECT_EQ(a.t_ns, b.t_ns);
    EXPECT_EQ(a.track_id, b.track_id);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.velocity, b.velocity);
  }
  EXPECT_EQ(*io::ReadTextFile(dir + "/a.csv"), *io::ReadTextFile(dir + "/b.csv"));

  // The tracks file is what uavtrack_mot reads.
  const std::string mot_bin = UAVTRACK_MOT_BIN;
  const auto mot = RunCommand(mot_bin + " --truth " + log + "/ground_truth.csv --tracks " + dir + "/a.csv");
  ASSERT_EQ(mot.exit_code, 0) << mot.output;
  EXPECT_THAT(from_file.output, HasSubstr(mot.output));
}

}  // namespace
}  // namespace uavtrack
