// Fuzzes the service end to end: one Process stream of a real in-process
// PerceptionServer (loopback, ephemeral port, started once) fed a sequence
// of messages made from the input. Each input gets its own session, closed
// afterwards, so the session limit is never what answers. The first byte
// picks the session's config and how the rest is read:
//   raw      length-prefixed chunks parsed as ProcessRequest or ScanMessage:
//            whatever protobuf accepts, in any order (the first message may
//            be the input's own, not the session's name);
//   scans    mostly-valid scans built from the bytes: blobs of returns a
//            detector can cluster, clutter of raw float bits, several
//            sensors, steps back in time, odd poses; so that the reorder
//            buffer, detectors and tracker are reached, not only the checks.
// Any status is fine. A crash, a sanitizer report, a stream that does not
// end within its deadline, or a server that stops answering GetStats and
// CloseSession for the session afterwards is a bug (__builtin_trap()).
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "fuzz/fuzz_input.h"
#include "lib/wire/service_metadata.h"
#include "server/perception_server.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::fuzz {
namespace {

// A stream that has not ended by then is hung: a few scans of at most
// kMaxPoints points take milliseconds.
constexpr auto kStreamDeadline = std::chrono::seconds(20);
constexpr int kMaxPoints = 2000;
constexpr size_t kMaxMessages = 32;

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "process_stream_fuzzer: %s\n", what.c_str());
  __builtin_trap();
}

struct Service {
  std::unique_ptr<server::PerceptionServer> server;
  std::unique_ptr<v1::PerceptionService::Stub> stub;
};

// Started on the first input and kept for the process's life: starting a
// server per input would measure gRPC's start-up, not our code. Shut down at
// exit so that no RPC thread runs while statics are destroyed.
Service& TheService() {
  static Service* service = [] {
    server::ServerOptions options;
    options.address = "127.0.0.1:0";
    options.max_sessions = 4;
    options.max_subscribers_per_session = 2;
    options.max_points_per_scan = kMaxPoints;
    options.max_message_bytes = 1 << 20;
    // Sessions end when the input ends, never under the fuzzer's feet.
    options.idle_timeout = absl::InfiniteDuration();
    options.shutdown_grace = absl::Seconds(1);
    options.log = [](absl::string_view) {};
    absl::StatusOr<std::unique_ptr<server::PerceptionServer>> started = server::PerceptionServer::Start(options);
    if (!started.ok()) Fail(absl::StrCat("cannot start the server: ", started.status().ToString()));
    auto* s = new Service;
    s->server = *std::move(started);
    s->stub = v1::PerceptionService::NewStub(grpc::CreateChannel(
        absl::StrCat("127.0.0.1:", s->server->port()), grpc::InsecureChannelCredentials()));
    std::atexit([] { service->server->Shutdown(); });
    return s;
  }();
  return *service;
}

void Authorize(grpc::ClientContext& context, const std::string& token) {
  context.AddMetadata(wire::kAuthorizationKey, absl::StrCat(wire::kBearerPrefix, token));
}

// A config a session is likely to accept, from the mode byte: a preset, the
// association, expected sensors and the re-order window; optionally merged
// with a chunk of the input parsed as a SessionConfig.
v1::SessionConfig ConfigFor(uint8_t mode, FuzzInput& in) {
  static const char* const kPresets[] = {"", "MR", "S1", "B"};
  v1::SessionConfig config;
  const char* preset = kPresets[(mode >> 2) & 3];
  if (*preset != '\0') config.mutable_detector()->set_preset(preset);
  config.mutable_tracker()->set_association((mode & 0x10) ? v1::ASSOCIATION_HUNGARIAN : v1::ASSOCIATION_JPDA);
  switch ((mode >> 5) & 3) {
    case 1:
      config.add_expected_sensors("a");
      config.add_expected_sensors("b");
      break;
    case 2:
      config.set_reorder_window_ns(0);
      break;
    case 3:
      config.add_expected_sensors("a");
      config.set_reorder_window_ns(50'000'000);
      break;
    default:
      break;
  }
  if (mode & 0x02) {
    v1::SessionConfig extra;
    if (extra.ParseFromString(in.Bytes(in.U8()))) config.MergeFrom(extra);
  }
  return config;
}

