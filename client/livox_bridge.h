// The Livox Mid-360 bridge's logic, without a process: datagrams (from a UDP
// socket or a recorded packet file) -> FrameAssembler -> a pose per scan ->
// a ScanSink (the service's PublishScans, or a vector in tests). Scan times
// go through a ClockRebaser (lib/livox/clock_rebaser.h) so that a sensor
// reboot or a far clock jump does not stop the session. The program
// (uavtrack_livox_bridge.cc) only parses flags and wires these up.
#ifndef UAVTRACK_CLIENT_LIVOX_BRIDGE_H_
#define UAVTRACK_CLIENT_LIVOX_BRIDGE_H_

#include <netinet/in.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"
#include "lib/client/service_client.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/livox/clock_rebaser.h"
#include "lib/livox/control.h"
#include "lib/livox/frame_assembler.h"
#include "lib/livox/packet_file.h"
#include "lib/livox/pose_source.h"
#include "lib/livox/udp_socket.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::client {

// What became of the scans handed to a sink. Every scan published is in
// exactly one of the four.
struct DeliveryCounts {
  int64_t accepted = 0;  // the server took them
  int64_t refused = 0;   // the server refused them (a bad scan; the reason is logged)
  int64_t lost = 0;      // not delivered, or the stream broke before the server said it took them
  int64_t pending = 0;   // written on the open stream: the server says what it took when the stream ends
};

// Where finished scans go.
class ScanSink {
 public:
  virtual ~ScanSink() = default;
  // An error drops this scan (counted); the next scan is tried again.
  virtual absl::Status Publish(const Scan& scan, const Pose& pose) = 0;
  // Ends the stream, waiting for the server to take what was written.
  virtual absl::Status Close() = 0;
  virtual DeliveryCounts delivery() const = 0;
};

// One PublishScans stream of a session, opened at the first scan and
// reopened at the next scan after it ends (server restart, network, a
// refused scan): the scan whose write failed is lost, the status is
// logged. PublishScans says how many scans it took only when the stream
// ends (in its response, or in the message of the status that ended it), so
// the scans of the open stream are pending until then.
class PublishScansSink : public ScanSink {
 public:
  PublishScansSink(std::shared_ptr<grpc::Channel> channel, SessionTicket ticket,
                   std::function<void(const std::string&)> log);
  ~PublishScansSink() override;

  absl::Status Publish(const Scan& scan, const Pose& pose) override;
  absl::Status Close() override;
  DeliveryCounts delivery() const override;

  int64_t streams_opened() const { return streams_opened_; }

 private:
  absl::Status Open();
  absl::Status FinishStream();  // the stream's final status, its scans settled
  void Settle(const absl::Status& end);

  std::unique_ptr<v1::PerceptionService::Stub> stub_;
  SessionTicket ticket_;
  std::function<void(const std::string&)> log_;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientWriter<v1::ProcessRequest>> writer_;
  v1::PublishScansResponse response_;
  int64_t streams_opened_ = 0;
  int64_t written_on_stream_ = 0;  // scans written on the open stream
  DeliveryCounts settled_;         // every scan of the streams that ended
};

// The server's PublishScans refusal says how many scans of the stream it took
// before the refused one ("... (N scans of this stream were accepted before
// it)", server/perception_service_impl.cc): N, or nullopt for any other status.
std::optional<int64_t> ScansAcceptedBeforeRefusal(const absl::Status& status);

struct BridgeCounters {
  DeliveryCounts delivery;          // of the frames handed to the sink (the sink's counts)
  int64_t frames_without_pose = 0;  // the pose source had none: not sent
  int64_t frames_over_limit = 0;    // assembled after --max_frames: not sent
  int64_t frames_bad_time = 0;      // the re-based time would pass int64: not sent
  int64_t clock_back_jumps = 0;     // the sensor clock went back (a reboot): re-based
  int64_t clock_forward_jumps = 0;  // it jumped more than the clock's max_gap_ns ahead: re-based
};

struct BridgeOptions {
  livox::AssemblerOptions assembler;
  // Its frame_ns is the assembler's (set by Create).
  livox::ClockRebaserOptions clock;
  int64_t max_frames = 0;  // stop after this many assembled frames; 0: never
  int stats_every = 0;     // log the counters every N frames; 0: never
};

