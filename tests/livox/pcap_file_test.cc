// Packet captures: the fixtures in tests/livox/fixtures were written by
// tcpdump (stream.pcap, with stream.pkts holding the same datagrams) and by
// make_capture_variants.py from the pcap and pcapng specifications
// (pcapng with VLAN tags; big-endian nanosecond pcap of Linux cooked
// frames), and read back by tcpdump too.
#include "lib/livox/pcap_file.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/io/text_file.h"
#include "lib/livox/packet_file.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::livox {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;
using testing_util::WriteTempFile;

const std::string kFixtures = "tests/livox/fixtures/";

std::vector<std::vector<uint8_t>> PacketFileDatagrams(const std::string& path) {
  std::vector<std::vector<uint8_t>> out;
  EXPECT_TRUE(ReadPacketFile(path, [&](absl::Span<const uint8_t> d) {
                out.emplace_back(d.begin(), d.end());
                return absl::OkStatus();
              }).ok());
  return out;
}

absl::StatusOr<CaptureCounts> Read(const std::string& path, std::vector<std::vector<uint8_t>>* out) {
  return ReadCaptureUdpPayloads(path, [out](absl::Span<const uint8_t> d) {
    out->emplace_back(d.begin(), d.end());
    return absl::OkStatus();
  });
}

TEST(PcapFileTest, EveryFixtureGivesThePacketFilesDatagramsByteForByte) {
  const std::vector<std::vector<uint8_t>> want = PacketFileDatagrams(kFixtures + "stream.pkts");
  ASSERT_EQ(want.size(), 18u);
  for (const char* name : {"stream.pcap", "stream_vlan.pcapng", "stream_sll.pcap"}) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(IsPacketCapture(kFixtures + name));
    std::vector<std::vector<uint8_t>> got;
    absl::StatusOr<CaptureCounts> counts = Read(kFixtures + name, &got);
    ASSERT_THAT(counts, IsOk());
    EXPECT_EQ(got, want);
    EXPECT_EQ(counts->packets, 18);
    EXPECT_EQ(counts->udp_datagrams, 18);
    EXPECT_EQ(counts->skipped + counts->fragments + counts->truncated, 0);
  }
  EXPECT_FALSE(IsPacketCapture(kFixtures + "stream.pkts"));
  EXPECT_FALSE(IsPacketCapture(kFixtures + "missing.pcap"));
}

TEST(PcapFileTest, ACaptureCutShortDeliversWhatCameBeforeAndNamesTheRecord) {
  absl::StatusOr<std::string> bytes = io::ReadTextFile(kFixtures + "stream.pcap");
  ASSERT_THAT(bytes, IsOk());
  const std::string cut = WriteTempFile("cut.pcap", bytes->substr(0, bytes->size() - 100));
  std::vector<std::vector<uint8_t>> got;
  EXPECT_THAT(Read(cut, &got).status(), StatusIs(absl::StatusCode::kDataLoss, "cut.pcap: record 18"));
  EXPECT_EQ(got.size(), 17u);
}

TEST(PcapFileTest, WhatIsNoCaptureIsRefusedNamingTheFile) {
  const std::string text = WriteTempFile("notes.pcap", "not a capture at all\n");
  std::vector<std::vector<uint8_t>> got;
  EXPECT_FALSE(IsPacketCapture(text));
  EXPECT_THAT(Read(text, &got).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "notes.pcap: not a packet capture"));
  EXPECT_THAT(Read(text + ".missing", &got).status(), StatusIs(absl::StatusCode::kNotFound, "cannot open"));
  // A link type the reader does not take apart (IEEE 802.11, 105).
  absl::StatusOr<std::string> bytes = io::ReadTextFile(kFixtures + "stream.pcap");
  ASSERT_THAT(bytes, IsOk());
  std::string wifi = *bytes;
  wifi[20] = 105;
  EXPECT_THAT(Read(WriteTempFile("wifi.pcap", wifi), &got).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, "is not Ethernet, Linux cooked, loopback or raw IPv4"));
  EXPECT_TRUE(got.empty());
}

// Frames cut by the snapshot length, IP fragments and other traffic are
// counted, not handed on.
TEST(PcapFileTest, TruncatedFragmentedAndForeignPacketsAreCountedAndSkipped) {
  absl::StatusOr<std::string> bytes = io::ReadTextFile(kFixtures + "stream.pcap");
  ASSERT_THAT(bytes, IsOk());
  std::string edited = *bytes;
  // The first record starts at 24: 16 bytes of record header, then the
  // Ethernet frame; IPv4 starts 14 bytes in.
  const size_t ip = 24 + 16 + 14;
  edited[ip + 6] = 0x20;  // more fragments
  const size_t second = 24 + 16 + static_cast<uint8_t>(edited[24 + 8]) + 256 * static_cast<uint8_t>(edited[24 + 9]);
  edited[second + 16 + 14 + 9] = 6;  // the second packet: TCP
  // The third cut by a 40-byte snapshot: its UDP header is incomplete.
  const size_t third = second + 16 + static_cast<uint8_t>(edited[second + 8]) +
                       256 * static_cast<uint8_t>(edited[second + 9]);
  const size_t third_frame = static_cast<uint8_t>(edited[third + 8]) + 256 * static_cast<uint8_t>(edited[third + 9]);
  std::string cut_record = edited.substr(third, 16 + 40);
  cut_record[8] = 40;
  cut_record[9] = 0;
  edited = edited.substr(0, third) + cut_record + edited.substr(third + 16 + third_frame);
  std::vector<std::vector<uint8_t>> got;
  absl::StatusOr<CaptureCounts> counts = Read(WriteTempFile("edited.pcap", edited), &got);
  ASSERT_THAT(counts, IsOk());
  EXPECT_EQ(counts->packets, 18);
  EXPECT_EQ(counts->fragments, 1);
  EXPECT_EQ(counts->skipped, 1);
  EXPECT_EQ(counts->truncated, 1);
  EXPECT_EQ(counts->udp_datagrams, 15);
  const std::vector<std::vector<uint8_t>> want = PacketFileDatagrams(kFixtures + "stream.pkts");
  EXPECT_EQ(got, std::vector<std::vector<uint8_t>>(want.begin() + 3, want.end()));
}

}  // namespace
}  // namespace uavtrack::livox
