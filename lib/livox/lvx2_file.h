// LVX2 files, the recordings Livox Viewer 2 writes, read as the Mid-360 UDP
// datagrams their point packages came from, so that the tools and the bridge
// take an .lvx2 through the same decoder and FrameAssembler as a packet
// capture (docs/formats.md, "LVX2 recordings").
//
// Layout (Livox, "LVX2 Specifications v1.0", 2023; docs/livox-mid360.md §8):
// a 24-byte public header ("livox_tech", version 2.0.0.0, magic 0xAC0EA767),
// a 5-byte private header (frame duration, device count), 63 bytes of device
// info per device, then frames: a 24-byte header (its own absolute offset, the
// next frame's, an index) and packages up to the next frame, each a 27-byte
// header and `length` bytes of points.
//
// Why datagrams rather than points: a package keeps every field of the wire
// header the decoder needs except two, and its point records are the wire's
// byte for byte (types 1 and 2). So each package of the chosen device becomes
// the 36-byte header it was cut from (version, udp_cnt, frame_cnt, data_type,
// time_type, timestamp copied back; dot_num = length / point size) followed by
// its points, and everything after that (checks, units, per-point times,
// frames) is the decoder's and the assembler's as for live packets. The two
// fields LVX2 drops are filled in:
//  - time_interval: LVX2 keeps none, so every datagram gets
//    kLvx2TimeInterval, a Mid-360 packet's span (see below);
//  - crc32: LVX2 keeps no per-packet CRC, so it is computed over the rebuilt
//    timestamp and points; it only says the copy is intact, not the sensor's.
// The 12 reserved header bytes are zero.
//
// Devices: packages of the first device whose device type is 9 (Mid-360) are
// read, unless Lvx2ReadOptions names a lidar_id; the others are counted and
// skipped, as are the chosen device's packages of data types other than 1 and
// 2 (the only ones the spec defines; an IMU type 0 is counted on its own).
#ifndef UAVTRACK_LIVOX_LVX2_FILE_H_
#define UAVTRACK_LIVOX_LVX2_FILE_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::livox {

// A Mid-360 point packet's time_interval (0.1 us units): 96 points at the
// spec sheet's 200,000 points/s lie 5 us apart, 95 x 5 us from first to last
// (docs/livox-mid360.md §4, a third-party figure that the measured 4750 of
// §4 agrees with) [unverified against a Viewer recording].
inline constexpr uint16_t kLvx2TimeInterval = 4750;
// "LVX2 Specifications v1.0", Device Info: device type 9 is the Mid-360.
inline constexpr uint8_t kLvx2DeviceMid360 = 9;

// Whether the file starts with LVX2's signature and version 2 (its content,
// not its name, says what it is).
bool IsLvx2File(const std::string& path);

struct Lvx2ReadOptions {
  // The device to read, by its device-info lidar_id; nullopt: the first
  // Mid-360 in the file.
  std::optional<uint32_t> lidar_id;
};

struct Lvx2Counts {
  uint32_t frame_duration_ms = 0;  // the private header's; unused (frames are cut by time)
  int devices = 0;                 // device-info records
  uint32_t lidar_id = 0;           // the device read
  std::string lidar_sn;            // its serial number
  int64_t frames = 0;              // frame headers read
  int64_t packages = 0;            // packages in those frames, every device
  int64_t datagrams = 0;           // rebuilt and handed to `each`
  int64_t other_devices = 0;       // packages of another lidar_id: skipped
  int64_t imu = 0;                 // the device's data type 0 packages: skipped
  int64_t other_data_types = 0;    // the device's types other than 0, 1, 2: skipped
};

// "LVX2: device 3232235888 (SN MID360TEST000112) of 1; 6 frames, 11
// packages, 11 datagrams; skipped: 0 of other devices, 0 IMU, 0 of other
// data types".
std::string FormatLvx2Counts(const Lvx2Counts& counts);

// Calls `each` with the datagram of every package of the chosen device, in
// file order; stops early with the status `each` returns. NotFound for a file
// that cannot be opened. InvalidArgument for a file that is no LVX2 (its
// signature or magic code), another version than 2, or no such device.
// DataLoss, naming the byte offset, for a header, frame or package cut short,
// a frame whose offsets point outside the file or elsewhere than where it
// lies, or a package whose points are not a whole number of records or too
// many for one datagram (the datagrams before it are delivered first).
absl::StatusOr<Lvx2Counts> ReadLvx2Datagrams(const std::string& path,
                                             const std::function<absl::Status(absl::Span<const uint8_t>)>& each,
                                             const Lvx2ReadOptions& options = {});

// The same from the file's bytes in memory; `name` stands for the file in the
// messages.
absl::StatusOr<Lvx2Counts> ReadLvx2DatagramsFromBytes(
    absl::Span<const uint8_t> bytes, const std::string& name,
    const std::function<absl::Status(absl::Span<const uint8_t>)>& each, const Lvx2ReadOptions& options = {});

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_LVX2_FILE_H_
