// lib/mavlink/messages.h from the message definitions: the fields of
// HEARTBEAT (minimal.xml) and ADSB_VEHICLE (common.xml) as the XML lists
// them, put into wire order and digested into CRC_EXTRA the way the MAVLink
// generator does (mavlink.io "Packet Serialization": "Field Reordering",
// "CRC_EXTRA Calculation"); the constants and the packers' byte offsets are
// checked against what that gives.
#include "lib/mavlink/messages.h"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "lib/mavlink/crc.h"
#include "lib/mavlink/frame.h"

namespace uavtrack::mavlink {
namespace {

// A <field> of a message definition.
struct FieldDefinition {
  std::string type;  // as in the XML; "char[9]" is type "char", array_length 9
  std::string name;
  int array_length = 0;    // 0: not an array
  bool extension = false;  // after <extensions/>
};

struct MessageDefinition {
  std::string name;
  std::vector<FieldDefinition> fields;  // in XML order
};

// The base type the generator digests and sizes: HEARTBEAT's
// "uint8_t_mavlink_version" is a uint8_t the library fills in.
std::string BaseType(const FieldDefinition& f) { return f.type == "uint8_t_mavlink_version" ? "uint8_t" : f.type; }

size_t TypeSize(const std::string& type) {
  static const std::map<std::string, size_t> kSizes = {
      {"char", 1},     {"int8_t", 1}, {"uint8_t", 1}, {"int16_t", 2},  {"uint16_t", 2}, {"int32_t", 4},
      {"uint32_t", 4}, {"float", 4},  {"int64_t", 8}, {"uint64_t", 8}, {"double", 8}};
  return kSizes.at(type);
}

// Wire order: the fields before <extensions/> sorted by type size, largest
// first, stably; the extension fields after them in XML order.
std::vector<FieldDefinition> WireOrder(const MessageDefinition& message) {
  std::vector<FieldDefinition> base, extensions;
  for (const FieldDefinition& f : message.fields) (f.extension ? extensions : base).push_back(f);
  std::stable_sort(base.begin(), base.end(), [](const FieldDefinition& a, const FieldDefinition& b) {
    return TypeSize(BaseType(a)) > TypeSize(BaseType(b));
  });
  base.insert(base.end(), extensions.begin(), extensions.end());
  return base;
}

// The CRC of "NAME " and, for each field before the extensions in wire
// order, "type name " and (arrays) the length as one byte; the two bytes of
// the CRC XORed.
uint8_t CrcExtra(const MessageDefinition& message) {
  uint16_t crc = Crc16Mcrf4xx(message.name + " ");
  for (const FieldDefinition& f : WireOrder(message)) {
    if (f.extension) continue;
    crc = Crc16Mcrf4xx(BaseType(f) + " ", crc);
    crc = Crc16Mcrf4xx(f.name + " ", crc);
    if (f.array_length > 0) {
      const uint8_t length = static_cast<uint8_t>(f.array_length);
      crc = Crc16Mcrf4xx(absl::MakeConstSpan(&length, 1), crc);
    }
  }
  return static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

// The byte offset and size of each field in a payload.
std::map<std::string, std::pair<size_t, size_t>> Layout(const MessageDefinition& message) {
  std::map<std::string, std::pair<size_t, size_t>> layout;
  size_t offset = 0;
  for (const FieldDefinition& f : WireOrder(message)) {
    const size_t size = TypeSize(BaseType(f)) * std::max(1, f.array_length);
    layout[f.name] = {offset, size};
    offset += size;
  }
  layout[""] = {offset, 0};  // the whole payload's size
  return layout;
}

// minimal.xml, <message id="0" name="HEARTBEAT">.
const MessageDefinition kHeartbeat = {"HEARTBEAT",
                                      {{"uint8_t", "type"},
                                       {"uint8_t", "autopilot"},
                                       {"uint8_t", "base_mode"},
                                       {"uint32_t", "custom_mode"},
                                       {"uint8_t", "system_status"},
                                       {"uint8_t_mavlink_version", "mavlink_version"}}};

// common.xml, <message id="246" name="ADSB_VEHICLE">.
const MessageDefinition kAdsbVehicle = {"ADSB_VEHICLE",
                                        {{"uint32_t", "ICAO_address"},
                                         {"int32_t", "lat"},
                                         {"int32_t", "lon"},
                                         {"uint8_t", "altitude_type"},
                                         {"int32_t", "altitude"},
                                         {"uint16_t", "heading"},
                                         {"uint16_t", "hor_velocity"},
                                         {"int16_t", "ver_velocity"},
                                         {"char", "callsign", 9},
                                         {"uint8_t", "emitter_type"},
                                         {"uint8_t", "tslc"},
                                         {"uint16_t", "flags"},
                                         {"uint16_t", "squawk"}}};

TEST(MavlinkMessagesTest, CrcExtraFromTheDefinitions) {
  EXPECT_EQ(CrcExtra(kHeartbeat), kHeartbeatCrcExtra);
  EXPECT_EQ(CrcExtra(kAdsbVehicle), kAdsbVehicleCrcExtra);
  EXPECT_EQ(CrcExtraOf(kHeartbeatId), kHeartbeatCrcExtra);
  EXPECT_EQ(CrcExtraOf(kAdsbVehicleId), kAdsbVehicleCrcExtra);
  EXPECT_EQ(CrcExtraOf(1), std::nullopt);
}

// The digest against published constants it was not fitted to: STATUSTEXT
// (common.xml, id 253: a char array and two extension fields, which stay out
// of it) is 83 in the generated libraries; ADSB_VEHICLE as first defined,
// with ver_velocity a uint16_t, was 158 (in generated C headers of MAVLink
// 1.0): the digest sees the type.
TEST(MavlinkMessagesTest, TheDigestMatchesOtherPublishedConstants) {
  const MessageDefinition statustext = {
      "STATUSTEXT",
      {{"uint8_t", "severity"}, {"char", "text", 50}, {"uint16_t", "id", 0, true}, {"uint8_t", "chunk_seq", 0, true}}};
  EXPECT_EQ(CrcExtra(statustext), 83);
  MessageDefinition unsigned_climb = kAdsbVehicle;
  unsigned_climb.fields[7].type = "uint16_t";
  EXPECT_EQ(CrcExtra(unsigned_climb), 158);
}

// Reads the little-endian unsigned value of `size` bytes at `offset`.
uint64_t ReadAt(const std::vector<uint8_t>& payload, std::pair<size_t, size_t> at) {
  uint64_t value = 0;
  for (size_t i = 0; i < at.second; ++i) value |= static_cast<uint64_t>(payload.at(at.first + i)) << (8 * i);
  return value;
}

TEST(MavlinkMessagesTest, HeartbeatFieldsAtTheirWireOffsets) {
  const auto layout = Layout(kHeartbeat);
  Heartbeat h;
  h.type = 27;
  h.autopilot = 8;
  h.base_mode = 0x81;
  h.custom_mode = 0xA1B2C3D4;
  h.system_status = 4;
  const std::vector<uint8_t> payload = PackHeartbeat(h);
  ASSERT_EQ(payload.size(), layout.at("").first);
  ASSERT_EQ(payload.size(), kHeartbeatSize);
  EXPECT_EQ(ReadAt(payload, layout.at("custom_mode")), 0xA1B2C3D4u);
  EXPECT_EQ(ReadAt(payload, layout.at("type")), 27u);
  EXPECT_EQ(ReadAt(payload, layout.at("autopilot")), 8u);
  EXPECT_EQ(ReadAt(payload, layout.at("base_mode")), 0x81u);
  EXPECT_EQ(ReadAt(payload, layout.at("system_status")), 4u);
  EXPECT_EQ(ReadAt(payload, layout.at("mavlink_version")), 3u);
}

AdsbVehicle TestVehicle() {
  AdsbVehicle v;
  v.icao_address = 0x00ABCDEF;
  v.lat_degE7 = -338765432;
  v.lon_degE7 = 1512109876;
  v.altitude_type = kAdsbAltitudeTypeGeometric;
  v.altitude_mm = -12345;
  v.heading_cdeg = 35999;
  v.hor_velocity_cms = 1234;
  v.ver_velocity_cms = -321;
  v.callsign = "UAV42";
  v.emitter_type = kAdsbEmitterTypeUav;
  v.tslc_s = 3;
  v.flags = kAdsbFlagValidCoords | kAdsbFlagValidCallsign;
  v.squawk = 0x1234;
  return v;
}

TEST(MavlinkMessagesTest, AdsbVehicleFieldsAtTheirWireOffsets) {
  const auto layout = Layout(kAdsbVehicle);
  const std::vector<uint8_t> payload = PackAdsbVehicle(TestVehicle());
  ASSERT_EQ(payload.size(), layout.at("").first);
  ASSERT_EQ(payload.size(), kAdsbVehicleSize);
  EXPECT_EQ(ReadAt(payload, layout.at("ICAO_address")), 0x00ABCDEFu);
  EXPECT_EQ(static_cast<int32_t>(ReadAt(payload, layout.at("lat"))), -338765432);
  EXPECT_EQ(static_cast<int32_t>(ReadAt(payload, layout.at("lon"))), 1512109876);
  EXPECT_EQ(static_cast<int32_t>(ReadAt(payload, layout.at("altitude"))), -12345);
  EXPECT_EQ(ReadAt(payload, layout.at("heading")), 35999u);
  EXPECT_EQ(ReadAt(payload, layout.at("hor_velocity")), 1234u);
  EXPECT_EQ(static_cast<int16_t>(ReadAt(payload, layout.at("ver_velocity"))), -321);
  EXPECT_EQ(ReadAt(payload, layout.at("flags")), 17u);
  EXPECT_EQ(ReadAt(payload, layout.at("squawk")), 0x1234u);
  EXPECT_EQ(ReadAt(payload, layout.at("altitude_type")), 1u);
  EXPECT_EQ(ReadAt(payload, layout.at("emitter_type")), 14u);
  EXPECT_EQ(ReadAt(payload, layout.at("tslc")), 3u);
  const auto [at, size] = layout.at("callsign");
  EXPECT_EQ(std::string(payload.begin() + at, payload.begin() + at + size), std::string("UAV42\0\0\0\0", 9));
}

// The same HEARTBEAT as node-mavlink 2.3.0 serialises it
// (MavLinkProtocolV2(1, 156).serialize(heartbeat, 0) with type 27, autopilot
// 8, system_status 4, mavlink_version 3), byte for byte.
TEST(MavlinkMessagesTest, AHeartbeatFrameAsNodeMavlinkWritesIt) {
  Heartbeat h;
  h.type = kMavTypeAdsb;
  h.autopilot = kMavAutopilotInvalid;
  h.system_status = kMavStateActive;
  FrameHeader header;
  header.system_id = 1;
  header.component_id = kMavCompIdAdsb;
  header.message_id = kHeartbeatId;
  const std::vector<uint8_t> node_mavlink = {0xfd, 0x09, 0x00, 0x00, 0x00, 0x01, 0x9c, 0x00, 0x00, 0x00, 0x00,
                                             0x00, 0x00, 0x00, 0x1b, 0x08, 0x00, 0x04, 0x03, 0x5c, 0xc5};
  EXPECT_EQ(EncodeFrame(header, PackHeartbeat(h), kHeartbeatCrcExtra), node_mavlink);
}

TEST(MavlinkMessagesTest, UnpackInvertsPackAndFillsTruncatedPayloads) {
  const AdsbVehicle v = TestVehicle();
  std::vector<uint8_t> payload = PackAdsbVehicle(v);
  const absl::StatusOr<AdsbVehicle> back = UnpackAdsbVehicle(payload);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->icao_address, v.icao_address);
  EXPECT_EQ(back->lat_degE7, v.lat_degE7);
  EXPECT_EQ(back->lon_degE7, v.lon_degE7);
  EXPECT_EQ(back->altitude_mm, v.altitude_mm);
  EXPECT_EQ(back->ver_velocity_cms, v.ver_velocity_cms);
  EXPECT_EQ(back->callsign, "UAV42");
  EXPECT_EQ(back->tslc_s, 3);
  // A payload cut after the callsign: emitter_type and tslc read as 0.
  payload.resize(36);
  const absl::StatusOr<AdsbVehicle> cut = UnpackAdsbVehicle(payload);
  ASSERT_TRUE(cut.ok());
  EXPECT_EQ(cut->callsign, "UAV42");
  EXPECT_EQ(cut->emitter_type, 0);
  EXPECT_EQ(cut->tslc_s, 0);
  payload.resize(39);
  EXPECT_EQ(UnpackAdsbVehicle(payload).status().code(), absl::StatusCode::kInvalidArgument);
  const absl::StatusOr<Heartbeat> heartbeat = UnpackHeartbeat(std::vector<uint8_t>{0, 0, 0, 0, 27});
  ASSERT_TRUE(heartbeat.ok());
  EXPECT_EQ(heartbeat->type, 27);
  EXPECT_EQ(heartbeat->mavlink_version, 0);
}

TEST(MavlinkMessagesTest, ALongCallsignIsCutToEightCharacters) {
  AdsbVehicle v = TestVehicle();
  v.callsign = "ABCDEFGHIJK";
  const absl::StatusOr<AdsbVehicle> back = UnpackAdsbVehicle(PackAdsbVehicle(v));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->callsign, "ABCDEFGH");
}

}  // namespace
}  // namespace uavtrack::mavlink
