// The ground station's --mavlink: the confirmed tracks as MAVLink 2 traffic
// for a ground control station (QGroundControl, Mission Planner), over UDP.
// Every confirmed track of each frame the board takes goes out as one
// ADSB_VEHICLE, as an ADS-B receiver reports aircraft; a HEARTBEAT once a
// second announces the sender as what it is, an ADS-B component
// (MAV_TYPE_ADSB, MAV_AUTOPILOT_INVALID), so that no ground station takes it
// for a vehicle to control. docs/mavlink.md has the field mapping, the ICAO
// addresses and how to see the tracks in QGroundControl and Mission Planner.
//
// Positions leave G through --origin: G is taken to be the local ENU frame
// at that WGS 84 point (x east, y north, z up; lib/geo/local_enu.h), and a
// track's latitude, longitude and ellipsoidal height are exact there
// (lib/geo). Sends never block: the socket is non-blocking, a datagram that
// does not fit is dropped and said, once (the station reports each distinct
// error once).
#ifndef UAVTRACK_CLIENT_STATION_MAVLINK_OUTPUT_H_
#define UAVTRACK_CLIENT_STATION_MAVLINK_OUTPUT_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "client/station/frame_sink.h"
#include "lib/core/track_estimate.h"
#include "lib/geo/local_enu.h"
#include "lib/mavlink/messages.h"

namespace uavtrack::client {

struct MavlinkOutputOptions {
  std::string host;  // a name, an IPv4 address or an IPv6 one (without brackets)
  uint16_t port = 0;
  geo::Geodetic origin;  // G's origin
  uint8_t system_id = 1;
  uint8_t component_id = mavlink::kMavCompIdAdsb;
};

// The flags' values checked: `destination` "udp:HOST:PORT" (HOST in
// brackets for IPv6), `origin` "LAT,LON,ALT" (degrees, degrees, metres above
// the WGS 84 ellipsoid), ids 1..255. An error names the flag and the value;
// --origin without --mavlink is one. nullopt when neither is given.
absl::StatusOr<std::optional<MavlinkOutputOptions>> MavlinkOptionsFromFlags(const std::string& destination,
                                                                            const std::string& origin, int system_id,
                                                                            int component_id);

// Resolves the host and opens the socket: an error names --mavlink.
absl::StatusOr<std::unique_ptr<FrameSink>> MakeMavlinkOutput(const MavlinkOutputOptions& options);

// Both of the above; nullptr when neither flag is given.
absl::StatusOr<std::unique_ptr<FrameSink>> MakeMavlinkOutputFromFlags(const std::string& destination,
                                                                      const std::string& origin, int system_id,
                                                                      int component_id);

// A track's 24-bit ICAO address: the top 8 bits of the 32-bit FNV-1a hash
// of the session id (Fowler, Noll and Vo; IETF draft-eastlake-fnv), then the
// low 16 bits of the track id. Stable (the same session and track give the
// same address in every run) and distinct for the tracks of a session whose
// ids differ by less than 65,536; two sessions whose hashes share the top
// byte are said (the tracker never reuses an id, so a wrapped one belongs to
// a track long gone).
uint32_t IcaoAddressOf(const std::string& session, int64_t track_id);

// The ADSB_VEHICLE of a confirmed track, with G at `g`: latitude,
// longitude and height exact; velocity and heading in the ENU frame at the
// track (heading: course over ground, 0 north, clockwise; valid only when
// the horizontal speed rounds to at least 1 cm/s); callsign "UAV" and the
// track id's last five digits; tslc 0 (each message goes out as its frame
// arrives, and the wire carries no time since the track's last detection).
mavlink::AdsbVehicle AdsbVehicleOf(const std::string& session, const TrackEstimate& track, const geo::LocalEnuFrame& g);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_MAVLINK_OUTPUT_H_
