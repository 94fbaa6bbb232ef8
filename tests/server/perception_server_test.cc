// The server around the service: health, reflection, TLS, limits, idle
// expiry, isolation of concurrent sessions, clients that vanish, and the
// graceful shutdown of the in-process server and of the binary.
#include "server/perception_server.h"

#include <csignal>
#include <functional>
#include <fstream>
#include <thread>

#include "gmock/gmock.h"
#include "google/protobuf/descriptor.pb.h"
#include "gtest/gtest.h"
#include "lib/client/health.h"
#include "lib/client/raw_call.h"
#include "lib/client/service_client.h"
#include "lib/detect/detector.h"
#include "lib/io/recorded_log.h"
#include "lib/sim/scenario_log.h"
#include "lib/track/tracker.h"
#include "lib/wire/scan_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/standard_services.pb.h"  // generated from tests/server/standard_services.proto
#include "tests/server/test_server.h"
#include "tests/testing/child_process.h"
#include "tests/testing/test_certificates.h"

namespace uavtrack::server {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

// The standard services' messages have no C++ headers here: they are
// called through the generic stub with raw bytes (lib/client/raw_call.h).
using client::CallRaw;

client::HealthStatus Health(const std::shared_ptr<grpc::Channel>& channel, const std::string& service,
                            grpc::Status* status) {
  absl::StatusOr<client::HealthStatus> health = client::HealthCheck(channel, service);
  *status = health.ok() ? grpc::Status::OK
                        : grpc::Status(static_cast<grpc::StatusCode>(health.status().code()),
                                       std::string(health.status().message()));
  return health.value_or(client::health::HealthCheckResponse::UNKNOWN);
}

TEST(PerceptionServerTest, HealthAnswersServingForTheServerAndTheService) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  grpc::Status status;
  EXPECT_EQ(Health(server.channel(), "", &status), client::health::HealthCheckResponse::SERVING);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(Health(server.channel(), "uavtrack.v1.PerceptionService", &status),
            client::health::HealthCheckResponse::SERVING);
  EXPECT_TRUE(status.ok());
  Health(server.channel(), "no.such.Service", &status);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST(PerceptionServerTest, ReflectionListsTheServicesAndDescribesTheContract) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  testing::ServerReflectionRequest list;
  list.set_list_services("");
  testing::ServerReflectionRequest describe;
  describe.set_file_containing_symbol("uavtrack.v1.PerceptionService");
  std::vector<std::string> responses;
  const grpc::Status status =
      CallRaw(server.channel(), "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
              {list.SerializeAsString(), describe.SerializeAsString()}, &responses);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(responses.size(), 2u);

  testing::ServerReflectionResponse services;
  ASSERT_TRUE(services.ParseFromString(responses[0]));
  std::vector<std::string> names;
  for (const testing::ServiceResponse& s : services.list_services_response().service()) names.push_back(s.name());
  EXPECT_THAT(names, Contains("uavtrack.v1.PerceptionService"));
  EXPECT_THAT(names, Contains("grpc.health.v1.Health"));

  testing::ServerReflectionResponse file;
  ASSERT_TRUE(file.ParseFromString(responses[1]));
  ASSERT_GE(file.file_descriptor_response().file_descriptor_proto_size(), 1);
  google::protobuf::FileDescriptorProto descriptor;
  ASSERT_TRUE(descriptor.ParseFromString(file.file_descriptor_response().file_descriptor_proto(0)));
  EXPECT_EQ(descriptor.name(), "uavtrack/v1/perception_service.proto");
  ASSERT_EQ(descriptor.service_size(), 1);
  std::vector<std::string> methods;
  for (const auto& m : descriptor.service(0).method()) methods.push_back(m.name());
  EXPECT_THAT(methods, ::testing::IsSupersetOf({"CreateSession", "Process", "PublishScans", "SubscribeTracks",
                                                "GetStats", "CloseSession"}));
}

// --- TLS -------------------------------------------------------------------

class TlsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pki_ = testing_util::MakeTestPki();
    ASSERT_FALSE(pki_.server_key.empty());
    dir_ = ::testing::TempDir() + "/uavtrack_tls_" + std::to_string(getpid());
    ASSERT_EQ(system(("mkdir -p " + dir_).c_str()), 0);
  }

  std::string Write(const std::string& name, const std::string& pem) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << pem;
    return path;
  }

  ServerOptions TlsOptions(bool mutual) {
    ServerOptions options;
    options.tls.certificate_chain = Write("server.pem", pki_.server_cert);
    options.tls.private_key = Write("server.key", pki_.server_key);
    if (mutual) options.tls.client_ca = Write("ca.pem", pki_.ca_cert);
    return options;
  }

  // CreateSession over a channel with these credentials.
  static grpc::Status TryCreate(const std::string& address, const std::shared_ptr<grpc::ChannelCredentials>& creds) {
    auto stub = v1::PerceptionService::NewStub(grpc::CreateChannel(address, creds));
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::CreateSessionRequest request;
    v1::CreateSessionResponse response;
    return stub->CreateSession(&context, request, &response);
  }

  std::shared_ptr<grpc::ChannelCredentials> Tls(const std::string& root, const std::string& cert = "",
                                                const std::string& key = "") {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = root;
    ssl.pem_cert_chain = cert;
    ssl.pem_private_key = key;
    return grpc::SslCredentials(ssl);
  }

  testing_util::TestPki pki_;
  std::string dir_;
};

