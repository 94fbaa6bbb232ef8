#include "lib/livox/frame_assembler.h"

#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "tests/livox/packet_builder.h"

namespace uavtrack::livox {
namespace {

using testing::ExpectedScan;
using testing::PacketsOf;

constexpr int64_t kFrameNs = 100'000'000;
constexpr int64_t kT0 = 5'000'000'000;  // a whole number of frames

std::vector<LidarPoint> Points(int n, float base) {
  std::vector<LidarPoint> points;
  for (int i = 0; i < n; ++i) {
    points.push_back(LidarPoint{base + 0.001f * i, -2.0f + 0.01f * i, 1.5f, static_cast<float>(i % 256)});
  }
  return points;
}

FrameAssembler Make(AssemblerOptions options = {}) {
  options.sensor_id = "mid";
  absl::StatusOr<FrameAssembler> a = FrameAssembler::Create(options);
  EXPECT_TRUE(a.ok()) << a.status();
  return *std::move(a);
}

void ExpectSameScan(const Scan& got, const Scan& want) {
  EXPECT_EQ(got.t_ns, want.t_ns);
  EXPECT_EQ(got.sensor_id, want.sensor_id);
  ASSERT_EQ(got.points.size(), want.points.size());
  for (size_t i = 0; i < got.points.size(); ++i) {
    EXPECT_EQ(got.points[i].x, want.points[i].x) << i;
    EXPECT_EQ(got.points[i].y, want.points[i].y) << i;
    EXPECT_EQ(got.points[i].z, want.points[i].z) << i;
    EXPECT_EQ(got.points[i].intensity, want.points[i].intensity) << i;
  }
  EXPECT_EQ(got.time_offset_ns, want.time_offset_ns);
}

TEST(FrameAssemblerTest, RejectsBadOptions) {
  AssemblerOptions o;
  o.frame_ns = 0;
  EXPECT_FALSE(FrameAssembler::Create(o).ok());
  o = {};
  o.max_jump_ns = o.frame_ns - 1;
  EXPECT_FALSE(FrameAssembler::Create(o).ok());
  o = {};
  o.resync_packets = 0;
  EXPECT_FALSE(FrameAssembler::Create(o).ok());
}

TEST(FrameAssemblerTest, CutsFramesAtWholeMultiplesOf100ms) {
  FrameAssembler a = Make();
  // 200 packets of 96 = 96 ms of packets from kT0 + 2 ms: one frame; the
  // next frame's first packet closes it.
  const std::vector<LidarPoint> first = Points(200 * 96, 1.0f);
  const std::vector<LidarPoint> second = Points(5 * 96 + 17, 7.0f);
  std::vector<Scan> out;
  for (const auto& p : PacketsOf(first, kT0 + 2'000'000)) a.AddDatagram(p, &out);
  EXPECT_TRUE(out.empty());
  for (const auto& p : PacketsOf(second, kT0 + kFrameNs + 10)) a.AddDatagram(p, &out);
  ASSERT_EQ(out.size(), 1u);
  ExpectSameScan(out[0], ExpectedScan(first, kT0 + 2'000'000, kT0, "mid"));
  a.Flush(&out);
  ASSERT_EQ(out.size(), 2u);
  ExpectSameScan(out[1], ExpectedScan(second, kT0 + kFrameNs + 10, kT0 + kFrameNs, "mid"));
  EXPECT_EQ(a.counters().frames, 2);
  EXPECT_EQ(a.counters().packets_ok, 200 + 6);
  EXPECT_EQ(a.counters().points, 200 * 96 + 5 * 96 + 17);
  EXPECT_EQ(a.counters().dropped(), 0);
  a.Flush(&out);  // nothing in progress
  EXPECT_EQ(out.size(), 2u);
}

TEST(FrameAssemblerTest, APacketBelongsWholeToTheWindowOfItsTimestamp) {
  FrameAssembler a = Make();
  std::vector<Scan> out;
  // Starts 0.1 ms before the boundary: its last points lie past it, yet it
  // is in the first frame, with offsets beyond 100 ms.
  for (const auto& p : PacketsOf(Points(96, 1.0f), kT0 + kFrameNs - 100'000)) a.AddDatagram(p, &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].t_ns, kT0);
  EXPECT_GT(out[0].time_offset_ns.back(), static_cast<uint32_t>(kFrameNs));
}

TEST(FrameAssemblerTest, EmptyWindowsGiveNoScanAndFrameLengthIsAnOption) {
  AssemblerOptions o;
  o.frame_ns = 50'000'000;
  FrameAssembler a = Make(o);
  std::vector<Scan> out;
  for (int64_t t : {kT0, kT0 + 49'000'000, kT0 + 50'000'000, kT0 + 260'000'000}) {
    for (const auto& p : PacketsOf(Points(10, 1.0f), t)) a.AddDatagram(p, &out);
  }
  a.Flush(&out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].t_ns, kT0);
  EXPECT_EQ(out[0].points.size(), 20u);
  EXPECT_EQ(out[1].t_ns, kT0 + 50'000'000);
  EXPECT_EQ(out[2].t_ns, kT0 + 250'000'000);
}

TEST(FrameAssemblerTest, DuplicatesAndOutOfOrderPacketsAreDroppedAndCounted) {
  FrameAssembler a = Make();
  const auto packets = PacketsOf(Points(4 * 96, 1.0f), kT0);
  std::vector<Scan> out;
  a.AddDatagram(packets[0], &out);
  a.AddDatagram(packets[2], &out);
  a.AddDatagram(packets[2], &out);  // duplicate
  a.AddDatagram(packets[1], &out);  // late: out of order
  a.AddDatagram(packets[0], &out);  // out of order
  a.AddDatagram(packets[3], &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 3u * 96);
  EXPECT_EQ(a.counters().duplicates, 1);
  EXPECT_EQ(a.counters().out_of_order, 2);
  EXPECT_EQ(a.counters().packets_ok, 3);
  EXPECT_EQ(a.counters().dropped(), 3);
  EXPECT_EQ(a.counters().datagrams, 6);
  // The frame's points are packets 0, 2, 3 in order.
  EXPECT_EQ(out[0].points[96].x, testing::AsMillimetres(1.0f + 0.001f * 192));
}

TEST(FrameAssemblerTest, MalformedDatagramsAreCountedByKindAndNeverStopAFrame) {
  FrameAssembler a = Make();
  const auto packets = PacketsOf(Points(2 * 96, 1.0f), kT0);
  std::vector<Scan> out;
  a.AddDatagram(packets[0], &out);
  std::vector<uint8_t> bad = packets[1];
  a.AddDatagram(absl::MakeConstSpan(bad).subspan(0, 10), &out);  // too short
  a.AddDatagram(absl::MakeConstSpan(bad).subspan(0, 100), &out);  // truncated
  bad[0] = 5;
  a.AddDatagram(bad, &out);  // wrong version
  bad = packets[1];
  bad.push_back(1);
  a.AddDatagram(bad, &out);  // length mismatch
  bad = packets[1];
  bad[10] = 9;
  a.AddDatagram(bad, &out);  // unknown data type
  bad = packets[1];
  bad[5] = 95;
  a.AddDatagram(bad, &out);  // dot_num
  a.AddDatagram(packets[1], &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 2u * 96);
  const AssemblerCounters& c = a.counters();
  for (PacketFault f : {PacketFault::kTooShort, PacketFault::kTruncated, PacketFault::kWrongVersion,
                        PacketFault::kLengthMismatch, PacketFault::kUnknownDataType, PacketFault::kDotNumMismatch}) {
    EXPECT_EQ(c.fault(f), 1) << PacketFaultName(f);
  }
  EXPECT_EQ(c.dropped(), 6);
  EXPECT_EQ(c.packets_ok, 2);
  EXPECT_EQ(c.bad_crc, 0);
}

TEST(FrameAssemblerTest, ImuPacketsAreSkippedAndBadCrcPacketsDropped) {
  FrameAssembler a = Make();
  std::vector<Scan> out;
  PacketHeader imu;
  imu.data_type = 0;
  imu.timestamp_ns = kT0 + 1;
  a.AddDatagram(EncodePacket(imu, {}, {ImuSample{}}), &out);
  const std::vector<std::vector<uint8_t>> packets = PacketsOf(Points(2 * 96, 1.0f), kT0 + 2);
  std::vector<uint8_t> p = packets[0];
  p[24] ^= 1;  // crc32 field
  a.AddDatagram(p, &out);
  // A corrupt timestamp under a bad CRC does not disturb the time line.
  std::vector<uint8_t> q = packets[1];
  q[35] ^= 0x40;  // the timestamp's top byte: about 146 years ahead
  a.AddDatagram(q, &out);
  a.AddDatagram(packets[1], &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 96u);
  EXPECT_EQ(out[0].points[0].x, testing::AsMillimetres(1.0f + 0.001f * 96));
  EXPECT_EQ(a.counters().imu_packets, 1);
  EXPECT_EQ(a.counters().bad_crc, 2);
  EXPECT_EQ(a.counters().bad_crc_kept, 0);
  EXPECT_EQ(a.counters().time_jumps, 0);
  EXPECT_EQ(a.counters().dropped(), 2);
  EXPECT_NE(FormatCounters(a.counters()).find("bad_crc 2"), std::string::npos);
}

TEST(FrameAssemblerTest, KeepBadCrcKeepsThemCounted) {
  AssemblerOptions o;
  o.keep_bad_crc = true;
  FrameAssembler a = Make(o);
  std::vector<Scan> out;
  std::vector<uint8_t> p = PacketsOf(Points(96, 1.0f), kT0 + 2)[0];
  p[24] ^= 1;
  a.AddDatagram(p, &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 96u);
  EXPECT_EQ(a.counters().bad_crc, 0);
  EXPECT_EQ(a.counters().bad_crc_kept, 1);
  EXPECT_EQ(a.counters().dropped(), 0);
}

TEST(FrameAssemblerTest, PointsBeyondTheRangeAndNonFiniteOnesAreDropped) {
  FrameAssembler a = Make();
  std::vector<Scan> out;
  // Type 1 reaches +-2,147 km: the largest i32 mm, and points just inside
  // and outside 200 m (checked against the Euclidean norm, not per axis).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  DecodedPacket packet;
  packet.crc_ok = true;
  packet.header.dot_num = 7;
  packet.header.time_interval = 4750;
  packet.header.timestamp_ns = kT0;
  packet.points = {PacketPoint{2147483.647f, 0, 0, 1, 0}, PacketPoint{-2147483.648f, 1, 1, 1, 0},
                   PacketPoint{199.9f, 0, 0, 1, 0},       PacketPoint{150, 150, 0, 1, 0},
                   PacketPoint{nan, 1, 1, 1, 0},          PacketPoint{1, -inf, 1, 1, 0},
                   PacketPoint{115, 115, 0, 1, 0}};
  a.AddPacket(packet, &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].points.size(), 2u);  // 199.9 m and 162.6 m
  EXPECT_EQ(out[0].points[0].x, 199.9f);
  EXPECT_EQ(out[0].points[1].x, 115.0f);
  EXPECT_EQ(out[0].time_offset_ns.size(), 2u);
  EXPECT_EQ(a.counters().far_points, 3);  // 2,147 km twice and 212 m
  EXPECT_EQ(a.counters().non_finite_points, 2);
  // The same from the wire: a type-1 packet at the i32 limit.
  FrameAssembler wire = Make();
  for (const auto& d : PacketsOf({LidarPoint{3e6f, 0, 0, 0}, LidarPoint{1, 2, 3, 0}}, kT0)) wire.AddDatagram(d, &out);
  wire.Flush(&out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].points.size(), 1u);
  EXPECT_EQ(wire.counters().far_points, 1);
  // The range is an option.
  AssemblerOptions near;
  near.max_range_m = 2.0;
  FrameAssembler close = Make(near);
  for (const auto& d : PacketsOf({LidarPoint{1.5f, 1.5f, 0, 0}, LidarPoint{1, 1, 1, 0}}, kT0)) close.AddDatagram(d, &out);
  close.Flush(&out);
  EXPECT_EQ(close.counters().far_points, 1);
  near.max_range_m = 0;
  EXPECT_FALSE(FrameAssembler::Create(near).ok());
}

TEST(FrameAssemblerTest, ZeroPointsAreDroppedAndTheFrameSizeIsBounded) {
  AssemblerOptions o;
  o.max_points_per_frame = 100;
  FrameAssembler a = Make(o);
  std::vector<LidarPoint> points = Points(2 * 96, 1.0f);
  points[3] = LidarPoint{0.0f, 0.0f, 0.0f, 60.0f};  // a FOV-cropped point (docs/livox-mid360.md §3.6)
  std::vector<Scan> out;
  for (const auto& p : PacketsOf(points, kT0)) a.AddDatagram(p, &out);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].points.size(), 100u);
  EXPECT_EQ(out[0].time_offset_ns.size(), 100u);
  EXPECT_EQ(a.counters().zero_points, 1);
  EXPECT_EQ(a.counters().overflow_points, 2 * 96 - 1 - 100);
}

