// Fuzzes lib/livox's LVX2 reader, which takes files from anyone's Livox
// Viewer 2. The input is read as a whole LVX2 file from memory, twice: for
// the first Mid-360 and for the lidar_id in the input's bytes 61-64 (the
// first device-info record's). Either way the reader must:
//   - refuse with InvalidArgument or DataLoss, naming the file, or succeed;
//   - count every package once (datagrams + other devices + IMU + other
//     data types) and hand on exactly `datagrams` datagrams;
//   - hand on only datagrams the decoder takes whole: length = size, data
//     type 1 or 2, dot_num records, the nominal time_interval and a right
//     CRC; a wrong version byte or a timestamp past 2^63 ns, both copied
//     from the package, are the faults allowed (the decoder counts them).
// A broken property is __builtin_trap(): libFuzzer saves the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>

#include "absl/strings/match.h"
#include "lib/livox/byte_order.h"
#include "lib/livox/lvx2_file.h"
#include "lib/livox/packet.h"

namespace uavtrack::fuzz {
namespace {

[[noreturn]] void FailLvx2(const char* what) {
  std::fprintf(stderr, "lvx2_file_fuzzer: %s\n", what);
  __builtin_trap();
}

void RequireLvx2(bool condition, const char* what) {
  if (!condition) FailLvx2(what);
}

void CheckDatagram(absl::Span<const uint8_t> datagram) {
  livox::PacketFault fault = livox::PacketFault::kNone;
  const absl::StatusOr<livox::DecodedPacket> p = livox::DecodePacket(datagram, &fault);
  if (!p.ok()) {
    RequireLvx2(fault == livox::PacketFault::kWrongVersion || fault == livox::PacketFault::kTimestampOutOfRange,
                "a datagram the decoder refuses for its shape");
    return;
  }
  RequireLvx2(p->crc_ok, "a datagram with a wrong CRC");
  RequireLvx2(p->header.data_type == 1 || p->header.data_type == 2, "a datagram of another data type");
  RequireLvx2(p->header.time_interval == livox::kLvx2TimeInterval, "a datagram without the nominal time_interval");
  RequireLvx2(p->points.size() == p->header.dot_num, "point count");
}

void CheckRead(const uint8_t* data, size_t size, const livox::Lvx2ReadOptions& options) {
  int64_t handed_on = 0;
  const absl::StatusOr<livox::Lvx2Counts> counts = livox::ReadLvx2DatagramsFromBytes(
      absl::MakeConstSpan(data, size), "fuzz.lvx2",
      [&](absl::Span<const uint8_t> datagram) {
        CheckDatagram(datagram);
        ++handed_on;
        return absl::OkStatus();
      },
      options);
  if (!counts.ok()) {
    const absl::StatusCode code = counts.status().code();
    RequireLvx2(code == absl::StatusCode::kInvalidArgument || code == absl::StatusCode::kDataLoss,
                "an error other than InvalidArgument or DataLoss");
    RequireLvx2(absl::StartsWith(counts.status().message(), "fuzz.lvx2: "), "an error not naming the file");
    return;
  }
  const livox::Lvx2Counts& c = *counts;
  RequireLvx2(c.datagrams == handed_on, "datagram count");
  RequireLvx2(c.packages == c.datagrams + c.other_devices + c.imu + c.other_data_types, "packages do not add up");
  RequireLvx2(c.devices >= 1 && c.frames >= 0, "devices or frames");
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uavtrack::fuzz::CheckRead(data, size, {});
  // The first device-info record's lidar_id: 24 + 5 + 32 bytes in.
  if (size >= 65) {
    uavtrack::livox::Lvx2ReadOptions options;
    options.lidar_id = uavtrack::livox::LoadU32(data + 61);
    uavtrack::fuzz::CheckRead(data, size, options);
  }
  return 0;
}
