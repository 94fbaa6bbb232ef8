// The offline tools read ROS recordings with the same --log as a recorded
// log: the scans, odometry and motion-capture truth of
// tests/fixtures/ros/source_log, written by independent writers as a ROS 1
// bag (Debian's python3-rosbag, at test time: uncompressed, lz4, bz2, and
// with the points as livox_ros_driver CustomMsg), a ROS 2 bag with sqlite3
// storage (better-sqlite3 and Foxglove's CDR writer), a ROS 2 bag with MCAP
// storage and a lone MCAP file (@mcap/core), give uavtrack_detect and
// uavtrack_track byte for byte the files and metrics the directory gives.
#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/file_text.h"
#include "tests/testing/run_command.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing_util::FileText;
using testing_util::RunCommand;

const std::string kRosFixtures = "tests/fixtures/ros/";
const std::string kTruthTopicsFlag = " --truth_topics /uav1/pose,/uav2/pose";

// A ROS 1 bag of the source log, written by python3-rosbag.
std::string WriteRos1Bag(const std::string& dir, const std::string& name, const std::string& flags) {
  const std::string bag = dir + "/" + name;
  const auto r = RunCommand("/usr/bin/python3 " + kRosFixtures + "write_ros1_bag.py " + bag + " " + flags);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return bag;
}

// The lines of a tool's output from "MOT metrics" on (absent without truth).
std::string MotMetricsLines(const std::string& output) {
  const size_t at = output.find("MOT metrics");
  return at == std::string::npos ? "" : output.substr(at);
}

struct ToolOutputs {
  std::string candidates;
  std::string detections;
  std::string tracks;
  std::string metrics;
};

ToolOutputs RunDetectAndTrack(const std::string& input, const std::string& out) {
  ToolOutputs o;
  const auto detect = RunCommand(std::string(UAVTRACK_DETECT_BIN) + " --log " + input + " --out " + out +
                                 "/det.csv --candidates " + out + "/cand.csv");
  EXPECT_EQ(detect.exit_code, 0) << detect.output;
  const auto track = RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + input + " --out " + out + "/tracks.csv");
  EXPECT_EQ(track.exit_code, 0) << track.output;
  o.candidates = FileText(out + "/cand.csv");
  o.detections = FileText(out + "/det.csv");
  o.tracks = FileText(out + "/tracks.csv");
  o.metrics = MotMetricsLines(track.output);
  return o;
}

TEST(RosInputTest, EveryRosRecordingGivesTheToolsWhatItsLogDirectoryGives) {
  const std::string out = testing_util::MakeTempDir();
  const ToolOutputs want = RunDetectAndTrack(kRosFixtures + "source_log", out);
  // Tracks and metrics worth comparing: the source log is tracked.
  ASSERT_GT(std::count(want.tracks.begin(), want.tracks.end(), '\n'), 50);
  ASSERT_THAT(want.metrics, HasSubstr("mota"));
  const std::vector<std::string> inputs = {
      WriteRos1Bag(out, "plain.bag", ""),
      WriteRos1Bag(out, "lz4.bag", "--compression lz4"),
      WriteRos1Bag(out, "bz2.bag", "--compression bz2"),
      WriteRos1Bag(out, "custom.bag", "--custom_msg"),
      // The pose as tf: map -> base_link moving, base_link -> livox_frame
      // static; and an identity --extrinsic on /odom.
      WriteRos1Bag(out, "tf.bag", "--pose_as_tf"),
      WriteRos1Bag(out, "extrinsic.bag", "") + " --extrinsic '0 0 0 0 0 0 1'",
      kRosFixtures + "ros2_sqlite",
      kRosFixtures + "ros2_mcap",
      kRosFixtures + "points.mcap",
  };
  for (const std::string& input : inputs) {
    SCOPED_TRACE(input);
    const ToolOutputs got = RunDetectAndTrack(input + kTruthTopicsFlag, out);
    EXPECT_EQ(got.candidates, want.candidates);
    EXPECT_EQ(got.detections, want.detections);
    EXPECT_EQ(got.tracks, want.tracks);
    EXPECT_EQ(got.metrics, want.metrics);
  }
}