TEST_F(TlsTest, ATlsServerAnswersClientsThatTrustItsCaOnly) {
  TestServer server(TlsOptions(false));
  ASSERT_NE(server.server(), nullptr);
  const std::string address = server.address();
  EXPECT_TRUE(TryCreate(address, Tls(pki_.ca_cert)).ok());
  EXPECT_EQ(TryCreate(address, Tls(pki_.other_ca_cert)).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(TryCreate(address, grpc::InsecureChannelCredentials()).error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST_F(TlsTest, MutualTlsNeedsAClientCertificateSignedByTheClientCa) {
  TestServer server(TlsOptions(true));
  ASSERT_NE(server.server(), nullptr);
  const std::string address = server.address();
  EXPECT_TRUE(TryCreate(address, Tls(pki_.ca_cert, pki_.client_cert, pki_.client_key)).ok());
  EXPECT_EQ(TryCreate(address, Tls(pki_.ca_cert)).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(TryCreate(address, Tls(pki_.ca_cert, pki_.other_client_cert, pki_.other_client_key)).error_code(),
            grpc::StatusCode::UNAVAILABLE);
}

TEST_F(TlsTest, BadTlsFilesAreRefusedNamingTheFlag) {
  ServerOptions options = TlsOptions(false);
  options.address = "127.0.0.1:0";
  options.tls.private_key = dir_ + "/missing.key";
  absl::StatusOr<std::unique_ptr<PerceptionServer>> server = PerceptionServer::Start(options);
  EXPECT_EQ(server.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(server.status().message(), HasSubstr("tls_key"));
  options = TlsOptions(false);
  options.tls.private_key.clear();
  EXPECT_EQ(PerceptionServer::Start(options).status().code(), absl::StatusCode::kInvalidArgument);
  options = TlsOptions(false);
  options.tls.certificate_chain = Write("not.pem", "hello");
  server = PerceptionServer::Start(options);
  EXPECT_EQ(server.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(server.status().message(), HasSubstr("tls_cert"));
}

// --- Sessions under load and clients that vanish ---------------------------

// The library's frames for the same scans.
std::vector<PerceptionFrame> DirectRun(const std::string& preset, const std::vector<v1::ScanMessage>& scans) {
  auto direct = session::PerceptionSession::Create(*config::DetectorPreset(preset), v1::TrackerConfig());
  EXPECT_TRUE(direct.ok());
  std::vector<PerceptionFrame> frames;
  for (const v1::ScanMessage& scan : scans) {
    auto decoded = wire::DecodeScan(scan);
    auto out = (*direct)->Submit(decoded->scan, decoded->pose);
    EXPECT_TRUE(out.ok()) << out.status();
    for (PerceptionFrame& f : *out) frames.push_back(std::move(f));
  }
  return frames;
}

TEST(PerceptionServerTest, TwentyConcurrentSessionsStayIsolated) {
  constexpr int kSessions = 20;
  constexpr int kScans = 8;
  ServerOptions options;
  options.max_sessions = kSessions;
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  // Each session sees other scans (a window of the scenario of its own)
  // with another sensor id and one of two detector presets.
  const std::vector<sim::SimFrame> frames = SimulatedScans(kScans + kSessions);
  std::vector<std::vector<v1::ScanMessage>> scans(kSessions);
  std::vector<std::string> presets(kSessions);
  std::vector<v1::CreateSessionResponse> sessions(kSessions);
  for (int s = 0; s < kSessions; ++s) {
    presets[s] = s % 2 == 0 ? "A_s" : "C_s";
    sessions[s] = server.Create(presets[s]);
    for (int k = 0; k < kScans; ++k) {
      Scan scan = frames[s + k].scan;
      scan.sensor_id = "observer-" + std::to_string(s);
      scans[s].push_back(wire::EncodeScan(scan, frames[s + k].sensor_pose));
    }
  }
  std::vector<std::vector<v1::TrackFrame>> got(kSessions);
  std::vector<grpc::Status> statuses(kSessions);
  std::vector<std::thread> clients;
  for (int s = 0; s < kSessions; ++s) {
    clients.emplace_back([&, s] { got[s] = ProcessAll(server.stub(), sessions[s], scans[s], &statuses[s]); });
  }
  for (std::thread& t : clients) t.join();
  for (int s = 0; s < kSessions; ++s) {
    SCOPED_TRACE("session " + std::to_string(s));
    EXPECT_TRUE(statuses[s].ok()) << statuses[s].error_message();
    const std::vector<PerceptionFrame> expected = DirectRun(presets[s], scans[s]);
    ASSERT_EQ(got[s].size(), expected.size());
    for (size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(got[s][k].sensor_id(), "observer-" + std::to_string(s));
      ExpectSameFrame(got[s][k], expected[k]);
    }
    EXPECT_EQ(server.Stats(sessions[s]).scans(), kScans);
  }
  // One session's token opens no other session's tracks.
  grpc::ClientContext context;
  TestServer::Authorize(context, sessions[1].access_token());
  v1::SessionRef other;
  other.set_session_id(sessions[0].session_id());
  auto reader = server.stub().SubscribeTracks(&context, other);
  v1::TrackFrame frame;
  EXPECT_FALSE(reader->Read(&frame));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::PERMISSION_DENIED);
}

TEST(PerceptionServerTest, AProducerThatVanishesMidStreamLeavesTheSessionUsable) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  std::vector<v1::ScanMessage> scans;
  for (const sim::SimFrame& f : SimulatedScans(8)) scans.push_back(wire::EncodeScan(f.scan, f.sensor_pose));
  {
    // Three scans, then the client goes without closing its side.
    grpc::ClientContext context;
    TestServer::Authorize(context, session.access_token());
    auto stream = server.stub().Process(&context);
    v1::ProcessRequest request;
    request.mutable_session()->set_session_id(session.session_id());
    ASSERT_TRUE(stream->Write(request));
    for (int k = 0; k < 3; ++k) {
      *request.mutable_scan() = scans[k];
      ASSERT_TRUE(stream->Write(request));
      v1::TrackFrame frame;
      ASSERT_TRUE(stream->Read(&frame));
    }
    context.TryCancel();
    stream->Finish();
  }
  ASSERT_TRUE(server.WaitForLog("Process stream ended"));
  // Another producer carries on where it stopped: the session is the same
  // as one that got all the scans from one client.
  grpc::Status status;
  const std::vector<v1::TrackFrame> rest =
      ProcessAll(server.stub(), session, std::vector<v1::ScanMessage>(scans.begin() + 3, scans.end()), &status);
  EXPECT_TRUE(status.ok()) << status.error_message();
  const std::vector<PerceptionFrame> expected = DirectRun("A_s", scans);
  ASSERT_EQ(rest.size(), 5u);
  for (size_t k = 0; k < rest.size(); ++k) ExpectSameFrame(rest[k], expected[k + 3]);
}

TEST(PerceptionServerTest, SubscribersAndMessageSizeAreLimited) {
  ServerOptions options;
  options.max_subscribers_per_session = 2;
  options.max_message_bytes = 100'000;  // a full 20k-point scan is 240 kB of xyz
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  v1::SessionRef ref;
  ref.set_session_id(session.session_id());
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::TrackFrame>>> readers;
  for (int i = 0; i < 2; ++i) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    TestServer::Authorize(*contexts.back(), session.access_token());
    readers.push_back(server.stub().SubscribeTracks(contexts.back().get(), ref));
  }
  ASSERT_TRUE(server.WaitForLog("(2 open)"));  // both are in
  grpc::ClientContext third_context;
  TestServer::Authorize(third_context, session.access_token());
  auto third = server.stub().SubscribeTracks(&third_context, ref);
  v1::TrackFrame frame;
  EXPECT_FALSE(third->Read(&frame));
  const grpc::Status refused = third->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("max_subscribers_per_session"));

  const std::vector<sim::SimFrame> frames = SimulatedScans(2);
  ASSERT_GT(frames[0].scan.points.size() * 12, 100'000u);
  grpc::Status status;
  ProcessAll(server.stub(), session, {wire::EncodeScan(frames[0].scan, frames[0].sensor_pose)}, &status);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  // A small scan still goes through, and the subscribers get it.
  Scan small = frames[1].scan;
  small.points.resize(1000);
  small.time_offset_ns.clear();
  const std::vector<v1::TrackFrame> out =
      ProcessAll(server.stub(), session, {wire::EncodeScan(small, frames[1].sensor_pose)}, &status);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(out.size(), 1u);
  for (auto& reader : readers) {
    ASSERT_TRUE(reader->Read(&frame));
    EXPECT_EQ(frame.t_ns(), small.t_ns);
  }
  // Leaving frees the places.
  for (auto& context : contexts) context->TryCancel();
  for (auto& reader : readers) reader->Finish();
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream ended", 2));
  EXPECT_EQ(server.Stats(session).subscribers(), 0);
  Subscriber again(server.stub(), session);
  ASSERT_TRUE(again.Read(&frame));  // the latest frame, first
  EXPECT_EQ(frame.t_ns(), small.t_ns);
  again.Leave();
}

TEST(PerceptionServerTest, PointsPerScanAndSensorsPerSessionAreLimited) {
  ServerOptions options;
  options.max_points_per_scan = 1000;
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  const std::vector<sim::SimFrame> frames = SimulatedScans(1);
  grpc::Status status;
  ProcessAll(server.stub(), session, {wire::EncodeScan(frames[0].scan, frames[0].sensor_pose)}, &status);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("max_points_per_scan = 1000"));
  // A session takes 16 sensors; the 17th is one too many.
  std::vector<v1::ScanMessage> scans;
  for (int k = 0; k < 17; ++k) {
    Scan scan = frames[0].scan;
    scan.points.resize(10);
    scan.time_offset_ns.clear();
    scan.sensor_id = "observer-" + std::to_string(k);
    scan.t_ns += k;
    scans.push_back(wire::EncodeScan(scan, frames[0].sensor_pose));
  }
  Publisher publisher(server.stub(), session);
  for (const v1::ScanMessage& scan : scans) publisher.Send(scan);
  status = publisher.Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(status.error_message(), HasSubstr("max_sensors_per_session"));
  EXPECT_THAT(status.error_message(), HasSubstr("16 scans of this stream were accepted"));
}

// A unary call of `stub` naming a session, as a function of the session id
// and the token: its status.
template <typename Response>
std::function<grpc::Status(const std::string&, const std::string&)> UnaryNaming(
    v1::PerceptionService::Stub& stub,
    grpc::Status (v1::PerceptionService::Stub::*method)(grpc::ClientContext*, const v1::SessionRef&, Response*)) {
  return [&stub, method](const std::string& id, const std::string& token) {
    grpc::ClientContext context;
    TestServer::Authorize(context, token);
    v1::SessionRef ref;
    ref.set_session_id(id);
    Response response;
    return (stub.*method)(&context, ref, &response);
  };
}

// Every call that names a session checks that it exists and that the
// token is its own, and producer streams check their messages' kinds.
TEST(PerceptionServerTest, EveryCallNamingASessionChecksItAndItsToken) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse mine = server.Create();
  const v1::CreateSessionResponse other = server.Create();
  v1::PerceptionService::Stub& stub = server.stub();
  // Each call, given a session id and a token: its status.
  const std::vector<std::pair<std::string, std::function<grpc::Status(const std::string&, const std::string&)>>>
      calls = {
          {"GetSession", UnaryNaming(stub, &v1::PerceptionService::Stub::GetSession)},
          {"GetStats", UnaryNaming(stub, &v1::PerceptionService::Stub::GetStats)},
          {"CloseSession", UnaryNaming(stub, &v1::PerceptionService::Stub::CloseSession)},
          {"SubscribeTracks",
           [&](const std::string& id, const std::string& token) {
             v1::CreateSessionResponse named;
             named.set_session_id(id);
             named.set_access_token(token);
             return Subscriber(stub, named).Finish();
           }},
          {"Process",
           [&](const std::string& id, const std::string& token) {
             v1::CreateSessionResponse named;
             named.set_session_id(id);
             named.set_access_token(token);
             grpc::Status status;
             ProcessAll(stub, named, {}, &status);
             return status;
           }},
          {"PublishScans",
           [&](const std::string& id, const std::string& token) {
             v1::CreateSessionResponse named;
             named.set_session_id(id);
             named.set_access_token(token);
             return Publisher(stub, named).Finish();
           }},
      };
  for (const auto& [name, call] : calls) {
    SCOPED_TRACE(name);
    const grpc::Status unknown = call("s999-00000000", mine.access_token());
    EXPECT_EQ(unknown.error_code(), grpc::StatusCode::NOT_FOUND);
    EXPECT_THAT(unknown.error_message(), HasSubstr("no such session"));
    EXPECT_EQ(call(mine.session_id(), other.access_token()).error_code(), grpc::StatusCode::PERMISSION_DENIED);
    EXPECT_EQ(call(mine.session_id(), "").error_code(), grpc::StatusCode::PERMISSION_DENIED);
  }
  // A stream's first message must name the session, and the later ones be
  // scans.
  for (const bool publish : {false, true}) {
    SCOPED_TRACE(publish ? "PublishScans" : "Process");
    v1::ProcessRequest scan_first;
    *scan_first.mutable_scan() = v1::ScanMessage();
    v1::ProcessRequest session_again;
    session_again.mutable_session()->set_session_id(mine.session_id());
    for (const auto& messages : std::vector<std::vector<v1::ProcessRequest>>{{scan_first},
                                                                              {session_again, session_again}}) {
      grpc::ClientContext context;
      TestServer::Authorize(context, mine.access_token());
      grpc::Status status;
      if (publish) {
        v1::PublishScansResponse response;
        auto writer = stub.PublishScans(&context, &response);
        for (const v1::ProcessRequest& m : messages) writer->Write(m);
        writer->WritesDone();
        status = writer->Finish();
      } else {
        auto stream = stub.Process(&context);
        for (const v1::ProcessRequest& m : messages) stream->Write(m);
        stream->WritesDone();
        v1::TrackFrame ignored;
        while (stream->Read(&ignored)) {
        }
        status = stream->Finish();
      }
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
      EXPECT_THAT(status.error_message(), ::testing::AnyOf(HasSubstr("first message must name the session"),
                                                           HasSubstr("every message is a scan")));
    }
  }
  // None of that touched the sessions.
  EXPECT_EQ(server.Stats(mine).scans(), 0);
  EXPECT_EQ(server.Stats(other).scans(), 0);
}

// Scans a multi-sensor session still holds for re-ordering are processed
// and published when it closes or the server shuts down, before its
// subscribers are told.
class HeldScansTest : public ::testing::TestWithParam<bool> {};

TEST_P(HeldScansTest, AreProcessedAndPublishedWhenTheSessionEnds) {
  const bool shutdown = GetParam();
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  v1::CreateSessionRequest create;
  create.mutable_config()->add_expected_sensors("a");
  create.mutable_config()->add_expected_sensors("b");
  v1::CreateSessionResponse session;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(server.stub().CreateSession(&context, create, &session).ok());
  }
  Subscriber subscriber(server.stub(), session);
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened"));
  Scan scan = SimulatedScans(1)[0].scan;
  scan.sensor_id = "a";
  Publisher publisher(server.stub(), session);
  publisher.Send(wire::EncodeScan(scan, SimulatedScans(1)[0].sensor_pose));
  ASSERT_TRUE(publisher.Finish().ok());
  EXPECT_EQ(server.Stats(session).frames(), 0);  // held: b has not sent yet
  std::thread ending([&] {
    if (shutdown) {
      server.server()->Shutdown();
      return;
    }
    grpc::ClientContext context;
    TestServer::Authorize(context, session.access_token());
    v1::SessionRef ref;
    ref.set_session_id(session.session_id());
    v1::CloseSessionResponse closed;
    EXPECT_TRUE(server.stub().CloseSession(&context, ref, &closed).ok());
  });
  v1::TrackFrame frame;
  ASSERT_TRUE(subscriber.Read(&frame));
  EXPECT_EQ(frame.t_ns(), scan.t_ns);
  EXPECT_EQ(frame.sensor_id(), "a");
  const grpc::Status ended = subscriber.Finish();
  EXPECT_EQ(ended.error_code(), shutdown ? grpc::StatusCode::UNAVAILABLE : grpc::StatusCode::CANCELLED);
  EXPECT_THAT(ended.error_message(), HasSubstr(shutdown ? "shutting down" : "session closed"));
  // Only a session's end says so in the trailing metadata.
  EXPECT_EQ(client::SessionEndedReason(ended, subscriber.context), shutdown ? "" : wire::kSessionClosed);
  ending.join();
}

