#include "lib/mcap/mcap_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

// A named namespace: unity builds join this binary's test files.
namespace uavtrack::mcap::reader_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_util::IsOk;
using testing_util::StatusIs;

// Written by @mcap/core from the source log (tests/fixtures/ros/write_fixtures.cjs).
const std::string kRosDir = "tests/fixtures/ros/";
const std::string kPointsMcap = kRosDir + "points.mcap";
const std::string kBagMcap = kRosDir + "ros2_mcap/ros2_mcap_0.mcap";
const std::string kUnitDir = kRosDir + "mcap_unit/";

std::vector<uint8_t> FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string Text(absl::Span<const uint8_t> bytes) { return std::string(bytes.begin(), bytes.end()); }

uint64_t Le(const std::vector<uint8_t>& b, size_t at, size_t n) {
  uint64_t v = 0;
  for (size_t i = 0; i < n; ++i) v |= uint64_t{b[at + i]} << (8 * i);
  return v;
}

void PutLe(std::vector<uint8_t>& b, size_t at, size_t n, uint64_t v) {
  for (size_t i = 0; i < n; ++i) b[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

struct ReadMessageCopy {
  std::string topic;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  std::vector<uint8_t> data;
  MessageLocation location;
};

std::vector<uint16_t> AllChannels(const McapReader& reader) {
  std::vector<uint16_t> ids;
  for (const Channel& c : reader.channels()) ids.push_back(c.id);
  return ids;
}

std::vector<ReadMessageCopy> ReadAll(const McapReader& reader, absl::Status* status = nullptr,
                                     std::vector<uint16_t> ids = {}) {
  if (ids.empty()) ids = AllChannels(reader);
  std::vector<ReadMessageCopy> out;
  const absl::Status s = reader.ForEachMessage(ids, [&](const MessageView& m) {
    out.push_back({reader.FindChannel(m.channel_id)->topic, m.log_time, m.publish_time,
                   std::vector<uint8_t>(m.data.begin(), m.data.end()), m.location});
    return absl::OkStatus();
  });
  if (status != nullptr) {
    *status = s;
  } else {
    EXPECT_THAT(s, IsOk());
  }
  return out;
}

std::unique_ptr<McapReader> OpenOrDie(const std::string& path) {
  absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::Open(path);
  EXPECT_THAT(r, IsOk());
  return r.ok() ? *std::move(r) : nullptr;
}

// The source log's scan k: its time and its PCD body (the points' bytes).
struct SourceScan {
  uint64_t t_ns = 0;
  std::vector<uint8_t> body;
};

std::vector<SourceScan> SourceScans() {
  std::ifstream csv(kRosDir + "source_log/scans.csv");
  std::string line;
  std::getline(csv, line);  // header
  std::vector<SourceScan> scans;
  while (std::getline(csv, line)) {
    const size_t a = line.find(','), b = line.find(',', a + 1);
    SourceScan s;
    s.t_ns = std::stoull(line.substr(a + 1, b - a - 1));
    const std::vector<uint8_t> pcd = FileBytes(kRosDir + "source_log/" + line.substr(b + 1));
    const std::string marker = "DATA binary\n";
    const auto at = std::search(pcd.begin(), pcd.end(), marker.begin(), marker.end());
    s.body.assign(at + static_cast<long>(marker.size()), pcd.end());
    scans.push_back(std::move(s));
  }
  return scans;
}

TEST(McapReaderTest, ReadsTheRosFixturesSchemasAndChannelsFromTheSummary) {
  const auto reader = OpenOrDie(kPointsMcap);
  ASSERT_NE(reader, nullptr);
  EXPECT_TRUE(reader->indexed_from_summary());
  EXPECT_THAT(reader->damage(), IsOk());
  EXPECT_EQ(reader->profile(), "ros2");
  std::vector<std::string> topics, types;
  for (const Channel& c : reader->channels()) {
    topics.push_back(c.topic);
    const Schema* s = reader->FindSchema(c.schema_id);
    ASSERT_NE(s, nullptr);
    types.push_back(s->name);
    EXPECT_EQ(s->encoding, "ros2msg");
    EXPECT_EQ(c.message_encoding, "cdr");
  }
  EXPECT_THAT(topics, ElementsAre("/livox/lidar", "/odom", "/uav1/pose", "/uav2/pose"));
  EXPECT_THAT(types, ElementsAre("sensor_msgs/msg/PointCloud2", "nav_msgs/msg/Odometry",
                                 "geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/PoseStamped"));
  const Schema* cloud = reader->FindSchema(reader->channels()[0].schema_id);
  EXPECT_THAT(cloud->data, HasSubstr("std_msgs/Header header\n"));
  EXPECT_THAT(cloud->data, HasSubstr("\nMSG: sensor_msgs/PointField\n"));
}

TEST(McapReaderTest, CountsAndTimesPerChannelMatchTheSourceLog) {
  const auto reader = OpenOrDie(kPointsMcap);
  ASSERT_NE(reader, nullptr);
  const std::vector<SourceScan> scans = SourceScans();
  ASSERT_EQ(scans.size(), 60u);
  const ChannelStats lidar = reader->StatsOf(reader->channels()[0].id);
  EXPECT_EQ(lidar.message_count, scans.size());
  EXPECT_EQ(lidar.first_log_time, scans.front().t_ns);
  EXPECT_EQ(lidar.last_log_time, scans.back().t_ns);
  for (const Channel& c : reader->channels()) {
    EXPECT_EQ(reader->StatsOf(c.id).message_count, 60u) << c.topic;
  }
}

// CDR (4-byte encapsulation header, little-endian): header.stamp's sec and
// nanosec first; the point bytes are the uint8[] before the final is_dense.
TEST(McapReaderTest, PointCloudMessagesHoldTheScansStampAndPcdBodyVerbatim) {
  const auto reader = OpenOrDie(kPointsMcap);
  ASSERT_NE(reader, nullptr);
  const std::vector<SourceScan> scans = SourceScans();
  const std::vector<ReadMessageCopy> clouds = ReadAll(*reader, nullptr, {reader->channels()[0].id});
  ASSERT_EQ(clouds.size(), scans.size());
  for (size_t k = 0; k < scans.size(); ++k) {
    const std::vector<uint8_t>& d = clouds[k].data;
    const size_t n = scans[k].body.size();
    ASSERT_GT(d.size(), n + 40);
    EXPECT_EQ(clouds[k].log_time, scans[k].t_ns);
    EXPECT_EQ(Le(d, 4, 4), scans[k].t_ns / 1'000'000'000) << k;
    EXPECT_EQ(Le(d, 8, 4), scans[k].t_ns % 1'000'000'000) << k;
    EXPECT_EQ(Text(absl::MakeConstSpan(d).subspan(16, 11)), "livox_frame");
    EXPECT_EQ(d.back(), 1) << "is_dense";
    EXPECT_EQ(Le(d, d.size() - 1 - n - 4, 4), n);
    EXPECT_TRUE(std::equal(scans[k].body.begin(), scans[k].body.end(), d.end() - 1 - static_cast<long>(n)))
        << "scan " << k;
  }
}

TEST(McapReaderTest, VisitsInLogTimeOrderAndReReadsEachMessageByLocation) {
  const auto reader = OpenOrDie(kPointsMcap);
  ASSERT_NE(reader, nullptr);
  const std::vector<ReadMessageCopy> all = ReadAll(*reader);
  ASSERT_EQ(all.size(), 240u);
  std::vector<uint8_t> again;
  for (size_t i = 0; i < all.size(); ++i) {
    if (i > 0) {
      EXPECT_LE(all[i - 1].log_time, all[i].log_time);
    }
    ASSERT_THAT(reader->ReadMessage(all[i].location, again), IsOk());
    EXPECT_EQ(again, all[i].data) << i;
  }
  // Backwards, so that the chunk cache is refilled.
  for (size_t i = all.size(); i-- > 0;) {
    ASSERT_THAT(reader->ReadMessage(all[i].location, again), IsOk());
    EXPECT_EQ(again, all[i].data) << i;
  }
}

TEST(McapReaderTest, TheLz4BagFileHoldsTheSameMessagesAsTheZstdFile) {
  const auto zstd = OpenOrDie(kPointsMcap);
  const auto lz4 = OpenOrDie(kBagMcap);
  ASSERT_NE(zstd, nullptr);
  ASSERT_NE(lz4, nullptr);
  const std::vector<ReadMessageCopy> a = ReadAll(*zstd), b = ReadAll(*lz4);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].topic, b[i].topic);
    EXPECT_EQ(a[i].log_time, b[i].log_time);
    EXPECT_EQ(a[i].data, b[i].data) << i;
  }
  EXPECT_EQ(lz4->FindChannel(lz4->channels()[0].id)->metadata.count("offered_qos_profiles"), 1u);
}


// The unit fixtures: /a (k = 0, 1, 2 at 100, 200, 300 ns) and /b (k = 0, 1
// at 150, 250) alternating; publish_time = log_time + 5; data {"topic":..,"k":..}.
void ExpectAlternatingMessages(const McapReader& reader) {
  const std::vector<ReadMessageCopy> all = ReadAll(reader);
  ASSERT_EQ(all.size(), 5u);
  const uint64_t times[] = {100, 150, 200, 250, 300};
  const char* texts[] = {R"({"topic":"/a","k":0})", R"({"topic":"/b","k":0})", R"({"topic":"/a","k":1})",
                         R"({"topic":"/b","k":1})", R"({"topic":"/a","k":2})"};
  std::vector<uint8_t> again;
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].log_time, times[i]);
    EXPECT_EQ(all[i].publish_time, times[i] + 5);
    EXPECT_EQ(Text(all[i].data), texts[i]);
    ASSERT_THAT(reader.ReadMessage(all[i].location, again), IsOk());
    EXPECT_EQ(again, all[i].data);
  }
  EXPECT_EQ(reader.StatsOf(reader.channels()[0].id).message_count, 3u);
  EXPECT_EQ(reader.StatsOf(reader.channels()[1].id).first_log_time, 150u);
  EXPECT_EQ(reader.StatsOf(reader.channels()[1].id).last_log_time, 250u);
  EXPECT_EQ(reader.channels()[0].metadata.at("role"), "a");
  EXPECT_EQ(reader.FindSchema(reader.channels()[1].schema_id)->name, "B");
}

