#include "lib/mcap/mcap_writer.h"

#include <unistd.h>
#include <zstd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/mcap/mcap_reader.h"
#include "tests/mcap/mcap_test_parser.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::mcap {
namespace {

using ::testing::ElementsAre;
using ::testing::Pair;
using testing_util::IsOk;
using testing_util::StatusIs;

std::string WriterTestBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

absl::StatusOr<std::string> ZstdForTest(const std::string& compression, absl::string_view stored, uint64_t size) {
  if (compression != "zstd") return absl::UnimplementedError(compression);
  std::string out(size, '\0');
  const size_t n = ZSTD_decompress(out.data(), out.size(), stored.data(), stored.size());
  if (ZSTD_isError(n)) return absl::DataLossError(ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

// Two schemas, three channels (one without a schema), `n` messages spread
// over the channels with distinct payloads.
void WriteWriterTestRun(McapWriter& writer, int n) {
  const uint16_t a = *writer.AddSchema("test.A", "protobuf", std::string("\x0a\x01\x00", 3));
  const uint16_t b = *writer.AddSchema("test.B", "jsonschema", "{}");
  const uint16_t ch1 = *writer.AddChannel(a, "/a", "protobuf", {{"k", "v"}});
  const uint16_t ch2 = *writer.AddChannel(b, "/b", "json");
  const uint16_t ch3 = *writer.AddChannel(0, "/raw", "");
  const uint16_t channels[] = {ch1, ch2, ch3};
  for (int i = 0; i < n; ++i) {
    ASSERT_THAT(writer.WriteMessage(channels[i % 3], 1000 + 10 * i, 2000 + i, "payload-" + std::to_string(i)),
                IsOk());
  }
}

TEST(McapWriterTest, RecordsParseBackWithEveryCrcAndIndex) {
  const std::string path = testing_util::MakeTempDir() + "/run.mcap";
  WriterOptions options;
  options.chunk_size = 200;  // several chunks
  auto writer = McapWriter::Open(path, options);
  ASSERT_THAT(writer, IsOk());
  WriteWriterTestRun(**writer, 30);
  ASSERT_THAT((*writer)->Close(), IsOk());
  EXPECT_THAT((*writer)->Close(), IsOk());
  EXPECT_GT((*writer)->counts().chunks, 3u);

  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(WriterTestBytes(path));
  ASSERT_THAT(parsed, IsOk());
  EXPECT_TRUE(parsed->complete);
  EXPECT_EQ(parsed->profile, "");
  EXPECT_EQ(parsed->library, "uavtrack");
  ASSERT_EQ(parsed->schemas.size(), 2u);
  EXPECT_EQ(parsed->schemas.at(1).name, "test.A");
  EXPECT_EQ(parsed->schemas.at(1).encoding, "protobuf");
  EXPECT_EQ(parsed->schemas.at(1).data, std::string("\x0a\x01\x00", 3));
  EXPECT_EQ(parsed->schemas.at(2).name, "test.B");
  ASSERT_EQ(parsed->channels.size(), 3u);
  EXPECT_EQ(parsed->channels.at(1).topic, "/a");
  EXPECT_THAT(parsed->channels.at(1).metadata, ElementsAre(Pair("k", "v")));
  EXPECT_EQ(parsed->channels.at(2).message_encoding, "json");
  EXPECT_EQ(parsed->channels.at(3).schema_id, 0);
  ASSERT_EQ(parsed->messages.size(), 30u);
  for (int i = 0; i < 30; ++i) {
    const mcap_test::TestMessage& m = parsed->messages[i];
    EXPECT_EQ(m.channel_id, i % 3 + 1);
    EXPECT_EQ(m.sequence, static_cast<uint32_t>(i / 3));
    EXPECT_EQ(m.log_time, 1000u + 10 * i);
    EXPECT_EQ(m.publish_time, 2000u + i);
    EXPECT_EQ(m.data, "payload-" + std::to_string(i));
  }
  EXPECT_EQ(parsed->chunks.size(), (*writer)->counts().chunks);
  EXPECT_EQ(parsed->statistics.message_start, 1000u);
  EXPECT_EQ(parsed->statistics.message_end, 1290u);
  EXPECT_EQ(parsed->summary_schemas, 2);
  EXPECT_EQ(parsed->summary_channels, 3);
}

// The CRCs cover what the spec says: a byte changed in a message, in the
// header or in the summary is caught by the chunk's, the data section's or
// the summary's CRC.
TEST(McapWriterTest, EachCrcCoversItsBytes) {
  const std::string path = testing_util::MakeTempDir() + "/crc.mcap";
  auto writer = McapWriter::Open(path);
  ASSERT_THAT(writer, IsOk());
  WriteWriterTestRun(**writer, 6);
  ASSERT_THAT((*writer)->Close(), IsOk());
  const std::string bytes = WriterTestBytes(path);
  ASSERT_THAT(mcap_test::ParseMcap(bytes), IsOk());
  auto flipped = [&](size_t at) {
    std::string copy = bytes;
    copy[at] ^= 0x01;
    return copy;
  };
  EXPECT_THAT(mcap_test::ParseMcap(flipped(bytes.find("payload-3") + 8)),
              StatusIs(absl::StatusCode::kDataLoss, "chunk CRC"));
  EXPECT_THAT(mcap_test::ParseMcap(flipped(bytes.find("uavtrack"))),
              StatusIs(absl::StatusCode::kDataLoss, "data section CRC"));
  EXPECT_THAT(mcap_test::ParseMcap(flipped(bytes.rfind("test.B"))),
              StatusIs(absl::StatusCode::kDataLoss, "summary CRC"));
}

TEST(McapWriterTest, ZstdChunksDecompressToTheSameMessages) {
  const std::string path = testing_util::MakeTempDir() + "/zstd.mcap";
  WriterOptions options;
  options.compression = ChunkCompression::kZstd;
  auto writer = McapWriter::Open(path, options);
  ASSERT_THAT(writer, IsOk());
  WriteWriterTestRun(**writer, 60);
  ASSERT_THAT((*writer)->Close(), IsOk());
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(WriterTestBytes(path), ZstdForTest);
  ASSERT_THAT(parsed, IsOk());
  ASSERT_EQ(parsed->chunks.size(), 1u);
  EXPECT_EQ(parsed->chunks[0].compression, "zstd");
  EXPECT_LT(parsed->chunks[0].stored_size, parsed->chunks[0].uncompressed_size);
  ASSERT_EQ(parsed->messages.size(), 60u);
  EXPECT_EQ(parsed->messages[59].data, "payload-59");
  // Without a decompressor the chunk is refused: it really is compressed.
  EXPECT_FALSE(mcap_test::ParseMcap(WriterTestBytes(path)).ok());
}

TEST(McapWriterTest, ChunkTimesAndIndexesHoldMessagesOutOfTimeOrder) {
  const std::string path = testing_util::MakeTempDir() + "/order.mcap";
  auto writer = McapWriter::Open(path);
  ASSERT_THAT(writer, IsOk());
  const uint16_t channel = *(*writer)->AddChannel(0, "/t", "");
  for (uint64_t t : {50, 10, 30}) ASSERT_THAT((*writer)->WriteMessage(channel, t, t, "x"), IsOk());
  ASSERT_THAT((*writer)->Close(), IsOk());
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(WriterTestBytes(path));
  ASSERT_THAT(parsed, IsOk());
  ASSERT_EQ(parsed->chunks.size(), 1u);
  EXPECT_EQ(parsed->chunks[0].start_time, 10u);
  EXPECT_EQ(parsed->chunks[0].end_time, 50u);
}

TEST(McapWriterTest, AChunkClosesOnceItsMessagesSpanTheLimit) {
  const std::string path = testing_util::MakeTempDir() + "/span.mcap";
  WriterOptions options;
  options.chunk_span_ns = 100;
  auto writer = McapWriter::Open(path, options);
  ASSERT_THAT(writer, IsOk());
  const uint16_t channel = *(*writer)->AddChannel(0, "/t", "");
  // 0 50 100 | 150 200 250 | 300: closed at 100 and at 250.
  for (uint64_t t = 0; t <= 300; t += 50) ASSERT_THAT((*writer)->WriteMessage(channel, t, t, "x"), IsOk());
  EXPECT_EQ((*writer)->counts().chunks, 2u);
  ASSERT_THAT((*writer)->Close(), IsOk());
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(WriterTestBytes(path));
  ASSERT_THAT(parsed, IsOk());
  ASSERT_EQ(parsed->chunks.size(), 3u);
  EXPECT_EQ(parsed->chunks[1].start_time, 150u);
  EXPECT_EQ(parsed->chunks[1].end_time, 250u);
}

TEST(McapWriterTest, AFileWithoutMessagesIsComplete) {
  const std::string path = testing_util::MakeTempDir() + "/empty.mcap";
  auto writer = McapWriter::Open(path);
  ASSERT_THAT(writer, IsOk());
  ASSERT_THAT((*writer)->Close(), IsOk());
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(WriterTestBytes(path));
  ASSERT_THAT(parsed, IsOk());
  EXPECT_TRUE(parsed->complete);
  EXPECT_EQ(parsed->statistics.message_count, 0u);
  EXPECT_TRUE(parsed->chunks.empty());
}

// What a writer that dies leaves: every chunk it finished is on disk and
// parses; the open chunk's messages are lost, nothing else.
TEST(McapWriterTest, AnUnclosedFileHoldsEveryFinishedChunk) {
  const std::string path = testing_util::MakeTempDir() + "/crash.mcap";
  WriterOptions options;
  options.chunk_size = 100;
  auto writer = McapWriter::Open(path, options);
  ASSERT_THAT(writer, IsOk());
  WriteWriterTestRun(**writer, 20);
  const uint32_t finished = (*writer)->counts().chunks;
  ASSERT_GT(finished, 2u);
  const std::string on_disk = WriterTestBytes(path);
  EXPECT_FALSE(mcap_test::ParseMcap(on_disk).ok());
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(on_disk, nullptr, true);
  ASSERT_THAT(parsed, IsOk());
  EXPECT_FALSE(parsed->complete);
  EXPECT_EQ(parsed->chunks.size(), finished);
  ASSERT_FALSE(parsed->messages.empty());
  EXPECT_LT(parsed->messages.size(), 20u);
  EXPECT_EQ(parsed->messages.back().data, "payload-" + std::to_string(parsed->messages.size() - 1));
  // A file cut inside a chunk keeps the chunks before it.
  const absl::StatusOr<mcap_test::ParsedMcap> cut =
      mcap_test::ParseMcap(on_disk.substr(0, parsed->chunks.back().offset + 20), nullptr, true);
  ASSERT_THAT(cut, IsOk());
  EXPECT_EQ(cut->chunks.size(), finished - 1);
}

// The project's own reader (mcap_reader.h) opens what the writer wrote from
// its summary, without damage, with every schema, channel and message.
TEST(McapWriterTest, OurReaderReadsTheFileFromItsSummary) {
  for (const ChunkCompression compression : {ChunkCompression::kNone, ChunkCompression::kZstd}) {
    const std::string path = testing_util::MakeTempDir() + "/back.mcap";
    WriterOptions options;
    options.chunk_size = 150;
    options.compression = compression;
    auto writer = McapWriter::Open(path, options);
    ASSERT_THAT(writer, IsOk());
    WriteWriterTestRun(**writer, 24);
    ASSERT_THAT((*writer)->Close(), IsOk());
    const absl::StatusOr<std::unique_ptr<McapReader>> reader = McapReader::Open(path);
    ASSERT_THAT(reader, IsOk());
    EXPECT_THAT((*reader)->damage(), IsOk());
    EXPECT_TRUE((*reader)->indexed_from_summary());
    ASSERT_EQ((*reader)->schemas().size(), 2u);
    EXPECT_EQ((*reader)->schemas()[1].name, "test.B");
    ASSERT_EQ((*reader)->channels().size(), 3u);
    EXPECT_EQ((*reader)->channels()[0].metadata.at("k"), "v");
    EXPECT_EQ((*reader)->StatsOf(1).message_count, 8u);
    EXPECT_EQ((*reader)->StatsOf(3).last_log_time, 1000u + 10 * 23);
    std::vector<std::string> payloads;
    ASSERT_THAT((*reader)->ForEachMessage({1, 2, 3}, [&](const MessageView& m) {
      payloads.emplace_back(m.data.begin(), m.data.end());
      return absl::OkStatus();
    }), IsOk());
    ASSERT_EQ(payloads.size(), 24u);
    for (int i = 0; i < 24; ++i) EXPECT_EQ(payloads[i], "payload-" + std::to_string(i));
  }
}

// A writer that died: our reader opens the file, says it is damaged, and
// gives the messages of every finished chunk.
TEST(McapWriterTest, OurReaderReadsAnUnclosedFileUpToItsLastChunk) {
  const std::string path = testing_util::MakeTempDir() + "/open.mcap";
  WriterOptions options;
  options.chunk_size = 100;
  auto writer = McapWriter::Open(path, options);
  ASSERT_THAT(writer, IsOk());
  WriteWriterTestRun(**writer, 20);
  const absl::StatusOr<mcap_test::ParsedMcap> parsed = mcap_test::ParseMcap(WriterTestBytes(path), nullptr, true);
  ASSERT_THAT(parsed, IsOk());
  const absl::StatusOr<std::unique_ptr<McapReader>> reader = McapReader::Open(path);
  ASSERT_THAT(reader, IsOk());
  EXPECT_FALSE((*reader)->damage().ok());
  uint64_t read = 0;
  for (uint16_t channel = 1; channel <= 3; ++channel) read += (*reader)->StatsOf(channel).message_count;
  EXPECT_EQ(read, parsed->messages.size());
  EXPECT_GT(read, 0u);
}

TEST(McapWriterTest, RefusesUnknownIdsWritesAfterCloseAndUnwritablePaths) {
  const std::string dir = testing_util::MakeTempDir();
  auto writer = McapWriter::Open(dir + "/e.mcap");
  ASSERT_THAT(writer, IsOk());
  EXPECT_THAT((*writer)->AddChannel(7, "/x", "protobuf"), StatusIs(absl::StatusCode::kInvalidArgument, "no schema 7"));
  EXPECT_THAT((*writer)->WriteMessage(3, 0, 0, "x"), StatusIs(absl::StatusCode::kInvalidArgument, "no channel 3"));
  ASSERT_THAT((*writer)->Close(), IsOk());
  EXPECT_THAT((*writer)->WriteMessage(1, 0, 0, "x"), StatusIs(absl::StatusCode::kFailedPrecondition, "e.mcap"));
  EXPECT_THAT(McapWriter::Open(dir + "/no/such/dir/f.mcap"),
              StatusIs(absl::StatusCode::kNotFound, "no/such/dir/f.mcap"));
}

// A disk that fills up (Linux's /dev/full refuses every write with ENOSPC):
// the error comes back from the call that reaches the disk and names it.
TEST(McapWriterTest, AWriteErrorNamesTheFile) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full";
  auto writer = McapWriter::Open("/dev/full");
  ASSERT_THAT(writer, IsOk());  // buffered so far
  EXPECT_THAT((*writer)->AddSchema("s", "protobuf", ""), StatusIs(absl::StatusCode::kResourceExhausted, "/dev/full"));
  EXPECT_THAT((*writer)->Close(), StatusIs(absl::StatusCode::kResourceExhausted, "/dev/full"));
}

}  // namespace
}  // namespace uavtrack::mcap
