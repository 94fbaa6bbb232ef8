// The service as a client sees it: the real server on an ephemeral loopback
// port, the generated stubs, and the tracks compared with a direct library
// run of the same scans.
#include "server/perception_service_impl.h"

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/client/service_client.h"
#include "lib/config/detector_config.h"
#include "lib/session/perception_session.h"
#include "lib/sim/scenario_presets.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/service_metadata.h"
#include "lib/wire/scan_codec.h"
#include "tests/server/test_server.h"
#include "tests/testing/run_command.h"

namespace uavtrack::server {
namespace {

using ::testing::HasSubstr;

class PerceptionServiceTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_NE(server_.server(), nullptr); }

  static ServerOptions FourSessions() {
    ServerOptions options;
    options.max_sessions = 4;
    return options;
  }

  v1::CreateSessionResponse Create(const std::string& preset = "A_s") { return server_.Create(preset); }
  static void Authorize(grpc::ClientContext& context, const std::string& token) {
    TestServer::Authorize(context, token);
  }

  TestServer server_{FourSessions()};
  v1::PerceptionService::Stub* stub_ = server_.server() != nullptr ? &server_.stub() : nullptr;
};

std::vector<sim::SimFrame> Scans(int n) { return SimulatedScans(n); }

// No logic lives only in the server: its frames equal a direct session run
// of the same scans, bit for bit.
TEST_F(PerceptionServiceTest, ProcessGivesTheLibrarysTracksBitForBit) {
  const v1::CreateSessionResponse created = Create();
  const std::vector<sim::SimFrame> scans = Scans(25);
  auto direct = session::PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(direct.ok());

  grpc::ClientContext context;
  Authorize(context, created.access_token());
  auto stream = stub_->Process(&context);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(created.session_id());
  ASSERT_TRUE(stream->Write(first));
  int confirmed = 0;
  for (const sim::SimFrame& f : scans) {
    v1::ProcessRequest request;
    *request.mutable_scan() = wire::EncodeScan(f.scan, f.sensor_pose);
    ASSERT_TRUE(stream->Write(request));
    v1::TrackFrame frame;
    ASSERT_TRUE(stream->Read(&frame));
    // The direct run gets exactly what the server decoded.
    auto decoded = wire::DecodeScan(request.scan());
    ASSERT_TRUE(decoded.ok());
    auto expected = (*direct)->Submit(decoded->scan, decoded->pose);
    ASSERT_TRUE(expected.ok());
    ASSERT_EQ(expected->size(), 1u);
    EXPECT_EQ(frame.t_ns(), f.scan.t_ns);
    ExpectSameFrame(frame, expected->front());
    for (const TrackEstimate& track : expected->front().tracks) confirmed += track.status == TrackStatus::kConfirmed;
  }
  ASSERT_TRUE(stream->WritesDone());
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_GT(confirmed, 5);  // the comparison compared tracks
}

// NOT_FOUND means "no such session" and nothing else.
TEST_F(PerceptionServiceTest, AnUnknownPresetIsAnInvalidArgumentNamingIt) {
  v1::CreateSessionRequest request;
  request.mutable_config()->mutable_detector()->set_preset("NoSuchPreset");
  v1::CreateSessionResponse response;
  grpc::ClientContext context;
  const grpc::Status status = stub_->CreateSession(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("\"NoSuchPreset\""));
}

TEST_F(PerceptionServiceTest, AReorderWindowPastItsBoundAndADuplicateSensorAreRefused) {
  for (const bool duplicate : {false, true}) {
    v1::CreateSessionRequest request;
    if (duplicate) {
      request.mutable_config()->add_expected_sensors("left");
      request.mutable_config()->add_expected_sensors("left");
    } else {
      request.mutable_config()->set_reorder_window_ns(std::numeric_limits<int64_t>::max());
    }
    v1::CreateSessionResponse response;
    grpc::ClientContext context;
    const grpc::Status status = stub_->CreateSession(&context, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr(duplicate ? "named twice" : "reorder_window_ns"));
  }
}

