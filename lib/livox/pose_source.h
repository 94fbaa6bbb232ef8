// Where the bridge takes the ego pose of each scan from: a TUM pose file, one
// fixed pose, or a live feed of text lines over UDP. The pose must be in the
// sensor's clock (the packets' timestamps, frame_assembler.h): with time_type 0
// that is time since the sensor powered on, so a TUM file or a live feed needs
// the sensor on PTP/GPS time (docs/livox-mid360.md §5) or poses stamped in its
// clock.
#ifndef UAVTRACK_LIVOX_POSE_SOURCE_H_
#define UAVTRACK_LIVOX_POSE_SOURCE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "lib/core/pose.h"
#include "lib/core/trajectory.h"
#include "lib/livox/udp_socket.h"

namespace uavtrack::livox {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // The ego pose at t_ns; an error when there is none (the scan is then
  // not sent, and counted).
  virtual absl::StatusOr<Pose> At(int64_t t_ns) = 0;
};

// The same pose at every time.
std::unique_ptr<PoseSource> MakeFixedPoseSource(const Pose& pose);

// Interpolated in a TUM file (lib/io/tum_file.h, lib/core/trajectory.h):
// linear in position and slerp between the poses around t_ns, the end
// pose up to max_gap_ns outside, OutOfRange beyond.
absl::StatusOr<std::unique_ptr<PoseSource>> MakeTumPoseSource(const std::string& path,
                                                              int64_t max_gap_ns = Trajectory::kDefaultMaxGapNs);
std::unique_ptr<PoseSource> MakeTrajectoryPoseSource(Trajectory trajectory);

// --pose "x,y,z,qw,qx,qy,qz" (metres; a unit quaternion, w first, as
// ValidatePose checks it). InvalidArgument naming what is wrong.
absl::StatusOr<Pose> ParsePoseFlag(absl::string_view text);

// Where a live feed's lines put the quaternion's w: last, as TUM files and
// --fixed_pose do ("t_ns x y z qx qy qz qw", the bridge's --pose_feed), or
// first ("t_ns x y z qw qx qy qz", the deprecated --pose_udp).
enum class QuaternionOrder { kWLast, kWFirst };

// One line of the live feed: t_ns then the pose, fields separated by spaces
// or tabs, t_ns an integer in ns, the rest decimal numbers, the quaternion
// unit and in `order`. Empty lines and lines starting with '#' are not
// poses (NotFound); anything else malformed is InvalidArgument.
absl::StatusOr<StampedPose> ParsePoseLine(absl::string_view line, QuaternionOrder order);

// The latest poses of a live feed, thread-safe. At(t):
//  - between two held poses at most max_gap_ns apart: interpolated (as the
//    TUM source);
//  - after the newest pose by at most max_gap_ns: the newest pose (the
//    feed usually lags the LiDAR by a few ms; extrapolating velocity would
//    invent motion);
//  - otherwise Unavailable (no pose yet, or the feed stalled) or OutOfRange
//    (older than the poses held).
// Poses not later than the newest are refused (InvalidArgument) and
// counted; at most `capacity` poses are kept, the oldest dropped.
class LivePoseFeed : public PoseSource {
 public:
  explicit LivePoseFeed(QuaternionOrder order, int64_t max_gap_ns = Trajectory::kDefaultMaxGapNs,
                        size_t capacity = 4096)
      : order_(order), max_gap_ns_(max_gap_ns), capacity_(capacity) {}

  absl::Status Add(const StampedPose& pose) ABSL_LOCKS_EXCLUDED(mutex_);
  absl::StatusOr<Pose> At(int64_t t_ns) override ABSL_LOCKS_EXCLUDED(mutex_);

  int64_t accepted() const { return accepted_; }
  int64_t rejected() const { return rejected_; }

  // Adds the poses of one datagram: one or more lines. Counts malformed or
  // refused lines as rejected.
  void AddDatagram(absl::string_view text) ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  const QuaternionOrder order_;
  const int64_t max_gap_ns_;
  const size_t capacity_;
  absl::Mutex mutex_;
  std::deque<StampedPose> poses_ ABSL_GUARDED_BY(mutex_);
  std::atomic<int64_t> accepted_{0};
  std::atomic<int64_t> rejected_{0};
};

// A LivePoseFeed filled by a thread receiving on a UDP socket until
// destruction.
class UdpPoseReceiver : public PoseSource {
 public:
  // Binds `address` (host:port); lines are read in `order`.
  static absl::StatusOr<std::unique_ptr<UdpPoseReceiver>> Start(const std::string& address, QuaternionOrder order,
                                                                int64_t max_gap_ns = Trajectory::kDefaultMaxGapNs);
  ~UdpPoseReceiver() override;

  absl::StatusOr<Pose> At(int64_t t_ns) override { return feed_.At(t_ns); }
  int port() const { return port_; }
  const LivePoseFeed& feed() const { return feed_; }
  int64_t datagrams() const ABSL_LOCKS_EXCLUDED(datagrams_mutex_);
  // For tests: waits until n datagrams have been taken (their poses are
  // then in the feed); false after `timeout`, a hang guard.
  bool WaitForDatagrams(int64_t n, std::chrono::milliseconds timeout) ABSL_LOCKS_EXCLUDED(datagrams_mutex_);

 private:
  UdpPoseReceiver(UdpSocket socket, QuaternionOrder order, int64_t max_gap_ns);
  void Run();

  UdpSocket socket_;
  int port_;
  LivePoseFeed feed_;
  std::atomic<bool> stop_{false};
  mutable absl::Mutex datagrams_mutex_;
  int64_t datagrams_ ABSL_GUARDED_BY(datagrams_mutex_) = 0;
  std::thread thread_;
};

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_POSE_SOURCE_H_
