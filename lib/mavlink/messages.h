// The MAVLink messages the ground station sends, packed from their
// definitions in the MAVLink repository (github.com/mavlink/mavlink,
// message_definitions/v1.0): HEARTBEAT (id 0, minimal.xml) and ADSB_VEHICLE
// (id 246, common.xml), with the enum values they use. A payload holds the
// fields in wire order, not in the order of the XML: sorted by the size of
// their type, largest first, keeping the XML order among equal sizes
// (mavlink.io "Packet Serialization", "Field Reordering"; neither message has
// extension fields), each little-endian.
//
// CRC_EXTRA, the byte folded into a frame's checksum so that sender and
// receiver agree on the definition, is a digest of the message name and its
// fields (same page, "CRC_EXTRA Calculation"); tests/mavlink/messages_test.cc
// computes both from the definitions, as the generator does, and checks the
// constants below and the byte offsets the packers use.
#ifndef UAVTRACK_MAVLINK_MESSAGES_H_
#define UAVTRACK_MAVLINK_MESSAGES_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::mavlink {

inline constexpr uint32_t kHeartbeatId = 0;
inline constexpr uint8_t kHeartbeatCrcExtra = 50;
inline constexpr size_t kHeartbeatSize = 9;
inline constexpr uint32_t kAdsbVehicleId = 246;
inline constexpr uint8_t kAdsbVehicleCrcExtra = 184;
inline constexpr size_t kAdsbVehicleSize = 38;

// MAV_TYPE_ADSB: "Onboard ADSB peripheral".
inline constexpr uint8_t kMavTypeAdsb = 27;
// MAV_AUTOPILOT_INVALID: "No valid autopilot, e.g. a GCS or other MAVLink
// component".
inline constexpr uint8_t kMavAutopilotInvalid = 8;
inline constexpr uint8_t kMavStateActive = 4;  // MAV_STATE_ACTIVE
// HEARTBEAT.mavlink_version is filled by the libraries with the protocol
// version of common.xml (<version>3</version>).
inline constexpr uint8_t kMavlinkVersion = 3;
// MAV_COMPONENT: MAV_COMP_ID_ADSB, "Automatic Dependent Surveillance-
// Broadcast (ADS-B) component".
inline constexpr uint8_t kMavCompIdAdsb = 156;

// ADSB_ALTITUDE_TYPE_GEOMETRIC: "Altitude reported from a GNSS source".
inline constexpr uint8_t kAdsbAltitudeTypeGeometric = 1;
inline constexpr uint8_t kAdsbEmitterTypeUav = 14;  // ADSB_EMITTER_TYPE_UAV

// ADSB_FLAGS, a bitmask of what an ADSB_VEHICLE carries.
inline constexpr uint16_t kAdsbFlagValidCoords = 1;
inline constexpr uint16_t kAdsbFlagValidAltitude = 2;
inline constexpr uint16_t kAdsbFlagValidHeading = 4;
inline constexpr uint16_t kAdsbFlagValidVelocity = 8;
inline constexpr uint16_t kAdsbFlagValidCallsign = 16;
inline constexpr uint16_t kAdsbFlagValidSquawk = 32;
inline constexpr uint16_t kAdsbFlagSimulated = 64;
inline constexpr uint16_t kAdsbFlagVerticalVelocityValid = 128;
inline constexpr uint16_t kAdsbFlagBaroValid = 256;

struct Heartbeat {
  uint8_t type = 0;       // MAV_TYPE
  uint8_t autopilot = 0;  // MAV_AUTOPILOT
  uint8_t base_mode = 0;  // MAV_MODE_FLAG bits
  uint32_t custom_mode = 0;
  uint8_t system_status = 0;  // MAV_STATE
  uint8_t mavlink_version = kMavlinkVersion;
};

// ADSB_VEHICLE with its units in the names.
struct AdsbVehicle {
  uint32_t icao_address = 0;
  int32_t lat_degE7 = 0;
  int32_t lon_degE7 = 0;
  uint8_t altitude_type = 0;  // ADSB_ALTITUDE_TYPE
  int32_t altitude_mm = 0;
  uint16_t heading_cdeg = 0;  // course over ground
  uint16_t hor_velocity_cms = 0;
  int16_t ver_velocity_cms = 0;  // positive up
  std::string callsign;          // at most 8 characters (char[9], 8 + NUL)
  uint8_t emitter_type = 0;      // ADSB_EMITTER_TYPE
  uint8_t tslc_s = 0;            // time since last communication
  uint16_t flags = 0;            // ADSB_FLAGS
  uint16_t squawk = 0;
};

// Whole payloads (kHeartbeatSize, kAdsbVehicleSize bytes) in wire order; a
// callsign longer than 8 characters is cut to 8.
std::vector<uint8_t> PackHeartbeat(const Heartbeat& message);
std::vector<uint8_t> PackAdsbVehicle(const AdsbVehicle& message);

// The inverse, for a payload as received: a truncated one is filled with
// zeros; InvalidArgument for one longer than the message.
absl::StatusOr<Heartbeat> UnpackHeartbeat(absl::Span<const uint8_t> payload);
absl::StatusOr<AdsbVehicle> UnpackAdsbVehicle(absl::Span<const uint8_t> payload);

// The CRC_EXTRA of the messages above, by id (for DecodeFrame).
std::optional<uint8_t> CrcExtraOf(uint32_t message_id);

}  // namespace uavtrack::mavlink

#endif  // UAVTRACK_MAVLINK_MESSAGES_H_
