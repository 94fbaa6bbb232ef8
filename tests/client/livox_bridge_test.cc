// The bridge without a process: packets over loopback UDP, a recorded
// packet file, a tcpdump capture, the control command against a fake sensor, and end to end
// with the real server: the bridge's scans give the same frames as the same
// points sent directly with Process.
#include "client/livox_bridge.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <optional>
#include <set>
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
  DeliveryCounts delivery() const override {
    DeliveryCounts counts;
    counts.accepted = static_cast<int64_t>(published.size());
    return counts;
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
  // One of each kind but the out-of-range timestamp (the fixtures made of
  // this stream have none).
  for (int k = 1; k < livox::kNumPacketFaults; ++k) {
    EXPECT_EQ(c.faults[k], k == static_cast<int>(livox::PacketFault::kTimestampOutOfRange) ? 0 : 1) << k;
  }
  EXPECT_EQ(c.duplicates, 1);
  EXPECT_EQ(c.out_of_order, 1);
  EXPECT_EQ(c.imu_packets, 1);
  EXPECT_EQ(c.frames, 3);
  EXPECT_EQ(bridge.counters().delivery.accepted, 3);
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
  EXPECT_EQ((*bridge)->counters().delivery.accepted, 3);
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
  EXPECT_EQ((*bridge)->counters().delivery.accepted, 1);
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

// The packets of sim frames k in [from, to), frame k's first packet at
// origin + (k - from) * kFrameNs, as PacketsOf makes them.
std::vector<std::vector<uint8_t>> FramesAsPackets(const std::vector<sim::SimFrame>& sim, int from, int to,
                                                  int64_t origin, uint16_t* cnt) {
  std::vector<std::vector<uint8_t>> datagrams;
  for (int k = from; k < to; ++k) {
    std::vector<std::vector<uint8_t>> packets = PacketsOf(sim[k].scan.points, origin + (k - from) * kFrameNs, 1, cnt);
    datagrams.insert(datagrams.end(), packets.begin(), packets.end());
  }
  return datagrams;
}

// A packet half a packet step after `packet` (so it would be taken, in time
// order, if it were kept) with these points.
std::vector<uint8_t> PacketBetween(const std::vector<uint8_t>& packet, const std::vector<livox::PacketPoint>& points) {
  absl::StatusOr<livox::DecodedPacket> decoded = livox::DecodePacket(packet);
  EXPECT_TRUE(decoded.ok());
  livox::PacketHeader h = decoded->header;
  h.timestamp_ns += livox::testing::kPacketStepNs / 2;
  return livox::EncodePacket(h, points);
}

struct BridgeRun {
  std::vector<v1::TrackFrame> frames;
  BridgeCounters counters;
  livox::AssemblerCounters assembler;
  v1::SessionStatsMessage stats;
  std::vector<std::string> log;
};

// `datagrams` over loopback UDP into a bridge pushing to a new session of
// `server`, with poses from `trajectory`; the session's frames as a
// subscriber got them.
BridgeRun RunBridge(server::TestServer& server, const std::vector<std::vector<uint8_t>>& datagrams,
                    const Trajectory& trajectory, int frames) {
  BridgeRun run;
  const v1::CreateSessionResponse session = server.Create("A_s");
  // Subscribed before the first scan: every frame reaches the subscriber.
  const std::string opened = "SubscribeTracks stream opened";
  const std::vector<std::string> before = server.Log();
  const int subscribed = static_cast<int>(std::count_if(
      before.begin(), before.end(), [&](const std::string& line) { return line.find(opened) != std::string::npos; }));
  server::Subscriber subscriber(server.stub(), session);
  EXPECT_TRUE(server.WaitForLog(opened, subscribed + 1));
  std::unique_ptr<livox::PoseSource> poses = livox::MakeTrajectoryPoseSource(trajectory);
  const auto log = [&run](const std::string& line) { run.log.push_back(line); };
  PublishScansSink sink(server.channel(), SessionTicket{session.session_id(), session.access_token()}, log);
  absl::StatusOr<std::unique_ptr<LivoxBridge>> bridge = LivoxBridge::Create(Options(), poses.get(), &sink, log);
  EXPECT_TRUE(bridge.ok());
  absl::StatusOr<livox::UdpSocket> socket = livox::UdpSocket::Bind("127.0.0.1:0");
  EXPECT_TRUE(socket.ok());
  std::atomic<bool> stop{false};
  absl::Status ran;
  std::thread receiver([&] { ran = (*bridge)->RunUdp(*socket, stop); });
  const absl::Status sent = SendAll(datagrams, socket->port(), **bridge);
  stop = true;
  receiver.join();
  EXPECT_TRUE(sent.ok()) << sent;
  EXPECT_TRUE(ran.ok()) << ran;
  EXPECT_TRUE((*bridge)->Finish().ok());
  run.counters = (*bridge)->counters();
  run.assembler = (*bridge)->assembler_counters();
  // As many frames as the session made (fewer if scans were refused: the
  // subscriber waits for no frame that will not come).
  run.stats = server.Stats(session);
  run.frames.resize(std::min<int64_t>(frames, run.stats.frames()));
  for (v1::TrackFrame& f : run.frames) EXPECT_TRUE(subscriber.Read(&f));
  subscriber.Leave();
  return run;
}

// End to end: simulated Mid-360 frames as packets over UDP into the bridge,
// pushed to a real server, read back by a subscriber, against the same
// points (as the packets carry them: mm) sent directly with Process.
TEST(LivoxBridgeEndToEndTest, BridgedPacketsGiveTheSameFramesAsTheSamePointsSentDirectly) {
  constexpr int kScans = 8;
  const std::vector<sim::SimFrame> sim = server::SimulatedScans(kScans);
  server::TestServer server;
  ASSERT_NE(server.server(), nullptr);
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

  const BridgeRun run = RunBridge(server, datagrams, *trajectory, kScans);
  EXPECT_EQ(run.counters.delivery.accepted, kScans);
  EXPECT_EQ(run.assembler.dropped(), 0);
  const std::vector<v1::TrackFrame>& via_bridge = run.frames;
  ASSERT_EQ(via_bridge.size(), static_cast<size_t>(kScans));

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
}

// A Mid-360 that reboots mid-stream starts its timestamps over near zero.
// The bridge re-bases them so that the session goes on: no scan refused,
// the same frames (track ids included) as a run without the reboot, one
// reset counted. Bad-CRC packets, far points and a 2^63 timestamp mixed
// into the stream are dropped and counted, and change no frame.
TEST(LivoxBridgeEndToEndTest, ASensorRebootMidStreamKeepsTheSessionAndItsTracks) {
  constexpr int kScans = 14;
  constexpr int kReboot = 7;
  const std::vector<sim::SimFrame> sim = server::SimulatedScans(kScans);
  server::TestServer server;
  ASSERT_NE(server.server(), nullptr);

  // Without the reboot: frame k at kT0 + k * 100 ms.
  uint16_t cnt = 0;
  const std::vector<std::vector<uint8_t>> plain = FramesAsPackets(sim, 0, kScans, kT0, &cnt);
  // With it: frames from kReboot on at (1 + k - kReboot) * 100 ms of the new
  // clock. The assembler follows a new time line once 16 packets agree
  // (resync_packets): 15 packets of the booting sensor come first, dropped
  // as time jumps, so that every frame keeps all its points. Junk follows
  // the first packet of three frames: in frame 2 a packet whose CRC is wrong
  // (of points that would change the frame), in frame 4 one of 96 points at
  // 2,147 km (the i32 mm limit) with a right CRC, in frame 9 (after the
  // reboot) one timestamped 2^63 ns.
  std::vector<std::vector<uint8_t>> rebooted;
  cnt = 0;
  for (int k = 0; k < kScans; ++k) {
    if (k == kReboot) {
      const std::vector<std::vector<uint8_t>> booting = PacketsOf(Points(15 * 96, 4.0f), 1'000'000, 1, &cnt);
      rebooted.insert(rebooted.end(), booting.begin(), booting.end());
    }
    const int64_t origin = k < kReboot ? kT0 + k * kFrameNs : (1 + k - kReboot) * kFrameNs;
    const std::vector<std::vector<uint8_t>> packets = FramesAsPackets(sim, k, k + 1, origin, &cnt);
    rebooted.push_back(packets[0]);
    if (k == 2) {
      std::vector<uint8_t> bad = PacketBetween(packets[0], std::vector<livox::PacketPoint>(96, {5, 5, 1, 100, 0}));
      bad[40] ^= 0x01;  // a point byte: the CRC no longer matches
      rebooted.push_back(bad);
    } else if (k == 4) {
      rebooted.push_back(PacketBetween(packets[0], std::vector<livox::PacketPoint>(96, {3e6f, 0, 0, 9, 0})));
    } else if (k == 9) {
      livox::PacketHeader h;
      h.time_interval = livox::testing::kTimeInterval;
      h.timestamp_ns = uint64_t{1} << 63;
      rebooted.push_back(livox::EncodePacket(h, {{1, 1, 1, 1, 0}}));
    }
    rebooted.insert(rebooted.end(), packets.begin() + 1, packets.end());
  }

  // The sensor's poses, stamped in its own clock: both time lines.
  std::vector<StampedPose> stamped;
  for (int k = kReboot; k < kScans; ++k) stamped.push_back({(1 + k - kReboot) * kFrameNs, sim[k].sensor_pose});
  for (int k = 0; k < kScans; ++k) stamped.push_back({kT0 + k * kFrameNs, sim[k].sensor_pose});
  absl::StatusOr<Trajectory> trajectory = Trajectory::Create(stamped);
  ASSERT_TRUE(trajectory.ok()) << trajectory.status();

  const BridgeRun want = RunBridge(server, plain, *trajectory, kScans);
  const BridgeRun got = RunBridge(server, rebooted, *trajectory, kScans);

  EXPECT_EQ(want.counters.clock_back_jumps, 0);
  EXPECT_EQ(got.counters.clock_back_jumps, 1);
  EXPECT_EQ(got.counters.clock_forward_jumps, 0);
  for (const BridgeRun* run : {&want, &got}) {
    EXPECT_EQ(run->counters.delivery.accepted, kScans);
    EXPECT_EQ(run->counters.delivery.refused, 0);
    EXPECT_EQ(run->counters.delivery.lost, 0);
    EXPECT_EQ(run->counters.delivery.pending, 0);
    EXPECT_EQ(run->stats.scans(), kScans);  // the server's own count
    EXPECT_EQ(run->stats.rejected_scans(), 0);
  }
  EXPECT_EQ(got.assembler.resyncs, 1);
  EXPECT_EQ(got.assembler.time_jumps, 15);
  EXPECT_EQ(got.assembler.bad_crc, 1);
  EXPECT_EQ(got.assembler.far_points, 96);
  EXPECT_EQ(got.assembler.fault(livox::PacketFault::kTimestampOutOfRange), 1);
  EXPECT_EQ(got.assembler.points, want.assembler.points);
  const auto said_reset = std::find_if(got.log.begin(), got.log.end(), [](const std::string& line) {
    return line.find("sensor clock jumped back") != std::string::npos;
  });
  EXPECT_NE(said_reset, got.log.end());

  // Frame for frame the same, t_ns and track ids included; and the
  // comparison is not of empty frames: tracks live across the reboot.
  ASSERT_EQ(want.frames.size(), static_cast<size_t>(kScans));
  ASSERT_EQ(got.frames.size(), static_cast<size_t>(kScans));
  std::set<int64_t> ids_before, ids_after;
  for (int k = 0; k < kScans; ++k) {
    EXPECT_EQ(got.frames[k].t_ns(), kT0 + k * kFrameNs);
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(got.frames[k], want.frames[k]))
        << "frame " << k << "\nrebooted: " << got.frames[k].ShortDebugString()
        << "\nwithout: " << want.frames[k].ShortDebugString();
    for (const v1::TrackMessage& track : got.frames[k].tracks()) {
      (k < kReboot ? ids_before : ids_after).insert(track.track_id());
    }
  }
  std::vector<int64_t> kept;
  std::set_intersection(ids_before.begin(), ids_before.end(), ids_after.begin(), ids_after.end(),
                        std::back_inserter(kept));
  EXPECT_FALSE(kept.empty()) << "no track lives across the reboot";
}

