// The real perception server on an ephemeral loopback port with its
// generated stub, its event log captured, and the scans and comparisons the
// service's contract tests share.
#ifndef UAVTRACK_TESTS_SERVER_TEST_SERVER_H_
#define UAVTRACK_TESTS_SERVER_TEST_SERVER_H_

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/base/thread_annotations.h"
#include "absl/strings/match.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "gtest/gtest.h"
#include "lib/config/detector_config.h"
#include "lib/session/perception_session.h"
#include "lib/sim/scenario_presets.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/perception_server.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::server {

class TestServer {
 public:
  // Starts on 127.0.0.1:0 with `options` otherwise; check server() != nullptr.
  explicit TestServer(ServerOptions options = {}) {
    options.address = "127.0.0.1:0";
    options.log = [this](absl::string_view line) {
      absl::MutexLock lock(&log_mutex_);  // releasing it wakes WaitForLog
      log_.emplace_back(line);
    };
    absl::StatusOr<std::unique_ptr<PerceptionServer>> server = PerceptionServer::Start(options);
    EXPECT_TRUE(server.ok()) << server.status();
    if (!server.ok()) return;
    server_ = *std::move(server);
    channel_ = grpc::CreateChannel(address(), grpc::InsecureChannelCredentials());
    stub_ = v1::PerceptionService::NewStub(channel_);
  }

  PerceptionServer* server() { return server_.get(); }
  std::string address() const { return "127.0.0.1:" + std::to_string(server_->port()); }
  v1::PerceptionService::Stub& stub() { return *stub_; }
  const std::shared_ptr<grpc::Channel>& channel() { return channel_; }