TEST(McapReaderTest, ReadsMessagesOutsideChunksByScanningTheDataSection) {
  const auto reader = OpenOrDie(kUnitDir + "unchunked.mcap");
  ASSERT_NE(reader, nullptr);
  EXPECT_FALSE(reader->indexed_from_summary());
  EXPECT_THAT(reader->damage(), IsOk());
  ExpectAlternatingMessages(*reader);
  for (const ReadMessageCopy& m : ReadAll(*reader)) {
    EXPECT_EQ(m.location.chunk_offset, 0u);
  }
}

TEST(McapReaderTest, ReadsAFileWithoutSummaryByScanningItsChunks) {
  const auto reader = OpenOrDie(kUnitDir + "no_summary.mcap");
  ASSERT_NE(reader, nullptr);
  EXPECT_FALSE(reader->indexed_from_summary());
  EXPECT_THAT(reader->damage(), IsOk());
  ExpectAlternatingMessages(*reader);
  EXPECT_NE(ReadAll(*reader).front().location.chunk_offset, 0u);
}

TEST(McapReaderTest, MergesChunksInLogTimeOrderWithTiesInFileOrder) {
  const auto reader = OpenOrDie(kUnitDir + "interleaved.mcap");
  ASSERT_NE(reader, nullptr);
  EXPECT_TRUE(reader->indexed_from_summary());
  std::vector<std::string> order;
  std::vector<uint64_t> chunks;
  for (const ReadMessageCopy& m : ReadAll(*reader)) {
    order.push_back(absl::StrCat(m.topic, "@", m.log_time));
    chunks.push_back(m.location.chunk_offset);
  }
  // /a's messages were written first, in chunks before /b's.
  EXPECT_THAT(order, ElementsAre("/a@100", "/b@200", "/a@300", "/b@300", "/a@500", "/b@600", "/a@700", "/b@800"));
  EXPECT_LT(chunks[0], chunks[1]);
  EXPECT_GT(chunks[1], chunks[2]);
  std::vector<uint64_t> only_b;
  for (const ReadMessageCopy& m : ReadAll(*reader, nullptr, {reader->channels()[1].id})) {
    only_b.push_back(m.log_time);
  }
  EXPECT_THAT(only_b, ElementsAre(200, 300, 600, 800));
}