INSTANTIATE_TEST_SUITE_P(CloseOrShutdown, HeldScansTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "ServerShutsDown" : "SessionCloses";
                         });

// The service's frames equal a direct run of the library's detector and
// tracker, without lib/session, over the same recorded log.
TEST(PerceptionServerTest, TracksEqualADirectDetectorAndTrackerRunOverARecordedLog) {
  sim::PresetOptions preset;
  preset.num_scans = 30;
  auto scenario = sim::Scenario::Create(*sim::MakeScenarioPreset("sc4-moderate", preset), 3);
  ASSERT_TRUE(scenario.ok());
  const std::string dir = ::testing::TempDir() + "/uavtrack_server_log_" + std::to_string(getpid());
  ASSERT_TRUE(sim::RecordScenario(*scenario, dir, /*overwrite=*/true, nullptr).ok());
  absl::StatusOr<io::RecordedLog> log = io::RecordedLog::Open(dir);
  ASSERT_TRUE(log.ok()) << log.status();

  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create("C_s");
  auto detector = detect::Detector::Create(*config::ResolveDetectorConfig(*config::DetectorPreset("C_s")));
  auto tracker = track::Tracker::Create(v1::TrackerConfig());
  ASSERT_TRUE(detector.ok() && tracker.ok());

  std::vector<v1::ScanMessage> scans;
  for (size_t i = 0; i < log->size(); ++i) {
    absl::StatusOr<Scan> scan = log->ReadScan(i);
    ASSERT_TRUE(scan.ok());
    scans.push_back(wire::EncodeScan(*scan, log->PoseAt(i)));
  }
  grpc::Status status;
  const std::vector<v1::TrackFrame> got = ProcessAll(server.stub(), session, scans, &status);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(got.size(), log->size());
  int tracked = 0;
  for (size_t i = 0; i < log->size(); ++i) {
    auto decoded = wire::DecodeScan(scans[i]);  // what the server was given
    absl::StatusOr<detect::DetectorOutput> detected = detector->Process(decoded->scan, decoded->pose);
    ASSERT_TRUE(detected.ok());
    PerceptionFrame expected;
    expected.t_ns = decoded->scan.t_ns;
    expected.sensor_id = decoded->scan.sensor_id;
    expected.sensor_pose = decoded->pose;
    expected.detections = detected->detections;
    absl::StatusOr<std::vector<TrackEstimate>> tracks = (*tracker)->Step(expected.t_ns, expected.detections);
    ASSERT_TRUE(tracks.ok());
    expected.tracks = *tracks;
    tracked += static_cast<int>(tracks->size());
    ExpectSameFrame(got[i], expected);
  }
  EXPECT_GT(tracked, 0);  // tracks were compared, not only empty frames
}