// A client that half-closes has sent its last scan: what the session held
// for a sensor that never came is processed, and comes back on the stream.
TEST_F(PerceptionServiceTest, AHalfCloseFlushesTheHeldScansOntoThatStream) {
  v1::CreateSessionRequest create;
  create.mutable_config()->mutable_detector()->set_preset("A_s");
  create.mutable_config()->add_expected_sensors("a");
  create.mutable_config()->add_expected_sensors("b");
  v1::CreateSessionResponse session;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->CreateSession(&context, create, &session).ok());
  }
  grpc::ClientContext context;
  Authorize(context, session.access_token());
  auto stream = stub_->Process(&context);
  v1::ProcessRequest request;
  request.mutable_session()->set_session_id(session.session_id());
  ASSERT_TRUE(stream->Write(request));
  const std::vector<sim::SimFrame> scans = Scans(2);
  for (const sim::SimFrame& f : scans) {
    Scan scan = f.scan;
    scan.sensor_id = "a";
    *request.mutable_scan() = wire::EncodeScan(scan, f.sensor_pose);
    ASSERT_TRUE(stream->Write(request));  // held: b has sent nothing
  }
  ASSERT_TRUE(stream->WritesDone());
  v1::TrackFrame frame;
  for (const sim::SimFrame& f : scans) {
    ASSERT_TRUE(stream->Read(&frame));
    EXPECT_EQ(frame.t_ns(), f.scan.t_ns);
    EXPECT_EQ(frame.sensor_id(), "a");
  }
  EXPECT_FALSE(stream->Read(&frame));
  EXPECT_TRUE(stream->Finish().ok());
}

TEST_F(PerceptionServiceTest, WrongTokenUnknownSessionAndBadScansAreRefused) {
  const v1::CreateSessionResponse created = Create();
  auto process = [&](const std::string& id, const std::string& token, const v1::ScanMessage* scan) {
    grpc::ClientContext context;
    if (!token.empty()) Authorize(context, token);
    auto stream = stub_->Process(&context);
    v1::ProcessRequest first;
    first.mutable_session()->set_session_id(id);
    stream->Write(first);
    if (scan != nullptr) {
      v1::ProcessRequest request;
      *request.mutable_scan() = *scan;
      stream->Write(request);
    }
    stream->WritesDone();
    v1::TrackFrame ignored;
    while (stream->Read(&ignored)) {
    }
    return stream->Finish();
  };
  EXPECT_EQ(process(created.session_id(), "not-the-token", nullptr).error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(process(created.session_id(), "", nullptr).error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(process("no-such-session", created.access_token(), nullptr).error_code(), grpc::StatusCode::NOT_FOUND);
  v1::ScanMessage odd = wire::EncodeScan(Scans(1)[0].scan, Scans(1)[0].sensor_pose);
  odd.mutable_xyz()->push_back('\0');
  const grpc::Status bad = process(created.session_id(), created.access_token(), &odd);
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad.error_message(), HasSubstr("multiple of 12"));
  // The session is still usable after the refusals.
  const v1::ScanMessage good = wire::EncodeScan(Scans(1)[0].scan, Scans(1)[0].sensor_pose);
  EXPECT_TRUE(process(created.session_id(), created.access_token(), &good).ok());
}

// Every malformed scan is INVALID_ARGUMENT naming what is wrong, and none
// of them changes the session: the frames after them equal a direct run of
// the good scans alone.
TEST_F(PerceptionServiceTest, RefusedScansNameTheFieldAndLeaveTheSessionAsItWas) {
  const v1::CreateSessionResponse created = Create();
  const std::vector<sim::SimFrame> scans = Scans(6);
  std::vector<v1::ScanMessage> good;
  for (const sim::SimFrame& f : scans) good.push_back(wire::EncodeScan(f.scan, f.sensor_pose));
  struct Bad {
    std::string name;
    v1::ScanMessage scan;
    std::string says;
  };
  std::vector<Bad> bad;
  const v1::ScanMessage& next = good[3];  // each bad one stands in for it
  bad.push_back({"odd xyz", next, "multiple of 12"});
  bad.back().scan.mutable_xyz()->append("abcde");
  bad.push_back({"short intensity", next, "intensity"});
  bad.back().scan.set_intensity("abc");
  bad.push_back({"short time offsets", next, "time_offset_ns"});
  bad.back().scan.set_time_offset_ns(std::string(8, '\0'));
  bad.push_back({"NaN position", next, "pose"});
  bad.back().scan.mutable_pose()->set_x(std::nan(""));
  bad.push_back({"NaN quaternion", next, "pose"});
  bad.back().scan.mutable_pose()->set_qx(std::nan(""));
  bad.push_back({"non-unit quaternion", next, "pose"});
  bad.back().scan.mutable_pose()->set_qw(3.0);
  bad.push_back({"time going back", next, "not later than the previous scan"});
  bad.back().scan.set_t_ns(good[1].t_ns());

  auto direct = session::PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig());
  ASSERT_TRUE(direct.ok());
  const auto send = [&](const v1::ScanMessage& scan, v1::TrackFrame* frame) {
    grpc::ClientContext context;
    Authorize(context, created.access_token());
    auto stream = stub_->Process(&context);
    v1::ProcessRequest request;
    request.mutable_session()->set_session_id(created.session_id());
    stream->Write(request);
    *request.mutable_scan() = scan;
    stream->Write(request);
    stream->WritesDone();
    const bool got = stream->Read(frame);
    const grpc::Status status = stream->Finish();
    EXPECT_EQ(got, status.ok());
    return status;
  };
  v1::TrackFrame frame;
  for (size_t k = 0; k < good.size(); ++k) {
    if (k == 3) {
      for (const Bad& b : bad) {
        SCOPED_TRACE(b.name);
        const grpc::Status status = send(b.scan, &frame);
        EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
        EXPECT_THAT(status.error_message(), HasSubstr(b.says));
      }
    }
    ASSERT_TRUE(send(good[k], &frame).ok());
    auto decoded = wire::DecodeScan(good[k]);
    auto expected = (*direct)->Submit(decoded->scan, decoded->pose);
    ASSERT_TRUE(expected.ok());
    ExpectSameFrame(frame, expected->front());
  }
  grpc::ClientContext context;
  Authorize(context, created.access_token());
  v1::SessionRef ref;
  ref.set_session_id(created.session_id());
  v1::SessionStatsMessage stats;
  ASSERT_TRUE(stub_->GetStats(&context, ref, &stats).ok());
  EXPECT_EQ(stats.scans(), 6);
  EXPECT_EQ(stats.rejected_scans(), static_cast<int64_t>(bad.size()));
}

