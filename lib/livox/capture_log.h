// A Mid-360 recording as a ScanLog (lib/io/scan_log.h), so that the offline
// tools read it with the same --log as a recorded log directory: a packet
// capture (pcap / pcapng, pcap_file.h), the bridge's packet file
// (packet_file.h) or a Livox Viewer 2 recording (LVX2, lvx2_file.h: its first
// Mid-360's packages as datagrams), its datagrams cut into frames by the same FrameAssembler
// as the bridge's live packets. The poses come from the caller: one fixed
// pose (a static sensor) or a trajectory interpolated at each frame's time.
// A recording has no ground truth.
#ifndef UAVTRACK_LIVOX_CAPTURE_LOG_H_
#define UAVTRACK_LIVOX_CAPTURE_LOG_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/core/trajectory.h"
#include "lib/io/scan_log.h"
#include "lib/livox/frame_assembler.h"
#include "lib/livox/lvx2_file.h"
#include "lib/livox/pcap_file.h"

namespace uavtrack::livox {

struct LogInputOptions {
  // For recordings, which carry no poses: exactly one of these.
  std::optional<Pose> fixed_pose;
  std::string tum_poses;  // a TUM file, interpolated at each frame's t_ns
  AssemblerOptions assembler;
};

// Calls `each` with every datagram of a Mid-360 recording, a capture's UDP
// payloads, a packet file's records or an LVX2's rebuilt packages (told apart
// by content), in order; stops early with the status `each` returns. The
// capture's counts for a capture, nullopt otherwise; an LVX2's counts in
// *lvx2 when given.
absl::StatusOr<std::optional<CaptureCounts>> ReadMid360Datagrams(
    const std::string& path, const std::function<absl::Status(absl::Span<const uint8_t>)>& each,
    std::optional<Lvx2Counts>* lvx2 = nullptr);

// A recording's frames, cut as the bridge cuts them, with what the
// assembler counted and, for a capture, the capture's counts.
struct AssembledRecording {
  std::vector<Scan> frames;
  AssemblerCounters counters;
  std::optional<CaptureCounts> capture;
  std::optional<Lvx2Counts> lvx2;
};
absl::StatusOr<AssembledRecording> AssembleMid360Recording(const std::string& path, const AssemblerOptions& options);

// Whether `path` is a Mid-360 recording this reads (a capture, an LVX2 or a
// packet file), told by content; false for a directory.
bool IsMid360Recording(const std::string& path);

// Every frame of the recording, in memory. InvalidArgument when neither or
// both pose options are given, or a frame has no pose in the TUM file
// (naming the frame's time); the reader's errors otherwise.
absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenMid360Recording(const std::string& path,
                                                                 const LogInputOptions& options);

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_CAPTURE_LOG_H_