std::vector<v1::ProcessRequest> RawRequests(FuzzInput& in) {
  std::vector<v1::ProcessRequest> out;
  while (in.remaining() > 0 && out.size() < kMaxMessages) {
    const uint16_t header = in.U16();
    const std::string chunk = in.Bytes(header & 0x7ff);
    v1::ProcessRequest request;
    // A failed parse sends the empty request: a message with no payload.
    if (header & 0x8000) {
      if (!request.mutable_scan()->ParseFromString(chunk)) request.clear_payload();
    } else if (!request.ParseFromString(chunk)) {
      request.Clear();
    }
    out.push_back(std::move(request));
  }
  return out;
}

void AppendF32(std::string& bytes, float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>(bits >> (8 * i) & 0xff));
}

// The observer's pose: level at 10 m, yawed, upside down (the paper's
// mounting), or raw double bits (mostly refused).
void ScanPose(FuzzInput& in, uint8_t how, v1::Pose* pose) {
  pose->set_z(10.0);
  switch (how & 3) {
    case 0:
      pose->set_qw(1.0);
      break;
    case 1: {
      const double half_yaw = in.U8() * (M_PI / 256.0);
      pose->set_qw(std::cos(half_yaw));
      pose->set_qz(std::sin(half_yaw));
      break;
    }
    case 2:
      pose->set_qx(1.0);
      break;
    default:
      pose->set_x(in.F64());
      pose->set_y(in.F64());
      pose->set_z(in.F64());
      pose->set_qw(in.F64());
      pose->set_qx(in.F64());
      pose->set_qy(in.F64());
      pose->set_qz(in.F64());
      break;
  }
}

v1::ScanMessage BuiltScan(FuzzInput& in, int64_t& t_ns) {
  static const char* const kSensors[] = {"", "a", "b", "a"};
  v1::ScanMessage scan;
  const uint8_t control = in.U8();
  scan.set_sensor_id(kSensors[control & 3]);
  // Mostly 100 ms steps; zero and backward steps are late or refused.
  const int8_t step = static_cast<int8_t>(in.U8());
  t_ns += (control & 0x04) ? int64_t{step} * 10'000'000 : 100'000'000;
  scan.set_t_ns(t_ns);
  ScanPose(in, control >> 3, scan.mutable_pose());

  std::string xyz;
  const int blobs = in.U8() % 4;
  for (int b = 0; b < blobs; ++b) {
    // A target within +-25 m of the observer, 1-6 returns within 0.6 m.
    const float cx = static_cast<int8_t>(in.U8()) * 0.2f;
    const float cy = static_cast<int8_t>(in.U8()) * 0.2f;
    const float cz = static_cast<int8_t>(in.U8()) * 0.05f;
    const int points = 1 + in.U8() % 6;
    for (int p = 0; p < points; ++p) {
      AppendF32(xyz, cx + static_cast<int8_t>(in.U8()) * 0.005f);
      AppendF32(xyz, cy + static_cast<int8_t>(in.U8()) * 0.005f);
      AppendF32(xyz, cz + static_cast<int8_t>(in.U8()) * 0.005f);
    }
  }
  // Clutter: raw bits, NaN, infinities and 1e38 included.
  const int clutter = in.U8() % 16;
  for (int p = 0; p < 3 * clutter; ++p) AppendF32(xyz, in.F32());
  const size_t n = xyz.size() / 12;
  scan.set_xyz(std::move(xyz));
  if (control & 0x20) {
    std::string intensity;
    for (size_t i = 0; i < n; ++i) AppendF32(intensity, in.U8());
    scan.set_intensity(std::move(intensity));
  }
  if (control & 0x40) scan.set_time_offset_ns(in.Bytes(4 * n));
  return scan;
}