// A session with an open stream does not expire, however long it is idle;
// it expires once the stream ends.
TEST(PerceptionServerTest, AnOpenStreamKeepsASessionFromExpiring) {
  ServerOptions options;
  options.idle_timeout = absl::Milliseconds(50);
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse watched = server.Create();
  auto subscriber = std::make_unique<Subscriber>(server.stub(), watched);
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened"));
  // A younger session without streams expires: the watched one was idle
  // longer, and is still there.
  const v1::CreateSessionResponse idle = server.Create();
  ASSERT_TRUE(server.WaitForLog("session " + idle.session_id() + ": expired"));
  EXPECT_EQ(server.Stats(watched).subscribers(), 1);
  subscriber->Leave();
  ASSERT_TRUE(server.WaitForLog("session " + watched.session_id() + ": expired"));
}

TEST(PerceptionServerTest, IdleSessionsExpireAndTheEventLogSaysSo) {
  ServerOptions options;
  options.idle_timeout = absl::Milliseconds(50);
  TestServer server(options);
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  ASSERT_TRUE(server.WaitForLog("expired"));
  grpc::ClientContext context;
  TestServer::Authorize(context, session.access_token());
  v1::SessionRef ref;
  ref.set_session_id(session.session_id());
  v1::SessionStatsMessage stats;
  EXPECT_EQ(server.stub().GetStats(&context, ref, &stats).error_code(), grpc::StatusCode::NOT_FOUND);
  const std::vector<std::string> log = server.Log();
  EXPECT_THAT(log, Contains(HasSubstr("session " + session.session_id() + ": created")));
  EXPECT_THAT(log, Contains(HasSubstr("session " + session.session_id() + ": expired")));
}