  v1::CreateSessionResponse Create(const std::string& preset = "A_s") {
    v1::CreateSessionRequest request;
    *request.mutable_config()->mutable_detector() = *config::DetectorPreset(preset);
    v1::CreateSessionResponse response;
    grpc::ClientContext context;
    const grpc::Status status = stub_->CreateSession(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

  static void Authorize(grpc::ClientContext& context, const std::string& token) {
    context.AddMetadata(wire::kAuthorizationKey, wire::kBearerPrefix + token);
  }

  // GetStats of the session (empty when it fails, which is a failure).
  v1::SessionStatsMessage Stats(const v1::CreateSessionResponse& session) {
    grpc::ClientContext context;
    Authorize(context, session.access_token());
    v1::SessionRef ref;
    ref.set_session_id(session.session_id());
    v1::SessionStatsMessage stats;
    const grpc::Status status = stub_->GetStats(&context, ref, &stats);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return stats;
  }

  std::vector<std::string> Log() ABSL_LOCKS_EXCLUDED(log_mutex_) {
    absl::MutexLock lock(&log_mutex_);
    return log_;
  }
  // Waits until `count` log lines contain `text`; false if they did not
  // within `timeout` (a bound against hangs, not a timing assertion).
  bool WaitForLog(const std::string& text, int count = 1, std::chrono::seconds timeout = std::chrono::seconds(30))
      ABSL_LOCKS_EXCLUDED(log_mutex_) {
    const auto logged = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(log_mutex_) {
      int seen = 0;
      for (const std::string& line : log_) seen += absl::StrContains(line, text);
      return seen >= count;
    };
    absl::MutexLock lock(&log_mutex_);
    return log_mutex_.AwaitWithTimeout(absl::Condition(&logged), absl::FromChrono(timeout));
  }

 private:
  absl::Mutex log_mutex_;
  std::vector<std::string> log_ ABSL_GUARDED_BY(log_mutex_);
  std::unique_ptr<PerceptionServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
};

// A PublishScans stream of a session, its first message sent.
struct Publisher {
  Publisher(v1::PerceptionService::Stub& stub, const v1::CreateSessionResponse& session) {
    TestServer::Authorize(context, session.access_token());
    writer = stub.PublishScans(&context, &response);
    v1::ProcessRequest first;
    first.mutable_session()->set_session_id(session.session_id());
    EXPECT_TRUE(writer->Write(first));
  }
  bool Send(const v1::ScanMessage& scan) {
    v1::ProcessRequest request;
    *request.mutable_scan() = scan;
    return writer->Write(request);
  }
  grpc::Status Finish() {
    writer->WritesDone();
    return writer->Finish();
  }

  grpc::ClientContext context;
  v1::PublishScansResponse response;
  std::unique_ptr<grpc::ClientWriter<v1::ProcessRequest>> writer;
};

// A SubscribeTracks stream of a session.
struct Subscriber {
  Subscriber(v1::PerceptionService::Stub& stub, const v1::CreateSessionResponse& session) {
    TestServer::Authorize(context, session.access_token());
    v1::SessionRef ref;
    ref.set_session_id(session.session_id());
    reader = stub.SubscribeTracks(&context, ref);
  }
  bool Read(v1::TrackFrame* frame) { return reader->Read(frame); }
  // Reads to the end of the stream; its status.
  grpc::Status Finish() {
    v1::TrackFrame ignored;
    while (reader->Read(&ignored)) {
    }
    return reader->Finish();
  }
  // The client goes away.
  void Leave() {
    context.TryCancel();
    Finish();
  }

  grpc::ClientContext context;
  std::unique_ptr<grpc::ClientReader<v1::TrackFrame>> reader;
};

// The first n scans of a simulated scenario (two UAVs crossing by default).
inline std::vector<sim::SimFrame> SimulatedScans(int n, const std::string& scenario = "sc2-crossings",
                                                 uint64_t seed = 2) {
  sim::PresetOptions preset;
  preset.num_scans = n;
  auto made = sim::Scenario::Create(*sim::MakeScenarioPreset(scenario, preset), seed);
  std::vector<sim::SimFrame> frames;
  for (int k = 0; k < n; ++k) frames.push_back(*made->Next());
  return frames;
}

// A frame off the wire equals the library's own, bit for bit: every
// field of every detection and track.
inline void ExpectSameFrame(const v1::TrackFrame& got, const PerceptionFrame& expected) {
  EXPECT_EQ(got.t_ns(), expected.t_ns);
  EXPECT_EQ(got.sensor_id(), expected.sensor_id);
  EXPECT_EQ(Eigen::Vector3d(got.sensor_pose().x(), got.sensor_pose().y(), got.sensor_pose().z()),
            expected.sensor_pose.position);
  EXPECT_EQ(got.sensor_pose().qw(), expected.sensor_pose.orientation.w());
  ASSERT_EQ(got.detections_size(), static_cast<int>(expected.detections.size()));
  for (int i = 0; i < got.detections_size(); ++i) {
    const v1::DetectionMessage& d = got.detections(i);
    const Detection& e = expected.detections[i];
    EXPECT_EQ(d.t_ns(), e.t_ns);
    EXPECT_EQ(d.sensor_id(), e.sensor_id);
    EXPECT_EQ(Eigen::Vector3d(d.position().x(), d.position().y(), d.position().z()), e.position_global);
    EXPECT_EQ(d.point_count(), e.point_count);
    EXPECT_EQ(d.range(), e.range);
  }
  const std::vector<TrackEstimate> tracks = wire::DecodeTracks(got);
  ASSERT_EQ(tracks.size(), expected.tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    EXPECT_EQ(tracks[i].track_id, expected.tracks[i].track_id);
    EXPECT_EQ(tracks[i].status, expected.tracks[i].status);
    EXPECT_EQ(tracks[i].position, expected.tracks[i].position);
    EXPECT_EQ(tracks[i].velocity, expected.tracks[i].velocity);
    EXPECT_EQ(tracks[i].covariance, expected.tracks[i].covariance);
  }
}

// Streams `scans` through one Process stream of the session, a frame read
// after each scan; its frames, and the stream's status in `*status`.
inline std::vector<v1::TrackFrame> ProcessAll(v1::PerceptionService::Stub& stub,
                                              const v1::CreateSessionResponse& session,
                                              const std::vector<v1::ScanMessage>& scans, grpc::Status* status) {
  grpc::ClientContext context;
  TestServer::Authorize(context, session.access_token());
  auto stream = stub.Process(&context);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(session.session_id());
  stream->Write(first);
  std::vector<v1::TrackFrame> frames;
  for (const v1::ScanMessage& scan : scans) {
    v1::ProcessRequest request;
    *request.mutable_scan() = scan;
    if (!stream->Write(request)) break;
    v1::TrackFrame frame;
    if (!stream->Read(&frame)) break;
    frames.push_back(std::move(frame));
  }
  stream->WritesDone();
  v1::TrackFrame extra;
  while (stream->Read(&extra)) frames.push_back(extra);
  *status = stream->Finish();
  return frames;
}

}  // namespace uavtrack::server

#endif  // UAVTRACK_TESTS_SERVER_TEST_SERVER_H_