// The bar of a new user: a bag of PointCloud2 points and Odometry poses
// tracks with --log and nothing else.
TEST(RosInputTest, ABagOfPointsAndOdometryTracksWithNoOtherFlag) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string bag = WriteRos1Bag(dir, "flight.bag", "");
  const auto r = RunCommand(std::string(UAVTRACK_TRACK_BIN) + " --log " + bag);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("log " + bag + ": 60 scans"));
  EXPECT_THAT(r.output, HasSubstr("ROS 1 bag: points from /livox/lidar, pose from /odom, no ground truth"));
  EXPECT_THAT(r.output, HasSubstr("ground truth not read: several candidate topics, /uav1/pose"));
  EXPECT_THAT(r.output, HasSubstr("2 confirmed"));
}

// --extrinsic puts the LiDAR in the pose topic's frame: 1 m along the
// odometry frame's z. The fixture's sensor is rolled about 180 degrees
// (looking down), so the first scan's first cluster, the same returns at
// the same range, lies 1 m lower in G.
TEST(RosInputTest, AnExtrinsicMovesWhatTheLidarSees) {
  const std::string out = testing_util::MakeTempDir();
  const std::string detect = std::string(UAVTRACK_DETECT_BIN) + " --log " + kRosFixtures + "points.mcap --candidates ";
  ASSERT_EQ(RunCommand(detect + out + "/plain.csv").exit_code, 0);
  const auto shifted = RunCommand(detect + out + "/shifted.csv --extrinsic '0 0 1 0 0 0 1'");
  ASSERT_EQ(shifted.exit_code, 0) << shifted.output;
  EXPECT_NE(FileText(out + "/plain.csv"), FileText(out + "/shifted.csv"));
  // Row 1 of config,t_ns,x,y,z,points,extent_max,range,verdict.
  auto first_row = [](const std::string& text) {
    const std::vector<std::string> lines = absl::StrSplit(text, '\n');
    return lines.size() > 1 ? std::vector<std::string>(absl::StrSplit(lines[1], ',')) : std::vector<std::string>();
  };
  const std::vector<std::string> plain = first_row(FileText(out + "/plain.csv"));
  const std::vector<std::string> shifted_row = first_row(FileText(out + "/shifted.csv"));
  ASSERT_EQ(plain.size(), 9u);
  ASSERT_EQ(shifted_row.size(), 9u);
  EXPECT_EQ(shifted_row[1], plain[1]);  // t_ns
  EXPECT_EQ(shifted_row[5], plain[5]);  // points
  EXPECT_EQ(shifted_row[7], plain[7]);  // range from the sensor
  EXPECT_NEAR(std::stod(plain[4]) - std::stod(shifted_row[4]), 1.0, 0.01);  // z in G
  const auto bad = RunCommand(detect + out + "/bad.csv --extrinsic '0 0 1'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("--extrinsic: pose \"0 0 1\": expected 7 numbers"));
}

TEST(RosInputTest, TopicAndFlagErrorsNameTheFileTheTopicAndTheFlag) {
  const std::string track = std::string(UAVTRACK_TRACK_BIN) + " --log ";
  const auto missing = RunCommand(track + kRosFixtures + "points.mcap --pose_topic /gps");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, HasSubstr("points.mcap: --pose_topic /gps: no such topic; the recording has "
                                        "/livox/lidar (sensor_msgs/msg/PointCloud2), /odom"));
  const auto wrong = RunCommand(track + kRosFixtures + "ros2_sqlite --points_topic /odom");
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_THAT(wrong.output, HasSubstr("--points_topic /odom is a nav_msgs/msg/Odometry topic, not points"));
  const auto both = RunCommand(track + kRosFixtures + "points.mcap --fixed_pose '0 0 0 0 0 0 1' --pose_topic /odom");
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_THAT(both.output, HasSubstr("--pose_topic and --fixed_pose: give one"));
  const auto dir_flags = RunCommand(track + kRosFixtures + "source_log --points_topic /livox/lidar");
  EXPECT_EQ(dir_flags.exit_code, 1);
  EXPECT_THAT(dir_flags.output, HasSubstr("source_log is a recorded log directory"));
  EXPECT_THAT(dir_flags.output, HasSubstr("not for it: --points_topic / --pose_topic / --truth_topics"));
  const auto bad_time = RunCommand(track + kRosFixtures + "points.mcap --duration -1");
  EXPECT_EQ(bad_time.exit_code, 1);
  EXPECT_THAT(bad_time.output, HasSubstr("--duration: -1 is not a duration"));
}