TEST(SessionRegistryTest, ExpiresOnlySessionsUnusedForTheTimeoutAndWithoutStreams) {
  SessionRegistry registry(RegistryLimits{}, nullptr);
  auto idle = registry.Create(v1::SessionConfig());
  auto streaming = registry.Create(v1::SessionConfig());
  ASSERT_TRUE(idle.ok() && streaming.ok());
  (*streaming)->StreamOpened();
  const auto now = std::chrono::steady_clock::now();
  EXPECT_TRUE(registry.ExpireIdle(now, std::chrono::minutes(10)).empty());  // not yet
  const std::vector<std::string> expired = registry.ExpireIdle(now + std::chrono::minutes(11), std::chrono::minutes(10));
  EXPECT_EQ(expired, std::vector<std::string>{(*idle)->id()});
  EXPECT_EQ(registry.Find((*idle)->id(), (*idle)->token()).status().code(), absl::StatusCode::kNotFound);
  EXPECT_TRUE(registry.Find((*streaming)->id(), (*streaming)->token()).ok());
  // Its subscribers and producers learn why.
  EXPECT_EQ((*idle)->broadcaster().Subscribe().status().code(), absl::StatusCode::kCancelled);
  EXPECT_THAT((*idle)->ended().message(), HasSubstr("expired"));
  EXPECT_EQ(SessionEndedReason((*idle)->ended()), wire::kSessionExpired);
}

