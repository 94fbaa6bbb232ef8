#include "lib/input/log_flags.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"
#include "lib/io/tum_file.h"

ABSL_FLAG(std::string, log, "",
          "The input, told apart by content: a recorded log directory (scans.csv, ego_poses.txt, ...); a Mid-360 "
          "recording (pcap / pcapng capture of its UDP stream, the bridge's packet file, or an LVX2 file), with "
          "--poses or --fixed_pose; or a ROS recording (ROS 1 .bag, ROS 2 bag folder with sqlite3 or MCAP "
          "storage, or an .mcap file), its topics chosen as uavtrack_inspect shows.");
ABSL_FLAG(std::string, poses, "", "For a Mid-360 recording: TUM pose file (t x y z qx qy qz qw), interpolated.");
ABSL_FLAG(std::string, fixed_pose, "",
          "For a Mid-360 or ROS recording from a static sensor: its pose \"x y z qx qy qz qw\" in the global frame "
          "(metres; the quaternion w last, as in TUM files).");
ABSL_FLAG(std::string, points_topic, "",
          "ROS recording: the points topic (PointCloud2 or Livox CustomMsg). Default: the only one.");
ABSL_FLAG(std::string, pose_topic, "",
          "ROS recording: the sensor's pose (Odometry, PoseStamped, PoseWithCovarianceStamped, TransformStamped "
          "or /tf). Default: the only Odometry topic, else a moving tf to the points' frame, else the only "
          "other pose topic.");
ABSL_FLAG(std::vector<std::string>, truth_topics, {},
          "ROS recording: ground truth, one pose topic per target (motion capture), comma-separated; target i "
          "is the i-th. Default: the only pose topic left, if there is exactly one.");
ABSL_FLAG(std::string, extrinsic, "",
          "ROS recording: the LiDAR's pose \"x y z qx qy qz qw\" in the frame the pose topic, tf or --fixed_pose "
          "gives (a pose that tracks the vehicle, not the sensor). Default: identity.");
ABSL_FLAG(double, start, 0.0, "ROS recording: skip this many seconds from the first scan.");
ABSL_FLAG(double, duration, 0.0, "ROS recording: read this many seconds from --start; 0: to the end.");

namespace uavtrack::input {
namespace {

absl::StatusOr<std::optional<Pose>> PoseFlag(const std::string& text, const char* flag) {
  if (text.empty()) return std::optional<Pose>();
  absl::StatusOr<Pose> pose = io::ParseTumPose(text);
  if (!pose.ok()) return WithPrefix(flag, pose.status());
  return std::optional<Pose>(*pose);
}

absl::StatusOr<int64_t> SecondsFlag(double seconds, const char* flag) {
  if (!std::isfinite(seconds) || seconds < 0 || seconds > 1e9) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": ", seconds, " is not a duration in seconds (>= 0)"));
  }
  return static_cast<int64_t>(std::llround(seconds * 1e9));
}

}  // namespace

absl::StatusOr<LogOptions> LogOptionsFromFlags() {
  LogOptions options;
  UAVTRACK_ASSIGN_OR_RETURN(options.fixed_pose, PoseFlag(absl::GetFlag(FLAGS_fixed_pose), "--fixed_pose"));
  UAVTRACK_ASSIGN_OR_RETURN(options.extrinsic, PoseFlag(absl::GetFlag(FLAGS_extrinsic), "--extrinsic"));
  if (options.fixed_pose && !absl::GetFlag(FLAGS_poses).empty()) {
    return absl::InvalidArgumentError("--poses and --fixed_pose: give one (a trajectory, or one pose)");
  }
  options.tum_poses = absl::GetFlag(FLAGS_poses);
  options.topics.points_topic = absl::GetFlag(FLAGS_points_topic);
  options.topics.pose_topic = absl::GetFlag(FLAGS_pose_topic);
  options.topics.truth_topics = absl::GetFlag(FLAGS_truth_topics);
  UAVTRACK_ASSIGN_OR_RETURN(options.start_ns, SecondsFlag(absl::GetFlag(FLAGS_start), "--start"));
  UAVTRACK_ASSIGN_OR_RETURN(options.duration_ns, SecondsFlag(absl::GetFlag(FLAGS_duration), "--duration"));
  return options;
}

absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenLogFromFlags() {
  if (absl::GetFlag(FLAGS_log).empty()) return absl::InvalidArgumentError("--log is required (see --help)");
  UAVTRACK_ASSIGN_OR_RETURN(const LogOptions options, LogOptionsFromFlags());
  return OpenScanLog(absl::GetFlag(FLAGS_log), options);
}

void PrintLogNotes(const io::ScanLog& log) {
  for (const std::string& note : log.Notes()) std::printf("  %s\n", note.c_str());
}

}  // namespace uavtrack::input