TEST(McapReaderTest, ScanningSkipsAttachmentsAndMetadataAndChecksTheAttachmentCrc) {
  std::vector<uint8_t> bytes = FileBytes(kUnitDir + "interleaved.mcap");
  bytes.resize(bytes.size() - 8);  // no trailing magic: the data section is scanned
  {
    absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(bytes, "cut.mcap");
    ASSERT_THAT(r, IsOk());
    EXPECT_FALSE((*r)->indexed_from_summary());
    EXPECT_THAT((*r)->damage(), StatusIs(absl::StatusCode::kDataLoss, "cut.mcap: no Footer"));
    EXPECT_EQ(ReadAll(**r).size(), 8u);
  }
  const std::string media = "application/yaml";
  const size_t at = std::search(bytes.begin(), bytes.end(), media.begin(), media.end()) - bytes.begin();
  const size_t crc_at = at + media.size() + 8 + Le(bytes, at + media.size(), 8);
  // opcode, length; log_time, create_time; name; media_type's length.
  const uint64_t attachment = at - 4 - std::strlen("calibration.yaml") - 4 - 16 - 9;
  ASSERT_EQ(bytes[attachment], 0x09);
  bytes[crc_at] ^= 0xFF;
  absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(bytes, "cut.mcap");
  ASSERT_THAT(r, IsOk());
  EXPECT_THAT((*r)->damage(), StatusIs(absl::StatusCode::kDataLoss,
                                       absl::StrCat("cut.mcap: Attachment record at offset ", attachment, ": crc")));
  // @mcap/core writes an attachment at once, before the chunk still open
  // (/a's fourth message): three messages precede the damage.
  EXPECT_EQ(ReadAll(**r).size(), 3u);
}


