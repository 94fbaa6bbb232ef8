#include "client/station/mavlink_output.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "client/station/udp_sender.h"
#include "lib/mavlink/frame.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client {
namespace {

constexpr double kPi = 3.14159265358979323846;

uint32_t Fnv1a32(const std::string& text) {
  uint32_t hash = 2166136261u;                                              // the offset basis
  for (char c : text) hash = (hash ^ static_cast<uint8_t>(c)) * 16777619u;  // the FNV prime
  return hash;
}

// Nearest integer, held within [low, high].
template <typename T>
T RoundInto(double value, T low, T high) {
  const double rounded = std::round(value);
  return static_cast<T>(std::clamp(rounded, static_cast<double>(low), static_cast<double>(high)));
}

absl::StatusOr<std::pair<std::string, uint16_t>> ParseDestination(const std::string& text) {
  const absl::Status bad = absl::InvalidArgumentError(
      absl::StrCat("--mavlink: '", text, "': expected udp:HOST:PORT (e.g. udp:127.0.0.1:14550, udp:[::1]:14550)"));
  constexpr absl::string_view kScheme = "udp:";
  if (!absl::StartsWith(text, kScheme)) return bad;
  const std::string rest = text.substr(kScheme.size());
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) return bad;
  std::string host = rest.substr(0, colon);
  if (host.front() == '[') {
    if (host.size() < 3 || host.back() != ']') return bad;
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string::npos) {
    return bad;  // an IPv6 address needs its brackets
  }
  int port = 0;
  if (!absl::SimpleAtoi(rest.substr(colon + 1), &port) || port < 1 || port > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("--mavlink: '", text, "': the port must be 1..65535"));
  }
  return std::make_pair(host, static_cast<uint16_t>(port));
}

absl::StatusOr<geo::Geodetic> ParseOrigin(const std::string& text) {
  const std::vector<std::string> parts = absl::StrSplit(text, ',');
  double values[3];
  if (parts.size() != 3 || !absl::SimpleAtod(parts[0], &values[0]) || !absl::SimpleAtod(parts[1], &values[1]) ||
      !absl::SimpleAtod(parts[2], &values[2])) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--origin: '", text, "': expected LAT,LON,ALT (degrees, degrees, metres above the WGS 84 ellipsoid)"));
  }
  if (!(std::abs(values[0]) <= 90.0)) {
    return absl::InvalidArgumentError(absl::StrCat("--origin: latitude ", parts[0], " is not within -90..90"));
  }
  if (!(std::abs(values[1]) <= 180.0)) {
    return absl::InvalidArgumentError(absl::StrCat("--origin: longitude ", parts[1], " is not within -180..180"));
  }
  if (!std::isfinite(values[2])) {
    return absl::InvalidArgumentError(absl::StrCat("--origin: altitude ", parts[2], " is not finite"));
  }
  return geo::Geodetic{values[0], values[1], values[2]};
}

absl::Status CheckId(const char* flag, int id) {
  if (id >= 1 && id <= 255) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(flag, ": ", id, ": a MAVLink id is 1..255"));
}

class MavlinkOutput : public FrameSink {
 public:
  MavlinkOutput(const MavlinkOutputOptions& options, UdpSender sender)
      : options_(options), g_(options.origin), sender_(std::move(sender)) {}

  absl::Status Took(const std::string& session, const v1::TrackFrame& frame, const TrackBoard& /*board*/) override {
    absl::Status result = CheckAddressPrefix(session);
    for (const TrackEstimate& track : wire::DecodeTracks(frame)) {
      if (track.status != TrackStatus::kConfirmed) continue;
      if (!track.position.allFinite() || !track.velocity.allFinite()) continue;
      result.Update(Send(mavlink::kAdsbVehicleId, mavlink::PackAdsbVehicle(AdsbVehicleOf(session, track, g_)),
                         mavlink::kAdsbVehicleCrcExtra));
    }
    return result;
  }

  // HEARTBEAT at 1 Hz: due a second after the last one was due, so that
  // ticks about twice a second keep the rate; after a stall it starts over.
  absl::Status Tick(const TrackBoard& /*board*/, absl::Time now) override {
    if (now < next_heartbeat_) return absl::OkStatus();
    next_heartbeat_ =
        now - next_heartbeat_ > absl::Seconds(1) ? now + absl::Seconds(1) : next_heartbeat_ + absl::Seconds(1);
    mavlink::Heartbeat heartbeat;
    heartbeat.type = mavlink::kMavTypeAdsb;
    heartbeat.autopilot = mavlink::kMavAutopilotInvalid;
    heartbeat.system_status = mavlink::kMavStateActive;
    return Send(mavlink::kHeartbeatId, mavlink::PackHeartbeat(heartbeat), mavlink::kHeartbeatCrcExtra);
  }

  absl::Status Ended(const std::string& session, FollowEnd /*why*/, const TrackBoard& /*board*/) override {
    const auto it = prefix_owners_.find(Fnv1a32(session) >> 24);
    if (it != prefix_owners_.end() && it->second == session) prefix_owners_.erase(it);
    return absl::OkStatus();
  }

 private:
  absl::Status Send(uint32_t message_id, const std::vector<uint8_t>& payload, uint8_t crc_extra) {
    mavlink::FrameHeader header;
    header.sequence = sequence_++;
    header.system_id = options_.system_id;
    header.component_id = options_.component_id;
    header.message_id = message_id;
    return sender_.Send(mavlink::EncodeFrame(header, payload, crc_extra));
  }

