#include "lib/livox/capture_log.h"

#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"
#include "lib/io/tum_file.h"
#include "lib/livox/packet_file.h"
#include "lib/livox/pcap_file.h"

namespace uavtrack::livox {
namespace {

class Mid360Recording final : public io::ScanLog {
 public:
  Mid360Recording(std::string path, std::vector<Scan> scans, std::vector<Pose> poses)
      : path_(std::move(path)), scans_(std::move(scans)), poses_(std::move(poses)) {}

  const std::string& path() const override { return path_; }
  size_t size() const override { return scans_.size(); }
  int64_t TimeNs(size_t i) const override { return scans_[i].t_ns; }
  absl::StatusOr<Scan> ReadScan(size_t i) const override {
    Scan scan = scans_[i];
    scan.sensor_id.clear();  // as a recorded log: the caller names the sensor
    return scan;
  }
  const Pose& PoseAt(size_t i) const override { return poses_[i]; }
  bool has_ground_truth() const override { return false; }
  absl::Span<const TargetTruth> TruthAt(size_t) const override { return {}; }
  const std::vector<TargetTruth>& AllTruth() const override { return no_truth_; }

 private:
  std::string path_;
  std::vector<Scan> scans_;
  std::vector<Pose> poses_;
  std::vector<TargetTruth> no_truth_;
};

absl::StatusOr<std::vector<Pose>> PosesOf(const std::string& path, const std::vector<Scan>& scans,
                                          const LogInputOptions& options) {
  if (options.fixed_pose.has_value() == !options.tum_poses.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ": a recording holds no poses: give one of a TUM pose file (--poses) or a fixed pose (--fixed_pose)"));
  }
  if (options.fixed_pose) {
    UAVTRACK_RETURN_IF_ERROR(CheckPose(*options.fixed_pose));
    return std::vector<Pose>(scans.size(), *options.fixed_pose);
  }
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<StampedPose> stamped, io::ReadTumFile(options.tum_poses));
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create(std::move(stamped));
  if (!trajectory.ok()) return WithPrefix(options.tum_poses, trajectory.status());
  std::vector<Pose> poses;
  for (const Scan& scan : scans) {
    absl::StatusOr<Pose> pose = trajectory->At(scan.t_ns);
    if (!pose.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": the frame at ", scan.t_ns, " ns has no pose in ",
                                                     options.tum_poses, ": ", pose.status().message()));
    }
    poses.push_back(*pose);
  }
  return poses;
}

}  // namespace

absl::StatusOr<std::optional<CaptureCounts>> ReadMid360Datagrams(
    const std::string& path, const std::function<absl::Status(absl::Span<const uint8_t>)>& each,
    std::optional<Lvx2Counts>* lvx2) {
  if (IsPacketCapture(path)) {
    UAVTRACK_ASSIGN_OR_RETURN(const CaptureCounts counts, ReadCaptureUdpPayloads(path, each));
    return std::optional<CaptureCounts>(counts);
  }
  if (IsLvx2File(path)) {
    UAVTRACK_ASSIGN_OR_RETURN(const Lvx2Counts counts, ReadLvx2Datagrams(path, each));
    if (lvx2 != nullptr) *lvx2 = counts;
    return std::optional<CaptureCounts>();
  }
  UAVTRACK_RETURN_IF_ERROR(ReadPacketFile(path, each));
  return std::optional<CaptureCounts>();
}

absl::StatusOr<AssembledRecording> AssembleMid360Recording(const std::string& path, const AssemblerOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(FrameAssembler assembler, FrameAssembler::Create(options));
  AssembledRecording out;
  UAVTRACK_ASSIGN_OR_RETURN(out.capture, ReadMid360Datagrams(path, [&](absl::Span<const uint8_t> datagram) {
                              assembler.AddDatagram(datagram, &out.frames);
                              return absl::OkStatus();
                            }, &out.lvx2));
  assembler.Flush(&out.frames);
  out.counters = assembler.counters();
  return out;
}

bool IsMid360Recording(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return false;
  if (IsPacketCapture(path) || IsLvx2File(path)) return true;
  // A packet file has no header: its first record's u32 length, then a
  // data packet whose first byte, the version, is 0 (docs/livox-mid360.md §2).
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  uint8_t b[5] = {};
  const size_t got = std::fread(b, 1, 5, f);
  std::fclose(f);
  const uint32_t length = uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24;
  return got == 5 && length >= 1 && length <= kMaxDatagramBytes && b[4] == 0;
}

absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenMid360Recording(const std::string& path,
                                                                 const LogInputOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(AssembledRecording recording, AssembleMid360Recording(path, options.assembler));
  if (recording.frames.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no Mid-360 point frames in it"));
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<Pose> poses, PosesOf(path, recording.frames, options));
  return std::unique_ptr<io::ScanLog>(new Mid360Recording(path, std::move(recording.frames), std::move(poses)));
}

}  // namespace uavtrack::livox
