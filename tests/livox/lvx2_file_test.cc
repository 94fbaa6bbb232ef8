// LVX2 recordings: the fixtures were written by make_lvx2.py, from the LVX2
// spec's tables alone, out of stream.pkts (every well-formed point packet of
// it, one package each, in 50 ms frames). Read back, each package must give
// the datagram it was cut from byte for byte, and the recording the frames
// the packet file and the tcpdump capture of the same stream give. The error
// cases edit the fixture's bytes.
#include "lib/livox/lvx2_file.h"

#include <cstring>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "lib/livox/byte_order.h"
#include "lib/livox/capture_log.h"
#include "lib/livox/packet.h"
#include "lib/livox/packet_file.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::livox {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;
using testing_util::WriteTempFile;
using Datagrams = std::vector<std::vector<uint8_t>>;

const std::string kLvx2Fixtures = "tests/livox/fixtures/";
constexpr uint32_t kMid360Id = 0xC0A80170;  // make_lvx2.py's lidar_ids
constexpr uint32_t kSecondMid360Id = 0xC0A80171;
constexpr uint32_t kHapId = 0xC0A80172;
constexpr size_t kFirstFrame = 24 + 5 + 63;  // one device

std::string Lvx2FixtureBytes(const std::string& name) {
  absl::StatusOr<std::string> bytes = io::ReadTextFile(kLvx2Fixtures + name);
  EXPECT_THAT(bytes, IsOk());
  return bytes.ok() ? *bytes : std::string();
}

absl::StatusOr<Lvx2Counts> ReadLvx2(const std::string& path, Datagrams* out, const Lvx2ReadOptions& options = {}) {
  return ReadLvx2Datagrams(
      path,
      [out](absl::Span<const uint8_t> d) {
        out->emplace_back(d.begin(), d.end());
        return absl::OkStatus();
      },
      options);
}

// The packet file's datagrams that decode as point packets.
Datagrams PointPacketsOfPacketFile() {
  Datagrams out;
  EXPECT_THAT(ReadPacketFile(kLvx2Fixtures + "stream.pkts",
                             [&](absl::Span<const uint8_t> d) {
                               absl::StatusOr<DecodedPacket> p = DecodePacket(d);
                               if (p.ok() && p->header.data_type != 0) out.emplace_back(d.begin(), d.end());
                               return absl::OkStatus();
                             }),
              IsOk());
  return out;
}

// The absolute offsets of the file's frames, following next_offset.
std::vector<size_t> Lvx2FrameOffsets(const std::string& bytes, size_t first) {
  std::vector<size_t> out;
  for (size_t at = first; at < bytes.size(); at = LoadU64(reinterpret_cast<const uint8_t*>(&bytes[at + 8]))) {
    out.push_back(at);
  }
  return out;
}

void SetU64(std::string& bytes, size_t at, uint64_t v) { StoreLe(reinterpret_cast<uint8_t*>(&bytes[at]), v, 8); }
void SetU32(std::string& bytes, size_t at, uint32_t v) { StoreLe(reinterpret_cast<uint8_t*>(&bytes[at]), v, 4); }

TEST(Lvx2FileTest, EachPackageGivesTheDatagramItWasCutFromByteForByte) {
  const Datagrams want = PointPacketsOfPacketFile();
  ASSERT_EQ(want.size(), 11u);
  Datagrams got;
  absl::StatusOr<Lvx2Counts> counts = ReadLvx2(kLvx2Fixtures + "stream.lvx2", &got);
  ASSERT_THAT(counts, IsOk());
  // time_interval (4750 in the stream, as kLvx2TimeInterval) and the CRC
  // are rebuilt; every other byte is the package's.
  EXPECT_EQ(got, want);
  EXPECT_EQ(counts->frame_duration_ms, 50u);
  EXPECT_EQ(counts->devices, 1);
  EXPECT_EQ(counts->lidar_id, kMid360Id);
  EXPECT_EQ(counts->lidar_sn, "MID360TEST000112");
  EXPECT_EQ(counts->packages, 11);
  EXPECT_EQ(counts->datagrams, 11);
  EXPECT_EQ(counts->other_devices + counts->imu + counts->other_data_types, 0);
  EXPECT_EQ(counts->frames, static_cast<int64_t>(Lvx2FrameOffsets(Lvx2FixtureBytes("stream.lvx2"), kFirstFrame).size()));
  EXPECT_THAT(FormatLvx2Counts(*counts), ::testing::HasSubstr("(SN MID360TEST000112) of 1;"));
}