// A scan the server refuses (not later than the previous) is counted as
// refused, not accepted, and the scans after it as the server says: the
// sink's counts add up to what was published and agree with the session's.
TEST(LivoxBridgeEndToEndTest, RefusedScansAreCountedAsRefusedNotAccepted) {
  server::TestServer server;
  ASSERT_NE(server.server(), nullptr);
  const v1::CreateSessionResponse session = server.Create("A_s");
  std::vector<std::string> log;
  PublishScansSink sink(server.channel(), SessionTicket{session.session_id(), session.access_token()},
                        [&log](const std::string& line) { log.push_back(line); });
  const std::vector<int64_t> times = {1, 2, 3, 2, 4, 5, 6, 7};  // the fourth goes back
  for (int64_t k : times) {
    Scan scan;
    scan.t_ns = kT0 + k * kFrameNs;
    scan.sensor_id = "mid360";
    scan.points = {{5, 5, 1, 10}};
    scan.time_offset_ns = {0};
    sink.Publish(scan, Pose()).IgnoreError();
  }
  // The refusal ends the stream: Close reports it unless a later write
  // found the stream ended first and opened another.
  sink.Close().IgnoreError();
  const DeliveryCounts c = sink.delivery();
  EXPECT_EQ(c.refused, 1);
  EXPECT_EQ(c.pending, 0);
  EXPECT_EQ(c.accepted + c.refused + c.lost, static_cast<int64_t>(times.size()));
  const v1::SessionStatsMessage stats = server.Stats(session);
  EXPECT_EQ(c.accepted, stats.scans());
  EXPECT_GE(c.accepted, 3);
  EXPECT_EQ(stats.rejected_scans(), 1);
  const auto said = std::find_if(log.begin(), log.end(), [](const std::string& line) {
    return line.find("the server refused scan 4 of the stream (3 accepted before it") != std::string::npos;
  });
  EXPECT_NE(said, log.end());
}

TEST(LivoxBridgeTest, TheAcceptedCountIsReadFromTheServersRefusal) {
  EXPECT_EQ(ScansAcceptedBeforeRefusal(absl::InvalidArgumentError(
                "t_ns = 5: not later than the previous scan (12 scans of this stream were accepted before it)")),
            12);
  EXPECT_EQ(ScansAcceptedBeforeRefusal(absl::UnavailableError("the server is shutting down")), std::nullopt);
  EXPECT_EQ(ScansAcceptedBeforeRefusal(absl::OkStatus()), std::nullopt);
  EXPECT_EQ(ScansAcceptedBeforeRefusal(absl::InvalidArgumentError("(x scans of this stream were accepted before it)")),
            std::nullopt);
}

}  // namespace
}  // namespace uavtrack::client
