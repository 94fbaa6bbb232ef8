// The bridge without a process: packets over loopback UDP, a recorded
// packet file, a tcpdump capture, the control command against a fake sensor, and end to end
// with the real server: the bridge's scans give the same frames as the same
// points sent directly with Process.
#include "client/livox_bridge.h"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "lib/livox/packet_file.h"
#include "lib/livox/pcap_file.h"
#include "lib/wire/scan_codec.h"
#include "tests/livox/packet_builder.h"
#include "tests/server/test_server.h"
#include "tests/testing/child_process.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::client {
namespace {

using livox::testing::ExpectedScan;
using livox::testing::PacketsOf;

constexpr int64_t kFrameNs = 100'000'000;
constexpr int64_t kT0 = 3'000'000'000;
constexpr auto kHangGuard = std::chrono::seconds(60);

struct Published {
  Scan scan;
  Pose pose;
};

class VectorSink : public ScanSink {
 public:
  absl::Status Publish(const Scan& scan, const Pose& pose) override {
    published.push_back({scan, pose});
    return absl::OkStatus();
  }
  absl::Status Close() override {
    ++closed;
    return absl::OkStatus();
  }
  std::vector<Published> published;
  int closed = 0;
};

std::vector<LidarPoint> Points(int n, float base) {
  std::vector<LidarPoint> points;
  for (int i = 0; i < n; ++i) points.push_back({base + 0.003f * i, 1.0f - 0.002f * i, 0.5f, static_cast<float>(i % 200)});
  return points;
}

void ExpectSameScan(const Scan& got, const Scan& want) {
  EXPECT_EQ(got.t_ns, want.t_ns);
  EXPECT_EQ(got.sensor_id, want.sensor_id);
  ASSERT_EQ(got.points.size(), want.points.size());
  for (size_t i = 0; i < got.points.size(); ++i) {
    ASSERT_EQ(got.points[i].x, want.points[i].x) << i;
    ASSERT_EQ(got.points[i].y, want.points[i].y) << i;
    ASSERT_EQ(got.points[i].z, want.points[i].z) << i;
    ASSERT_EQ(got.points[i].intensity, want.points[i].intensity) << i;
  }
  EXPECT_EQ(got.time_offset_ns, want.time_offset_ns);
}

// Three frames of packets (with every malformed kind, a duplicate and a
// late packet mixed in) and the scans they must give.
struct Stream {
  std::vector<std::vector<uint8_t>> datagrams;
  std::vector<Scan> expected;
};

Stream MakeStream() {
  Stream s;
  uint16_t cnt = 0;
  for (int f = 0; f < 3; ++f) {
    const std::vector<LidarPoint> points = Points(150 + 96 * f, 2.0f + f);
    const int64_t t0 = kT0 + f * kFrameNs + 1'000'000;
    std::vector<std::vector<uint8_t>> packets = PacketsOf(points, t0, 1, &cnt);
    s.expected.push_back(ExpectedScan(points, t0, kT0 + f * kFrameNs, "mid360"));
    for (size_t k = 0; k < packets.size(); ++k) {
      s.datagrams.push_back(packets[k]);
      if (f == 1 && k == 1) {
        std::vector<uint8_t> bad = packets[k];
        s.datagrams.push_back(std::vector<uint8_t>(bad.begin(), bad.begin() + 20));   // too short
        s.datagrams.push_back(std::vector<uint8_t>(bad.begin(), bad.end() - 14));     // truncated
        bad[0] = 2;
        s.datagrams.push_back(bad);                                                   // wrong version
        bad = packets[k];
        bad.insert(bad.end(), {0, 0});
        s.datagrams.push_back(bad);                                                   // length mismatch
        bad = packets[k];
        bad[10] = 0x11;
        s.datagrams.push_back(bad);                                                   // unknown type
        bad = packets[k];
        bad[5] ^= 1;
        s.datagrams.push_back(bad);                                                   // dot_num
        s.datagrams.push_back(packets[k]);                                            // duplicate
        s.datagrams.push_back(packets[0]);                                            // out of order
        livox::PacketHeader imu;
        imu.data_type = 0;
        imu.timestamp_ns = 1;
        s.datagrams.push_back(livox::EncodePacket(imu, {}, {livox::ImuSample{}}));    // IMU: skipped
      }
    }
  }
  return s;
}

void ExpectStreamCounters(const LivoxBridge& bridge) {
  const livox::AssemblerCounters& c = bridge.assembler_counters();
  for (int k = 1; k < livox::kNumPacketFaults; ++k) EXPECT_EQ(c.faults[k], 1) << k;
  EXPECT_EQ(c.duplicates, 1);
  EXPECT_EQ(c.out_of_order, 1);
  EXPECT_EQ(c.imu_packets, 1);
  EXPECT_EQ(c.frames, 3);
  EXPECT_EQ(bridge.counters().frames_sent, 3);
}

BridgeOptions Options() {
  BridgeOptions o;
  o.assembler.sensor_id = "mid360";
  return o;
}

absl::Status SendAll(const std::vector<std::vector<uint8_t>>& datagrams, int port, LivoxBridge& bridge) {
  absl::StatusOr<livox::UdpSocket> sender = livox::UdpSocket::Bind("127.0.0.1:0");
  if (!sender.ok()) return sender.status();
  absl::StatusOr<sockaddr_in> to = livox::ParseHostPort("127.0.0.1:" + std::to_string(port));
  if (!to.ok()) return to.status();
  // A window of 64 datagrams in flight: the receive buffer never
  // overflows however slow the bridge is, and the wait is on the bridge
  // having taken them, not on time.
  int64_t sent = 0;
  for (const std::vector<uint8_t>& d : datagrams) {
    if (sent >= 64 && !bridge.WaitForDatagrams(sent - 63, kHangGuard)) {
      return absl::DeadlineExceededError("bridge stalled");
    }
    if (absl::Status s = sender->SendTo(d, *to); !s.ok()) return s;
    ++sent;
  }
  if (!bridge.WaitForDatagrams(sent, kHangGuard)) return absl::DeadlineExceededError("bridge stalled");
  return absl::OkStatus();
}

TEST(LivoxBridgeTest, LoopbackPacketsGiveTheExpectedScans) {
  const Stream stream = MakeStream();
  VectorSink sink;
  Pose pose;
  pose.position = Eigen::Vector3d(1, 2, 3);
  std::unique_ptr<livox::PoseSource> poses = livox::MakeFixedPoseSource(pose);
  absl::StatusOr<livox::UdpSocket> socket = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(socket.ok()) << socket.status();
  const std::string record = testing_util::MakeTempDir() + "/recorded.pkts";
  absl::StatusOr<livox::PacketFileWriter> recorder = livox::PacketFileWriter::Open(record);
  ASSERT_TRUE(recorder.ok());
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge =
      LivoxBridge::Create(Options(), poses.get(), &sink, {}, &*recorder);
  ASSERT_TRUE(bridge.ok()) << bridge.status();

  std::atomic<bool> stop{false};
  absl::Status ran;
  std::thread receiver([&] { ran = (*bridge)->RunUdp(*socket, stop); });
  const absl::Status sent = SendAll(stream.datagrams, socket->port(), **bridge);
  stop = true;
  receiver.join();
  ASSERT_TRUE(sent.ok()) << sent;
  ASSERT_TRUE(ran.ok()) << ran;
  ASSERT_TRUE((*bridge)->Finish().ok());
  EXPECT_EQ(sink.closed, 1);

  ASSERT_EQ(sink.published.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    ExpectSameScan(sink.published[i].scan, stream.expected[i]);
    EXPECT_EQ(sink.published[i].pose.position, pose.position);
  }
  ExpectStreamCounters(**bridge);

  // What it recorded is the stream, datagram for datagram.
  ASSERT_TRUE(recorder->Close().ok());
  std::vector<std::vector<uint8_t>> recorded;
  ASSERT_TRUE(livox::ReadPacketFile(record, [&](absl::Span<const uint8_t> d) {
                recorded.emplace_back(d.begin(), d.end());
                return absl::OkStatus();
              }).ok());
  EXPECT_EQ(recorded, stream.datagrams);
}

TEST(LivoxBridgeTest, ARecordedPacketFileGivesTheSameScans) {
  const Stream stream = MakeStream();
  const std::string path = testing_util::MakeTempDir() + "/stream.pkts";
  ASSERT_TRUE(livox::WritePacketFile(path, stream.datagrams).ok());
  VectorSink sink;
  std::unique_ptr<livox::PoseSource> poses = livox::MakeFixedPoseSource(Pose());
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge = LivoxBridge::Create(Options(), poses.get(), &sink);
  ASSERT_TRUE(bridge.ok());
  std::atomic<bool> stop{false};
  ASSERT_TRUE((*bridge)->Replay(path, stop).ok());
  ASSERT_TRUE((*bridge)->Finish().ok());
  ASSERT_EQ(sink.published.size(), 3u);
  for (size_t i = 0; i < 3; ++i) ExpectSameScan(sink.published[i].scan, stream.expected[i]);
  ExpectStreamCounters(**bridge);
}

// The stream as Livox Viewer 2 would record it (tests/livox/fixtures/
// stream.lvx2, written by the fixtures' own LVX2 writer from stream.pkts):
// --replay_packets gives the same scans. (The file holds only the stream's
// well-formed point packets: LVX2 has no room for a malformed one.)
TEST(LivoxBridgeTest, AnLvx2RecordingOfTheStreamGivesTheSameScans) {
  const Stream stream = MakeStream();
  VectorSink sink;
  std::unique_ptr<livox::PoseSource> poses = livox::MakeFixedPoseSource(Pose());
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge = LivoxBridge::Create(Options(), poses.get(), &sink);
  ASSERT_TRUE(bridge.ok());
  std::atomic<bool> stop{false};
  ASSERT_TRUE((*bridge)->Replay("tests/livox/fixtures/stream.lvx2", stop).ok());
  ASSERT_TRUE((*bridge)->Finish().ok());
  ASSERT_EQ(sink.published.size(), 3u);
  for (size_t i = 0; i < 3; ++i) ExpectSameScan(sink.published[i].scan, stream.expected[i]);
  EXPECT_EQ((*bridge)->assembler_counters().frames, 3);
  EXPECT_EQ((*bridge)->counters().frames_sent, 3);
}

// The stream as tcpdump records it on loopback (an independent writer of
// the pcap format): ReadCaptureUdpPayloads gives back every datagram byte
// for byte, and the bridge the same scans as from the packet file. Needs
// tcpdump (scripts/setup) and the right to capture (root or CAP_NET_RAW);
// skipped otherwise, saying why. With UAVTRACK_CAPTURE_FIXTURE_DIR set it
// also writes the capture and its packet file there: that is how
// tests/livox/fixtures/stream.{pcap,pkts} were made.
TEST(LivoxBridgeTest, ATcpdumpCaptureOfTheStreamGivesTheSameScans) {
  const Stream stream = MakeStream();
  absl::StatusOr<livox::UdpSocket> receiver = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(receiver.ok()) << receiver.status();
  const std::string dir = testing_util::MakeTempDir();
  const std::string capture = dir + "/stream.pcap";
  const std::string port = std::to_string(receiver->port());
  testing_util::ChildProcess tcpdump(
      {"/bin/sh", "-c",
       "exec tcpdump -i lo -n -U -c " + std::to_string(stream.datagrams.size()) + " -w " + capture +
           " udp and dst port " + port + " 2>&1"});
  // tcpdump says "listening on lo" once its capture is live.
  const std::optional<std::string> ready = tcpdump.ReadLine();
  if (!ready || ready->find("listening on") == std::string::npos) {
    GTEST_SKIP() << "tcpdump cannot capture on lo here: " << ready.value_or("(no output)");
  }
  absl::StatusOr<livox::UdpSocket> sender = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(sender.ok());
  absl::StatusOr<sockaddr_in> to = livox::ParseHostPort("127.0.0.1:" + port);
  ASSERT_TRUE(to.ok());
  for (const std::vector<uint8_t>& d : stream.datagrams) ASSERT_TRUE(sender->SendTo(d, *to).ok());
  ASSERT_EQ(tcpdump.Wait(), 0);  // -c: it exits once it has them all

  std::vector<std::vector<uint8_t>> captured;
  absl::StatusOr<livox::CaptureCounts> counts =
      livox::ReadCaptureUdpPayloads(capture, [&](absl::Span<const uint8_t> d) {
        captured.emplace_back(d.begin(), d.end());
        return absl::OkStatus();
      });
  ASSERT_TRUE(counts.ok()) << counts.status();
  EXPECT_EQ(captured, stream.datagrams);
  EXPECT_EQ(counts->udp_datagrams, static_cast<int64_t>(stream.datagrams.size()));

  VectorSink sink;
  std::unique_ptr<livox::PoseSource> poses = livox::MakeFixedPoseSource(Pose());
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge = LivoxBridge::Create(Options(), poses.get(), &sink);
  ASSERT_TRUE(bridge.ok());
  std::atomic<bool> stop{false};
  ASSERT_TRUE((*bridge)->Replay(capture, stop).ok());
  ASSERT_TRUE((*bridge)->Finish().ok());
  ASSERT_EQ(sink.published.size(), 3u);
  for (size_t i = 0; i < 3; ++i) ExpectSameScan(sink.published[i].scan, stream.expected[i]);
  ExpectStreamCounters(**bridge);

  if (const char* out = std::getenv("UAVTRACK_CAPTURE_FIXTURE_DIR")) {
    std::filesystem::copy_file(capture, std::string(out) + "/stream.pcap",
                               std::filesystem::copy_options::overwrite_existing);
    ASSERT_TRUE(livox::WritePacketFile(std::string(out) + "/stream.pkts", stream.datagrams).ok());
  }
}

TEST(LivoxBridgeTest, MaxFramesStopsAndFramesWithoutAPoseAreNotSent) {
  const Stream stream = MakeStream();
  const std::string path = testing_util::MakeTempDir() + "/stream.pkts";
  ASSERT_TRUE(livox::WritePacketFile(path, stream.datagrams).ok());
  // Poses only around the first frame.
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create({{kT0 - 1, Pose()}, {kT0 + 1, Pose()}}, 10);
  ASSERT_TRUE(trajectory.ok());
  std::unique_ptr<livox::PoseSource> poses = livox::MakeTrajectoryPoseSource(*trajectory);
  VectorSink sink;
  BridgeOptions o = Options();
  o.max_frames = 2;
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge = LivoxBridge::Create(o, poses.get(), &sink);
  ASSERT_TRUE(bridge.ok());
  std::atomic<bool> stop{false};
  ASSERT_TRUE((*bridge)->Replay(path, stop).ok());
  EXPECT_TRUE((*bridge)->done());
  ASSERT_TRUE((*bridge)->Finish().ok());
  ASSERT_EQ(sink.published.size(), 1u);
  EXPECT_EQ(sink.published[0].scan.t_ns, kT0);
  EXPECT_EQ((*bridge)->counters().frames_without_pose, 1);
  EXPECT_EQ((*bridge)->counters().frames_sent, 1);
}

TEST(LivoxBridgeTest, ControlCommandReachesAFakeSensorAndItsAckIsRead) {
  absl::StatusOr<livox::UdpSocket> sensor = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(sensor.ok());
  ControlOptions options;
  options.sensor = *livox::ParseHostPort("127.0.0.1:" + std::to_string(sensor->port()));
  options.host_port = 40000;
  options.timeout_ms = 30'000;  // a hang guard: the fake sensor answers at once
  std::vector<uint8_t> request;
  std::thread fake([&] {
    sockaddr_in from{};
    absl::StatusOr<std::optional<std::vector<uint8_t>>> got = sensor->Receive(30'000, &from);
    if (!got.ok() || !got->has_value()) return;
    request = **got;
    absl::StatusOr<livox::ControlFrame> frame = livox::DecodeControlFrame(request);
    if (!frame.ok()) return;
    livox::ControlFrame ack;
    ack.cmd_id = frame->cmd_id;
    ack.cmd_type = 1;
    ack.sender_type = 1;
    ack.seq_num = frame->seq_num;
    ack.data = {0, 0, 0};
    (void)sensor->SendTo(livox::EncodeControlFrame(ack), from);
  });
  const absl::Status status = SendDestinationCommand(options, {});
  fake.join();
  EXPECT_TRUE(status.ok()) << status;
  livox::DestinationCommand expected;
  expected.host_ip = {127, 0, 0, 1};  // the local address towards the sensor
  expected.host_port = 40000;
  expected.seq_num = 1;
  EXPECT_EQ(request, livox::EncodeDestinationCommand(expected));
}

TEST(LivoxBridgeTest, ControlCommandWithoutAnAnswerTimesOut) {
  absl::StatusOr<livox::UdpSocket> sensor = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(sensor.ok());
  ControlOptions options;
  options.sensor = *livox::ParseHostPort("127.0.0.1:" + std::to_string(sensor->port()));
  options.host_ip = "10.0.0.7";
  options.attempts = 2;
  options.timeout_ms = 1;
  EXPECT_EQ(SendDestinationCommand(options, {}).code(), absl::StatusCode::kDeadlineExceeded);
}

// End to end: simulated Mid-360 frames as packets over UDP into the bridge,
// pushed to a real server, read back by a subscriber, against the same
// points (as the packets carry them: mm) sent directly with Process.
TEST(LivoxBridgeEndToEndTest, BridgedPacketsGiveTheSameFramesAsTheSamePointsSentDirectly) {
  constexpr int kScans = 8;
  const std::vector<sim::SimFrame> sim = server::SimulatedScans(kScans);
  server::TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse bridged = server.Create("A_s");
  const v1::CreateSessionResponse direct = server.Create("A_s");

  // The stream, and the scans the bridge is expected to make of it.
  std::vector<std::vector<uint8_t>> datagrams;
  std::vector<StampedPose> stamped;
  std::vector<Scan> expected;
  uint16_t cnt = 0;
  for (int k = 0; k < kScans; ++k) {
    const int64_t window = kT0 + k * kFrameNs;
    const std::vector<LidarPoint>& points = sim[k].scan.points;
    std::vector<std::vector<uint8_t>> packets = PacketsOf(points, window, 1, &cnt);
    datagrams.insert(datagrams.end(), packets.begin(), packets.end());
    expected.push_back(ExpectedScan(points, window, window, "mid360"));
    stamped.push_back({window, sim[k].sensor_pose});
  }
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create(stamped);
  ASSERT_TRUE(trajectory.ok()) << trajectory.status();
  std::unique_ptr<livox::PoseSource> poses = livox::MakeTrajectoryPoseSource(*trajectory);

  server::Subscriber subscriber(server.stub(), bridged);
  ASSERT_TRUE(server.WaitForLog("SubscribeTracks stream opened"));

  PublishScansSink sink(server.channel(), SessionTicket{bridged.session_id(), bridged.access_token()}, {});
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge = LivoxBridge::Create(Options(), poses.get(), &sink);
  ASSERT_TRUE(bridge.ok());
  absl::StatusOr<livox::UdpSocket> socket = livox::UdpSocket::Bind("127.0.0.1:0");
  ASSERT_TRUE(socket.ok());
  std::atomic<bool> stop{false};
  absl::Status ran;
  std::thread receiver([&] { ran = (*bridge)->RunUdp(*socket, stop); });
  const absl::Status sent = SendAll(datagrams, socket->port(), **bridge);
  stop = true;
  receiver.join();
  ASSERT_TRUE(sent.ok()) << sent;
  ASSERT_TRUE(ran.ok()) << ran;
  ASSERT_TRUE((*bridge)->Finish().ok());
  EXPECT_EQ((*bridge)->counters().frames_sent, kScans);
  EXPECT_EQ((*bridge)->assembler_counters().dropped(), 0);

  std::vector<v1::TrackFrame> via_bridge(kScans);
  for (v1::TrackFrame& f : via_bridge) ASSERT_TRUE(subscriber.Read(&f));

  // Directly: the expected scans with the poses the bridge looked up.
  grpc::ClientContext context;
  server::TestServer::Authorize(context, direct.access_token());
  auto stream = server.stub().Process(&context);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(direct.session_id());
  ASSERT_TRUE(stream->Write(first));
  int detections = 0;
  for (int k = 0; k < kScans; ++k) {
    v1::ProcessRequest request;
    *request.mutable_scan() = wire::EncodeScan(expected[k], *trajectory->At(expected[k].t_ns));
    ASSERT_TRUE(stream->Write(request));
    v1::TrackFrame frame;
    ASSERT_TRUE(stream->Read(&frame));
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(frame, via_bridge[k]))
        << "frame " << k << "\ndirect: " << frame.ShortDebugString() << "\nbridge: " << via_bridge[k].ShortDebugString();
    detections += frame.detections_size();
  }
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
  EXPECT_GT(detections, 0);  // the comparison is not of empty frames
  subscriber.Leave();
}

}  // namespace
}  // namespace uavtrack::client