// Damaged copies of the fixtures, edited in memory.
class DamagedMcapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    points_ = FileBytes(kPointsMcap);
    const auto reader = OpenOrDie(kPointsMcap);
    ASSERT_NE(reader, nullptr);
    full_ = ReadAll(*reader);
    ASSERT_FALSE(full_.empty());
    chunk_ = full_.front().location.chunk_offset;  // the first chunk, zstd
    ASSERT_NE(chunk_, 0u);
    ASSERT_EQ(Text(absl::MakeConstSpan(points_).subspan(chunk_ + 9 + 32, 4)), "zstd");
  }

  // The error of opening and reading all of `bytes` as "bad.mcap".
  absl::Status OpenAndReadAll(const std::vector<uint8_t>& bytes) {
    absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(bytes, "bad.mcap");
    if (!r.ok()) return r.status();
    absl::Status s;
    ReadAll(**r, &s);
    return s;
  }

  std::vector<uint8_t> points_;
  std::vector<ReadMessageCopy> full_;
  uint64_t chunk_ = 0;
  // Chunk content: message_start_time, message_end_time (8 each),
  // uncompressed_size (8), uncompressed_crc (4), compression (4 + 4), records length (8).
  static constexpr size_t kUncompressedSizeAt = 9 + 16;
  static constexpr size_t kCrcAt = 9 + 24;
  static constexpr size_t kCompressionAt = 9 + 32;
  static constexpr size_t kRecordsLengthAt = 9 + 32 + 4;
};

TEST_F(DamagedMcapTest, BadLeadingMagicIsNoMcapFile) {
  points_[1] = 'X';
  EXPECT_THAT(McapReader::FromBuffer(points_, "bad.mcap"),
              StatusIs(absl::StatusCode::kInvalidArgument, "bad.mcap: not an MCAP file: no magic"));
  const absl::Status short_file = McapReader::FromBuffer({0x89, 'M'}, "short.mcap").status();
  EXPECT_THAT(short_file, StatusIs(absl::StatusCode::kInvalidArgument, "short.mcap: not an MCAP file"));
  EXPECT_THAT(short_file.message(), HasSubstr("at offset 0"));
  EXPECT_THAT(McapReader::Open("/nonexistent/x.mcap"), StatusIs(absl::StatusCode::kNotFound, "/nonexistent/x.mcap"));
}