TEST(SessionRegistryTest, RefusesNewSessionsOnceShuttingDown) {
  SessionRegistry registry(RegistryLimits{}, nullptr);
  auto open = registry.Create(v1::SessionConfig());
  ASSERT_TRUE(open.ok());
  registry.BeginShutdown();
  EXPECT_EQ(registry.Create(v1::SessionConfig()).status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ((*open)->broadcaster().Subscribe().status().code(), absl::StatusCode::kUnavailable);
}

// Two observer UAVs feed one session from two clients; a ground station
// reads the merged tracks. Their scans are put into time order across the
// streams, and equal a direct run fed the same scans in that order.
TEST(PerceptionServerTest, TwoSensorsOnTwoStreamsAreMergedInTimeOrder) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  v1::CreateSessionRequest create;
  *create.mutable_config()->mutable_detector() = *config::DetectorPreset("A_s");
  create.mutable_config()->add_expected_sensors("a");
  create.mutable_config()->add_expected_sensors("b");
  v1::CreateSessionResponse session;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(server.stub().CreateSession(&context, create, &session).ok());
  }
  Subscriber subscriber(server.stub(), session);
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened"));

  const std::vector<sim::SimFrame> frames = SimulatedScans(6);
  std::vector<v1::ScanMessage> in_time_order;  // a0 b0 a1 b1 ...
  for (const sim::SimFrame& f : frames) {
    for (const char* sensor : {"a", "b"}) {
      Scan scan = f.scan;
      scan.sensor_id = sensor;
      in_time_order.push_back(wire::EncodeScan(scan, f.sensor_pose));
    }
  }
  session::SessionOptions options;
  options.expected_sensors = {"a", "b"};
  auto direct = session::PerceptionSession::Create(*config::DetectorPreset("A_s"), v1::TrackerConfig(), options);
  ASSERT_TRUE(direct.ok());

  Publisher a(server.stub(), session), b(server.stub(), session);
  v1::TrackFrame frame;
  for (size_t k = 0; k + 1 < in_time_order.size(); k += 2) {
    // Whichever arrives first waits for the other.
    ASSERT_TRUE(b.Send(in_time_order[k + 1]));
    ASSERT_TRUE(a.Send(in_time_order[k]));
    std::vector<PerceptionFrame> expected;
    for (size_t i : {k, k + 1}) {
      auto decoded = wire::DecodeScan(in_time_order[i]);
      auto out = (*direct)->Submit(decoded->scan, decoded->pose);
      ASSERT_TRUE(out.ok());
      expected.insert(expected.end(), out->begin(), out->end());
    }
    ASSERT_EQ(expected.size(), 2u);
    for (const PerceptionFrame& e : expected) {
      ASSERT_TRUE(subscriber.Read(&frame));
      EXPECT_EQ(frame.sensor_id(), e.sensor_id);
      ExpectSameFrame(frame, e);
    }
  }
  // A scan of a sensor the session does not expect (a typo) is refused
  // naming it, and adds no sensor; one of a sensor going back in time is
  // INVALID_ARGUMENT too.
  Scan late = frames.back().scan;
  late.sensor_id = "c";
  late.t_ns -= 1;
  Publisher c(server.stub(), session);
  EXPECT_TRUE(c.Send(wire::EncodeScan(late, frames.back().sensor_pose)));
  const grpc::Status unexpected = c.Finish();
  EXPECT_EQ(unexpected.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(unexpected.error_message(), HasSubstr("sensor_id \"c\""));
  late.sensor_id = "a";
  EXPECT_TRUE(a.Send(wire::EncodeScan(late, frames.back().sensor_pose)));
  const grpc::Status back = a.Finish();
  EXPECT_EQ(back.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(back.error_message(), HasSubstr("not later than the previous scan"));
  EXPECT_TRUE(b.Finish().ok());
  const v1::SessionStatsMessage stats = server.Stats(session);
  EXPECT_EQ(stats.scans(), 12);
  EXPECT_EQ(stats.late_scans(), 0);
  EXPECT_EQ(stats.rejected_scans(), 2);
  EXPECT_EQ(stats.sensors(), 2);
  subscriber.Leave();
}

// A stub whose connection takes little before it stops reading: a small
// HTTP/2 window, not grown by bandwidth probes.
std::unique_ptr<v1::PerceptionService::Stub> SmallWindowStub(TestServer& server) {
  grpc::ChannelArguments small_window;
  small_window.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 1024);
  small_window.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  return v1::PerceptionService::NewStub(
      grpc::CreateCustomChannel(server.address(), grpc::InsecureChannelCredentials(), small_window));
}

