// lib/mavlink/crc.h against the catalogue's check value and by pieces.
#include "lib/mavlink/crc.h"

#include <vector>

#include "gtest/gtest.h"

namespace uavtrack::mavlink {
namespace {

TEST(MavlinkCrcTest, CatalogueCheckValue) { EXPECT_EQ(Crc16Mcrf4xx("123456789"), 0x6F91); }

TEST(MavlinkCrcTest, EmptyInputIsTheInitialValue) { EXPECT_EQ(Crc16Mcrf4xx(""), 0xFFFF); }

TEST(MavlinkCrcTest, PiecesFedInOrderGiveTheWhole) {
  const std::vector<uint8_t> bytes = {0x09, 0x00, 0x00, 0xFD, 0xFF, 0x01, 0x00, 0x80, 0x33};
  uint16_t crc = Crc16Mcrf4xx(absl::MakeConstSpan(bytes).first(4));
  crc = Crc16Mcrf4xx(absl::MakeConstSpan(bytes).subspan(4), crc);
  EXPECT_EQ(crc, Crc16Mcrf4xx(bytes));
  EXPECT_EQ(Crc16Mcrf4xx("6789", Crc16Mcrf4xx("12345")), 0x6F91);
}

}  // namespace
}  // namespace uavtrack::mavlink