TEST_F(DamagedMcapTest, ATruncatedFileGivesTheMessagesBeforeTheDamageAndSaysWhereItIs) {
  points_.resize(points_.size() / 2);
  absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(points_, "cut.mcap");
  ASSERT_THAT(r, IsOk());
  EXPECT_THAT((*r)->damage(), StatusIs(absl::StatusCode::kDataLoss, "cut.mcap: Chunk record at offset "));
  EXPECT_THAT((*r)->damage().message(), HasSubstr("runs past the end"));
  const std::vector<ReadMessageCopy> got = ReadAll(**r);
  ASSERT_GT(got.size(), 0u);
  ASSERT_LT(got.size(), full_.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].data, full_[i].data) << i;
  }
}

TEST_F(DamagedMcapTest, AChunkWithABadCrcIsAnErrorNamingTheChunkAndTopic) {
  points_[chunk_ + kCrcAt] ^= 0x01;
  EXPECT_THAT(OpenAndReadAll(points_),
              StatusIs(absl::StatusCode::kDataLoss,
                       absl::StrCat("bad.mcap: Chunk record at offset ", chunk_, " (topic /livox/lidar): the CRC-32")));
}

TEST_F(DamagedMcapTest, ABadChunkLengthIsAnErrorWithTheOffset) {
  std::vector<uint8_t> records_length = points_;
  PutLe(records_length, chunk_ + kRecordsLengthAt, 8, uint64_t{1} << 40);
  EXPECT_THAT(OpenAndReadAll(records_length),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       absl::StrCat("bad.mcap: Chunk record at offset ", chunk_,
                                    " (topic /livox/lidar): records length")));
  PutLe(points_, chunk_ + 1, 8, uint64_t{1} << 40);
  EXPECT_THAT(OpenAndReadAll(points_),
              StatusIs(absl::StatusCode::kDataLoss,
                       absl::StrCat("bad.mcap: Chunk record at offset ", chunk_,
                                    ": its length 1099511627776 runs past")));
}

TEST_F(DamagedMcapTest, AnUnknownCompressionIsUnimplemented) {
  std::memcpy(&points_[chunk_ + kCompressionAt], "zzzz", 4);
  EXPECT_THAT(OpenAndReadAll(points_), StatusIs(absl::StatusCode::kUnimplemented,
                                                absl::StrCat("bad.mcap: Chunk record at offset ", chunk_,
                                                             " (topic /livox/lidar): unknown compression \"zzzz\"")));
}

TEST_F(DamagedMcapTest, AHostileUncompressedSizeIsRefusedBeforeAllocating) {
  const uint64_t size = Le(points_, chunk_ + kUncompressedSizeAt, 8);
  PutLe(points_, chunk_ + kUncompressedSizeAt, 8, size * 100);  // the zstd frame says `size`
  EXPECT_THAT(OpenAndReadAll(points_),
              StatusIs(absl::StatusCode::kDataLoss, absl::StrCat("zstd: the frame holds ", size,
                                                                 " bytes, not the uncompressed_size ", size * 100)));
  PutLe(points_, chunk_ + kUncompressedSizeAt, 8, uint64_t{1} << 40);
  EXPECT_THAT(OpenAndReadAll(points_), StatusIs(absl::StatusCode::kInvalidArgument, "is over the cap"));
  // A chunk of about 100 bytes cannot hold 64 MiB, although the cap allows that.
  std::vector<uint8_t> small = FileBytes(kUnitDir + "no_summary.mcap");
  const size_t first_chunk = 8 + 9 + Le(small, 9, 8);
  ASSERT_EQ(small[first_chunk], 0x06);
  ASSERT_LT(Le(small, first_chunk + 1, 8), 200u);
  PutLe(small, first_chunk + kUncompressedSizeAt, 8, uint64_t{64} << 20);
  absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(small, "small.mcap");
  ASSERT_THAT(r, IsOk());
  EXPECT_THAT((*r)->damage(), StatusIs(absl::StatusCode::kInvalidArgument, "beyond zstd's ratio"));
}