// Scan k of a stream of cheap scans: 20 points of `base`, 100 ms apart.
v1::ScanMessage SmallScan(const sim::SimFrame& base, int k) {
  Scan scan = base.scan;
  scan.points.resize(20);
  scan.time_offset_ns.clear();
  scan.t_ns = base.scan.t_ns + int64_t{k} * 100'000'000;
  return wire::EncodeScan(scan, base.sensor_pose);
}

// A subscriber that reads nothing while the producer streams: the producer
// is never held up, and every frame is either delivered or counted in
// dropped_before.
TEST(PerceptionServerTest, ASubscriberThatDoesNotReadNeverHoldsUpTheProducerNorLosesFramesUntold) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  // The subscriber's connection takes little before it stops reading, so
  // its queue at the server must overflow.
  auto slow_stub = SmallWindowStub(server);
  Subscriber subscriber(*slow_stub, session);
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened"));

  // Small scans, many of them: more frames than the queue and the window
  // hold.
  const sim::SimFrame base = SimulatedScans(1)[0];
  constexpr int kScans = 3000;
  Publisher publisher(server.stub(), session);
  for (int k = 0; k < kScans; ++k) ASSERT_TRUE(publisher.Send(SmallScan(base, k)));
  const grpc::Status published = publisher.Finish();
  ASSERT_TRUE(published.ok()) << published.error_message();
  EXPECT_EQ(publisher.response.scans_accepted(), kScans);

  int64_t received = 0, dropped = 0;
  v1::TrackFrame frame;
  while (subscriber.Read(&frame)) {
    ++received;
    dropped += frame.dropped_before();
    if (frame.t_ns() == base.scan.t_ns + int64_t{kScans - 1} * 100'000'000) break;
  }
  EXPECT_EQ(received + dropped, kScans);
  EXPECT_GT(dropped, 0);  // the slow path was taken
  subscriber.Leave();
}

