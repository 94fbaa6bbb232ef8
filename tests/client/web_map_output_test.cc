// The web map output in process, on an ephemeral loopback port: the page and
// its assets as client/web/ has them, the token, the event stream from its
// snapshot on, and a browser that stops reading, which loses events but
// never holds the station up. (The page itself is tested in a real browser:
// web_map_browser_test.cjs.)
#include "client/station/web_map_output.h"

#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/file_text.h"

namespace uavtrack::client {
namespace {

using ::testing::HasSubstr;

std::string SourceDir() {
  const char* root = std::getenv("UAVTRACK_SOURCE_DIR");
  return root != nullptr && *root != '\0' ? root : ".";
}

// A web map on 127.0.0.1:0 and the port it printed.
struct RunningMap {
  explicit RunningMap(WebMapOptions options) {
    options.address = "127.0.0.1:0";
    std::string url;
    absl::StatusOr<std::unique_ptr<FrameSink>> made = MakeWebMapOutput(options, &url);
    EXPECT_TRUE(made.ok()) << made.status();
    if (made.ok()) output = *std::move(made);
    constexpr absl::string_view kPrefix = "http://127.0.0.1:";
    EXPECT_TRUE(absl::StartsWith(url, kPrefix)) << url;
    EXPECT_TRUE(absl::EndsWith(url, "/")) << url;
    if (absl::StartsWith(url, kPrefix)) {
      EXPECT_TRUE(absl::SimpleAtoi(url.substr(kPrefix.size(), url.size() - kPrefix.size() - 1), &port)) << url;
    }
  }
  ~RunningMap() {
    if (output != nullptr) {
      EXPECT_TRUE(output->Close(board).ok());
    }
  }
  httplib::Client Client() const { return httplib::Client("127.0.0.1", port); }

  std::unique_ptr<FrameSink> output;
  TrackBoard board;
  int port = 0;
};

// A bare HTTP/1.1 connection, read as bytes: a browser that can also stop
// reading. Reads give up after 20 s, so a broken server fails the test
// instead of hanging it.
class RawConnection {
 public:
  RawConnection(int port, int receive_buffer = 0) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    if (receive_buffer > 0) setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof(receive_buffer));
    timeval limit{20, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof(limit));
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  }
  ~RawConnection() { close(fd_); }