void ExpectBitIdenticalFrames(const std::vector<Scan>& got, const std::vector<Scan>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t f = 0; f < got.size(); ++f) {
    SCOPED_TRACE(f);
    EXPECT_EQ(got[f].t_ns, want[f].t_ns);
    ASSERT_EQ(got[f].points.size(), want[f].points.size());
    EXPECT_EQ(std::memcmp(got[f].points.data(), want[f].points.data(), got[f].points.size() * sizeof(LidarPoint)), 0);
    EXPECT_EQ(got[f].time_offset_ns, want[f].time_offset_ns);
  }
}

TEST(Lvx2FileTest, TheRecordingGivesTheFramesOfThePacketFileAndTheCaptureBitForBit) {
  absl::StatusOr<AssembledRecording> lvx2 = AssembleMid360Recording(kLvx2Fixtures + "stream.lvx2", {});
  ASSERT_THAT(lvx2, IsOk());
  ASSERT_TRUE(lvx2->lvx2.has_value());
  EXPECT_FALSE(lvx2->capture.has_value());
  EXPECT_EQ(lvx2->lvx2->datagrams, 11);
  for (const char* name : {"stream.pkts", "stream.pcap"}) {
    SCOPED_TRACE(name);
    absl::StatusOr<AssembledRecording> want = AssembleMid360Recording(kLvx2Fixtures + name, {});
    ASSERT_THAT(want, IsOk());
    EXPECT_FALSE(want->lvx2.has_value());
    ASSERT_EQ(want->frames.size(), 3u);
    ExpectBitIdenticalFrames(lvx2->frames, want->frames);
    const AssemblerCounters& got = lvx2->counters;
    const AssemblerCounters& wire = want->counters;
    EXPECT_EQ(got.packets_ok, wire.packets_ok);
    EXPECT_EQ(got.duplicates, wire.duplicates);
    EXPECT_EQ(got.out_of_order, wire.out_of_order);
    EXPECT_EQ(got.points, wire.points);
    EXPECT_EQ(got.zero_points, wire.zero_points);
    EXPECT_EQ(got.frames, wire.frames);
    EXPECT_EQ(got.bad_crc, 0);
    // The broken datagrams and the IMU packet were never recorded.
    EXPECT_EQ(got.datagrams, wire.datagrams - wire.imu_packets - (wire.dropped() - wire.duplicates - wire.out_of_order));
    EXPECT_EQ(got.dropped(), got.duplicates + got.out_of_order);
    EXPECT_EQ(got.imu_packets, 0);
  }
  EXPECT_TRUE(IsLvx2File(kLvx2Fixtures + "stream.lvx2"));
  EXPECT_TRUE(IsMid360Recording(kLvx2Fixtures + "stream.lvx2"));
  EXPECT_FALSE(IsLvx2File(kLvx2Fixtures + "stream.pcap"));
  EXPECT_FALSE(IsLvx2File(kLvx2Fixtures + "stream.pkts"));
  EXPECT_FALSE(IsLvx2File(kLvx2Fixtures + "missing.lvx2"));
}

TEST(Lvx2FileTest, TheFirstMid360IsReadByDefaultAndOthersByTheirLidarId) {
  const std::string three = kLvx2Fixtures + "stream_three_devices.lvx2";
  Datagrams single;
  ASSERT_THAT(ReadLvx2(kLvx2Fixtures + "stream.lvx2", &single), IsOk());
  Datagrams got;
  absl::StatusOr<Lvx2Counts> counts = ReadLvx2(three, &got);
  ASSERT_THAT(counts, IsOk());
  EXPECT_EQ(got, single);  // not the HAP listed first
  EXPECT_EQ(counts->devices, 3);
  EXPECT_EQ(counts->lidar_id, kMid360Id);
  EXPECT_EQ(counts->packages, 11 + 11 + 3 + 2);
  EXPECT_EQ(counts->other_devices, 11 + 3);
  EXPECT_EQ(counts->imu, 1);
  EXPECT_EQ(counts->other_data_types, 1);

  Datagrams second;
  counts = ReadLvx2(three, &second, Lvx2ReadOptions{kSecondMid360Id});
  ASSERT_THAT(counts, IsOk());
  EXPECT_EQ(counts->lidar_sn, "MID360TEST000113");
  ASSERT_EQ(second.size(), 3u);
  for (size_t i = 0; i < second.size(); ++i) {
    absl::StatusOr<DecodedPacket> moved = DecodePacket(second[i]);
    absl::StatusOr<DecodedPacket> base = DecodePacket(single[i]);
    ASSERT_THAT(moved, IsOk());
    ASSERT_THAT(base, IsOk());
    EXPECT_EQ(moved->header.time_type, 1);
    EXPECT_EQ(moved->header.frame_cnt, 7 + i);
    EXPECT_EQ(moved->header.udp_cnt, base->header.udp_cnt);
    EXPECT_EQ(moved->header.timestamp_ns, base->header.timestamp_ns);
    EXPECT_TRUE(moved->crc_ok);
    ASSERT_EQ(moved->points.size(), base->points.size());
    for (size_t k = 0; k < base->points.size(); ++k) {
      EXPECT_NEAR(moved->points[k].x, base->points[k].x + 1.0f, 1e-4) << i << " " << k;
      EXPECT_EQ(moved->points[k].y, base->points[k].y);
    }
  }
  Datagrams hap;
  ASSERT_THAT(ReadLvx2(three, &hap, Lvx2ReadOptions{kHapId}), IsOk());
  EXPECT_EQ(hap, single);
  EXPECT_THAT(ReadLvx2(three, &hap, Lvx2ReadOptions{7}).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "no device with lidar_id 7 among its 3 devices"));
}

