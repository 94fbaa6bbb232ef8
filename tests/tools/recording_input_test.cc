// The offline tools read a Mid-360 recording with the same --log as a
// recorded log: a tcpdump capture (tests/livox/fixtures/stream.pcap) and the
// bridge's packet file of the same stream give, through uavtrack_detect and
// uavtrack_track, byte for byte the files that the log directory holding the
// same frames gives.
#include <algorithm>
#include <memory>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/recorded_log.h"
#include "lib/io/tum_file.h"
#include "lib/livox/capture_log.h"
#include "tests/testing/file_text.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using testing_util::FileText;
using testing_util::RunCommand;

const std::string kFixtures = "tests/livox/fixtures/";
const std::string kPose = "0 0 10 0 0 0.3826834323650898 0.9238795325112867";  // 10 m up, yawed 45 degrees

// The recording's frames written as a recorded log directory.
std::string LogOf(const std::string& recording) {
  livox::LogInputOptions options;
  options.fixed_pose = *io::ParseTumPose(kPose);
  absl::StatusOr<std::unique_ptr<io::ScanLog>> frames = livox::OpenMid360Recording(recording, options);
  EXPECT_TRUE(frames.ok()) << frames.status();
  const std::string dir = testing_util::MakeTempDir() + "/log";
  io::RecordedLogWriter::Options write;
  write.with_ground_truth = false;
  absl::StatusOr<io::RecordedLogWriter> writer = io::RecordedLogWriter::Create(dir, write);
  EXPECT_TRUE(writer.ok()) << writer.status();
  for (size_t i = 0; frames.ok() && writer.ok() && i < (*frames)->size(); ++i) {
    EXPECT_TRUE(writer->Add(*(*frames)->ReadScan(i), (*frames)->PoseAt(i), {}).ok());
  }
  if (writer.ok()) {
    EXPECT_TRUE(writer->Finish().ok());
  }
  return dir;
}

TEST(RecordingInputTest, ACaptureAndAPacketFileGiveTheToolsWhatTheirLogDirectoryGives) {
  const std::string log = LogOf(kFixtures + "stream.pcap");
  const std::string out = testing_util::MakeTempDir();
  // The test stream's three frames form one cluster each, which Layer 3
  // rejects: the candidates file (every cluster, its place in G, its
  // verdict) is what shows the frames and their poses.
  const std::string detect_flags = " --preset S1 --out " + out + "/detections.csv --candidates ";
  const std::string track_flags = " --preset S1 --out ";
  ASSERT_EQ(RunCommand(std::string(UAVTRACK_DETECT_BIN) + " --log " + log + detect_flags + out + "/dir.csv").exit_code,
            0);
  ASSERT_EQ(RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + log + track_flags + out + "/dir_tracks.csv")
                .exit_code,
            0);
  const std::string candidates = FileText(out + "/dir.csv");
  const std::string tracks = FileText(out + "/dir_tracks.csv");
  EXPECT_EQ(std::count(candidates.begin(), candidates.end(), '\n'), 4);  // the header and three clusters
  for (const char* name : {"stream.pcap", "stream_vlan.pcapng", "stream.pkts", "stream.lvx2"}) {
    SCOPED_TRACE(name);
    const std::string input = " --log " + kFixtures + name + " --fixed_pose '" + kPose + "'";
    const auto detect = RunCommand(std::string(UAVTRACK_DETECT_BIN) + input + detect_flags + out + "/rec.csv");
    ASSERT_EQ(detect.exit_code, 0) << detect.output;
    EXPECT_THAT(detect.output, HasSubstr("3 scans"));
    EXPECT_EQ(FileText(out + "/rec.csv"), candidates);
    const auto track = RunCommand(std::string(UAVTRACK_TRACK_BIN) + input + track_flags + out + "/rec_tracks.csv");
    ASSERT_EQ(track.exit_code, 0) << track.output;
    EXPECT_EQ(FileText(out + "/rec_tracks.csv"), tracks);
  }
}

TEST(RecordingInputTest, ARecordingWithoutPosesIsRefusedNamingBothFlags) {
  const auto r = RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + kFixtures + "stream.pcap");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("stream.pcap: a recording holds no poses: give one of a TUM pose file (--poses) "
                                  "or a fixed pose (--fixed_pose)"));
  const auto bad = RunCommand(std::string(UAVTRACK_DETECT_BIN) + " --log " + kFixtures +
                              "stream.pcap --fixed_pose '0 0 10'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("--fixed_pose: pose \"0 0 10\": expected 7 numbers"));
}

// uavtrack_inspect tells each input by its content and says what reads it.
TEST(InspectToolTest, SaysWhatEachInputIsAndWhatReadsIt) {
  const std::string inspect = UAVTRACK_INSPECT_BIN;
  const std::string log = testing_util::MakeTempDir() + "/log";
  ASSERT_EQ(RunCommand(std::string(UAVTRACK_SIMULATE_BIN) + " --out " + log + " --scans 5").exit_code, 0);
  const auto r = RunCommand(inspect + " " + log + " " + kFixtures + "stream.pcap " + kFixtures + "stream.pkts");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("format: recorded log directory"));
  EXPECT_THAT(r.output, HasSubstr("5 scans, first at t_ns"));
  EXPECT_THAT(r.output, HasSubstr("read with: uavtrack_track --log " + log));
  EXPECT_THAT(r.output, HasSubstr("format: packet capture (pcap / pcapng) of Mid-360 UDP"));
  EXPECT_THAT(r.output, HasSubstr("packets: 18 captured, 18 UDP datagrams"));
  EXPECT_THAT(r.output, HasSubstr("format: Livox packet file"));
  EXPECT_THAT(r.output, HasSubstr("3 frames, first at t_ns 3000000000, over 0.200 s (10.00 Hz)"));
  EXPECT_THAT(r.output, HasSubstr("--fixed_pose"));
  const auto bad = RunCommand(inspect + " " + kFixtures + "make_capture_variants.py /nonexistent");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("make_capture_variants.py: not an input uavtrack reads"));
  EXPECT_THAT(bad.output, HasSubstr("/nonexistent: no such file"));
  EXPECT_EQ(RunCommand(inspect).exit_code, 1);
  EXPECT_THAT(RunCommand(inspect + " --help").output, HasSubstr("uavtrack_inspect PATH"));
}

}  // namespace
}  // namespace uavtrack