  void Get(const std::string& path) {
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: text/event-stream\r\n\r\n";
    ASSERT_EQ(send(fd_, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
  }
  // Reads until what came so far holds `text` after `from`; false at the
  // end of the stream or on a timeout.
  bool ReadUntil(absl::string_view text, size_t from = 0) {
    while (received_.find(text.data(), from, text.size()) == std::string::npos) {
      if (!ReadSome()) return false;
    }
    return true;
  }
  // Reads until the server closes the connection; false on a timeout.
  bool ReadToEnd() {
    while (ReadSome()) {
    }
    return closed_;
  }
  const std::string& received() const { return received_; }

 private:
  bool ReadSome() {
    char buffer[65536];
    const ssize_t n = recv(fd_, buffer, sizeof(buffer), 0);
    if (n == 0) closed_ = true;
    if (n <= 0) return false;
    received_.append(buffer, static_cast<size_t>(n));
    return true;
  }

  const int fd_;
  std::string received_;
  bool closed_ = false;
};

v1::TrackFrame ManyTracks(int64_t t_ns, int tracks) {
  v1::TrackFrame frame;
  frame.set_t_ns(t_ns);
  frame.mutable_sensor_pose()->set_qw(1.0);
  for (int id = 1; id <= tracks; ++id) {
    v1::TrackMessage* t = frame.add_tracks();
    t->set_track_id(id);
    t->set_status(v1::TRACK_STATUS_CONFIRMED);
    t->mutable_position()->set_x(0.1234567 * id + 1e-9 * t_ns);
    t->mutable_position()->set_y(-0.7654321 * id);
    t->mutable_velocity()->set_x(1.0 / 3.0);
  }
  return frame;
}

TEST(WebMapOutputTest, ServesEveryFileOfClientWebAsItIs) {
  RunningMap map({});
  httplib::Client client = map.Client();
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SourceDir() + "/client/web")) {
    const std::string name = entry.path().filename().string();
    const httplib::Result got = client.Get("/" + name);
    ASSERT_TRUE(got) << name;
    EXPECT_EQ(got->status, 200) << name;
    EXPECT_EQ(got->body, testing_util::FileText(entry.path().string()))
        << name << " is not served as it is in client/web/";
    ++files;
  }
  EXPECT_GE(files, 4u);
  const httplib::Result index = client.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->body, testing_util::FileText(SourceDir() + "/client/web/index.html"));
  EXPECT_EQ(index->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_THAT(index->get_header_value("Content-Security-Policy"), HasSubstr("default-src 'none'"));
  EXPECT_EQ(index->get_header_value("Referrer-Policy"), "no-referrer");
  const httplib::Result missing = client.Get("/secrets.txt");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(WebMapOutputTest, TheSnapshotHoldsWhatTheStationTook) {
  RunningMap map({});
  const v1::TrackFrame frame = ManyTracks(1'700'000'000'000'000'001, 2);
  ASSERT_TRUE(map.output->Received("s1", frame).ok());
  ASSERT_TRUE(map.output->Took("s1", frame, map.board).ok());
  const httplib::Result snapshot = map.Client().Get("/api/snapshot");
  ASSERT_TRUE(snapshot);
  EXPECT_EQ(snapshot->status, 200);
  EXPECT_EQ(snapshot->get_header_value("Content-Type"), "application/json");
  EXPECT_THAT(snapshot->body, HasSubstr("\"session\":\"s1\",\"t_ns\":\"1700000000000000001\""));
}

TEST(WebMapOutputTest, EveryRequestCarriesTheToken) {
  WebMapOptions options;
  options.token = "0123456789abcdef-token";
  RunningMap map(options);
  httplib::Client client = map.Client();
  for (const char* path : {"/", "/map.js", "/api/snapshot", "/api/events", "/nothing"}) {
    const httplib::Result refused = client.Get(path);
    ASSERT_TRUE(refused) << path;
    EXPECT_EQ(refused->status, 401) << path;
    EXPECT_EQ(refused->get_header_value("WWW-Authenticate"), "Bearer realm=\"uavtrack web map\"");
  }
  const httplib::Result first = client.Get("/?token=" + options.token);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->status, 200);
  const std::string cookie = first->get_header_value("Set-Cookie");
  EXPECT_EQ(cookie, absl::StrCat("uavtrack_map_", map.port, "=", options.token, "; Path=/; HttpOnly; SameSite=Strict"));
  const httplib::Result with_cookie = client.Get("/map.js", {{"Cookie", cookie.substr(0, cookie.find(';'))}});
  ASSERT_TRUE(with_cookie);
  EXPECT_EQ(with_cookie->status, 200);
  const httplib::Result bearer = client.Get("/api/snapshot", {{"Authorization", "Bearer " + options.token}});
  ASSERT_TRUE(bearer);
  EXPECT_EQ(bearer->status, 200);
  const httplib::Result wrong = client.Get("/?token=" + options.token + "0");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 401);
}

TEST(WebMapOutputTest, AnotherSitesHostNameIsRefused) {
  RunningMap map({});
  const httplib::Result rebound = map.Client().Get("/", {{"Host", "attacker.example"}});
  ASSERT_TRUE(rebound);
  EXPECT_EQ(rebound->status, 403);
}

TEST(WebMapOutputTest, APortInUseIsRefusedNotShared) {
  RunningMap first(WebMapOptions{});
  WebMapOptions options;
  options.address = absl::StrCat("127.0.0.1:", first.port);
  std::string url;
  const absl::StatusOr<std::unique_ptr<FrameSink>> second = MakeWebMapOutput(options, &url);
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable) << url;
  EXPECT_THAT(std::string(second.status().message()), HasSubstr("cannot listen"));
}

