#include "lib/livox/packet_file.h"

#include <filesystem>
#include <fstream>
#include <vector>

#include "gtest/gtest.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::livox {
namespace {

std::vector<std::vector<uint8_t>> ReadAll(const std::string& path, absl::Status* status) {
  std::vector<std::vector<uint8_t>> got;
  *status = ReadPacketFile(path, [&](absl::Span<const uint8_t> d) {
    got.emplace_back(d.begin(), d.end());
    return absl::OkStatus();
  });
  return got;
}

TEST(PacketFileTest, RoundTripsLengthPrefixedDatagrams) {
  const std::string path = testing_util::MakeTempDir() + "/stream.pkts";
  const std::vector<std::vector<uint8_t>> sent = {{1, 2, 3}, {}, std::vector<uint8_t>(1380, 7)};
  ASSERT_TRUE(WritePacketFile(path, sent).ok());
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 3 * 4 + 3 + 1380u);
  EXPECT_EQ(bytes[0], 3);  // u32 LE length
  EXPECT_EQ(bytes[1], 0);
  EXPECT_EQ(bytes[4], 1);
  absl::Status status;
  EXPECT_EQ(ReadAll(path, &status), sent);
  EXPECT_TRUE(status.ok()) << status;
}

TEST(PacketFileTest, ACutFileDeliversWhatItHasThenDataLoss) {
  const std::string path = testing_util::MakeTempDir() + "/cut.pkts";
  ASSERT_TRUE(WritePacketFile(path, {{1, 2, 3}, {4, 5, 6, 7}}).ok());
  std::filesystem::resize_file(path, 7 + 6);
  absl::Status status;
  EXPECT_EQ(ReadAll(path, &status).size(), 1u);
  EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss);
  std::filesystem::resize_file(path, 7 + 2);
  EXPECT_EQ(ReadAll(path, &status).size(), 1u);
  EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write("\xff\xff\xff\x7f", 4);  // 2 GB record
  }
  EXPECT_TRUE(ReadAll(path, &status).empty());
  EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(ReadAll(path + ".missing", &status).size(), 0u);
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace uavtrack::livox