  // Sessions followed at once whose addresses share the prefix could give
  // two tracks one address.
  absl::Status CheckAddressPrefix(const std::string& session) {
    const auto [it, added] = prefix_owners_.emplace(Fnv1a32(session) >> 24, session);
    if (added || it->second == session) return absl::OkStatus();
    return absl::FailedPreconditionError(absl::StrFormat(
        "--mavlink: sessions %s and %s share the ICAO address prefix 0x%02X: tracks with the same id get one address",
        it->second, session, it->first));
  }

  const MavlinkOutputOptions options_;
  const geo::LocalEnuFrame g_;
  UdpSender sender_;
  uint8_t sequence_ = 0;
  absl::Time next_heartbeat_ = absl::InfinitePast();
  std::map<uint32_t, std::string> prefix_owners_;  // address prefix -> session
};

}  // namespace

absl::StatusOr<std::optional<MavlinkOutputOptions>> MavlinkOptionsFromFlags(const std::string& destination,
                                                                            const std::string& origin, int system_id,
                                                                            int component_id) {
  if (destination.empty()) {
    if (origin.empty()) return std::nullopt;
    return absl::InvalidArgumentError("--origin places G on the Earth for --mavlink, and is refused without it");
  }
  if (origin.empty()) {
    return absl::InvalidArgumentError(
        "--mavlink needs --origin LAT,LON,ALT: where G's origin is (degrees, degrees, metres above the WGS 84 "
        "ellipsoid)");
  }
  absl::StatusOr<std::pair<std::string, uint16_t>> to = ParseDestination(destination);
  if (!to.ok()) return to.status();
  absl::StatusOr<geo::Geodetic> g = ParseOrigin(origin);
  if (!g.ok()) return g.status();
  if (absl::Status ok = CheckId("--mavlink_system_id", system_id); !ok.ok()) return ok;
  if (absl::Status ok = CheckId("--mavlink_component_id", component_id); !ok.ok()) return ok;
  MavlinkOutputOptions options;
  options.host = to->first;
  options.port = to->second;
  options.origin = *g;
  options.system_id = static_cast<uint8_t>(system_id);
  options.component_id = static_cast<uint8_t>(component_id);
  return options;
}

absl::StatusOr<std::unique_ptr<FrameSink>> MakeMavlinkOutput(const MavlinkOutputOptions& options) {
  const bool ipv6 = options.host.find(':') != std::string::npos;
  const std::string what =
      absl::StrCat("--mavlink udp:", ipv6 ? "[" : "", options.host, ipv6 ? "]" : "", ":", options.port);
  absl::StatusOr<UdpSender> sender = UdpSender::Open(options.host, options.port, what);
  if (!sender.ok()) return sender.status();
  return std::make_unique<MavlinkOutput>(options, *std::move(sender));
}

absl::StatusOr<std::unique_ptr<FrameSink>> MakeMavlinkOutputFromFlags(const std::string& destination,
                                                                      const std::string& origin, int system_id,
                                                                      int component_id) {
  absl::StatusOr<std::optional<MavlinkOutputOptions>> options =
      MavlinkOptionsFromFlags(destination, origin, system_id, component_id);
  if (!options.ok()) return options.status();
  if (!options->has_value()) return std::unique_ptr<FrameSink>();
  return MakeMavlinkOutput(**options);
}

uint32_t IcaoAddressOf(const std::string& session, int64_t track_id) {
  return ((Fnv1a32(session) >> 24) << 16) | static_cast<uint32_t>(track_id & 0xFFFF);
}

mavlink::AdsbVehicle AdsbVehicleOf(const std::string& session, const TrackEstimate& track,
                                   const geo::LocalEnuFrame& g) {
  const geo::Geodetic where = g.ToGeodetic(track.position);
  const Eigen::Vector3d velocity = g.VectorAt(where, track.velocity);  // east, north, up at the track
  mavlink::AdsbVehicle out;
  out.icao_address = IcaoAddressOf(session, track.track_id);
  out.lat_degE7 = RoundInto<int32_t>(where.latitude_deg * 1e7, -900000000, 900000000);
  out.lon_degE7 = RoundInto<int32_t>(where.longitude_deg * 1e7, -1800000000, 1800000000);
  out.altitude_type = mavlink::kAdsbAltitudeTypeGeometric;
  out.altitude_mm = RoundInto<int32_t>(where.height_m * 1e3, std::numeric_limits<int32_t>::min(),
                                       std::numeric_limits<int32_t>::max());
  // UINT16_MAX and INT16_MAX stand for "unknown" in receivers: held below.
  out.hor_velocity_cms = RoundInto<uint16_t>(std::hypot(velocity.x(), velocity.y()) * 100.0, 0, 65534);
  out.ver_velocity_cms = RoundInto<int16_t>(velocity.z() * 100.0, -32767, 32766);
  double course_deg = std::atan2(velocity.x(), velocity.y()) * 180.0 / kPi;  // from north towards east
  if (course_deg < 0.0) course_deg += 360.0;
  out.heading_cdeg = static_cast<uint16_t>(RoundInto<int>(course_deg * 100.0, 0, 36000) % 36000);
  out.callsign = absl::StrCat("UAV", std::llabs(track.track_id) % 100000);
  out.emitter_type = mavlink::kAdsbEmitterTypeUav;
  out.tslc_s = 0;
  out.flags = mavlink::kAdsbFlagValidCoords | mavlink::kAdsbFlagValidAltitude | mavlink::kAdsbFlagValidVelocity |
              mavlink::kAdsbFlagVerticalVelocityValid | mavlink::kAdsbFlagValidCallsign;
  if (out.hor_velocity_cms > 0) out.flags |= mavlink::kAdsbFlagValidHeading;
  return out;
}

}  // namespace uavtrack::client