TEST(WebMapOutputTest, RefusesANetworkAddressWithoutAToken) {
  WebMapOptions options;
  options.address = "0.0.0.0:0";
  const absl::StatusOr<std::unique_ptr<FrameSink>> made = MakeWebMapOutput(options, nullptr);
  EXPECT_EQ(made.status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_THAT(std::string(made.status().message()), HasSubstr("--http_token"));
}

TEST(WebMapOutputTest, EventsStartWithTheSnapshotFollowTheStationAndEndAtClose) {
  WebMapOptions options;
  options.max_streams = 1;
  RunningMap map(options);
  ASSERT_TRUE(map.output->Took("s1", ManyTracks(100, 1), map.board).ok());
  RawConnection browser(map.port);
  browser.Get("/api/events");
  ASSERT_TRUE(browser.ReadUntil("event: snapshot\ndata: {")) << browser.received();
  EXPECT_THAT(browser.received(), HasSubstr("Content-Type: text/event-stream"));
  EXPECT_THAT(browser.received(), HasSubstr("\"t_ns\":\"100\""));
  // One stream at a time here: a second page is refused, not queued.
  const httplib::Result second = map.Client().Get("/api/events");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503);

  const size_t after_snapshot = browser.received().size();
  ASSERT_TRUE(map.output->Took("s1", ManyTracks(200, 1), map.board).ok());
  v1::SessionStatsMessage stats;
  stats.set_scans(2);
  ASSERT_TRUE(map.output->Stats("s1", stats).ok());
  ASSERT_TRUE(map.output->Tick(map.board, absl::Now()).ok());
  // A station that stops has not seen the session end: no event (the map's
  // connections close instead); one that saw it end says so.
  ASSERT_TRUE(map.output->Ended("s1", FollowEnd::kStopped, map.board).ok());
  ASSERT_TRUE(map.output->Ended("s1", FollowEnd::kEnded, map.board).ok());
  ASSERT_TRUE(browser.ReadUntil("event: ended\ndata: {\"session\":\"s1\"}", after_snapshot)) << browser.received();
  EXPECT_EQ(browser.received().find("event: ended"), browser.received().rfind("event: ended"));
  const std::string events = browser.received().substr(after_snapshot);
  const size_t frame = events.find("event: frame\ndata: {\"session\":\"s1\",\"t_ns\":\"200\"");
  const size_t counters = events.find("event: stats\ndata: {\"session\":\"s1\",\"stats\":{\"scans\":2,");
  const size_t heartbeat = events.find("event: heartbeat\ndata: {\"sessions\":[{\"session\":\"s1\",\"since_frame_s\":");
  ASSERT_NE(frame, std::string::npos) << events;
  ASSERT_NE(counters, std::string::npos) << events;
  ASSERT_NE(heartbeat, std::string::npos) << events;
  EXPECT_LT(frame, counters);
  EXPECT_LT(counters, heartbeat);

  ASSERT_TRUE(map.output->Close(map.board).ok());
  EXPECT_TRUE(browser.ReadToEnd());
  map.output.reset();
}

// A browser that stops reading: the station's calls go on returning at once
// (this test would hang otherwise), the browser's queue overflows, and when
// it reads again it is told how many events it lost and gets a fresh
// snapshot.
TEST(WebMapOutputTest, ABrowserThatStopsReadingLosesEventsNotTheStation) {
  WebMapOptions options;
  options.queue_events = 8;
  RunningMap map(options);
  RawConnection browser(map.port, /*receive_buffer=*/4096);
  browser.Get("/api/events");
  ASSERT_TRUE(browser.ReadUntil("event: snapshot")) << browser.received();
  // About 20 MB of events: far more than the sockets' buffers hold.
  constexpr int kFrames = 800;
  for (int i = 1; i <= kFrames; ++i) {
    ASSERT_TRUE(map.output->Took("s1", ManyTracks(i * 100'000'000LL, 100), map.board).ok());
  }
  const size_t before = browser.received().size();
  ASSERT_TRUE(browser.ReadUntil("event: dropped\ndata: {\"events\":", before)) << browser.received().size();
  const size_t dropped = browser.received().find("event: dropped", before);
  ASSERT_TRUE(browser.ReadUntil("event: snapshot\ndata: ", dropped));
  const size_t resync = browser.received().find("event: snapshot\ndata: ", dropped);
  // The fresh snapshot holds the station's latest frame.
  ASSERT_TRUE(browser.ReadUntil(absl::StrCat("\"t_ns\":\"", kFrames * 100'000'000LL, "\""), resync));
}

}  // namespace
}  // namespace uavtrack::client
