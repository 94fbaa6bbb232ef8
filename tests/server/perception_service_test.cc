// The service as a client sees it: the real server on an ephemeral loopback
// port, the generated stubs, and the tracks compared with a direct library
// run of the same scans.
#include "server/perception_service_impl.h"

#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/detect/detector_config.h"
#include "lib/session/perception_session.h"
#include "lib/sim/scenario_presets.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"
#include "tests/testing/run_command.h"

namespace uavtrack::server {
namespace {

using ::testing::HasSubstr;

class PerceptionServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    grpc::ServerBuilder builder;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterService(&service_);
    server_ = builder.BuildAndStart();
    ASSERT_TRUE(server_ != nullptr);
    ASSERT_GT(port_, 0);
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(port_), grpc::InsecureChannelCredentials());
    stub_ = v1::PerceptionService::NewStub(channel_);
  }
  void TearDown() override { server_->Shutdown(); }

  v1::CreateSessionResponse Create(const std::string& preset = "A_s") {
    v1::CreateSessionRequest request;
    *request.mutable_config()->mutable_detector() = *detect::DetectorPreset(preset);
    v1::CreateSessionResponse response;
    grpc::ClientContext context;
    const grpc::Status status = stub_->CreateSession(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

  static void Authorize(grpc::ClientContext& context, const std::string& token) {
    context.AddMetadata(kAuthorizationKey, "Bearer " + token);
  }

  PerceptionServiceImpl service_{4};
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
};

std::vector<sim::SimFrame> Scans(int n) {
  sim::PresetOptions preset;
  preset.num_scans = n;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc2-crossings", preset), 2);
  std::vector<sim::SimFrame> frames;
  for (int k = 0; k < n; ++k) frames.push_back(*scenario->Next());
  return frames;
}

// No logic lives only in the server: its frames equal a direct session run
// of the same scans, bit for bit.
TEST_F(PerceptionServiceTest, ProcessGivesTheLibrarysTracksBitForBit) {
  const v1::CreateSessionResponse created = Create();
  const std::vector<sim::SimFrame> scans = Scans(25);
  auto direct = session::PerceptionSession::Create(*detect::DetectorPreset("A_s"), track::TrackerConfig());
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
    EXPECT_EQ(frame.detections_size(), static_cast<int>(expected->front().detections.size()));
    const std::vector<TrackEstimate> got = wire::DecodeTracks(frame);
    ASSERT_EQ(got.size(), expected->front().tracks.size());
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].track_id, expected->front().tracks[i].track_id);
      EXPECT_EQ(got[i].status, expected->front().tracks[i].status);
      EXPECT_EQ(got[i].position, expected->front().tracks[i].position);
      EXPECT_EQ(got[i].covariance, expected->front().tracks[i].covariance);
      confirmed += got[i].status == TrackStatus::kConfirmed;
    }
  }
  ASSERT_TRUE(stream->WritesDone());
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_GT(confirmed, 5);  // the comparison compared tracks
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
  *request.mutable_config()->mutable_detector() = *detect::DetectorPreset("A_s");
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
  EXPECT_THAT(bad.output, HasSubstr("error: --max_sessions"));
}

}  // namespace
}  // namespace uavtrack::server