TEST(FrameAssemblerTest, ALoneTimeJumpIsDroppedAndARunOfThemResyncs) {
  AssemblerOptions o;
  o.resync_packets = 3;
  FrameAssembler a = Make(o);
  std::vector<Scan> out;
  uint16_t cnt = 0;
  for (const auto& p : PacketsOf(Points(96, 1.0f), kT0, 1, &cnt)) a.AddDatagram(p, &out);
  // One corrupt timestamp an hour ahead, then the stream goes on.
  for (const auto& p : PacketsOf(Points(96, 2.0f), kT0 + 3'600'000'000'000, 1, &cnt)) a.AddDatagram(p, &out);
  for (const auto& p : PacketsOf(Points(96, 3.0f), kT0 + 1'000'000, 1, &cnt)) a.AddDatagram(p, &out);
  EXPECT_EQ(a.counters().time_jumps, 1);
  EXPECT_TRUE(out.empty());
  // The sensor rebooted: its clock restarts near zero, three packets agree.
  for (const auto& p : PacketsOf(Points(3 * 96, 4.0f), 1'000'000, 1, &cnt)) a.AddDatagram(p, &out);
  EXPECT_EQ(a.counters().time_jumps, 3);  // the first two of the run
  EXPECT_EQ(a.counters().resyncs, 1);
  ASSERT_EQ(out.size(), 1u);  // the frame before the reboot
  EXPECT_EQ(out[0].t_ns, kT0);
  EXPECT_EQ(out[0].points.size(), 2u * 96);
  a.Flush(&out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].t_ns, 0);
  EXPECT_EQ(out[1].points.size(), 96u);  // the third packet of the run, the one that resynced
}

TEST(FrameAssemblerTest, WildTimestampsNeverOverflowAndThoseFrom2To63AreRefused) {
  FrameAssembler a = Make();
  std::vector<Scan> out;
  for (uint64_t t : {~0ull, 0ull, ~0ull - 5, 1ull << 63, (1ull << 63) - 1}) {
    PacketHeader h;
    h.timestamp_ns = t;
    h.time_interval = 0xFFFF;
    std::vector<PacketPoint> pts(96, PacketPoint{1, 2, 3, 0, 0});
    a.AddDatagram(EncodePacket(h, pts), &out);
  }
  a.Flush(&out);
  EXPECT_FALSE(out.empty());
  EXPECT_EQ(a.counters().fault(PacketFault::kTimestampOutOfRange), 3);
  for (const Scan& scan : out) EXPECT_GE(scan.t_ns, 0);
}

}  // namespace
}  // namespace uavtrack::livox
