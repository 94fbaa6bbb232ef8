// Fuzzes lib/livox's Mid-360 packet decoder and frame assembler, the code
// that reads UDP datagrams from the network. Each input is used twice:
//   - as one datagram: DecodePacket must refuse it with InvalidArgument and
//     a fault kind, or accept it with a consistent header (length == size,
//     dot_num records of a known type filling the payload exactly); an
//     accepted packet of type 2, or of type 1 with coordinates within 1 km,
//     re-encodes (EncodePacket) to the same bytes, CRC included;
//   - as a stream: the input cut into datagrams by u16 length prefixes and
//     fed to a FrameAssembler, whose counters must add up (every datagram
//     counted exactly once) and whose scans have one time offset per point.
// A broken property is __builtin_trap(): libFuzzer saves the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "lib/livox/frame_assembler.h"
#include "lib/livox/packet.h"

namespace uavtrack::fuzz {
namespace {

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "livox_packet_fuzzer: %s\n", what);
  __builtin_trap();
}

void Require(bool condition, const char* what) {
  if (!condition) Fail(what);
}

void CheckOne(const uint8_t* data, size_t size) {
  livox::PacketFault fault = livox::PacketFault::kNone;
  const absl::StatusOr<livox::DecodedPacket> p = livox::DecodePacket(absl::MakeConstSpan(data, size), &fault);
  if (!p.ok()) {
    Require(p.status().code() == absl::StatusCode::kInvalidArgument, "error other than InvalidArgument");
    Require(fault != livox::PacketFault::kNone, "refused without a fault kind");
    return;
  }
  Require(fault == livox::PacketFault::kNone, "accepted with a fault kind");
  const livox::PacketHeader& h = p->header;
  Require(h.version == 0, "accepted a wrong version");
  Require(h.length == size, "accepted a length mismatch");
  const size_t record = livox::RecordSize(h.data_type);
  Require(record != 0, "accepted an unknown data type");
  Require(livox::kHeaderSize + size_t{h.dot_num} * record == size, "accepted a dot_num mismatch");
  if (h.data_type == 0) {
    Require(p->imu.size() == h.dot_num && p->points.empty(), "IMU sample count");
    return;
  }
  Require(p->points.size() == h.dot_num && p->imu.empty(), "point count");
  bool exact = h.data_type == 2;
  if (h.data_type == 1) {
    exact = true;
    for (const livox::PacketPoint& q : p->points) {
      if (std::abs(q.x) > 1000.0f || std::abs(q.y) > 1000.0f || std::abs(q.z) > 1000.0f) exact = false;
    }
  }
  if (!exact) return;
  const std::vector<uint8_t> again = livox::EncodePacket(h, p->points);
  // The encoder writes the reserved bytes 12-23 as zeros, and recomputes
  // the CRC field: equal only when the input's was right.
  for (size_t i = 0; i < size; ++i) {
    if (i >= 12 && i < 24) continue;
    if (i >= 24 && i < 28 && !p->crc_ok) continue;
    Require(again[i] == data[i], "re-encoding changed a byte");
  }
  Require(again.size() == size, "re-encoding changed the size");
}

void CheckStream(FuzzInput& in) {
  livox::AssemblerOptions options;
  const uint8_t flags = in.U8();
  options.frame_ns = (flags & 1) ? 1'000'000 : 100'000'000;
  options.max_jump_ns = options.frame_ns * (1 + (flags >> 1 & 7));
  options.resync_packets = 1 + (flags >> 4 & 3);
  options.max_points_per_frame = (flags & 0x40) ? 50 : 200'000;
  absl::StatusOr<livox::FrameAssembler> assembler = livox::FrameAssembler::Create(options);
  Require(assembler.ok(), "assembler options refused");
  std::vector<Scan> scans;
  int64_t fed = 0;
  while (in.remaining() > 0) {
    const std::string d = in.Bytes(in.U16() % 1500);
    assembler->AddDatagram(absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(d.data()), d.size()), &scans);
    ++fed;
  }
  assembler->Flush(&scans);
  const livox::AssemblerCounters& c = assembler->counters();
  Require(c.datagrams == fed, "datagram count");
  Require(c.packets_ok + c.imu_packets + c.dropped() == fed, "counters do not add up");
  Require(c.frames == static_cast<int64_t>(scans.size()), "frame count");
  int64_t points = 0;
  for (size_t i = 0; i < scans.size(); ++i) {
    Require(scans[i].time_offset_ns.size() == scans[i].points.size(), "time offsets per point");
    Require(static_cast<int64_t>(scans[i].points.size()) <= options.max_points_per_frame, "frame over its bound");
    points += static_cast<int64_t>(scans[i].points.size());
  }
  Require(points == c.points, "point count");
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uavtrack::fuzz::CheckOne(data, size);
  uavtrack::fuzz::FuzzInput in(data, size);
  uavtrack::fuzz::CheckStream(in);
  return 0;
}
