// --log PATH of the offline tools and the replay, told apart by content,
// not by name: a recorded log directory (lib/io/recorded_log.h); a Mid-360
// recording, i.e. a pcap / pcapng capture, the bridge's packet file or an
// LVX2 file (lib/livox/capture_log.h); or a ROS recording, i.e. a ROS 1
// bag, a ROS 2 bag or an MCAP file (lib/rosbag/bag_log.h). Each kind takes
// the options that make sense for it and refuses the others by name, so
// that a flag given for nothing is not silently ignored.
#ifndef UAVTRACK_INPUT_OPEN_LOG_H_
#define UAVTRACK_INPUT_OPEN_LOG_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/io/scan_log.h"
#include "lib/livox/frame_assembler.h"
#include "lib/rosbag/topic_roles.h"

namespace uavtrack::input {

struct LogOptions {
  // A static sensor's pose: for a Mid-360 recording (which holds no poses)
  // or a ROS recording without a pose topic.
  std::optional<Pose> fixed_pose;
  // A TUM pose file, interpolated at each frame: for a Mid-360 recording.
  std::string tum_poses;
  // ROS recordings: the topics, the LiDAR in the pose topic's frame, and
  // the part to read (from the first scan plus start_ns, for duration_ns;
  // 0: to the end).
  rosbag::TopicChoice topics;
  std::optional<Pose> extrinsic;
  int64_t start_ns = 0;
  int64_t duration_ns = 0;
  livox::AssemblerOptions assembler;
};

enum class LogKind { kNone, kLogDirectory, kMid360Recording, kRosRecording };
LogKind DetectLogKind(const std::string& path);
// "recorded log directory", "Mid-360 recording", "ROS recording".
const char* LogKindName(LogKind kind);

// The log at `path`. InvalidArgument naming the path and the flag when an
// option does not apply to its kind; the reader's errors otherwise.
absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenScanLog(const std::string& path, const LogOptions& options);

}  // namespace uavtrack::input

#endif  // UAVTRACK_INPUT_OPEN_LOG_H_