struct Lvx2Corruption {
  const char* what;
  std::string bytes;
  absl::StatusCode code;
  std::string message;
  size_t datagrams_before;  // delivered before the error
};

std::vector<Lvx2Corruption> HeaderCorruptions(const std::string& good) {
  std::vector<Lvx2Corruption> out;
  std::string signature = good;
  signature[0] = 'L';
  out.push_back({"signature", signature, absl::StatusCode::kInvalidArgument,
                 "not an LVX2 file: no \"livox_tech\" signature at byte 0", 0});
  std::string version = good;
  version[16] = 1;
  out.push_back({"version", version, absl::StatusCode::kInvalidArgument,
                 "LVX version 1.0.0.0 at byte 16; this reads version 2", 0});
  std::string magic = good;
  magic[20] ^= 1;
  out.push_back({"magic", magic, absl::StatusCode::kInvalidArgument, "magic code 0xAC0EA766 at byte 20", 0});
  out.push_back({"headers", good.substr(0, 20), absl::StatusCode::kDataLoss, "the headers at byte 0 cut short", 0});
  out.push_back({"devices", good.substr(0, 50), absl::StatusCode::kDataLoss, "the device info at byte 29 cut short", 0});
  std::string hap = good;
  hap[29 + 37] = 10;
  out.push_back({"no Mid-360", hap, absl::StatusCode::kInvalidArgument,
                 "no Mid-360 (device type 9) among its 1 devices", 0});
  return out;
}

std::vector<Lvx2Corruption> FrameCorruptions(const std::string& good) {
  std::vector<Lvx2Corruption> out;
  const std::vector<size_t> frames = Lvx2FrameOffsets(good, kFirstFrame);
  const size_t last = frames.back();
  const size_t before_last = 7;  // datagrams in the frames before the last (make_lvx2.py's grouping: 2, 5, 4)
  out.push_back({"frame header", good.substr(0, kFirstFrame + 10), absl::StatusCode::kDataLoss,
                 "frame header at byte 92 cut short", 0});
  std::string current = good;
  SetU64(current, kFirstFrame, 93);
  out.push_back({"current offset", current, absl::StatusCode::kDataLoss,
                 "frame header at byte 92 gives its offset as 93", 0});
  for (const int64_t next : {int64_t{-1}, int64_t{100}, static_cast<int64_t>(good.size() + 1)}) {
    std::string outside = good;
    SetU64(outside, kFirstFrame + 8, static_cast<uint64_t>(next));
    out.push_back({"next offset", outside, absl::StatusCode::kDataLoss,
                   absl::StrCat("frame at byte 92: next frame offset ", next, " is outside"), 0});
  }
  out.push_back({"cut tail", good.substr(0, good.size() - 100), absl::StatusCode::kDataLoss,
                 absl::StrCat("frame at byte ", last, ": next frame offset ", good.size(), " is outside"),
                 before_last});
  // The last frame shortened to end inside its first package's header, then
  // inside its points.
  std::string header_cut = good.substr(0, last + 24 + 10);
  SetU64(header_cut, last + 8, header_cut.size());
  out.push_back({"package header", header_cut, absl::StatusCode::kDataLoss,
                 absl::StrCat("package header at byte ", last + 24, " cut short by its frame's end at byte ",
                              header_cut.size()),
                 before_last});
  std::string points_cut = good.substr(0, last + 24 + 27 + 100);
  SetU64(points_cut, last + 8, points_cut.size());
  out.push_back({"package points", points_cut, absl::StatusCode::kDataLoss,
                 absl::StrCat("package at byte ", last + 24, ": 1344 bytes of points run past"), before_last});
  return out;
}