TEST_F(DamagedMcapTest, ABadSummaryCrcFailsToOpen) {
  const size_t footer = points_.size() - 8 - 29;
  ASSERT_EQ(points_[footer], 0x02);
  const uint64_t summary_start = Le(points_, footer + 9, 8);
  points_[summary_start + 12] ^= 0x20;
  EXPECT_THAT(McapReader::FromBuffer(points_, "bad.mcap"),
              StatusIs(absl::StatusCode::kDataLoss,
                       absl::StrCat("bad.mcap: Footer record at offset ", footer, ": summary_crc")));
}

TEST(DamagedUnscannedMcapTest, TheDataSectionCrcAndChunkCrcAreCheckedWhenScanning) {
  std::vector<uint8_t> bytes = FileBytes(kUnitDir + "no_summary.mcap");
  const size_t data_end = bytes.size() - 8 - 29 - 13;
  ASSERT_EQ(bytes[data_end], 0x0F);
  std::vector<uint8_t> bad_data_crc = bytes;
  bad_data_crc[data_end + 9] ^= 0x01;
  absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(bad_data_crc, "scan.mcap");
  ASSERT_THAT(r, IsOk());
  EXPECT_THAT((*r)->damage(), StatusIs(absl::StatusCode::kDataLoss,
                                       absl::StrCat("scan.mcap: Data End record at offset ", data_end,
                                                    ": data_section_crc")));
  EXPECT_EQ(ReadAll(**r).size(), 5u);

  const std::string magic_then_header(reinterpret_cast<const char*>(bytes.data()), 8);
  const size_t first_chunk = 8 + 9 + Le(bytes, 9, 8);
  ASSERT_EQ(bytes[first_chunk], 0x06);
  bytes[first_chunk + 9 + 24] ^= 0x01;
  r = McapReader::FromBuffer(bytes, "scan.mcap");
  ASSERT_THAT(r, IsOk());
  EXPECT_THAT((*r)->damage(), StatusIs(absl::StatusCode::kDataLoss,
                                       absl::StrCat("scan.mcap: Chunk record at offset ", first_chunk,
                                                    ": the CRC-32")));
  EXPECT_EQ(ReadAll(**r).size(), 0u);
}

// Every truncation and every single-byte change of the unit fixtures: an
// error naming the file, or messages; never a crash (run under ASan or
// valgrind to see the difference).
TEST(DamagedUnscannedMcapTest, EveryTruncationAndByteFlipIsHandled) {
  for (const char* name : {"unchunked.mcap", "no_summary.mcap", "interleaved.mcap"}) {
    const std::vector<uint8_t> bytes = FileBytes(kUnitDir + name);
    for (size_t variant = 0; variant < 2 * bytes.size(); ++variant) {
      std::vector<uint8_t> b = bytes;
      if (variant < bytes.size()) {
        b.resize(variant);
      } else {
        b[variant - bytes.size()] ^= 0x5A;
      }
      absl::StatusOr<std::unique_ptr<McapReader>> r = McapReader::FromBuffer(b, "sweep.mcap");
      if (!r.ok()) {
        ASSERT_THAT(r.status().message(), HasSubstr("sweep.mcap")) << name << " variant " << variant;
        continue;
      }
      if (!(*r)->damage().ok()) {
        ASSERT_THAT((*r)->damage().message(), HasSubstr("sweep.mcap"));
      }
      absl::Status s;
      std::vector<uint8_t> again;
      for (const ReadMessageCopy& m : ReadAll(**r, &s)) {
        if ((*r)->ReadMessage(m.location, again).ok()) {
          ASSERT_EQ(again, m.data) << name << " variant " << variant;
        }
      }
      if (!s.ok()) {
        ASSERT_THAT(s.message(), HasSubstr("sweep.mcap")) << name << " variant " << variant;
      }
    }
  }
}

}  // namespace
}  // namespace uavtrack::mcap::reader_test