TEST_F(PerceptionServiceTest, SessionsAreLimitedAndClosed) {
  std::vector<v1::CreateSessionResponse> sessions;
  for (int i = 0; i < 4; ++i) sessions.push_back(Create());
  v1::CreateSessionRequest request;
  v1::CreateSessionResponse response;
  grpc::ClientContext full;
  EXPECT_EQ(stub_->CreateSession(&full, request, &response).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  v1::SessionRef ref;
  ref.set_session_id(sessions[0].session_id());
  v1::CloseSessionResponse closed;
  grpc::ClientContext wrong;
  Authorize(wrong, sessions[1].access_token());  // another session's token
  EXPECT_EQ(stub_->CloseSession(&wrong, ref, &closed).error_code(), grpc::StatusCode::PERMISSION_DENIED);
  grpc::ClientContext right;
  Authorize(right, sessions[0].access_token());
  EXPECT_TRUE(stub_->CloseSession(&right, ref, &closed).ok());
  grpc::ClientContext again;
  EXPECT_TRUE(stub_->CreateSession(&again, request, &response).ok());  // a place came free
}

TEST_F(PerceptionServiceTest, ABadConfigIsInvalidArgumentNamingTheField) {
  v1::CreateSessionRequest request;
  *request.mutable_config()->mutable_detector() = *config::DetectorPreset("A_s");
  request.mutable_config()->mutable_detector()->mutable_clustering()->set_voxel_size(-1);
  v1::CreateSessionResponse response;
  grpc::ClientContext context;
  const grpc::Status status = stub_->CreateSession(&context, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("clustering.voxel_size"));
}

TEST_F(PerceptionServiceTest, GetSessionListSessionsAndGetStatsReportTheSession) {
  const v1::CreateSessionResponse a = Create("A_s");
  const v1::CreateSessionResponse b = Create("B_s");
  // Three scans through a.
  {
    grpc::ClientContext context;
    Authorize(context, a.access_token());
    auto stream = stub_->Process(&context);
    v1::ProcessRequest first;
    first.mutable_session()->set_session_id(a.session_id());
    stream->Write(first);
    for (const sim::SimFrame& f : Scans(3)) {
      v1::ProcessRequest request;
      *request.mutable_scan() = wire::EncodeScan(f.scan, f.sensor_pose);
      stream->Write(request);
    }
    stream->WritesDone();
    v1::TrackFrame frame;
    int frames = 0;
    while (stream->Read(&frame)) ++frames;
    EXPECT_EQ(frames, 3);
    EXPECT_TRUE(stream->Finish().ok());
  }
  v1::SessionRef ref;
  ref.set_session_id(a.session_id());
  v1::SessionStatsMessage stats;
  grpc::ClientContext stats_context;
  Authorize(stats_context, a.access_token());
  ASSERT_TRUE(stub_->GetStats(&stats_context, ref, &stats).ok());
  EXPECT_EQ(stats.scans(), 3);
  EXPECT_EQ(stats.frames(), 3);
  EXPECT_EQ(stats.sensors(), 1);
  EXPECT_GT(stats.points(), 30000);
  EXPECT_GT(stats.processing_us_p50(), 0.0);
  EXPECT_GE(stats.processing_us_p99(), stats.processing_us_p50());

  v1::SessionInfo info;
  grpc::ClientContext info_context;
  Authorize(info_context, a.access_token());
  ASSERT_TRUE(stub_->GetSession(&info_context, ref, &info).ok());
  EXPECT_EQ(info.session_id(), a.session_id());
  EXPECT_EQ(info.config().detector().preset(), "A_s");
  EXPECT_EQ(info.config().detector().clustering().min_pts(), 3);  // resolved from the preset
  EXPECT_EQ(info.stats().scans(), 3);
  // b's token does not open a.
  grpc::ClientContext wrong;
  Authorize(wrong, b.access_token());
  EXPECT_EQ(stub_->GetStats(&wrong, ref, &stats).error_code(), grpc::StatusCode::PERMISSION_DENIED);

  v1::ListSessionsResponse list;
  grpc::ClientContext list_context;
  ASSERT_TRUE(stub_->ListSessions(&list_context, v1::ListSessionsRequest(), &list).ok());
  ASSERT_EQ(list.sessions_size(), 2);
  for (const v1::SessionInfo& s : list.sessions()) {
    EXPECT_TRUE(s.session_id() == a.session_id() || s.session_id() == b.session_id());
    EXPECT_FALSE(s.has_stats());  // ids and configs only
  }
}

// Scans in through Process on one stream, the frames it returned.
std::vector<v1::TrackFrame> ProcessScans(v1::PerceptionService::Stub& stub, const v1::CreateSessionResponse& session,
                                         const std::vector<sim::SimFrame>& scans) {
  grpc::ClientContext context;
  context.AddMetadata(wire::kAuthorizationKey, wire::kBearerPrefix + session.access_token());
  auto stream = stub.Process(&context);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(session.session_id());
  stream->Write(first);
  std::vector<v1::TrackFrame> frames;
  for (const sim::SimFrame& f : scans) {
    v1::ProcessRequest request;
    *request.mutable_scan() = wire::EncodeScan(f.scan, f.sensor_pose);
    stream->Write(request);
    v1::TrackFrame frame;
    if (stream->Read(&frame)) frames.push_back(frame);
  }
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
  return frames;
}

TEST_F(PerceptionServiceTest, SubscribersGetIdenticalFramesAndALateJoinerTheLatestFirst) {
  const v1::CreateSessionResponse created = Create("B_s");
  const std::vector<sim::SimFrame> scans = Scans(7);
  const std::vector<v1::TrackFrame> head = ProcessScans(*stub_, created, {scans[0]});
  ASSERT_EQ(head.size(), 1u);
  v1::SessionRef ref;
  ref.set_session_id(created.session_id());
  grpc::ClientContext c1, c2;
  Authorize(c1, created.access_token());
  Authorize(c2, created.access_token());
  auto s1 = stub_->SubscribeTracks(&c1, ref);
  auto s2 = stub_->SubscribeTracks(&c2, ref);
  // Joining late, each first gets the latest frame: once read, both are
  // surely subscribed.
  v1::TrackFrame f1, f2;
  ASSERT_TRUE(s1->Read(&f1));
  ASSERT_TRUE(s2->Read(&f2));
  EXPECT_EQ(f1.SerializeAsString(), head[0].SerializeAsString());
  EXPECT_EQ(f2.SerializeAsString(), head[0].SerializeAsString());
  const std::vector<v1::TrackFrame> sent =
      ProcessScans(*stub_, created, std::vector<sim::SimFrame>(scans.begin() + 1, scans.end()));
  ASSERT_EQ(sent.size(), 6u);
  for (const v1::TrackFrame& expected : sent) {
    ASSERT_TRUE(s1->Read(&f1));
    ASSERT_TRUE(s2->Read(&f2));
    EXPECT_EQ(f1.SerializeAsString(), expected.SerializeAsString());  // identical, nothing dropped
    EXPECT_EQ(f2.SerializeAsString(), expected.SerializeAsString());
  }
  // One subscriber leaves; the session goes on serving the other.
  c1.TryCancel();
  while (s1->Read(&f1)) {
  }
  s1->Finish();
  EXPECT_EQ(ProcessScans(*stub_, created, {Scans(8)[7]}).size(), 1u);
  ASSERT_TRUE(s2->Read(&f2));
  EXPECT_EQ(f2.t_ns(), Scans(8)[7].scan.t_ns);
  // Closing the session ends the remaining stream with a status.
  v1::CloseSessionResponse closed;
  grpc::ClientContext close_context;
  Authorize(close_context, created.access_token());
  ASSERT_TRUE(stub_->CloseSession(&close_context, ref, &closed).ok());
  while (s2->Read(&f2)) {
  }
  const grpc::Status end = s2->Finish();
  EXPECT_EQ(end.error_code(), grpc::StatusCode::CANCELLED);
  EXPECT_THAT(end.error_message(), HasSubstr("session closed"));
  // Machine-readably, so that no client parses the message.
  EXPECT_EQ(client::SessionEndedReason(end, c2), wire::kSessionClosed);
}

TEST_F(PerceptionServiceTest, PublishScansFeedsTheSubscribers) {
  const v1::CreateSessionResponse created = Create("B_s");
  const std::vector<sim::SimFrame> scans = Scans(4);
  ProcessScans(*stub_, created, {scans[0]});
  v1::SessionRef ref;
  ref.set_session_id(created.session_id());
  grpc::ClientContext sub_context;
  Authorize(sub_context, created.access_token());
  auto subscriber = stub_->SubscribeTracks(&sub_context, ref);
  v1::TrackFrame frame;
  ASSERT_TRUE(subscriber->Read(&frame));  // the latest: subscribed
  grpc::ClientContext pub_context;
  Authorize(pub_context, created.access_token());
  v1::PublishScansResponse response;
  auto publisher = stub_->PublishScans(&pub_context, &response);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(created.session_id());
  ASSERT_TRUE(publisher->Write(first));
  for (size_t k = 1; k < scans.size(); ++k) {
    v1::ProcessRequest request;
    *request.mutable_scan() = wire::EncodeScan(scans[k].scan, scans[k].sensor_pose);
    ASSERT_TRUE(publisher->Write(request));
  }
  publisher->WritesDone();
  ASSERT_TRUE(publisher->Finish().ok());
  EXPECT_EQ(response.scans_accepted(), 3);
  for (size_t k = 1; k < scans.size(); ++k) {
    ASSERT_TRUE(subscriber->Read(&frame));
    EXPECT_EQ(frame.t_ns(), scans[k].scan.t_ns);
    EXPECT_EQ(frame.dropped_before(), 0);
  }
  sub_context.TryCancel();
  while (subscriber->Read(&frame)) {
  }
  subscriber->Finish();
}

TEST(FrameBroadcasterTest, ASlowSubscriberLosesItsOldestFramesAndIsToldHowMany) {
  FrameBroadcaster broadcaster(3, 2);
  auto slow = *broadcaster.Subscribe();
  for (int t = 1; t <= 5; ++t) {
    v1::TrackFrame frame;
    frame.set_t_ns(t);
    broadcaster.Publish(frame);
  }
  const auto deadline = std::chrono::steady_clock::now();  // no waiting: the frames are there
  auto first = slow->Next(deadline);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->t_ns(), 3);  // 1 and 2 were dropped
  EXPECT_EQ(first->dropped_before(), 2);
  EXPECT_EQ(slow->Next(deadline)->dropped_before(), 0);
  EXPECT_EQ(broadcaster.frames_dropped(), 2);
  // A late joiner starts with the latest frame.
  auto late = *broadcaster.Subscribe();
  EXPECT_EQ(late->Next(deadline)->t_ns(), 5);
  EXPECT_FALSE(late->Next(deadline).has_value());
  EXPECT_EQ(broadcaster.subscribers(), 2u);
  // A third is one too many.
  EXPECT_EQ(broadcaster.Subscribe().status().code(), absl::StatusCode::kResourceExhausted);
  broadcaster.CloseAll(absl::CancelledError("session closed"));
  EXPECT_TRUE(late->closed());
  EXPECT_EQ(late->status(), absl::CancelledError("session closed"));
  EXPECT_EQ(broadcaster.subscribers(), 0u);
  // Nobody subscribes to a closed session.
  EXPECT_EQ(broadcaster.Subscribe().status(), absl::CancelledError("session closed"));
}