class LivoxBridge {
 public:
  // `pose` and `sink` must outlive the bridge; `log` gets one line per event
  // (may be empty). `recorder`, when given, gets every datagram received.
  static absl::StatusOr<std::unique_ptr<LivoxBridge>> Create(BridgeOptions options, livox::PoseSource* pose,
                                                             ScanSink* sink,
                                                             std::function<void(const std::string&)> log = {},
                                                             livox::PacketFileWriter* recorder = nullptr);

  // One datagram as received.
  void HandleDatagram(absl::Span<const uint8_t> datagram) ABSL_LOCKS_EXCLUDED(handled_mutex_);

  // Receives on `socket` until `stop` is set or max_frames frames are done.
  // Errors only for a failing socket.
  absl::Status RunUdp(livox::UdpSocket& socket, const std::atomic<bool>& stop);

  // Every datagram of a recorded packet file (packet_file.h) or every UDP
  // payload of a packet capture (pcap_file.h; told apart by content), as
  // fast as the sink takes the scans, until its end, `stop` or max_frames.
  absl::Status Replay(const std::string& path, const std::atomic<bool>& stop);

  // Emits and sends the frame in progress (unless max_frames is reached)
  // and closes the sink. Returns the sink's final status.
  absl::Status Finish();

  bool done() const;  // max_frames reached

  // Thread-safe: for a test sending datagrams to wait until the bridge has
  // taken them (a real event, not a sleep); false after `timeout`.
  bool WaitForDatagrams(int64_t n, std::chrono::milliseconds timeout) ABSL_LOCKS_EXCLUDED(handled_mutex_);

  // Copies of the counters (not thread-safe against a running RunUdp
  // except datagrams_handled).
  const livox::AssemblerCounters& assembler_counters() const { return assembler_.counters(); }
  BridgeCounters counters() const;
  int64_t datagrams_handled() const ABSL_LOCKS_EXCLUDED(handled_mutex_);

  // Every counter on one line.
  std::string FormatStats() const;

 private:
  LivoxBridge(BridgeOptions options, livox::FrameAssembler assembler, livox::ClockRebaser rebaser,
              livox::PoseSource* pose, ScanSink* sink, std::function<void(const std::string&)> log,
              livox::PacketFileWriter* recorder)
      : options_(std::move(options)),
        assembler_(std::move(assembler)),
        rebaser_(rebaser),
        pose_(pose),
        sink_(sink),
        log_(std::move(log)),
        recorder_(recorder) {}
  void Send(std::vector<Scan>& scans);
  // The scan's time re-based (logging a clock jump); false: not to be sent.
  bool Rebase(Scan& scan);
  void Log(const std::string& line) const {
    if (log_) log_(line);
  }

  BridgeOptions options_;
  livox::FrameAssembler assembler_;
  livox::ClockRebaser rebaser_;
  livox::PoseSource* pose_;
  ScanSink* sink_;
  std::function<void(const std::string&)> log_;
  livox::PacketFileWriter* recorder_;
  BridgeCounters counters_;
  int64_t frames_assembled_ = 0;
  bool recorder_failed_ = false;
  bool told_bad_crc_ = false;

  // Only the count of datagrams handled is shared with other threads.
  mutable absl::Mutex handled_mutex_;
  int64_t handled_ ABSL_GUARDED_BY(handled_mutex_) = 0;
};

// The optional active mode (docs/livox-mid360.md §1.2, §6): sends the sensor
// cmd 0x0100 setting its point-cloud destination to host_ip:host_port and
// its work mode to SAMPLING, and waits for the ACK.
struct ControlOptions {
  sockaddr_in sensor{};         // the sensor's control address (port 56100)
  std::string host_ip;          // empty: the local address the kernel routes to the sensor from
  uint16_t host_port = livox::kPointCloudHostPort;
  int attempts = 3;
  int timeout_ms = 1000;        // per attempt
};
// OK on a success ACK; DeadlineExceeded when no ACK came; the sensor's
// refusal (FailedPrecondition) otherwise. Logs what it sends.
absl::Status SendDestinationCommand(const ControlOptions& options, const std::function<void(const std::string&)>& log);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_LIVOX_BRIDGE_H_
