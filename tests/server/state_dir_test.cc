// uavtrack_server --state_dir: the token's SHA-256, the session files, and
// a server killed with SIGKILL mid-replay and restarted on its directory
// serving the same session (id, token, tracks) from its last checkpoint on.
#include <grpcpp/grpcpp.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/escaping.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/config/detector_config.h"
#include "lib/session/perception_session.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/session_store.h"
#include "server/token_hash.h"
#include "tests/server/test_server.h"
#include "tests/testing/child_process.h"
#include "tests/testing/file_text.h"
#include "tests/testing/temp_dir.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::server {
namespace state_dir_test {

using ::testing::HasSubstr;

// FIPS 180-4's examples (NIST's "SHA256.pdf" of the Cryptographic
// Standards and Guidelines examples): one block, two blocks, empty.
TEST(TokenHashTest, GivesTheStandardsExampleDigests) {
  EXPECT_EQ(absl::BytesToHexString(TokenSha256("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(absl::BytesToHexString(TokenSha256("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(absl::BytesToHexString(TokenSha256("")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_TRUE(SameDigest(TokenSha256("t"), TokenSha256("t")));
  EXPECT_FALSE(SameDigest(TokenSha256("t"), TokenSha256("u")));
  EXPECT_FALSE(SameDigest("", ""));  // no digest matches nothing
}

TEST(SessionStoreTest, SavesLoadsAndRemovesSessionsAndRefusesBadFiles) {
  const std::string dir = testing_util::MakeTempDir() + "/state";
  absl::StatusOr<SessionStore> store = SessionStore::Open(dir);  // made
  ASSERT_TRUE(store.ok()) << store.status();
  v1::PersistedSession session;
  session.set_format_version(kPersistedSessionFormatVersion);
  session.set_session_id("s1-0123abcd@127.0.0.1:50051");
  session.set_access_token_sha256(TokenSha256("secret"));
  ASSERT_TRUE(store->Save(session).ok());
  session.set_session_id("s2-0123abcd");
  ASSERT_TRUE(store->Save(session).ok());
  std::ofstream(store->PathOf("s3") + ".tmp") << "half a write";  // ignored
  absl::StatusOr<std::vector<v1::PersistedSession>> loaded = store->LoadAll();
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_EQ(loaded->size(), 2u);
  EXPECT_EQ(testing_util::FileText(store->PathOf("s1-0123abcd@127.0.0.1:50051")).find("secret"), std::string::npos);
  ASSERT_TRUE(store->Remove("s2-0123abcd").ok());
  ASSERT_TRUE(store->Remove("s2-0123abcd").ok());  // gone already
  loaded = store->LoadAll();
  ASSERT_TRUE(loaded.ok());
  ASSERT_EQ(loaded->size(), 1u);
  EXPECT_EQ((*loaded)[0].session_id(), "s1-0123abcd@127.0.0.1:50051");

  session.set_format_version(kPersistedSessionFormatVersion + 1);
  session.set_session_id("s4");
  ASSERT_TRUE(store->Save(session).ok());
  EXPECT_THAT(store->LoadAll().status().message(), HasSubstr(store->PathOf("s4")));
  ASSERT_TRUE(store->Remove("s4").ok());
  std::ofstream(store->PathOf("s5"), std::ios::binary) << "\xff\xff\xff not a session";
  EXPECT_EQ(store->LoadAll().status().code(), absl::StatusCode::kDataLoss);
  EXPECT_FALSE(SessionStore::Open(store->PathOf("s1-0123abcd@127.0.0.1:50051")).ok());  // a file
}

// --- the binary, killed and restarted -----------------------------------

class ServerProcess {
 public:
  ServerProcess(const std::string& dir, const std::string& address)
      : child_({UAVTRACK_SERVER_BIN, "--address=" + address, "--state_dir=" + dir, "--checkpoint_every_scans=10",
                "--checkpoint_interval=inf", "--shutdown_grace=1s"}) {
    const std::optional<std::string> line = child_.ReadLine();
    EXPECT_TRUE(line.has_value()) << child_.Stderr();
    if (!line.has_value()) return;
    EXPECT_THAT(*line, HasSubstr("listening on port "));
    port_ = line->substr(line->rfind(' ') + 1);
    stub_ =
        v1::PerceptionService::NewStub(grpc::CreateChannel("127.0.0.1:" + port_, grpc::InsecureChannelCredentials()));
  }
  const std::string& port() const { return port_; }
  v1::PerceptionService::Stub& stub() { return *stub_; }
  testing_util::ChildProcess& child() { return child_; }

 private:
  testing_util::ChildProcess child_;
  std::string port_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
};

// Every frame of `scans` through one Process stream.
std::vector<v1::TrackFrame> Process(v1::PerceptionService::Stub& stub, const v1::CreateSessionResponse& session,
                                    const std::vector<sim::SimFrame>& scans, grpc::Status* status) {
  std::vector<v1::ScanMessage> messages;
  for (const sim::SimFrame& scan : scans) messages.push_back(wire::EncodeScan(scan.scan, scan.sensor_pose));
  return ProcessAll(stub, session, messages, status);
}

grpc::Status Stats(v1::PerceptionService::Stub& stub, const v1::CreateSessionResponse& session,
                   v1::SessionStatsMessage* stats) {
  grpc::ClientContext context;
  TestServer::Authorize(context, session.access_token());
  v1::SessionRef ref;
  ref.set_session_id(session.session_id());
  return stub.GetStats(&context, ref, stats);
}

// 35 scans, SIGKILL (the last checkpoint after scan 30: scans 31-35 are
// lost), a restart on the same directory and port, 25 more scans from the
// producer's own position on. The restarted server's frames equal a
// library run of scans 1-30 and then the same 25, bit for bit; the confirmed
// tracks of before keep their ids.
TEST(StateDirTest, ASessionSurvivesSigkillFromItsLastCheckpoint) {
  const std::string dir = testing_util::MakeTempDir() + "/state";
  const std::vector<sim::SimFrame> scans = SimulatedScans(60);
  const std::vector<sim::SimFrame> before(scans.begin(), scans.begin() + 35);
  const std::vector<sim::SimFrame> after(scans.begin() + 35, scans.end());
  v1::CreateSessionResponse session;
  std::string port;
  std::vector<int64_t> confirmed_before;
  {
    ServerProcess first(dir, "127.0.0.1:0");
    ASSERT_FALSE(first.port().empty());
    port = first.port();
    v1::CreateSessionRequest create;
    *create.mutable_config()->mutable_detector() = *config::DetectorPreset("A_s");
    grpc::ClientContext context;
    ASSERT_TRUE(first.stub().CreateSession(&context, create, &session).ok());
    grpc::Status status;
    const std::vector<v1::TrackFrame> frames = Process(first.stub(), session, before, &status);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ASSERT_EQ(frames.size(), before.size());
    for (const TrackEstimate& t : wire::DecodeTracks(frames[29])) {
      if (t.status == TrackStatus::kConfirmed) confirmed_before.push_back(t.track_id);
    }
    ASSERT_FALSE(confirmed_before.empty());
    first.child().Signal(SIGKILL);
    EXPECT_EQ(first.child().Wait(), -1);
  }
  const std::string stored = testing_util::FileText(SessionStore::Open(dir)->PathOf(session.session_id()));
  ASSERT_FALSE(stored.empty());
  EXPECT_EQ(stored.find(session.access_token()), std::string::npos);  // only its hash

  ServerProcess second(dir, "127.0.0.1:" + port);
  ASSERT_EQ(second.port(), port);
  EXPECT_THAT(second.child().Stderr(), HasSubstr("1 sessions restored"));
  v1::SessionStatsMessage stats;
  ASSERT_TRUE(Stats(second.stub(), session, &stats).ok());
  EXPECT_EQ(stats.scans(), 30);  // the checkpoint's: 5 of the producer's 35 were lost
  v1::CreateSessionResponse wrong = session;
  wrong.set_access_token("not-the-token");
  EXPECT_EQ(Stats(second.stub(), wrong, &stats).error_code(), grpc::StatusCode::PERMISSION_DENIED);

  grpc::Status status;
  const std::vector<v1::TrackFrame> resumed = Process(second.stub(), session, after, &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(resumed.size(), after.size());
  auto direct = session::PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(direct.ok());
  for (size_t k = 0; k < 30; ++k) ASSERT_TRUE((*direct)->Submit(scans[k].scan, scans[k].sensor_pose).ok());
  std::vector<int64_t> ids_after;
  for (size_t k = 0; k < after.size(); ++k) {
    auto expected = (*direct)->Submit(after[k].scan, after[k].sensor_pose);
    ASSERT_TRUE(expected.ok());
    ASSERT_EQ(expected->size(), 1u);
    ExpectSameFrame(resumed[k], expected->front());
    for (const TrackEstimate& t : wire::DecodeTracks(resumed[k])) ids_after.push_back(t.track_id);
  }
  for (int64_t id : confirmed_before) EXPECT_THAT(ids_after, ::testing::Contains(id)) << "track " << id;
  // The producer is told what the restart lost: scans 31-35.
  ASSERT_TRUE(Stats(second.stub(), session, &stats).ok());
  EXPECT_EQ(stats.restores(), 1);
  EXPECT_EQ(stats.scans_lost_in_restart(), 5);
  EXPECT_EQ(stats.scans(), 30 + static_cast<int64_t>(after.size()));
  EXPECT_THAT(second.child().Stderr(), HasSubstr("lost 5 scans in the restart"));

  // Closed, its file goes.
  {
    grpc::ClientContext context;
    TestServer::Authorize(context, session.access_token());
    v1::SessionRef ref;
    ref.set_session_id(session.session_id());
    v1::CloseSessionResponse closed;
    ASSERT_TRUE(second.stub().CloseSession(&context, ref, &closed).ok());
  }
  EXPECT_TRUE(SessionStore::Open(dir)->LoadAll()->empty());
  second.child().Signal(SIGTERM);
  EXPECT_EQ(second.child().Wait(), 0);
}

// A graceful shutdown writes every session's checkpoint: nothing is lost.
TEST(StateDirTest, AGracefulRestartLosesNoScan) {
  const std::string dir = testing_util::MakeTempDir() + "/state";
  const std::vector<sim::SimFrame> scans = SimulatedScans(13);
  v1::CreateSessionResponse session;
  std::string port;
  {
    ServerProcess first(dir, "127.0.0.1:0");
    port = first.port();
    grpc::ClientContext context;
    ASSERT_TRUE(first.stub().CreateSession(&context, v1::CreateSessionRequest(), &session).ok());
    grpc::Status status;
    Process(first.stub(), session, scans, &status);
    ASSERT_TRUE(status.ok()) << status.error_message();
    first.child().Signal(SIGTERM);
    EXPECT_EQ(first.child().Wait(), 0);
  }
  ServerProcess second(dir, "127.0.0.1:" + port);
  v1::SessionStatsMessage stats;
  ASSERT_TRUE(Stats(second.stub(), session, &stats).ok());
  EXPECT_EQ(stats.scans(), 13);
  EXPECT_EQ(stats.frames(), 13);
  EXPECT_EQ(stats.restores(), 1);
  EXPECT_EQ(stats.scans_lost_in_restart(), 0);
}

TEST(StateDirTest, AnUnreadableSessionFileStopsTheServerNamingIt) {
  const std::string dir = testing_util::MakeTempDir() + "/state";
  ASSERT_TRUE(SessionStore::Open(dir).ok());
  const std::string path = SessionStore::Open(dir)->PathOf("s1-00000000");
  std::ofstream(path, std::ios::binary) << "\xff\xff\xff";
  testing_util::ChildProcess child({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--state_dir=" + dir});
  EXPECT_EQ(child.Wait(), 1);
  EXPECT_THAT(child.Stderr(), HasSubstr(path));
}

// A closed or expired session's file goes with it; a live one's stays,
// written after every scan with --checkpoint_every_scans 1.
TEST(StateDirTest, AnExpiredSessionsFileIsRemoved) {
  ServerOptions options;
  options.state_dir = testing_util::MakeTempDir() + "/state";
  options.checkpoint_every_scans = 1;
  v1::CreateSessionResponse kept, expired;
  {
    TestServer server(options);
    ASSERT_NE(server.server(), nullptr);
    kept = server.Create();
    expired = server.Create();
    grpc::Status status;
    Process(server.stub(), kept, SimulatedScans(2), &status);
    ASSERT_TRUE(status.ok()) << status.error_message();
    // Used an hour ago, within 90 minutes: nothing expires.
    SessionRegistry& registry = server.server()->service().registry();
    ASSERT_TRUE(registry.Find(kept.session_id(), kept.access_token()).ok());
    const std::vector<std::string> gone =
        registry.ExpireIdle(std::chrono::steady_clock::now() + std::chrono::hours(1), std::chrono::minutes(90));
    EXPECT_TRUE(gone.empty());
    ASSERT_TRUE(registry.Close(expired.session_id(), expired.access_token()).ok());
    absl::StatusOr<std::vector<v1::PersistedSession>> stored = SessionStore::Open(options.state_dir)->LoadAll();
    ASSERT_TRUE(stored.ok());
    ASSERT_EQ(stored->size(), 1u);
    EXPECT_EQ((*stored)[0].session_id(), kept.session_id());
    EXPECT_EQ((*stored)[0].state().stats().scans(), 2);  // written after every scan
    EXPECT_EQ(registry.ExpireIdle(std::chrono::steady_clock::now() + std::chrono::hours(1), std::chrono::minutes(1)),
              std::vector<std::string>{kept.session_id()});
    EXPECT_TRUE(SessionStore::Open(options.state_dir)->LoadAll()->empty());
  }
}

// uavtrack_checkpoint_age_seconds: how long a processed scan has waited to
// be on disk. Nothing waits once a checkpoint holds every scan; a failed
// write leaves its scans waiting.
TEST(StateDirTest, TheCheckpointAgeCountsOnlyScansNotOnDisk) {
  ServerOptions options;
  options.state_dir = testing_util::MakeTempDir() + "/state";
  options.checkpoint_every_scans = 3;
  options.checkpoint_interval = absl::InfiniteDuration();
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  std::shared_ptr<HostedSession> hosted =
      *server.server()->service().registry().Find(session.session_id(), session.access_token());
  const auto age_in_an_hour = [&] { return *hosted->CheckpointAge(absl::Now() + absl::Hours(1)); };
  EXPECT_EQ(age_in_an_hour(), absl::ZeroDuration());  // no scan yet
  const std::vector<sim::SimFrame> scans = SimulatedScans(6);
  grpc::Status status;
  Process(server.stub(), session, {scans[0], scans[1]}, &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_GE(age_in_an_hour(), absl::Hours(1));  // two scans wait for the third's checkpoint
  Process(server.stub(), session, {scans[2]}, &status);
  EXPECT_EQ(age_in_an_hour(), absl::ZeroDuration());
  EXPECT_THAT(server.server()->metrics().Render(), HasSubstr("\nuavtrack_checkpoint_age_seconds 0\n"));
  // The directory replaced by a file: the next checkpoint cannot be
  // written, and its scans keep waiting.
  ASSERT_EQ(std::system(("rm -rf '" + options.state_dir + "' && touch '" + options.state_dir + "'").c_str()), 0);
  Process(server.stub(), session, {scans[3], scans[4], scans[5]}, &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_TRUE(server.WaitForLog("checkpoint not written"));
  EXPECT_GE(age_in_an_hour(), absl::Hours(1));
  // A server without a state directory has no such gauge.
  TestServer stateless;
  ASSERT_NE(stateless.server(), nullptr);
  EXPECT_THAT(stateless.server()->metrics().Render(), ::testing::Not(HasSubstr("uavtrack_checkpoint_age_seconds")));
}

}  // namespace state_dir_test
}  // namespace uavtrack::server