// A Process client that sends and does not read: its frames wait (at the
// server, then in its small window) and its scans stop being read, while
// another session goes on; once it reads, every frame comes, in order.
TEST(PerceptionServerTest, AProcessClientThatStopsReadingHoldsUpOnlyItselfAndLosesNoFrame) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse stalled = server.Create();
  const v1::CreateSessionResponse other = server.Create();
  auto slow_stub = SmallWindowStub(server);
  const sim::SimFrame base = SimulatedScans(1)[0];
  constexpr int kScans = 2000;
  grpc::ClientContext context;
  TestServer::Authorize(context, stalled.access_token());
  auto stream = slow_stub->Process(&context);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(stalled.session_id());
  ASSERT_TRUE(stream->Write(first));
  // The writer is held once the server stops reading: it runs beside the
  // reads below, which release it.
  std::thread writer([&] {
    for (int k = 0; k < kScans; ++k) {
      v1::ProcessRequest request;
      *request.mutable_scan() = SmallScan(base, k);
      if (!stream->Write(request)) return;
    }
    stream->WritesDone();
  });
  // Meanwhile the other session is served as if alone.
  std::vector<v1::ScanMessage> others;
  for (int k = 0; k < 50; ++k) others.push_back(SmallScan(base, k));
  grpc::Status other_status;
  const std::vector<v1::TrackFrame> other_frames = ProcessAll(server.stub(), other, others, &other_status);
  EXPECT_TRUE(other_status.ok()) << other_status.error_message();
  EXPECT_EQ(other_frames.size(), others.size());

  std::vector<int64_t> t_ns;
  v1::TrackFrame frame;
  while (stream->Read(&frame)) t_ns.push_back(frame.t_ns());
  writer.join();
  const grpc::Status status = stream->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(t_ns.size(), static_cast<size_t>(kScans));
  for (int k = 0; k < kScans; ++k) EXPECT_EQ(t_ns[k], base.scan.t_ns + int64_t{k} * 100'000'000) << k;
}

// --- Shutdown --------------------------------------------------------------

TEST(PerceptionServerTest, ShutdownEndsEveryStreamWithAStatus) {
  TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create();
  const std::vector<sim::SimFrame> frames = SimulatedScans(2);
  Subscriber subscriber(server.stub(), session);
  grpc::ClientContext producer_context;
  TestServer::Authorize(producer_context, session.access_token());
  auto producer = server.stub().Process(&producer_context);
  v1::ProcessRequest request;
  request.mutable_session()->set_session_id(session.session_id());
  ASSERT_TRUE(producer->Write(request));
  *request.mutable_scan() = wire::EncodeScan(frames[0].scan, frames[0].sensor_pose);
  ASSERT_TRUE(producer->Write(request));
  v1::TrackFrame frame;
  ASSERT_TRUE(producer->Read(&frame));
  ASSERT_TRUE(subscriber.Read(&frame));

  std::thread shutdown([&] { server.server()->Shutdown(); });
  // The subscriber is told first...
  const grpc::Status ended = subscriber.Finish();
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(ended.error_message(), HasSubstr("shutting down"));
  // No new sessions...
  {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    v1::CreateSessionResponse response;
    EXPECT_FALSE(server.stub().CreateSession(&context, request, &response).ok());
  }
  // ...and a producer's next scan is refused with UNAVAILABLE, which says
  // that every scan before it was processed.
  *request.mutable_scan() = wire::EncodeScan(frames[1].scan, frames[1].sensor_pose);
  producer->Write(request);
  EXPECT_FALSE(producer->Read(&frame));
  const grpc::Status producer_ended = producer->Finish();
  EXPECT_EQ(producer_ended.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(producer_ended.error_message(), HasSubstr("every scan before this message was processed"));
  shutdown.join();
  EXPECT_THAT(server.Log(), Contains(HasSubstr("shut down")));
}

TEST(ServerBinaryTest, SigtermShutsDownGracefullyAndExitsZero) {
  // gRPC waits for clients to drop their connections, up to the grace: a
  // short one keeps the test short.
  testing_util::ChildProcess child({UAVTRACK_SERVER_BIN, "--address=127.0.0.1:0", "--shutdown_grace=1s"});
  ASSERT_TRUE(child.running());
  const std::optional<std::string> line = child.ReadLine();
  ASSERT_TRUE(line.has_value());
  ASSERT_THAT(*line, HasSubstr("listening on port "));
  const std::string address = "127.0.0.1:" + line->substr(line->rfind(' ') + 1);
  auto stub = v1::PerceptionService::NewStub(grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
  v1::CreateSessionRequest create;
  v1::CreateSessionResponse session;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub->CreateSession(&context, create, &session).ok());
  }
  Subscriber subscriber(*stub, session);
  // The subscription is in once it gets a frame.
  const sim::SimFrame scan = SimulatedScans(1)[0];
  grpc::Status processed;
  ProcessAll(*stub, session, {wire::EncodeScan(scan.scan, scan.sensor_pose)}, &processed);
  ASSERT_TRUE(processed.ok()) << processed.error_message();
  v1::TrackFrame frame;
  ASSERT_TRUE(subscriber.Read(&frame));
  EXPECT_EQ(frame.t_ns(), scan.scan.t_ns);
  child.Signal(SIGTERM);
  const grpc::Status ended = subscriber.Finish();
  EXPECT_EQ(ended.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(ended.error_message(), HasSubstr("shutting down"));
  EXPECT_EQ(child.Wait(), 0);
  const std::string log = child.Stderr();
  EXPECT_THAT(log, HasSubstr("SIGTERM: shutting down"));
  EXPECT_THAT(log, HasSubstr("session " + session.session_id() + ": created"));
  EXPECT_THAT(log, HasSubstr("shut down"));
}

}  // namespace
}  // namespace uavtrack::server