// A ROS 1 bag written by python3-rosbag: one three-point cloud on /points
// at 5 s in livox_frame, and what `more` (Python lines using the open bag
// `b` and nav_msgs' Odometry) writes beside it.
void WriteOneCloudBag(const std::string& bag, const std::string& more) {
  const auto w = RunCommand(
      "/usr/bin/python3 -c 'import rosbag, rospy, struct\n"
      "from sensor_msgs.msg import PointCloud2, PointField\n"
      "from nav_msgs.msg import Odometry\n"
      "m = PointCloud2(); m.header.stamp = rospy.Time(5, 0); m.header.frame_id = \"livox_frame\"\n"
      "m.height = 1; m.width = 3; m.point_step = 12; m.row_step = 36; m.is_dense = True\n"
      "m.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate(\"xyz\")]\n"
      "m.data = struct.pack(\"<9f\", 1, 2, 3, 4, 5, 6, 7, 8, 9)\n"
      "b = rosbag.Bag(\"" + bag + "\", \"w\")\n" + more +
      "b.write(\"/points\", m, t=m.header.stamp); b.close()'");
  ASSERT_EQ(w.exit_code, 0) << w.output;
}

TEST(RosInputTest, AFileWithPointsAndNoPoseNeedsAFixedPose) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string bag = dir + "/points_only.bag";
  ASSERT_NO_FATAL_FAILURE(WriteOneCloudBag(bag, ""));
  const std::string detect = std::string(UAVTRACK_DETECT_BIN) + " --log " + bag;
  const auto refused = RunCommand(detect);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_THAT(refused.output, HasSubstr(bag + ": no pose topic (Odometry, PoseStamped, TransformStamped or tf): give "
                                        "--pose_topic or, for a static sensor, --fixed_pose"));
  const auto fixed = RunCommand(detect + " --fixed_pose '0 0 10 0 0 0 1'");
  EXPECT_EQ(fixed.exit_code, 0) << fixed.output;
  EXPECT_THAT(fixed.output, HasSubstr("1 scans"));
  EXPECT_THAT(fixed.output, HasSubstr("points from /points, pose from --fixed_pose"));
}

// One undecodable pose sample (a zero quaternion) is skipped and said, not
// a reason to refuse the recording: the scan's pose comes from the two
// samples around it.
TEST(RosInputTest, AnUndecodablePoseMessageIsSkippedAndSaid) {
  const std::string dir = testing_util::MakeTempDir();
  const std::string bag = dir + "/bad_odom.bag";
  ASSERT_NO_FATAL_FAILURE(WriteOneCloudBag(
      bag,
      "for t, w in ((4.9, 1.0), (5.0, 0.0), (5.1, 1.0)):\n"
      "  o = Odometry(); o.header.stamp = rospy.Time.from_sec(t); o.pose.pose.orientation.w = w\n"
      "  b.write(\"/odom\", o, t=o.header.stamp)\n"));
  const auto r = RunCommand(std::string(UAVTRACK_DETECT_BIN) + " --log " + bag);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("1 scans"));
  EXPECT_THAT(r.output, HasSubstr("1 pose messages skipped, not decodable (first: " + bag + ": /odom"));
}

TEST(RosInputTest, StartAndDurationReadAPartOfTheRecording) {
  const auto r = RunCommand(std::string(UAVTRACK_DETECT_BIN) + " --log " + kRosFixtures +
                            "points.mcap --start 1 --duration 2.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Scans every 0.1 s from the first: [1.0 s, 3.05 s) holds 21 of them.
  EXPECT_THAT(r.output, HasSubstr("points.mcap: 21 scans"));
  const auto past = RunCommand(std::string(UAVTRACK_DETECT_BIN) + " --log " + kRosFixtures + "points.mcap --start 100");
  EXPECT_EQ(past.exit_code, 1);
  EXPECT_THAT(past.output, HasSubstr("no scan of /livox/lidar in the window --start/--duration gives"));
}

TEST(InspectToolTest, ListsARosRecordingsTopicsAndWhatTheToolsWouldUse) {
  const auto r = RunCommand(std::string(UAVTRACK_INSPECT_BIN) + " " + kRosFixtures + "ros2_mcap " + kRosFixtures + "ros2_sqlite");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("format: ROS 2 bag (MCAP)"));
  EXPECT_THAT(r.output, HasSubstr("format: ROS 2 bag (sqlite3)"));
  EXPECT_THAT(r.output, HasSubstr("/livox/lidar: sensor_msgs/msg/PointCloud2, 60 messages over 5.900 s (10.00"));
  EXPECT_THAT(r.output, HasSubstr("the tools use: points /livox/lidar, pose /odom"));
  EXPECT_THAT(r.output, HasSubstr("--truth_topics"));
  EXPECT_THAT(r.output, Not(HasSubstr("error")));
}

}  // namespace
}  // namespace uavtrack
