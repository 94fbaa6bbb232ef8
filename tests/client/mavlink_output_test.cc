// The ground station's --mavlink in process, as the station drives it
// (frame_sink.h), sending to a UDP socket of the loopback: which tracks go
// out, the fields of ADSB_VEHICLE (course, speeds, flags, callsign, ICAO
// address), the HEARTBEAT's rate and fields, one sequence counter, the
// flags' refusals. Read back with lib/mavlink; node-mavlink and PROJ check
// the same traffic from the real programs in ground_station_mavlink_test.cc.
#include "client/station/mavlink_output.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/livox/udp_socket.h"
#include "lib/mavlink/frame.h"
#include "lib/wire/frame_codec.h"

namespace uavtrack::client {
namespace {

using ::testing::HasSubstr;

constexpr char kOrigin[] = "47.397742,8.545594,488.0";

TrackEstimate Track(int64_t id, TrackStatus status, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity) {
  TrackEstimate t;
  t.track_id = id;
  t.status = status;
  t.t_ns = 1'000'000'000;
  t.position = position;
  t.velocity = velocity;
  return t;
}

v1::TrackFrame FrameOf(const std::vector<TrackEstimate>& tracks) {
  PerceptionFrame frame;
  frame.t_ns = 1'000'000'000;
  frame.tracks = tracks;
  return wire::EncodeFrame(frame);
}

// A loopback socket and an output sending to it.
struct Link {
  Link() : socket(livox::UdpSocket::Bind("127.0.0.1:0")) {
    EXPECT_TRUE(socket.ok()) << socket.status();
    absl::StatusOr<std::unique_ptr<FrameSink>> made =
        MakeMavlinkOutputFromFlags(absl::StrCat("udp:127.0.0.1:", socket->port()), kOrigin, 7, 156);
    EXPECT_TRUE(made.ok()) << made.status();
    if (made.ok()) output = *std::move(made);
  }
  // The next frame sent, decoded; nullopt when none comes within
  // `timeout_ms` (a send on the loopback is there when sendto returns, so
  // 0 asks whether one was sent).
  std::optional<mavlink::Frame> Next(int timeout_ms = 2000) {
    absl::StatusOr<std::optional<std::vector<uint8_t>>> datagram = socket->Receive(timeout_ms);
    EXPECT_TRUE(datagram.ok()) << datagram.status();
    if (!datagram.ok() || !datagram->has_value()) return std::nullopt;
    absl::StatusOr<mavlink::Frame> frame = mavlink::DecodeFrame(**datagram, mavlink::CrcExtraOf);
    EXPECT_TRUE(frame.ok()) << frame.status();
    return frame.ok() ? std::optional<mavlink::Frame>(*frame) : std::nullopt;
  }
  absl::StatusOr<livox::UdpSocket> socket;
  std::unique_ptr<FrameSink> output;
  TrackBoard board;
};

TEST(MavlinkOutputTest, EveryConfirmedTrackOfAFrameGoesOutInOrder) {
  Link link;
  ASSERT_NE(link.output, nullptr);
  const v1::TrackFrame frame = FrameOf({Track(5, TrackStatus::kConfirmed, {10, 20, 30}, {1, 0, 0}),
                                        Track(6, TrackStatus::kTentative, {1, 1, 1}, {0, 0, 0}),
                                        Track(7, TrackStatus::kDormant, {2, 2, 2}, {0, 0, 0}),
                                        Track(70000, TrackStatus::kConfirmed, {-5, 3, 12}, {0, 0, 0})});
  ASSERT_TRUE(link.output->Took("s1", frame, link.board).ok());
  std::vector<mavlink::AdsbVehicle> sent;
  for (int i = 0; i < 2; ++i) {
    const std::optional<mavlink::Frame> f = link.Next();
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->header.message_id, mavlink::kAdsbVehicleId);
    EXPECT_EQ(f->header.system_id, 7);
    EXPECT_EQ(f->header.component_id, 156);
    EXPECT_EQ(f->header.sequence, i);
    absl::StatusOr<mavlink::AdsbVehicle> v = mavlink::UnpackAdsbVehicle(f->payload);
    ASSERT_TRUE(v.ok());
    sent.push_back(*v);
  }
  EXPECT_FALSE(link.Next(0).has_value());  // tentative and dormant tracks are not sent
  EXPECT_EQ(sent[0].icao_address, IcaoAddressOf("s1", 5));
  EXPECT_EQ(sent[0].callsign, "UAV5");
  EXPECT_EQ(sent[0].heading_cdeg, 9000);  // east
  EXPECT_EQ(sent[0].hor_velocity_cms, 100);
  EXPECT_EQ(sent[1].callsign, "UAV70000");
  EXPECT_EQ(sent[1].icao_address & 0xFFFF, 70000u & 0xFFFF);
  const geo::Geodetic where = geo::LocalEnuFrame({47.397742, 8.545594, 488.0}).ToGeodetic({10, 20, 30});
  EXPECT_EQ(sent[0].lat_degE7, std::lround(where.latitude_deg * 1e7));
  EXPECT_EQ(sent[0].lon_degE7, std::lround(where.longitude_deg * 1e7));
  EXPECT_EQ(sent[0].altitude_mm, std::lround(where.height_m * 1e3));
}

// Course over ground from north, clockwise, in the ENU frame at the track.
TEST(MavlinkOutputTest, CourseSpeedsAndFlags) {
  const geo::LocalEnuFrame g({47.397742, 8.545594, 488.0});
  struct Case {
    Eigen::Vector3d velocity;
    int heading_cdeg, hor_cms, ver_cms;
    bool heading_valid;
  };
  const std::vector<Case> cases = {{{0, 2, 0}, 0, 200, 0, true},          {{2, 0, 1}, 9000, 200, 100, true},
                                   {{0, -2, -1}, 18000, 200, -100, true}, {{-2, 0, 0}, 27000, 200, 0, true},
                                   {{3, 4, 0.5}, 3687, 500, 50, true},    {{-1, 1, 0}, 31500, 141, 0, true},
                                   {{0, 0, 2}, 0, 0, 200, false},         {{0.003, 0.003, 0}, 4500, 0, 0, false},
                                   {{0.006, 0, 0}, 9000, 1, 0, true},     {{0, 1000, -400}, 0, 65534, -32767, true}};
  for (const Case& c : cases) {
    const mavlink::AdsbVehicle v = AdsbVehicleOf("s", Track(1, TrackStatus::kConfirmed, {0, 0, 0}, c.velocity), g);
    EXPECT_EQ(v.hor_velocity_cms, c.hor_cms) << c.velocity.transpose();
    EXPECT_EQ(v.ver_velocity_cms, c.ver_cms) << c.velocity.transpose();
    EXPECT_EQ((v.flags & mavlink::kAdsbFlagValidHeading) != 0, c.heading_valid) << c.velocity.transpose();
    if (c.heading_valid) {
      EXPECT_EQ(v.heading_cdeg, c.heading_cdeg) << c.velocity.transpose();
    }
    EXPECT_EQ(v.flags & ~mavlink::kAdsbFlagValidHeading,
              mavlink::kAdsbFlagValidCoords | mavlink::kAdsbFlagValidAltitude | mavlink::kAdsbFlagValidVelocity |
                  mavlink::kAdsbFlagVerticalVelocityValid | mavlink::kAdsbFlagValidCallsign);
    EXPECT_EQ(v.altitude_type, mavlink::kAdsbAltitudeTypeGeometric);
    EXPECT_EQ(v.emitter_type, mavlink::kAdsbEmitterTypeUav);
    EXPECT_EQ(v.tslc_s, 0);
  }
  // Far from the origin north is no longer G's y: 50 km east of it, the
  // meridian there has turned by the convergence of meridians, about
  // (longitude difference) sin(latitude) = 0.663 deg * 0.736 = 0.49 deg, so
  // G's +y points that much east of north.
  const mavlink::AdsbVehicle east_far =
      AdsbVehicleOf("s", Track(1, TrackStatus::kConfirmed, {50000, 0, 0}, {0, 10, 0}), g);
  EXPECT_NEAR(east_far.heading_cdeg, 49, 1);
  EXPECT_EQ(AdsbVehicleOf("s", Track(123456, TrackStatus::kConfirmed, {0, 0, 0}, {0, 0, 0}), g).callsign, "UAV23456");
}

// FNV-1a test vectors (the FNV reference code's: "a" 0xE40C292C, "foobar"
// 0xBF9CF968).
TEST(MavlinkOutputTest, IcaoAddressesFromSessionAndTrack) {
  EXPECT_EQ(IcaoAddressOf("a", 1), 0xE40001u);
  EXPECT_EQ(IcaoAddressOf("foobar", 0x12345), 0xBF2345u);
  EXPECT_EQ(IcaoAddressOf("foobar", 0x2345), IcaoAddressOf("foobar", 0x12345));  // 16 bits of the track id
  EXPECT_NE(IcaoAddressOf("s1-7e628660@127.0.0.1:50051", 3), IcaoAddressOf("s1-7e628660@127.0.0.1:50051", 4));
  EXPECT_LE(IcaoAddressOf("s1-7e628660@127.0.0.1:50051", 65535), 0xFFFFFFu);
}

TEST(MavlinkOutputTest, SessionsSharingAnAddressPrefixAreSaid) {
  std::map<uint32_t, std::string> by_prefix;
  std::string first, second;
  for (int i = 0; second.empty(); ++i) {
    const std::string session = absl::StrCat("s", i);
    const auto [it, added] = by_prefix.emplace(IcaoAddressOf(session, 0) >> 16, session);
    if (!added) first = it->second, second = session;
  }
  Link link;
  ASSERT_NE(link.output, nullptr);
  const v1::TrackFrame frame = FrameOf({Track(1, TrackStatus::kConfirmed, {0, 0, 0}, {0, 0, 0})});
  EXPECT_TRUE(link.output->Took(first, frame, link.board).ok());
  const absl::Status shared = link.output->Took(second, frame, link.board);
  EXPECT_EQ(shared.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(shared.message()), HasSubstr(first));
  EXPECT_THAT(std::string(shared.message()), HasSubstr(second));
  EXPECT_TRUE(link.Next().has_value());
  EXPECT_TRUE(link.Next().has_value());  // sent all the same
  ASSERT_TRUE(link.output->Ended(first, FollowEnd::kEnded, link.board).ok());
  EXPECT_TRUE(link.output->Took(second, frame, link.board).ok());
}

TEST(MavlinkOutputTest, HeartbeatOnceASecondFromTheTicks) {
  Link link;
  ASSERT_NE(link.output, nullptr);
  const absl::Time t0 = absl::FromUnixSeconds(1'700'000'000);
  std::vector<int> beats;  // the ticks, in half seconds from t0, that sent one
  for (int half : {0, 1, 2, 3, 4, 5, 14, 15, 16}) {
    ASSERT_TRUE(link.output->Tick(link.board, t0 + absl::Milliseconds(500 * half)).ok());
    const std::optional<mavlink::Frame> f = link.Next(0);
    if (!f.has_value()) continue;
    beats.push_back(half);
    EXPECT_EQ(f->header.message_id, mavlink::kHeartbeatId);
    EXPECT_EQ(f->header.component_id, 156);
    absl::StatusOr<mavlink::Heartbeat> h = mavlink::UnpackHeartbeat(f->payload);
    ASSERT_TRUE(h.ok());
    EXPECT_EQ(h->type, mavlink::kMavTypeAdsb);
    EXPECT_EQ(h->autopilot, mavlink::kMavAutopilotInvalid);
    EXPECT_EQ(h->base_mode, 0);
    EXPECT_EQ(h->custom_mode, 0u);
    EXPECT_EQ(h->system_status, mavlink::kMavStateActive);
    EXPECT_EQ(h->mavlink_version, 3);
  }
  // 0 s, 1 s, 2 s; after a stall to 7 s it starts over from there.
  EXPECT_EQ(beats, (std::vector<int>{0, 2, 4, 14, 16}));
}

TEST(MavlinkOutputTest, FlagsAreRefusedNamingTheFlag) {
  struct Case {
    std::string destination, origin;
    int system_id, component_id;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"", "", 1, 156, ""},
      {"", kOrigin, 1, 156, "--origin"},
      {"udp:127.0.0.1:14550", "", 1, 156, "--mavlink needs --origin"},
      {"tcp:127.0.0.1:14550", kOrigin, 1, 156, "--mavlink: 'tcp:127.0.0.1:14550'"},
      {"udp:127.0.0.1", kOrigin, 1, 156, "--mavlink"},
      {"udp:127.0.0.1:0", kOrigin, 1, 156, "1..65535"},
      {"udp:127.0.0.1:99999", kOrigin, 1, 156, "1..65535"},
      {"udp:::1:14550", kOrigin, 1, 156, "--mavlink"},
      {"udp:127.0.0.1:14550", "47.4,8.5", 1, 156, "--origin: '47.4,8.5'"},
      {"udp:127.0.0.1:14550", "91,8.5,0", 1, 156, "--origin: latitude 91"},
      {"udp:127.0.0.1:14550", "47,181,0", 1, 156, "--origin: longitude 181"},
      {"udp:127.0.0.1:14550", "47,8,nan", 1, 156, "--origin: altitude nan"},
      {"udp:127.0.0.1:14550", kOrigin, 0, 156, "--mavlink_system_id: 0"},
      {"udp:127.0.0.1:14550", kOrigin, 1, 256, "--mavlink_component_id: 256"},
  };
  for (const Case& c : cases) {
    const absl::StatusOr<std::optional<MavlinkOutputOptions>> options =
        MavlinkOptionsFromFlags(c.destination, c.origin, c.system_id, c.component_id);
    if (c.says.empty()) {
      ASSERT_TRUE(options.ok());
      EXPECT_FALSE(options->has_value());
      continue;
    }
    ASSERT_FALSE(options.ok()) << c.destination << " " << c.origin;
    EXPECT_EQ(options.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(options.status().message()), HasSubstr(c.says));
  }
  const absl::StatusOr<std::optional<MavlinkOutputOptions>> ipv6 =
      MavlinkOptionsFromFlags("udp:[::1]:14550", "-33.9,151.2,10", 255, 1);
  ASSERT_TRUE(ipv6.ok()) << ipv6.status();
  EXPECT_EQ((*ipv6)->host, "::1");
  EXPECT_EQ((*ipv6)->port, 14550);
  EXPECT_EQ((*ipv6)->origin.longitude_deg, 151.2);
  EXPECT_EQ((*ipv6)->system_id, 255);
  const absl::StatusOr<std::unique_ptr<FrameSink>> unresolved =
      MakeMavlinkOutputFromFlags("udp:no-such-host.invalid:14550", kOrigin, 1, 156);
  ASSERT_FALSE(unresolved.ok());
  EXPECT_THAT(std::string(unresolved.status().message()), HasSubstr("--mavlink udp:no-such-host.invalid:14550"));
}

}  // namespace
}  // namespace uavtrack::client