TEST(FrameBroadcasterTest, TellsASubscriberWhenAFrameIsReadyAndWhenItCloses) {
  FrameBroadcaster broadcaster(4, 2);
  std::shared_ptr<Subscription> subscription;
  std::vector<int64_t> taken;
  int told_closed = 0;
  // The callback takes its frames at once: it runs without the
  // broadcaster's or the subscription's lock (else Next would deadlock).
  subscription = *broadcaster.Subscribe([&] {
    while (std::optional<v1::TrackFrame> frame = subscription->Next(std::chrono::steady_clock::now())) {
      taken.push_back(frame->t_ns());
    }
    told_closed += subscription->closed();
  });
  for (int t = 1; t <= 3; ++t) {
    v1::TrackFrame frame;
    frame.set_t_ns(t);
    broadcaster.Publish(frame);  // under the session's mutex: nobody is told yet
    EXPECT_EQ(taken.size(), static_cast<size_t>(t - 1));
    broadcaster.TellSubscribers();
    EXPECT_EQ(taken.size(), static_cast<size_t>(t));
  }
  broadcaster.TellSubscribers();  // nothing new: not told again
  EXPECT_EQ(taken.size(), 3u);
  EXPECT_EQ(taken, (std::vector<int64_t>{1, 2, 3}));
  EXPECT_EQ(told_closed, 0);
  broadcaster.CloseAll(absl::CancelledError("session closed"));
  EXPECT_EQ(told_closed, 1);
}