std::vector<v1::ProcessRequest> BuiltRequests(FuzzInput& in) {
  std::vector<v1::ProcessRequest> out;
  int64_t t_ns = 1'000'000'000;
  while (in.remaining() > 0 && out.size() < kMaxMessages) {
    v1::ProcessRequest request;
    *request.mutable_scan() = BuiltScan(in, t_ns);
    out.push_back(std::move(request));
  }
  return out;
}

// Sends the requests on one Process stream, reading frames as they come (a
// reader that waited for the end could stall the server's writes).
grpc::Status RunStream(Service& service, const std::string& token, const std::vector<v1::ProcessRequest>& requests) {
  grpc::ClientContext context;
  Authorize(context, token);
  context.set_deadline(std::chrono::system_clock::now() + kStreamDeadline);
  std::unique_ptr<grpc::ClientReaderWriter<v1::ProcessRequest, v1::TrackFrame>> stream =
      service.stub->Process(&context);
  std::thread reader([&stream] {
    v1::TrackFrame frame;
    while (stream->Read(&frame)) {
    }
  });
  for (const v1::ProcessRequest& request : requests) {
    if (!stream->Write(request)) break;  // the server ended the stream
  }
  stream->WritesDone();
  reader.join();
  return stream->Finish();
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fuzz = uavtrack::fuzz;
  namespace v1 = uavtrack::v1;
  using uavtrack::fuzz::Fail;
  fuzz::Service& service = fuzz::TheService();
  fuzz::FuzzInput in(data, size);
  const uint8_t mode = in.U8();

  v1::CreateSessionRequest create;
  *create.mutable_config() = fuzz::ConfigFor(mode, in);
  v1::CreateSessionResponse session;
  {
    grpc::ClientContext context;
    if (!service.stub->CreateSession(&context, create, &session).ok()) {
      // The input's config was refused (that is fine): use the defaults.
      grpc::ClientContext retry;
      const grpc::Status status = service.stub->CreateSession(&retry, v1::CreateSessionRequest(), &session);
      if (!status.ok()) Fail(absl::StrCat("CreateSession with defaults: ", status.error_message()));
    }
  }

  std::vector<v1::ProcessRequest> requests;
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(session.session_id());
  if (mode & 0x01) {
    requests = fuzz::BuiltRequests(in);
    requests.insert(requests.begin(), first);
  } else {
    requests = fuzz::RawRequests(in);
    // Mostly the session's name first, so that the scans are reached.
    if (!(mode & 0x80) || requests.empty()) requests.insert(requests.begin(), first);
  }
  const grpc::Status status = fuzz::RunStream(service, session.access_token(), requests);
  if (status.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
    Fail(absl::StrCat("the Process stream did not end within its deadline: ", status.error_message()));
  }

  v1::SessionRef ref;
  ref.set_session_id(session.session_id());
  {
    grpc::ClientContext context;
    fuzz::Authorize(context, session.access_token());
    v1::SessionStatsMessage stats;
    const grpc::Status answered = service.stub->GetStats(&context, ref, &stats);
    if (!answered.ok()) Fail(absl::StrCat("GetStats after the stream: ", answered.error_message()));
    // UAVTRACK_FUZZ_VERBOSE=1: what each input reached, to judge seeds.
    if (std::getenv("UAVTRACK_FUZZ_VERBOSE") != nullptr) {
      std::fprintf(stderr, "stream: %d %s; %zu messages; stats: %s\n", static_cast<int>(status.error_code()),
                   status.error_message().c_str(), requests.size(), stats.ShortDebugString().c_str());
    }
    if (stats.scans() + stats.rejected_scans() > static_cast<int64_t>(requests.size()) ||
        stats.frames() > stats.scans()) {
      Fail(absl::StrCat("GetStats counts more than was sent: ", stats.ShortDebugString()));
    }
  }
  {
    grpc::ClientContext context;
    fuzz::Authorize(context, session.access_token());
    v1::CloseSessionResponse closed;
    const grpc::Status answered = service.stub->CloseSession(&context, ref, &closed);
    if (!answered.ok()) Fail(absl::StrCat("CloseSession: ", answered.error_message()));
  }
  return 0;
}
