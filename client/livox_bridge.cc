#include "client/livox_bridge.h"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "lib/livox/capture_log.h"
#include "lib/wire/scan_codec.h"

namespace uavtrack::client {

// ---------------------------------------------------------------------------
// PublishScansSink

PublishScansSink::PublishScansSink(std::shared_ptr<grpc::Channel> channel, SessionTicket ticket,
                                   std::function<void(const std::string&)> log)
    : stub_(v1::PerceptionService::NewStub(channel)), ticket_(std::move(ticket)), log_(std::move(log)) {}

PublishScansSink::~PublishScansSink() { Close().IgnoreError(); }

absl::Status PublishScansSink::Open() {
  context_ = std::make_unique<grpc::ClientContext>();
  Authorize(*context_, ticket_);
  response_.Clear();
  writer_ = stub_->PublishScans(context_.get(), &response_);
  v1::ProcessRequest first;
  first.mutable_session()->set_session_id(ticket_.session_id);
  ++streams_opened_;
  if (!writer_->Write(first)) {
    const absl::Status ended = FinishStream();
    return ended.ok() ? absl::UnavailableError("PublishScans: the stream ended at its first message") : ended;
  }
  return absl::OkStatus();
}

absl::Status PublishScansSink::FinishStream() {
  if (writer_ == nullptr) return absl::OkStatus();
  writer_->WritesDone();
  const grpc::Status status = writer_->Finish();
  writer_.reset();
  context_.reset();
  const absl::Status end = FromGrpc(status, "PublishScans");
  Settle(end);
  return end;
}

void PublishScansSink::Settle(const absl::Status& end) {
  const int64_t written = written_on_stream_;
  written_on_stream_ = 0;
  const std::optional<int64_t> before_refusal = ScansAcceptedBeforeRefusal(end);
  int64_t accepted = 0;
  int64_t refused = 0;
  if (end.ok()) {
    accepted = std::min(response_.scans_accepted(), written);
  } else if (before_refusal.has_value()) {
    accepted = std::min(*before_refusal, written);
    refused = accepted < written ? 1 : 0;
  }
  // Without the server's word (the server went away, the network broke)
  // the scans of the stream count as lost: some may have been processed.
  const int64_t lost = written - accepted - refused;
  settled_.accepted += accepted;
  settled_.refused += refused;
  settled_.lost += lost;
  if (refused > 0 && log_) {
    log_(absl::StrCat("PublishScans: the server refused scan ", accepted + 1, " of the stream (", accepted,
                      " accepted before it, ", lost, " written after it lost): ", end.ToString()));
  }
}

DeliveryCounts PublishScansSink::delivery() const {
  DeliveryCounts counts = settled_;
  counts.pending = written_on_stream_;
  return counts;
}

std::optional<int64_t> ScansAcceptedBeforeRefusal(const absl::Status& status) {
  constexpr absl::string_view kSuffix = " scans of this stream were accepted before it)";
  const absl::string_view message = status.message();
  if (status.ok() || !absl::EndsWith(message, kSuffix)) return std::nullopt;
  const absl::string_view head = message.substr(0, message.size() - kSuffix.size());
  const size_t open = head.rfind('(');
  int64_t count = 0;
  if (open == absl::string_view::npos || !absl::SimpleAtoi(head.substr(open + 1), &count) || count < 0) {
    return std::nullopt;
  }
  return count;
}

absl::Status PublishScansSink::Publish(const Scan& scan, const Pose& pose) {
  if (writer_ == nullptr) {
    if (absl::Status s = Open(); !s.ok()) {
      if (log_) log_(absl::StrCat("stream did not open: ", s.ToString()));
      ++settled_.lost;
      return s;
    }
    if (streams_opened_ > 1 && log_) log_("PublishScans stream reopened");
  }
  v1::ProcessRequest request;
  *request.mutable_scan() = wire::EncodeScan(scan, pose);
  if (writer_->Write(request)) {
    ++written_on_stream_;
    return absl::OkStatus();
  }
  ++settled_.lost;  // this scan: the stream had already ended
  // The stream ended under us: its status says why (a refused scan, the
  // server going away, the session closed). The next scan reopens it.
  absl::Status status = FinishStream();
  if (status.ok()) status = absl::UnavailableError("PublishScans: the stream ended");
  if (log_) log_(absl::StrCat("PublishScans stream ended: ", status.ToString()));
  return status;
}

absl::Status PublishScansSink::Close() {
  const bool open = writer_ != nullptr;  // Close may come twice: report the stream once
  const absl::Status status = FinishStream();
  if (status.ok() && log_ && open) {
    log_(absl::StrCat("PublishScans: server accepted ", response_.scans_accepted(), " scans on the last stream"));
  }
  return status;
}

// ---------------------------------------------------------------------------
// LivoxBridge

absl::StatusOr<std::unique_ptr<LivoxBridge>> LivoxBridge::Create(BridgeOptions options, livox::PoseSource* pose,
                                                                 ScanSink* sink,
                                                                 std::function<void(const std::string&)> log,
                                                                 livox::PacketFileWriter* recorder) {
  if (pose == nullptr || sink == nullptr) return absl::InvalidArgumentError("a bridge needs a pose source and a sink");
  if (options.max_frames < 0) return absl::InvalidArgumentError("max_frames must not be negative");
  absl::StatusOr<livox::FrameAssembler> assembler = livox::FrameAssembler::Create(options.assembler);
  if (!assembler.ok()) return assembler.status();
  options.clock.frame_ns = options.assembler.frame_ns;
  absl::StatusOr<livox::ClockRebaser> rebaser = livox::ClockRebaser::Create(options.clock);
  if (!rebaser.ok()) return rebaser.status();
  return std::unique_ptr<LivoxBridge>(
      new LivoxBridge(std::move(options), *std::move(assembler), *rebaser, pose, sink, std::move(log), recorder));
}

bool LivoxBridge::done() const { return options_.max_frames > 0 && frames_assembled_ >= options_.max_frames; }

void LivoxBridge::HandleDatagram(absl::Span<const uint8_t> datagram) {
  if (recorder_ != nullptr && !recorder_failed_) {
    if (absl::Status s = recorder_->Write(datagram); !s.ok()) {
      recorder_failed_ = true;
      Log(absl::StrCat("recording stopped: ", s.ToString()));
    }
  }
  std::vector<Scan> scans;
  assembler_.AddDatagram(datagram, &scans);
  if (!told_bad_crc_ && assembler_.counters().bad_crc > 0) {
    told_bad_crc_ = true;
    Log("a packet's CRC-32 did not match: dropped (counted in bad_crc). If every packet fails, the sensor's "
        "firmware may leave the field unfilled: --keep_bad_crc keeps them (docs/livox-mid360.md §9.3)");
  }
  Send(scans);
  absl::MutexLock lock(&handled_mutex_);  // releasing it wakes WaitForDatagrams
  ++handled_;
}

void LivoxBridge::Send(std::vector<Scan>& scans) {
  for (Scan& scan : scans) {
    if (done()) {
      ++counters_.frames_over_limit;
      continue;
    }
    ++frames_assembled_;
    // The pose source is in the sensor's clock (docs/livox-mid360.md §5):
    // looked up at the sensor's time, the scan sent at the re-based one.
    const int64_t sensor_t_ns = scan.t_ns;
    if (Rebase(scan)) {
      absl::StatusOr<Pose> pose = pose_->At(sensor_t_ns);
      if (!pose.ok()) {
        ++counters_.frames_without_pose;
        Log(absl::StrCat("frame at ", sensor_t_ns, " ns not sent: ", pose.status().ToString()));
      } else {
        // Its fate is in the sink's DeliveryCounts.
        sink_->Publish(scan, *pose).IgnoreError();
      }
    }
    if (options_.stats_every > 0 && frames_assembled_ % options_.stats_every == 0) Log(FormatStats());
  }
}

bool LivoxBridge::Rebase(Scan& scan) {
  const int64_t previous = rebaser_.last_raw_ns();
  absl::StatusOr<livox::RebasedTime> rebased = rebaser_.Rebase(scan.t_ns);
  if (!rebased.ok()) {
    ++counters_.frames_bad_time;
    Log(absl::StrCat("frame at ", scan.t_ns, " ns not sent: ", rebased.status().ToString()));
    return false;
  }
  if (rebased->step == livox::ClockStep::kBack || rebased->step == livox::ClockStep::kForward) {
    const bool back = rebased->step == livox::ClockStep::kBack;
    ++(back ? counters_.clock_back_jumps : counters_.clock_forward_jumps);
    Log(absl::StrCat("sensor clock jumped ", back ? "back (a reboot?)" : "forward", ": frame at ", scan.t_ns,
                     " ns after ", previous, " ns; re-based to t_ns ", rebased->t_ns, ", one frame after the previous",
                     " (offset now ", rebaser_.offset_ns(), " ns)"));
  }
  scan.t_ns = rebased->t_ns;
  return true;
}

BridgeCounters LivoxBridge::counters() const {
  BridgeCounters counters = counters_;
  counters.delivery = sink_->delivery();
  return counters;
}

absl::Status LivoxBridge::RunUdp(livox::UdpSocket& socket, const std::atomic<bool>& stop) {
  while (!stop && !done()) {
    // The timeout only bounds how long a stop request waits.
    absl::StatusOr<std::optional<std::vector<uint8_t>>> got = socket.Receive(200);
    if (!got.ok()) return got.status();
    if (got->has_value()) HandleDatagram(**got);
  }
  return absl::OkStatus();
}

absl::Status LivoxBridge::Replay(const std::string& path, const std::atomic<bool>& stop) {
  auto each = [&](absl::Span<const uint8_t> d) {
    if (stop || done()) return absl::CancelledError("stopped");
    HandleDatagram(d);
    return absl::OkStatus();
  };
  std::optional<livox::Lvx2Counts> lvx2;
  const absl::StatusOr<std::optional<livox::CaptureCounts>> capture = livox::ReadMid360Datagrams(path, each, &lvx2);
  if (!capture.ok()) return absl::IsCancelled(capture.status()) ? absl::OkStatus() : capture.status();
  if (*capture) Log(absl::StrCat(path, ": ", livox::FormatCaptureCounts(**capture)));
  if (lvx2) Log(absl::StrCat(path, ": ", livox::FormatLvx2Counts(*lvx2)));
  return absl::OkStatus();
}

absl::Status LivoxBridge::Finish() {
  std::vector<Scan> scans;
  assembler_.Flush(&scans);
  Send(scans);
  return sink_->Close();
}

bool LivoxBridge::WaitForDatagrams(int64_t n, std::chrono::milliseconds timeout) {
  const auto handled = [this, n]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(handled_mutex_) { return handled_ >= n; };
  absl::MutexLock lock(&handled_mutex_);
  return handled_mutex_.AwaitWithTimeout(absl::Condition(&handled), absl::FromChrono(timeout));
}

int64_t LivoxBridge::datagrams_handled() const {
  absl::MutexLock lock(&handled_mutex_);
  return handled_;
}

std::string LivoxBridge::FormatStats() const {
  const BridgeCounters c = counters();
  return absl::StrCat(livox::FormatCounters(assembler_.counters()), " frames_accepted ", c.delivery.accepted,
                      " frames_refused ", c.delivery.refused, " frames_lost ", c.delivery.lost, " frames_pending ",
                      c.delivery.pending, " frames_without_pose ", c.frames_without_pose, " frames_over_limit ",
                      c.frames_over_limit, " frames_bad_time ", c.frames_bad_time, " clock_back_jumps ",
                      c.clock_back_jumps, " clock_forward_jumps ", c.clock_forward_jumps);
}

// ---------------------------------------------------------------------------
// The control command

namespace {

// The local address the kernel would send to the sensor from: a connected
// UDP socket's own address (nothing is sent).
absl::StatusOr<std::string> LocalAddressTowards(const sockaddr_in& sensor) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return absl::InternalError("socket");
  sockaddr_in local{};
  socklen_t len = sizeof local;
  const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&sensor), sizeof sensor) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) == 0;
  close(fd);
  if (!ok) return absl::UnavailableError("no route to the sensor");
  char text[INET_ADDRSTRLEN];
  inet_ntop(AF_INET, &local.sin_addr, text, sizeof text);
  return std::string(text);
}

}  // namespace