std::vector<Lvx2Corruption> PackageCorruptions(const std::string& good) {
  std::vector<Lvx2Corruption> out;
  const size_t last = Lvx2FrameOffsets(good, kFirstFrame).back();
  const size_t package = last + 24;
  // The last frame's first package one byte short of 96 points (the frame
  // and the file shortened with it: the frame holds just that package).
  std::string ragged = good.substr(0, package + 27 + 1343);
  SetU64(ragged, last + 8, ragged.size());
  SetU32(ragged, package + 18, 1343);
  out.push_back({"ragged points", ragged, absl::StatusCode::kDataLoss,
                 absl::StrCat("package at byte ", package, ": 1343 bytes of points are not a whole number of "
                              "14-byte points"),
                 7});
  // A frame appended holding one package of 4,679 points, 65,506 bytes: its
  // datagram's u16 length could not hold 36 more.
  std::string big = good;
  const size_t big_frame = big.size();
  std::string header = good.substr(package, 27);
  SetU32(header, 18, 4679 * 14);
  std::string frame(24, '\0');
  SetU64(frame, 0, big_frame);
  SetU64(frame, 8, big_frame + 24 + 27 + 4679 * 14);
  big += frame + header + std::string(4679 * 14, '\1');
  out.push_back({"too many points", big, absl::StatusCode::kDataLoss,
                 absl::StrCat("package at byte ", big_frame + 24, ": 4679 points, more than one Mid-360 datagram"),
                 11});
  return out;
}

TEST(Lvx2FileTest, BrokenFilesAreRefusedNamingTheFileAndTheByte) {
  const std::string good = Lvx2FixtureBytes("stream.lvx2");
  ASSERT_EQ(Lvx2FrameOffsets(good, kFirstFrame).size(), 3u);  // the last frame opens with a 96-point package
  std::vector<Lvx2Corruption> cases = HeaderCorruptions(good);
  for (std::vector<Lvx2Corruption> more : {FrameCorruptions(good), PackageCorruptions(good)}) {
    cases.insert(cases.end(), more.begin(), more.end());
  }
  for (const Lvx2Corruption& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string path = WriteTempFile("broken.lvx2", c.bytes);
    Datagrams got;
    EXPECT_THAT(ReadLvx2(path, &got).status(), StatusIs(c.code, "broken.lvx2: " + c.message));
    EXPECT_EQ(got.size(), c.datagrams_before);
    // The same from memory, under the name given.
    got.clear();
    absl::StatusOr<Lvx2Counts> from_bytes = ReadLvx2DatagramsFromBytes(
        absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(c.bytes.data()), c.bytes.size()), "mem.lvx2",
        [&](absl::Span<const uint8_t> d) {
          got.emplace_back(d.begin(), d.end());
          return absl::OkStatus();
        });
    EXPECT_THAT(from_bytes.status(), StatusIs(c.code, "mem.lvx2: " + c.message));
    EXPECT_EQ(got.size(), c.datagrams_before);
  }
  Datagrams none;
  EXPECT_THAT(ReadLvx2(kLvx2Fixtures + "missing.lvx2", &none).status(),
              StatusIs(absl::StatusCode::kNotFound, "missing.lvx2: cannot open"));
}

TEST(Lvx2FileTest, AnEmptyFrameAndTheCallersErrorAreTakenAsTheyCome) {
  std::string bytes = Lvx2FixtureBytes("stream.lvx2");
  const size_t end = bytes.size();
  std::string frame(24, '\0');
  SetU64(frame, 0, end);
  SetU64(frame, 8, end + 24);
  bytes += frame;
  Datagrams got;
  absl::StatusOr<Lvx2Counts> counts = ReadLvx2(WriteTempFile("empty_frame.lvx2", bytes), &got);
  ASSERT_THAT(counts, IsOk());
  EXPECT_EQ(got.size(), 11u);
  EXPECT_EQ(counts->frames, static_cast<int64_t>(Lvx2FrameOffsets(bytes, kFirstFrame).size()));
  int calls = 0;
  EXPECT_THAT(ReadLvx2Datagrams(kLvx2Fixtures + "stream.lvx2",
                                [&](absl::Span<const uint8_t>) {
                                  ++calls;
                                  return absl::CancelledError("enough");
                                })
                  .status(),
              StatusIs(absl::StatusCode::kCancelled, "enough"));
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace uavtrack::livox