TEST(LatencyWindowTest, NearestRankQuantilesOfTheLatestSamples) {
  LatencyWindow window;
  EXPECT_EQ(window.Quantile(0.5), 0.0);
  for (int i = 1; i <= 100; ++i) window.Add(i);
  EXPECT_EQ(window.Quantile(0.5), 50.0);
  EXPECT_EQ(window.Quantile(0.99), 99.0);
  EXPECT_EQ(window.Quantile(1.0), 100.0);
  EXPECT_EQ(window.Quantile(0.0), 1.0);
  // Past 1024 samples, the oldest go: 2000 large ones replace all of them.
  for (int i = 0; i < 2000; ++i) window.Add(1000.0);
  EXPECT_EQ(window.Quantile(0.0), 1000.0);
}

TEST(ServerBinaryTest, HelpAndBadFlags) {
  const auto help = testing_util::RunCommand(std::string(UAVTRACK_SERVER_BIN) + " --help 2>&1");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.output, HasSubstr("--address"));
  EXPECT_THAT(help.output, HasSubstr("--max_sessions"));
  const auto bad = testing_util::RunCommand(std::string(UAVTRACK_SERVER_BIN) + " --max_sessions 0 2>&1");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("error: max_sessions must be >= 1"));
  for (const char* flag : {"--max_subscribers_per_session", "--max_points_per_scan", "--max_message_bytes",
                           "--idle_timeout", "--shutdown_grace", "--tls_cert", "--tls_key", "--tls_client_ca",
                           "--flagfile", "--worker_threads", "--state_dir", "--metrics_address"}) {
    EXPECT_THAT(help.output, HasSubstr(flag));
  }
  const auto no_workers = testing_util::RunCommand(std::string(UAVTRACK_SERVER_BIN) + " --worker_threads=-1 2>&1");
  EXPECT_EQ(no_workers.exit_code, 1);
  EXPECT_THAT(no_workers.output, HasSubstr("error: worker_threads must be >= 0"));
  // Flags from a file: the same checks.
  const std::string flagfile = ::testing::TempDir() + "/uavtrack_server_test.flags";
  ASSERT_EQ(testing_util::RunCommand("printf -- '--idle_timeout=0s\\n' > " + flagfile).exit_code, 0);
  const auto from_file =
      testing_util::RunCommand(std::string(UAVTRACK_SERVER_BIN) + " --flagfile=" + flagfile + " 2>&1");
  EXPECT_EQ(from_file.exit_code, 1);
  EXPECT_THAT(from_file.output, HasSubstr("idle_timeout must be positive"));
  const auto half_tls =
      testing_util::RunCommand(std::string(UAVTRACK_SERVER_BIN) + " --tls_cert=/nonexistent.pem 2>&1");
  EXPECT_EQ(half_tls.exit_code, 1);
  EXPECT_THAT(half_tls.output, HasSubstr("tls_cert and tls_key go together"));
}

}  // namespace
}  // namespace uavtrack::server
