#include "lib/input/open_log.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "lib/core/status_macros.h"
#include "lib/io/recorded_log.h"
#include "lib/livox/capture_log.h"
#include "lib/rosbag/bag_log.h"
#include "lib/rosbag/open_store.h"

namespace uavtrack::input {
namespace {

bool HasTopicOptions(const LogOptions& o) {
  return !o.topics.points_topic.empty() || !o.topics.pose_topic.empty() || !o.topics.truth_topics.empty();
}

// The flags given that `kind` has no use for.
std::vector<std::string> Unused(LogKind kind, const LogOptions& o) {
  std::vector<std::string> unused;
  const bool ros = kind == LogKind::kRosRecording;
  if (!ros && HasTopicOptions(o)) unused.push_back("--points_topic / --pose_topic / --truth_topics");
  if (!ros && o.extrinsic) unused.push_back("--extrinsic");
  if (!ros && (o.start_ns != 0 || o.duration_ns != 0)) unused.push_back("--start / --duration");
  if (kind != LogKind::kMid360Recording && !o.tum_poses.empty()) unused.push_back("--poses");
  if (kind == LogKind::kLogDirectory && o.fixed_pose) unused.push_back("--fixed_pose");
  return unused;
}

absl::Status CheckOptions(const std::string& path, LogKind kind, const LogOptions& options) {
  const std::vector<std::string> unused = Unused(kind, options);
  if (unused.empty()) return absl::OkStatus();
  const char* why = kind == LogKind::kLogDirectory    ? "it holds its own ego poses and one sensor's scans"
                    : kind == LogKind::kRosRecording ? "its poses come from --pose_topic or --fixed_pose"
                                                      : "it holds one stream of Mid-360 packets";
  return absl::InvalidArgumentError(absl::StrCat(path, " is a ", LogKindName(kind), " (", why,
                                                 "); not for it: ", absl::StrJoin(unused, ", ")));
}

absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenRosRecording(const std::string& path, const LogOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<rosbag::MessageStore> store, rosbag::OpenMessageStore(path));
  rosbag::BagLogOptions bag;
  bag.topics = options.topics;
  bag.fixed_pose = options.fixed_pose;
  bag.extrinsic = options.extrinsic;
  bag.start_ns = options.start_ns;
  bag.duration_ns = options.duration_ns;
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<rosbag::BagLog> log, rosbag::BagLog::Open(std::move(store), bag));
  return std::unique_ptr<io::ScanLog>(std::move(log));
}

}  // namespace

LogKind DetectLogKind(const std::string& path) {
  if (rosbag::DetectStoreKind(path) != rosbag::StoreKind::kNone) return LogKind::kRosRecording;
  if (livox::IsMid360Recording(path)) return LogKind::kMid360Recording;
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) return LogKind::kLogDirectory;
  return LogKind::kNone;
}

const char* LogKindName(LogKind kind) {
  switch (kind) {
    case LogKind::kLogDirectory:
      return "recorded log directory";
    case LogKind::kMid360Recording:
      return "Mid-360 recording";
    case LogKind::kRosRecording:
      return "ROS recording";
    case LogKind::kNone:
      break;
  }
  return "file of no known format";
}

absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenScanLog(const std::string& path, const LogOptions& options) {
  const LogKind kind = DetectLogKind(path);
  if (kind == LogKind::kNone) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) return absl::NotFoundError(absl::StrCat(path, ": no such file or directory"));
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": not a recorded log directory, a Mid-360 recording (pcap, pcapng, packet file, LVX2) or a ROS "
              "recording (ROS 1 bag, ROS 2 bag, MCAP)"));
  }
  UAVTRACK_RETURN_IF_ERROR(CheckOptions(path, kind, options));
  if (kind == LogKind::kRosRecording) return OpenRosRecording(path, options);
  if (kind == LogKind::kMid360Recording) {
    livox::LogInputOptions recording;
    recording.fixed_pose = options.fixed_pose;
    recording.tum_poses = options.tum_poses;
    recording.assembler = options.assembler;
    return livox::OpenMid360Recording(path, recording);
  }
  UAVTRACK_ASSIGN_OR_RETURN(io::RecordedLog log, io::RecordedLog::Open(path));
  return std::unique_ptr<io::ScanLog>(new io::RecordedLog(std::move(log)));
}

}  // namespace uavtrack::input