absl::Status SendDestinationCommand(const ControlOptions& options,
                                    const std::function<void(const std::string&)>& log) {
  std::string host_ip = options.host_ip;
  if (host_ip.empty()) {
    absl::StatusOr<std::string> local = LocalAddressTowards(options.sensor);
    if (!local.ok()) return local.status();
    host_ip = *local;
  }
  absl::StatusOr<std::array<uint8_t, 4>> ip = livox::ParseIpv4(host_ip);
  if (!ip.ok()) return ip.status();
  // Any local port: the sensor answers to the request's source
  // (docs/livox-mid360.md §1.1 suggests 56101, which a second program may
  // hold).
  absl::StatusOr<livox::UdpSocket> socket = livox::UdpSocket::Bind("0.0.0.0:0");
  if (!socket.ok()) return socket.status();
  char sensor_text[INET_ADDRSTRLEN];
  inet_ntop(AF_INET, &options.sensor.sin_addr, sensor_text, sizeof sensor_text);
  for (int attempt = 1; attempt <= options.attempts; ++attempt) {
    livox::DestinationCommand command;
    command.host_ip = *ip;
    command.host_port = options.host_port;
    command.seq_num = static_cast<uint32_t>(attempt);
    const std::vector<uint8_t> bytes = livox::EncodeDestinationCommand(command);
    if (log) {
      log(absl::StrCat("control: asking ", sensor_text, ":", ntohs(options.sensor.sin_port),
                       " to send point clouds to ", host_ip, ":", options.host_port, " and to sample (attempt ",
                       attempt, ")"));
    }
    if (absl::Status s = socket->SendTo(bytes, options.sensor); !s.ok()) return s;
    // Answers other than our ACK (late ACKs of an earlier attempt, noise)
    // are skipped until the attempt's time is up.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(options.timeout_ms);
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      absl::StatusOr<std::optional<std::vector<uint8_t>>> got = socket->Receive(static_cast<int>(left.count()));
      if (!got.ok()) return got.status();
      if (!got->has_value()) break;
      const absl::Status ack = livox::CheckSetParametersAck(**got, command.seq_num);
      if (absl::IsInvalidArgument(ack)) continue;  // not our ACK
      if (log) log(ack.ok() ? "control: the sensor acknowledged" : absl::StrCat("control: ", ack.ToString()));
      return ack;
    }
  }
  return absl::DeadlineExceededError(absl::StrCat("control: no ACK from ", sensor_text, " after ", options.attempts,
                                                  " attempts"));
}

}  // namespace uavtrack::client
