// The web map's parts that need no network: its JSON (read back with
// protobuf's JSON parser into google.protobuf.Struct, an independent
// reader), the per-browser queue, and who may read the map.
#include "client/station/web_map_state.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "client/station/web_map_access.h"
#include "client/station/web_map_queue.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace uavtrack::client {
namespace {

using google::protobuf::Struct;
using google::protobuf::Value;
using ::testing::HasSubstr;

Struct Parse(const std::string& json) {
  Struct parsed;
  const auto status = google::protobuf::util::JsonStringToMessage(json, &parsed);
  EXPECT_TRUE(status.ok()) << status << "\n" << json;
  return parsed;
}

const Value& Field(const Struct& s, const std::string& name) {
  static const Value kMissing;
  const auto it = s.fields().find(name);
  EXPECT_NE(it, s.fields().end()) << "no field " << name;
  return it == s.fields().end() ? kMissing : it->second;
}

std::vector<double> Numbers(const Value& list) {
  std::vector<double> out;
  for (const Value& v : list.list_value().values()) out.push_back(v.number_value());
  return out;
}

constexpr int64_t kT0 = 1'700'000'000'123'456'789;  // beyond 2^53: must travel exactly

v1::TrackFrame Frame(int64_t t_ns, const std::vector<std::pair<int64_t, double>>& tracks_at_x) {
  v1::TrackFrame frame;
  frame.set_t_ns(t_ns);
  frame.mutable_sensor_pose()->set_x(1.0);
  frame.mutable_sensor_pose()->set_y(2.0);
  frame.mutable_sensor_pose()->set_z(3.0);
  // 90 degrees about z: the sensor's x axis points along G's y.
  frame.mutable_sensor_pose()->set_qw(std::sqrt(0.5));
  frame.mutable_sensor_pose()->set_qz(std::sqrt(0.5));
  for (const auto& [id, x] : tracks_at_x) {
    v1::TrackMessage* t = frame.add_tracks();
    t->set_track_id(id);
    t->set_status(v1::TRACK_STATUS_CONFIRMED);
    t->mutable_position()->set_x(x);
    t->mutable_position()->set_y(-4.0);
    t->mutable_position()->set_z(10.0);
    t->mutable_velocity()->set_x(2.0);
    for (int i = 0; i < 36; ++i) t->add_covariance(0.0);
    t->set_covariance(0, 0.25);  // xx
    t->set_covariance(1, 0.05);  // xy
    t->set_covariance(6, 0.05);  // yx
    t->set_covariance(7, 0.16);  // yy
    t->set_covariance(14, 9.0);  // zz: not part of the map's ellipse
  }
  return frame;
}

TEST(WebMapStateTest, AFrameEventCarriesTheSensorTheTracksAndTheirAges) {
  WebMapState state(absl::Seconds(30));
  v1::TrackFrame first = Frame(kT0, {{7, 5.0}});
  first.set_dropped_before(2);
  state.Receive("s1", first);
  state.Take("s1", first, absl::UnixEpoch());
  v1::TrackFrame second = Frame(kT0 + 1'500'000'000, {{7, 6.0}, {8, 0.5}});
  second.set_dropped_before(3);
  state.Receive("s1", second);
  const Struct event = Parse(state.Take("s1", second, absl::UnixEpoch()));

  EXPECT_EQ(Field(event, "session").string_value(), "s1");
  EXPECT_EQ(Field(event, "t_ns").string_value(), absl::StrCat(kT0 + 1'500'000'000));
  EXPECT_EQ(Field(event, "station_dropped").number_value(), 5.0);
  const Struct& sensor = Field(event, "sensors").list_value().values(0).struct_value();
  EXPECT_EQ(Field(sensor, "sensor_id").string_value(), "");
  EXPECT_THAT(Numbers(Field(sensor, "position")), ::testing::ElementsAre(1.0, 2.0, 3.0));
  EXPECT_NEAR(Field(sensor, "yaw_rad").number_value(), M_PI / 2, 1e-12);

  const auto& tracks = Field(event, "tracks").list_value().values();
  ASSERT_EQ(tracks.size(), 2);
  const Struct& old_track = tracks[0].struct_value();
  EXPECT_EQ(Field(old_track, "id").number_value(), 7.0);
  EXPECT_EQ(Field(old_track, "status").string_value(), "confirmed");
  EXPECT_THAT(Numbers(Field(old_track, "position")), ::testing::ElementsAre(6.0, -4.0, 10.0));
  EXPECT_THAT(Numbers(Field(old_track, "velocity")), ::testing::ElementsAre(2.0, 0.0, 0.0));
  EXPECT_THAT(Numbers(Field(old_track, "cov_xy")), ::testing::ElementsAre(0.25, 0.05, 0.16));
  EXPECT_DOUBLE_EQ(Field(old_track, "age_s").number_value(), 1.5);
  EXPECT_THAT(Numbers(Field(old_track, "start")), ::testing::ElementsAre(5.0, -4.0));  // where it was first seen
  const Struct& new_track = tracks[1].struct_value();
  EXPECT_EQ(Field(new_track, "age_s").number_value(), 0.0);
  EXPECT_THAT(Numbers(Field(new_track, "start")), ::testing::ElementsAre(0.5, -4.0));
}

TEST(WebMapStateTest, TheSnapshotKeepsTheTrailWindowAndForgetsWhatFellOutOfIt) {
  WebMapState state(absl::Seconds(1));
  // Track 1 every 0.5 s from 0 to 2 s; track 2 only at 0 and 0.5 s.
  for (int i = 0; i <= 4; ++i) {
    std::vector<std::pair<int64_t, double>> tracks = {{1, 1.0 * i}};
    if (i <= 1) tracks.push_back({2, -1.0 * i});
    state.Take("s", Frame(kT0 + i * 500'000'000LL, tracks), absl::UnixEpoch());
  }
  const Struct snapshot = Parse(state.Snapshot(absl::UnixEpoch() + absl::Seconds(3)));
  EXPECT_EQ(Field(snapshot, "trail_s").number_value(), 1.0);
  const Struct& session = Field(snapshot, "sessions").list_value().values(0).struct_value();
  EXPECT_EQ(Field(session, "since_frame_s").number_value(), 3.0);
  EXPECT_FALSE(Field(session, "ended").bool_value());
  EXPECT_EQ(Field(session, "stats").kind_case(), Value::kNullValue);
  const auto& trails = Field(session, "trails").list_value().values();
  // Track 2 was last seen 1.5 s before the latest frame: its trail is gone,
  // and so is the track.
  ASSERT_EQ(trails.size(), 1);
  EXPECT_EQ(Field(trails[0].struct_value(), "id").number_value(), 1.0);
  std::vector<std::vector<double>> points;
  for (const Value& p : Field(trails[0].struct_value(), "points").list_value().values()) points.push_back(Numbers(p));
  // Oldest first, seconds before the latest frame, then x and y.
  EXPECT_THAT(points,
              ::testing::ElementsAre(::testing::ElementsAre(1.0, 2.0, -4.0), ::testing::ElementsAre(0.5, 3.0, -4.0),
                                     ::testing::ElementsAre(0.0, 4.0, -4.0)));
}

TEST(WebMapStateTest, AGoneTracksTrailStaysForTheWindow) {
  WebMapState state(absl::Seconds(10));
  state.Take("s", Frame(kT0, {{1, 0.0}, {2, 5.0}}), absl::UnixEpoch());
  state.Take("s", Frame(kT0 + 1'000'000'000, {{1, 1.0}}), absl::UnixEpoch());
  const Struct snapshot = Parse(state.Snapshot(absl::UnixEpoch()));
  const Struct& session = Field(snapshot, "sessions").list_value().values(0).struct_value();
  EXPECT_EQ(Field(session, "tracks").list_value().values_size(), 1);
  const auto& trails = Field(session, "trails").list_value().values();
  ASSERT_EQ(trails.size(), 2);
  EXPECT_EQ(Field(trails[1].struct_value(), "id").number_value(), 2.0);
  EXPECT_EQ(Field(trails[1].struct_value(), "points").list_value().values_size(), 1);
}

TEST(WebMapStateTest, HeartbeatStatsAndEndNameTheSession) {
  WebMapState state(absl::Seconds(30));
  v1::SessionStatsMessage stats;
  stats.set_scans(60);
  stats.set_frames(59);
  stats.set_detections(12);
  stats.set_rejected_scans(1);
  stats.set_late_scans(1);
  stats.set_frames_dropped_for_subscribers(4);
  stats.set_subscribers(2);
  stats.set_processing_us_p50(850.5);
  stats.set_processing_us_p99(2100.0);
  const Struct stats_event = Parse(state.SetStats("waiting", stats));
  const Struct& counters = Field(stats_event, "stats").struct_value();
  EXPECT_EQ(Field(counters, "scans").number_value(), 60.0);
  EXPECT_EQ(Field(counters, "frames").number_value(), 59.0);
  EXPECT_EQ(Field(counters, "rejected_scans").number_value(), 1.0);
  EXPECT_EQ(Field(counters, "frames_dropped_for_subscribers").number_value(), 4.0);
  EXPECT_EQ(Field(counters, "processing_us_p50").number_value(), 850.5);
  EXPECT_EQ(Field(counters, "processing_us_p99").number_value(), 2100.0);

  const absl::Time wall = absl::FromUnixSeconds(1'000'000);
  state.Take("live", Frame(kT0, {}), wall);
  EXPECT_EQ(Field(Parse(state.End("live")), "session").string_value(), "live");
  const Struct heartbeat = Parse(state.Heartbeat(wall + absl::Milliseconds(2500)));
  const auto& sessions = Field(heartbeat, "sessions").list_value();
  ASSERT_EQ(sessions.values_size(), 2);
  const Struct& live = sessions.values(0).struct_value();
  EXPECT_EQ(Field(live, "session").string_value(), "live");
  EXPECT_EQ(Field(live, "since_frame_s").number_value(), 2.5);
  EXPECT_TRUE(Field(live, "ended").bool_value());
  const Struct& waiting = sessions.values(1).struct_value();
  EXPECT_EQ(Field(waiting, "since_frame_s").kind_case(), Value::kNullValue);  // no frame yet
  const Struct snapshot = Parse(state.Snapshot(wall));
  EXPECT_EQ(Field(Field(snapshot, "sessions").list_value().values(1).struct_value(), "t_ns").kind_case(),
            Value::kNullValue);
}

TEST(WebMapStateTest, StringsAreEscapedAndNonFiniteNumbersAreNull) {
  WebMapState state(absl::Seconds(30));
  const std::string id = "a\"b\\c\n\x01@127.0.0.1:1";
  v1::TrackFrame frame = Frame(kT0, {{1, std::numeric_limits<double>::quiet_NaN()}});
  frame.set_sensor_id("left\tmid360");
  state.Receive(id, frame);
  const Struct event = Parse(state.Take(id, frame, absl::UnixEpoch()));
  EXPECT_EQ(Field(event, "session").string_value(), id);
  EXPECT_EQ(Field(Field(event, "sensors").list_value().values(0).struct_value(), "sensor_id").string_value(),
            "left\tmid360");
  const Struct& track = Field(event, "tracks").list_value().values(0).struct_value();
  EXPECT_EQ(Field(track, "position").list_value().values(0).kind_case(), Value::kNullValue);
  Parse(state.Snapshot(absl::UnixEpoch()));
}

TEST(WebMapStateTest, ATrackWithoutCovarianceHasNoEllipse) {
  WebMapState state(absl::Seconds(30));
  v1::TrackFrame frame = Frame(kT0, {{1, 0.0}});
  frame.mutable_tracks(0)->clear_covariance();
  const Struct event = Parse(state.Take("s", frame, absl::UnixEpoch()));
  EXPECT_EQ(Field(Field(event, "tracks").list_value().values(0).struct_value(), "cov_xy").kind_case(),
            Value::kNullValue);
}

// --- the per-browser queue ---------------------------------------------------

std::shared_ptr<const std::string> Event(const std::string& text) { return std::make_shared<const std::string>(text); }

TEST(BrowserQueueTest, HandsOverEventsInOrder) {
  BrowserQueue queue(3);
  EXPECT_FALSE(queue.HasWork());
  queue.Push(Event("a"));
  queue.Push(Event("b"));
  EXPECT_TRUE(queue.HasWork());
  EXPECT_EQ(queue.Take([] { return std::string("SNAPSHOT"); }), "ab");
  EXPECT_FALSE(queue.HasWork());
  EXPECT_EQ(queue.dropped(), 0);
}

TEST(BrowserQueueTest, AFullQueueDropsWhatWaitsAndResynchronisesWithASnapshot) {
  BrowserQueue queue(2);
  queue.Push(Event("a"));
  queue.Push(Event("b"));
  queue.Push(Event("c"));  // full: a, b and c are lost
  queue.Push(Event("d"));  // and so is everything until the browser takes
  EXPECT_EQ(queue.dropped(), 4);
  EXPECT_EQ(queue.Take([] { return std::string("SNAPSHOT"); }),
            ServerSentEvent("dropped", "{\"events\":4}") + "SNAPSHOT");
  queue.Push(Event("e"));
  EXPECT_EQ(queue.Take([] { return std::string("SNAPSHOT"); }), "e");
}

TEST(BrowserQueueTest, AnEventIsOneServerSentEvent) {
  EXPECT_EQ(ServerSentEvent("frame", "{}"), "event: frame\ndata: {}\n\n");
}

// --- who may read the map ------------------------------------------------------

TEST(WebMapAccessTest, ParsesHostAndPort) {
  absl::StatusOr<HttpAddress> v4 = ParseHttpAddress("127.0.0.1:8080");
  ASSERT_TRUE(v4.ok()) << v4.status();
  EXPECT_EQ(v4->host, "127.0.0.1");
  EXPECT_EQ(v4->port, 8080);
  absl::StatusOr<HttpAddress> v6 = ParseHttpAddress("[::1]:0");
  ASSERT_TRUE(v6.ok()) << v6.status();
  EXPECT_EQ(v6->host, "::1");
  EXPECT_EQ(v6->port, 0);
  for (const char* bad : {"8080", ":8080", "localhost:", "localhost:65536", "localhost:-1", "[::1:80", "h:8o"}) {
    const absl::StatusOr<HttpAddress> parsed = ParseHttpAddress(bad);
    EXPECT_FALSE(parsed.ok()) << bad;
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("--http"));
  }
}

TEST(WebMapAccessTest, LoopbackIsWhatNoOtherMachineReaches) {
  for (const char* host : {"127.0.0.1", "127.8.9.10", "::1", "localhost", "LocalHost"}) {
    EXPECT_TRUE(IsLoopbackHost(host)) << host;
  }
  for (const char* host : {"0.0.0.0", "::", "192.168.1.20", "128.0.0.1", "10.0.0.1", "example.com", "::ffff:1.2.3.4"}) {
    EXPECT_FALSE(IsLoopbackHost(host)) << host;
  }
}

TEST(WebMapAccessTest, ANetworkAddressNeedsAToken) {
  EXPECT_TRUE(CheckHttpExposure({"127.0.0.1", 0}, "").ok());
  const absl::Status open = CheckHttpExposure({"0.0.0.0", 8080}, "");
  EXPECT_EQ(open.code(), absl::StatusCode::kPermissionDenied);
  EXPECT_THAT(std::string(open.message()), HasSubstr("--http_token"));
  EXPECT_THAT(std::string(open.message()), HasSubstr("0.0.0.0:8080"));
  EXPECT_TRUE(CheckHttpExposure({"0.0.0.0", 8080}, "0123456789abcdef").ok());
  EXPECT_EQ(CheckHttpExposure({"127.0.0.1", 0}, "short").code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(CheckHttpExposure({"127.0.0.1", 0}, "0123456789abcde+").code(), absl::StatusCode::kInvalidArgument);
}

RequestCredentials Credentials(const std::string& host) {
  RequestCredentials c;
  c.host = host;
  return c;
}

TEST(WebMapAccessTest, ATokenComesByQueryThenCookieOrBearer) {
  const std::string token = "s3cret-token-0123";
  const AccessPolicy policy(token, /*loopback=*/true, 8080);
  RequestCredentials request = Credentials("127.0.0.1:8080");
  EXPECT_EQ(policy.Check(request).status, 401);

  request.has_query_token = true;
  request.query_token = token;
  AccessVerdict verdict = policy.Check(request);
  EXPECT_EQ(verdict.status, 200);
  EXPECT_TRUE(verdict.set_cookie);
  EXPECT_EQ(policy.SetCookieHeader(), "uavtrack_map_8080=" + token + "; Path=/; HttpOnly; SameSite=Strict");
  request.query_token = token + "x";
  EXPECT_EQ(policy.Check(request).status, 401);

  request = Credentials("localhost:8080");
  request.cookie = "other=1; uavtrack_map_8080=" + token + "; more=2";
  verdict = policy.Check(request);
  EXPECT_EQ(verdict.status, 200);
  EXPECT_FALSE(verdict.set_cookie);
  request.cookie = "uavtrack_map_9090=" + token;  // another station's cookie
  EXPECT_EQ(policy.Check(request).status, 401);

  request = Credentials("[::1]:8080");
  request.authorization = "Bearer " + token;
  EXPECT_EQ(policy.Check(request).status, 200);
  request.authorization = "Bearer " + token.substr(1);
  EXPECT_EQ(policy.Check(request).status, 401);
}

TEST(WebMapAccessTest, ALoopbackMapRefusesOtherHostNames) {
  const AccessPolicy open("", /*loopback=*/true, 8080);
  EXPECT_EQ(open.Check(Credentials("127.0.0.1:8080")).status, 200);
  EXPECT_EQ(open.Check(Credentials("localhost")).status, 200);
  EXPECT_EQ(open.Check(Credentials("")).status, 200);  // no Host: not a browser
  const AccessVerdict rebound = open.Check(Credentials("attacker.example:8080"));
  EXPECT_EQ(rebound.status, 403);
  EXPECT_THAT(rebound.reason, HasSubstr("loopback"));
  const AccessPolicy network("0123456789abcdef", /*loopback=*/false, 8080);
  RequestCredentials named = Credentials("station.local:8080");
  named.authorization = "Bearer 0123456789abcdef";
  EXPECT_EQ(network.Check(named).status, 200);
}

TEST(WebMapAccessTest, SameSecretComparesWholeStrings) {
  EXPECT_TRUE(SameSecret("abc", "abc"));
  EXPECT_FALSE(SameSecret("abc", "abd"));
  EXPECT_FALSE(SameSecret("ab", "abc"));
  EXPECT_FALSE(SameSecret("abcabc", "abc"));
  EXPECT_FALSE(SameSecret("", "abc"));
  EXPECT_FALSE(SameSecret("abc", ""));
  EXPECT_TRUE(SameSecret("", ""));
}

}  // namespace
}  // namespace uavtrack::client
