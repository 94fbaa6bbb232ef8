#include "lib/core/crc32.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace uavtrack {
namespace {

absl::Span<const uint8_t> BytesOf(const std::string& text) {
  return absl::MakeConstSpan(reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

// The definition, one bit at a time: the reference the tables must match.
uint32_t BitwiseCrc32(absl::Span<const uint8_t> bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (const uint8_t b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

TEST(Crc32Test, CatalogueCheckValues) {
  EXPECT_EQ(Crc32(BytesOf("123456789")), 0xCBF43926u);
  EXPECT_EQ(Crc32({}), 0u);
  // zlib's crc32() of these strings (python3 -c "import zlib; ...").
  EXPECT_EQ(Crc32(BytesOf("a")), 0xE8B7BE43u);
  EXPECT_EQ(Crc32(BytesOf("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
}

TEST(Crc32Test, MatchesTheBitwiseDefinitionForEveryLengthAndAlignment) {
  std::mt19937 rng(32);
  std::vector<uint8_t> data(1100);
  for (uint8_t& b : data) b = static_cast<uint8_t>(rng());
  const auto all = absl::MakeConstSpan(data);
  for (size_t start = 0; start < 9; ++start) {
    for (size_t length = 0; start + length <= all.size(); length += (length < 40 ? 1 : 97)) {
      const auto piece = all.subspan(start, length);
      ASSERT_EQ(Crc32(piece), BitwiseCrc32(piece)) << "start " << start << " length " << length;
    }
  }
}

// Long enough for the folding path's 64-byte loop, at every alignment and
// every length modulo 16 near the end.
TEST(Crc32Test, MatchesTheBitwiseDefinitionOnLongBuffers) {
  std::mt19937 rng(64);
  std::vector<uint8_t> data(40'000);
  for (uint8_t& b : data) b = static_cast<uint8_t>(rng());
  const auto all = absl::MakeConstSpan(data);
  for (size_t start = 0; start < 16; ++start) {
    for (size_t cut = 0; cut < 17; ++cut) {
      const auto piece = all.subspan(start, all.size() - start - cut * 97);
      ASSERT_EQ(Crc32(piece), BitwiseCrc32(piece)) << "start " << start << " cut " << cut;
    }
  }
}

TEST(Crc32Test, UpdatingPieceByPieceEqualsTheWhole) {
  const std::string text = "MCAP checks a CRC-32 over every chunk it decompresses";
  const auto bytes = BytesOf(text);
  for (size_t cut = 0; cut <= bytes.size(); ++cut) {
    EXPECT_EQ(Crc32Update(Crc32Update(0, bytes.subspan(0, cut)), bytes.subspan(cut)), Crc32(bytes));
  }
}

}  // namespace
}  // namespace uavtrack
