// Cuts a Mid-360's point packets into frames by time and turns each frame into
// a Scan (lib/core/scan.h): points in the sensor frame, metres, with per-point
// time offsets.
//
// Time: the packet header's `timestamp` (offset 28, u64 ns, the time of the
// packet's first point; docs/livox-mid360.md §5), in whatever clock its
// `time_type` names (0 since power-on, 1 PTP, 2 GPS); the device time is kept,
// never replaced by host time. Point i of a packet is at PointTimeNs()
// (packet.h).
//
// Frames: `frame_cnt` means nothing in non-repetitive scanning
// (docs/livox-mid360.md §2, §4), so frames are cut like livox_ros_driver2 does
// with a sync source (docs/livox-mid360.md §4): at whole multiples of frame_ns
// of the packet timestamps. A packet belongs, whole, to the window its
// timestamp falls in (its last points may lie up to one packet span, ~0.5 ms,
// past the window). The Scan's t_ns is the window's start; the frame is emitted
// when the first packet of a later window arrives, or on Flush(). Windows
// without packets give no scan.
//
// Order: a packet not later than the previous accepted one is dropped and
// counted (duplicate when its timestamp equals it, out of order when earlier);
// UDP on a direct link rarely reorders, and a frame already emitted cannot take
// more points. A timestamp more than max_jump_ns away from the previous one
// either way (a corrupt packet, or the sensor rebooted or switched clocks) is
// dropped as a time jump, unless resync_packets such packets in a row agree
// with each other (each after the previous, within max_jump_ns): then the
// assembler flushes its frame and follows the new time line (counted as a
// resync). The scans of the new time line are earlier than the old ones after
// a reboot: the bridge re-bases them (lib/livox/clock_rebaser.h) before the
// server, which refuses a scan not later than the previous, sees them.
//
// Guards: a packet whose CRC-32 does not match is dropped unless keep_bad_crc
// (docs/livox-mid360.md §7, §9.3); a point farther than max_range_m from the
// sensor, or with a coordinate that is not finite, is dropped. Each is counted.
#ifndef UAVTRACK_LIVOX_FRAME_ASSEMBLER_H_
#define UAVTRACK_LIVOX_FRAME_ASSEMBLER_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/scan.h"
#include "lib/livox/packet.h"

namespace uavtrack::livox {

// Points farther than this from the sensor are not returns but garbage (a
// type-1 record reaches 2,147 km): Livox specifies the Mid-360's range as
// 70 m at 80% reflectivity (docs/livox-mid360.md §4); 200 m leaves room for
// a retro-reflector's returns beyond it.
inline constexpr double kMid360MaxRangeM = 200.0;

struct AssemblerOptions {
  int64_t frame_ns = 100'000'000;  // 10 Hz, the ROS driver's default (docs/livox-mid360.md §4)
  std::string sensor_id;
  int64_t max_jump_ns = 1'000'000'000;
  int resync_packets = 16;
  // The server's default per-scan limit: points past it in one frame are
  // dropped and counted (a 100 ms Mid-360 frame has about 20,000).
  int64_t max_points_per_frame = 200'000;
  // Keep packets whose CRC-32 does not match (counted in bad_crc_kept), for
  // a firmware that leaves the field unfilled (docs/livox-mid360.md §9.3).
  bool keep_bad_crc = false;
  double max_range_m = kMid360MaxRangeM;
};

struct AssemblerCounters {
  int64_t datagrams = 0;        // everything fed in
  int64_t packets_ok = 0;       // decoded point packets taken into a frame
  int64_t imu_packets = 0;      // decoded, data_type 0: skipped
  std::array<int64_t, kNumPacketFaults> faults{};  // indexed by PacketFault
  int64_t bad_crc = 0;          // CRC-32 mismatch: dropped (docs/livox-mid360.md §7, §9.3)
  int64_t bad_crc_kept = 0;     // CRC-32 mismatch, used anyway (keep_bad_crc)
  int64_t duplicates = 0;
  int64_t out_of_order = 0;
  int64_t time_jumps = 0;
  int64_t resyncs = 0;
  int64_t points = 0;           // in emitted scans
  int64_t zero_points = 0;      // x = y = z = 0, "no return" / FOV-cropped (docs/livox-mid360.md §3.6): dropped
  int64_t overflow_points = 0;  // past max_points_per_frame: dropped
  int64_t far_points = 0;       // farther than max_range_m: dropped
  int64_t non_finite_points = 0;  // a coordinate NaN or infinite: dropped
  int64_t frames = 0;           // scans emitted

  int64_t fault(PacketFault f) const { return faults[static_cast<int>(f)]; }
  // Every datagram refused or dropped, whatever the reason (not IMU).
  int64_t dropped() const;
};

// "datagrams 12 ok 10 imu 0 dropped 2 (too_short 1 ...) ... frames 1".
std::string FormatCounters(const AssemblerCounters& counters);

class FrameAssembler {
 public:
  // InvalidArgument for frame_ns < 1 ms or > 1 s (offsets are uint32 ns;
  // one second keeps them far from overflowing), max_jump_ns < frame_ns,
  // resync_packets < 1, max_points_per_frame < 1 or max_range_m not > 0.
  static absl::StatusOr<FrameAssembler> Create(AssemblerOptions options);

  // Decodes one datagram and takes it; completed scans are appended to *out.
  void AddDatagram(absl::Span<const uint8_t> datagram, std::vector<Scan>* out);
  // A decoded packet (counted as a datagram too).
  void AddPacket(const DecodedPacket& packet, std::vector<Scan>* out);
  // Emits the frame in progress, if any.
  void Flush(std::vector<Scan>* out);

  const AssemblerCounters& counters() const { return counters_; }
  const AssemblerOptions& options() const { return options_; }

 private:
  explicit FrameAssembler(AssemblerOptions options) : options_(std::move(options)) {}
  void Take(const DecodedPacket& packet, std::vector<Scan>* out);
  bool InTimeOrder(uint64_t t, std::vector<Scan>* out);  // false: dropped (counted)
  void AddPoints(const DecodedPacket& packet, uint64_t window);
  uint64_t WindowStart(uint64_t t_ns) const;

  AssemblerOptions options_;
  AssemblerCounters counters_;
  std::optional<uint64_t> last_ns_;       // timestamp of the last accepted packet
  std::optional<uint64_t> jump_last_ns_;  // the run of jumped packets that may become a resync
  int jump_run_ = 0;
  std::optional<Scan> frame_;             // the frame in progress
  uint64_t frame_window_ = 0;             // its window's start
};

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_FRAME_ASSEMBLER_H_
