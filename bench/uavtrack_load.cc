// uavtrack_load: drives N concurrent perception sessions, each streaming
// 10 Hz Mid-360-sized scans from a simulated log over its own Process
// stream, and reports throughput, CPU per scan, latency from a scan sent to
// its frame received, lost frames and memory (the service's load bars;
// figures in bench/README.md).
//
// Each session is what a real client is: its own channel (one TCP
// connection), one bidirectional Process stream, a writer that sends on an
// absolute 10 Hz schedule and a reader that matches every frame to its scan
// by t_ns. The scans are simulated once and pre-encoded, so the measured
// work is the service's, not the simulator's.
#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "lib/cli/command_line.h"
#include "lib/config/detector_config.h"
#include "lib/sim/benchmark_frame.h"
#include "lib/sim/scenario.h"
#include "lib/sim/scenario_presets.h"
#include "lib/wire/scan_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/perception_server.h"
#include "server/perception_service_impl.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

ABSL_FLAG(int, sessions, 50, "Concurrent sessions, each with its own Process stream (and channel, see --channels).");
ABSL_FLAG(double, rate_hz, 10.0, "Scans per second per session (a Mid-360 frame is 100 ms: 10 Hz).");
ABSL_FLAG(absl::Duration, duration, absl::Seconds(60),
          "Measured time after the warm-up (e.g. 60s, 5m); the run lasts --warmup + --duration.");
ABSL_FLAG(absl::Duration, warmup, absl::Seconds(5),
          "Time from the first send that is excluded from latency, throughput, CPU and the start RSS.");
ABSL_FLAG(std::string, address, "",
          "host:port of a running uavtrack_server. Empty: start a PerceptionServer in this process on "
          "127.0.0.1:0 (CPU and RSS then include the server).");
ABSL_FLAG(int, server_pid, 0,
          "With --address: pid of the server process on this machine, to report its RSS and CPU "
          "(/proc/<pid>/status and stat) over the measured interval. 0: not reported.");
ABSL_FLAG(std::string, detector, "S1",
          "Detector preset of every session (O A B C D S1 S4 MR A_s B_s C_s); S1, the paper's best on its "
          "flight. Empty: the session default (the proto defaults: MR's clustering without Layer 3).");
ABSL_FLAG(int, scans, 100, "Distinct simulated scans to pre-generate; each session cycles through them.");
ABSL_FLAG(std::string, scenario, "flight",
          "Where the scans come from: a scenario preset (flight, sc1-occlusion, sc2-crossings, sc3-separated, "
          "sc4-moderate; their frames have 14-17k returns, the sky giving none), or courtyard: the detector "
          "benchmarks' frame, 20,000 returns, a new noise seed per scan, static observer.");
ABSL_FLAG(uint64_t, seed, 1, "Seed of the simulator's range noise.");
ABSL_FLAG(std::string, mocap_dir, UAVTRACK_SOURCE_DIR "/data/mocap",
          "Directory of the recorded flights that 'flight' and 'sc3-separated' replay.");
ABSL_FLAG(int, channels, 0,
          "gRPC channels (TCP connections) shared round-robin by the sessions. 0: one per session, as "
          "separate clients would have.");
ABSL_FLAG(absl::Duration, send_slack, absl::Milliseconds(5),
          "A scan whose send starts later than its deadline plus this counts as a missed send deadline (it is "
          "still sent, with its scheduled t_ns).");
ABSL_FLAG(absl::Duration, drain_timeout, absl::Seconds(10),
          "After the last send, how long to wait for outstanding frames before cancelling the streams.");
ABSL_FLAG(std::string, csv, "", "Optional file for one CSV row of results per session.");
ABSL_FLAG(bool, server_log, false, "In-process server: its session events on stderr (default: quiet).");
ABSL_FLAG(int, worker_threads, 0,
          "In-process server: threads that process scans (ServerOptions::worker_threads); 0: one per hardware "
          "thread, the server's default.");
ABSL_FLAG(bool, progress, true, "A progress line on stderr every 10 s.");

namespace uavtrack {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::nanoseconds;

// Not a preset: the detector benchmarks' 20,000-return frame (below).
constexpr char kCourtyard[] = "courtyard";

constexpr char kUsage[] =
    "uavtrack_load [--sessions 50] [--rate_hz 10] [--duration 60s] [--warmup 5s] [--address HOST:PORT]\n"
    "              [--detector S1] [--scenario flight] [--scans 100] [--channels 0] [--csv FILE]\n\n"
    "Load test of the perception service: N sessions, each streaming pre-encoded simulated Mid-360 scans\n"
    "at --rate_hz over its own Process stream, starting at staggered phases over one period. Reports on\n"
    "stdout: scans sent, frames received, lost frames, missed send deadlines, throughput, latency (scan send\n"
    "start to its frame received) p50/p90/p99/max, process CPU per scan, the server's own processing\n"
    "percentiles (GetStats) and RSS at the start (after the warm-up) and the end. Without --address it\n"
    "starts the server in-process; with --address the CPU and RSS are the load tool's own (add\n"
    "--server_pid for the server's). Exit status 0 when the run completed (whatever the figures), 1 on\n"
    "a usage or connection error.";

// ---------------------------------------------------------------------------
// Process figures.

double RusageCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

long MaxRssKb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// Current resident set, not the peak: /proc/self/statm's second field.
double CurrentRssMb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  if (!(statm >> size >> resident)) return -1.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
}

// VmRSS of another process, MB; negative when it cannot be read.
double ProcessRssMb(int pid) {
  std::ifstream status(absl::StrCat("/proc/", pid, "/status"));
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
    status.ignore(1 << 16, '\n');
  }
  return -1.0;
}

// utime + stime of another process, seconds; negative when unreadable.
double ProcessCpuSeconds(int pid) {
  std::ifstream stat(absl::StrCat("/proc/", pid, "/stat"));
  std::string line;
  if (!std::getline(stat, line)) return -1.0;
  // The command name may hold spaces: fields count from after its ')'.
  const size_t close = line.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::vector<std::string> fields;
  size_t pos = close + 2;
  while (pos < line.size()) {
    size_t end = line.find(' ', pos);
    if (end == std::string::npos) end = line.size();
    fields.push_back(line.substr(pos, end - pos));
    pos = end + 1;
  }
  // Field 3 is the state; utime and stime are fields 14 and 15 (1-based).
  if (fields.size() < 13) return -1.0;
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  return (std::stod(fields[11]) + std::stod(fields[12])) / ticks;
}

double ThreadCpuSeconds(std::thread& thread) {
  clockid_t clock;
  if (pthread_getcpuclockid(thread.native_handle(), &clock) != 0) return 0.0;
  timespec ts{};
  if (clock_gettime(clock, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

// Nearest-rank quantile of sorted values; 0 when empty.
double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const size_t rank = static_cast<size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * sorted.size()));
  return sorted[rank == 0 ? 0 : rank - 1];
}

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// ---------------------------------------------------------------------------
// The scans.

struct ScanSet {
  std::vector<v1::ProcessRequest> requests;  // each holds one encoded scan
  int min_points = 0, max_points = 0;
  double mean_points = 0.0;
  double mean_bytes = 0.0;  // serialized ScanMessage
  bool has_time_offsets = false, has_intensity = false;
};

// The courtyard frame of the detector benchmarks, a fresh noise seed per
// scan: every one of the 20,000 beams returns, where the scenario presets'
// frames lose the 25-30 % of beams that see sky.
absl::StatusOr<std::vector<sim::SimFrame>> CourtyardFrames(int count) {
  std::vector<sim::SimFrame> frames;
  for (int i = 0; i < count; ++i) {
    absl::StatusOr<sim::SimFrame> frame = sim::MakeBenchmarkFrame(absl::GetFlag(FLAGS_seed) + i);
    if (!frame.ok()) return frame.status();
    frames.push_back(*std::move(frame));
  }
  return frames;
}

absl::StatusOr<std::vector<sim::SimFrame>> ScenarioFrames() {
  if (absl::GetFlag(FLAGS_scenario) == kCourtyard) return CourtyardFrames(absl::GetFlag(FLAGS_scans));
  sim::PresetOptions preset;
  preset.mocap_dir = absl::GetFlag(FLAGS_mocap_dir);
  preset.num_scans = absl::GetFlag(FLAGS_scans);
  absl::StatusOr<sim::ScenarioSpec> spec = sim::MakeScenarioPreset(absl::GetFlag(FLAGS_scenario), preset);
  if (!spec.ok()) return spec.status();
  absl::StatusOr<sim::Scenario> scenario = sim::Scenario::Create(*std::move(spec), absl::GetFlag(FLAGS_seed));
  if (!scenario.ok()) return scenario.status();
  std::vector<sim::SimFrame> frames;
  for (int i = 0; i < scenario->num_scans(); ++i) {
    absl::StatusOr<sim::SimFrame> frame = scenario->Next();
    if (!frame.ok()) return frame.status();
    frames.push_back(*std::move(frame));
  }
  return frames;
}

absl::StatusOr<ScanSet> MakeScans() {
  absl::StatusOr<std::vector<sim::SimFrame>> frames = ScenarioFrames();
  if (!frames.ok()) return frames.status();
  ScanSet set;
  set.min_points = INT_MAX;
  double points = 0.0, bytes = 0.0;
  for (const sim::SimFrame& f : *frames) {
    const sim::SimFrame* frame = &f;
    const int n = static_cast<int>(frame->scan.points.size());
    set.min_points = std::min(set.min_points, n);
    set.max_points = std::max(set.max_points, n);
    points += n;
    v1::ProcessRequest request;
    *request.mutable_scan() = wire::EncodeScan(frame->scan, frame->sensor_pose);
    set.has_time_offsets |= !request.scan().time_offset_ns().empty();
    set.has_intensity |= !request.scan().intensity().empty();
    bytes += static_cast<double>(request.scan().ByteSizeLong());
    set.requests.push_back(std::move(request));
  }
  set.mean_points = points / set.requests.size();
  set.mean_bytes = bytes / set.requests.size();
  return set;
}

// What the server pays per scan before the detector sees it, timed here on
// the same messages (one core, no network): protobuf serialization and
// parsing of the ScanMessage, and wire::DecodeScan into library types.
struct CodecCost {
  double serialize_us = 0.0, parse_us = 0.0, decode_us = 0.0;
};

CodecCost MeasureCodec(const ScanSet& set) {
  CodecCost cost;
  std::string bytes;
  v1::ScanMessage parsed;
  size_t runs = 0;
  for (int pass = 0; pass < 3; ++pass) {
    for (const v1::ProcessRequest& request : set.requests) {
      const auto t0 = Clock::now();
      request.scan().SerializeToString(&bytes);
      const auto t1 = Clock::now();
      parsed.ParseFromString(bytes);
      const auto t2 = Clock::now();
      absl::StatusOr<wire::DecodedScan> decoded = wire::DecodeScan(parsed);
      const auto t3 = Clock::now();
      if (!decoded.ok()) continue;
      if (pass == 0) continue;  // warms the caches and the allocator
      cost.serialize_us += Ms(t1 - t0) * 1e3;
      cost.parse_us += Ms(t2 - t1) * 1e3;
      cost.decode_us += Ms(t3 - t2) * 1e3;
      ++runs;
    }
  }
  if (runs > 0) {
    cost.serialize_us /= runs;
    cost.parse_us /= runs;
    cost.decode_us /= runs;
  }
  return cost;
}

// ---------------------------------------------------------------------------
// One session: its stream, writer and reader.

struct Schedule {
  Clock::time_point measure_begin;  // end of the warm-up
  Clock::time_point stop;           // no deadline at or after it is sent
  nanoseconds period;
  // Ready once the end-of-run figures are taken: writers stay alive (and
  // their CPU clocks readable) until then.
  std::shared_future<void> end_taken;
};

class LoadSession {
 public:
  LoadSession(int index, std::shared_ptr<grpc::Channel> channel, int channel_index)
      : index_(index), channel_index_(channel_index), stub_(v1::PerceptionService::NewStub(channel)) {}

  int index() const { return index_; }
  int channel_index() const { return channel_index_; }
  const std::string& id() const { return id_; }

  absl::Status Create(const std::string& detector_preset) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::CreateSessionRequest request;
    if (!detector_preset.empty()) request.mutable_config()->mutable_detector()->set_preset(detector_preset);
    v1::CreateSessionResponse response;
    const grpc::Status status = stub_->CreateSession(&context, request, &response);
    if (!status.ok()) return ToAbsl(status, "CreateSession");
    id_ = response.session_id();
    token_ = response.access_token();
    return absl::OkStatus();
  }

  // Opens the Process stream and names the session in its first message.
  absl::Status Open() {
    Authorize(stream_context_);
    stream_ = stub_->Process(&stream_context_);
    v1::ProcessRequest first;
    first.mutable_session()->set_session_id(id_);
    if (!stream_->Write(first)) return absl::UnavailableError("Process: the stream closed on its first message");
    return absl::OkStatus();
  }

  // Starts the writer and the reader. The session's first deadline is
  // `start`; its scans carry t_ns = start_ns + k * period.
  void Run(const ScanSet& scans, const Schedule& schedule, Clock::time_point start, int64_t start_ns) {
    writer_ = std::thread([this, &scans, schedule, start, start_ns] { Write(scans, schedule, start, start_ns); });
    reader_ = std::thread([this] { Read(); });
  }

  // CPU of the writer and reader threads so far (0 once joined).
  double ThreadCpu() {
    double cpu = 0.0;
    if (writer_.joinable()) cpu += ThreadCpuSeconds(writer_);
    if (reader_.joinable()) cpu += ThreadCpuSeconds(reader_);
    return cpu;
  }

  bool reader_done() const { return reader_done_.load(); }
  void Cancel() { stream_context_.TryCancel(); }

  // Joins the threads and ends the stream; its status is kept.
  void Finish() {
    if (writer_.joinable()) writer_.join();
    if (reader_.joinable()) reader_.join();
    if (stream_ != nullptr) status_ = stream_->Finish();
  }

  // Closes the session; any error is kept for the report.
  void Close() {
    if (id_.empty()) return;
    grpc::ClientContext context;
    Authorize(context);
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::SessionRef ref;
    ref.set_session_id(id_);
    v1::CloseSessionResponse response;
    const grpc::Status status = stub_->CloseSession(&context, ref, &response);
    if (!status.ok()) close_error_ = ToAbsl(status, "CloseSession").ToString();
  }

  void FetchStatsAndClose() {
    {
      grpc::ClientContext context;
      Authorize(context);
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
      v1::SessionRef ref;
      ref.set_session_id(id_);
      const grpc::Status status = stub_->GetStats(&context, ref, &stats_);
      if (!status.ok()) stats_error_ = ToAbsl(status, "GetStats").ToString();
    }
    Close();
  }

  // Results, read after Finish.
  struct Result {
    int64_t sent = 0, received = 0, lost = 0;
    int64_t measured_sent = 0, measured_received = 0, measured_lost = 0;
    int64_t unexpected = 0, misses = 0, measured_misses = 0;
    std::vector<double> latency_ms;   // measured scans, send start to frame received
    std::vector<double> lateness_ms;  // measured scans, send start minus deadline
    std::vector<double> write_ms;     // measured scans, time inside Write
  };
  Result TakeResult() {
    absl::MutexLock lock(&mutex_);
    Result r;
    r.sent = sent_;
    r.received = received_;
    r.measured_sent = measured_sent_;
    r.measured_received = measured_received_;
    r.unexpected = unexpected_;
    r.misses = misses_;
    r.measured_misses = measured_misses_;
    for (const auto& [t_ns, pending] : pending_) {
      ++r.lost;
      r.measured_lost += pending.measured;
    }
    r.latency_ms = latency_ms_;
    r.lateness_ms = lateness_ms_;
    r.write_ms = write_ms_;
    return r;
  }

  // Progress: counters and the latencies recorded since the previous call.
  void Poll(int64_t* sent, int64_t* received, std::vector<double>* new_latencies) {
    absl::MutexLock lock(&mutex_);
    *sent += sent_;
    *received += received_;
    new_latencies->insert(new_latencies->end(), latency_ms_.begin() + polled_, latency_ms_.end());
    polled_ = latency_ms_.size();
  }

  const grpc::Status& status() const { return status_; }
  const v1::SessionStatsMessage& stats() const { return stats_; }
  const std::string& stats_error() const { return stats_error_; }
  const std::string& close_error() const { return close_error_; }
  bool write_failed() const { return write_failed_; }

 private:
  struct Pending {
    Clock::time_point sent;
    bool measured;
  };

  static absl::Status ToAbsl(const grpc::Status& status, absl::string_view call) {
    return absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                        absl::StrCat(call, ": ", status.error_message()));
  }

  void Authorize(grpc::ClientContext& context) const {
    context.AddMetadata(wire::kAuthorizationKey, absl::StrCat(wire::kBearerPrefix, token_));
  }

  void Write(const ScanSet& scans, const Schedule& schedule, Clock::time_point start, int64_t start_ns) {
    const size_t count = scans.requests.size();
    v1::ProcessRequest request;
    for (int64_t k = 0;; ++k) {
      const Clock::time_point deadline = start + k * schedule.period;
      if (deadline >= schedule.stop) break;
      // Built before the deadline: the copy of ~400 kB is the client's
      // preparation, not part of the send.
      request = scans.requests[k % count];
      const int64_t t_ns = start_ns + k * schedule.period.count();
      request.mutable_scan()->set_t_ns(t_ns);
      std::this_thread::sleep_until(deadline);
      const Clock::time_point now = Clock::now();
      const bool measured = deadline >= schedule.measure_begin;
      {
        absl::MutexLock lock(&mutex_);
        // Late sends are sent anyway, with their scheduled t_ns, and
        // counted: a behind writer must show, not catch up silently.
        if (now - deadline > slack_) {
          ++misses_;
          measured_misses_ += measured;
        }
        if (measured) lateness_ms_.push_back(Ms(now - deadline));
        pending_[t_ns] = Pending{now, measured};
      }
      if (!stream_->Write(request)) {
        absl::MutexLock lock(&mutex_);
        pending_.erase(t_ns);  // never sent
        write_failed_ = true;
        break;
      }
      const Clock::time_point written = Clock::now();
      absl::MutexLock lock(&mutex_);
      ++sent_;
      measured_sent_ += measured;
      // How long Write held the writer: long when gRPC's flow control or a
      // busy transport makes it wait.
      if (measured) write_ms_.push_back(Ms(written - now));
    }
    schedule.end_taken.wait();
    stream_->WritesDone();
  }

  void Read() {
    v1::TrackFrame frame;
    while (stream_->Read(&frame)) {
      const Clock::time_point now = Clock::now();
      absl::MutexLock lock(&mutex_);
      const auto it = pending_.find(frame.t_ns());
      if (it == pending_.end()) {
        ++unexpected_;
        continue;
      }
      ++received_;
      if (it->second.measured) {
        ++measured_received_;
        latency_ms_.push_back(Ms(now - it->second.sent));
      }
      pending_.erase(it);
    }
    reader_done_ = true;
  }

  const int index_;
  const int channel_index_;
  const nanoseconds slack_ = absl::ToChronoNanoseconds(absl::GetFlag(FLAGS_send_slack));
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
  std::string id_, token_;
  grpc::ClientContext stream_context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::ProcessRequest, v1::TrackFrame>> stream_;
  std::thread writer_, reader_;
  std::atomic<bool> reader_done_{false};
  bool write_failed_ = false;  // the writer's, read after join
  grpc::Status status_;
  v1::SessionStatsMessage stats_;
  std::string stats_error_, close_error_;

  absl::Mutex mutex_;
  std::unordered_map<int64_t, Pending> pending_ ABSL_GUARDED_BY(mutex_);
  int64_t sent_ ABSL_GUARDED_BY(mutex_) = 0, received_ ABSL_GUARDED_BY(mutex_) = 0;
  int64_t measured_sent_ ABSL_GUARDED_BY(mutex_) = 0, measured_received_ ABSL_GUARDED_BY(mutex_) = 0;
  int64_t unexpected_ ABSL_GUARDED_BY(mutex_) = 0, misses_ ABSL_GUARDED_BY(mutex_) = 0;
  int64_t measured_misses_ ABSL_GUARDED_BY(mutex_) = 0;
  std::vector<double> latency_ms_ ABSL_GUARDED_BY(mutex_), lateness_ms_ ABSL_GUARDED_BY(mutex_),
      write_ms_ ABSL_GUARDED_BY(mutex_);
  size_t polled_ ABSL_GUARDED_BY(mutex_) = 0;
};

std::string Describe(const grpc::Status& status) {
  if (status.ok()) return "OK";
  return absl::StrCat(absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code())), ": ",
                      status.error_message());
}

// A channel of its own: gRPC otherwise shares one connection among
// channels with equal arguments (the global subchannel pool).
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target, int index) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  args.SetInt("uavtrack.load.channel", index);
  args.SetMaxReceiveMessageSize(-1);
  return grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
}

absl::Status CheckFlags() {
  if (absl::GetFlag(FLAGS_sessions) < 1) return absl::InvalidArgumentError("--sessions must be >= 1");
  const double rate = absl::GetFlag(FLAGS_rate_hz);
  if (!(rate > 0.0 && rate <= 1000.0)) return absl::InvalidArgumentError("--rate_hz must be in (0, 1000]");
  if (absl::GetFlag(FLAGS_duration) <= absl::ZeroDuration() ||
      absl::GetFlag(FLAGS_duration) == absl::InfiniteDuration()) {
    return absl::InvalidArgumentError("--duration must be positive and finite");
  }
  if (absl::GetFlag(FLAGS_warmup) < absl::ZeroDuration() || absl::GetFlag(FLAGS_warmup) == absl::InfiniteDuration()) {
    return absl::InvalidArgumentError("--warmup must be >= 0 and finite");
  }
  if (absl::GetFlag(FLAGS_scans) < 1) return absl::InvalidArgumentError("--scans must be >= 1");
  if (absl::GetFlag(FLAGS_channels) < 0) return absl::InvalidArgumentError("--channels must be >= 0");
  if (absl::GetFlag(FLAGS_server_pid) != 0 && absl::GetFlag(FLAGS_address).empty()) {
    return absl::InvalidArgumentError("--server_pid needs --address (the in-process server is this process)");
  }
  if (const std::string preset = absl::GetFlag(FLAGS_detector); !preset.empty()) {
    if (absl::Status s = config::DetectorPreset(preset).status(); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--detector: ", s.message()));
    }
  }
  return absl::OkStatus();
}

struct Snapshot {
  double cpu_s = 0.0;          // this process
  double client_cpu_s = 0.0;   // the sessions' writer and reader threads
  double rss_mb = 0.0;
  double server_cpu_s = -1.0;  // --server_pid
  double server_rss_mb = -1.0;
};

Snapshot Take(std::vector<std::unique_ptr<LoadSession>>& sessions, int server_pid) {
  Snapshot s;
  s.cpu_s = RusageCpuSeconds();
  for (auto& session : sessions) s.client_cpu_s += session->ThreadCpu();
  s.rss_mb = CurrentRssMb();
  if (server_pid > 0) {
    s.server_cpu_s = ProcessCpuSeconds(server_pid);
    s.server_rss_mb = ProcessRssMb(server_pid);
  }
  return s;
}

// The run's shape, from the flags (checked by CheckFlags).
struct LoadSettings {
  int sessions = 0;
  std::string detector;
  int server_pid = 0;
  double rate = 0.0;
  nanoseconds period{0};
  absl::Duration warmup, duration;
};

LoadSettings SettingsFromFlags() {
  LoadSettings s;
  s.sessions = absl::GetFlag(FLAGS_sessions);
  s.detector = absl::GetFlag(FLAGS_detector);
  s.server_pid = absl::GetFlag(FLAGS_server_pid);
  s.rate = absl::GetFlag(FLAGS_rate_hz);
  s.period = nanoseconds(static_cast<int64_t>(std::llround(1e9 / s.rate)));
  s.warmup = absl::GetFlag(FLAGS_warmup);
  s.duration = absl::GetFlag(FLAGS_duration);
  return s;
}

// Phase 1: the scans, simulated and encoded once.
absl::StatusOr<ScanSet> SimulateScans() {
  const auto sim_begin = Clock::now();
  absl::StatusOr<ScanSet> scans = MakeScans();
  if (!scans.ok()) return scans.status();
  std::fprintf(stderr, "simulated %zu scans of '%s' in %.1f s: %d-%d points (mean %.0f), %.0f kB per message%s%s\n",
               scans->requests.size(), absl::GetFlag(FLAGS_scenario).c_str(), Ms(Clock::now() - sim_begin) / 1e3,
               scans->min_points, scans->max_points, scans->mean_points, scans->mean_bytes / 1e3,
               scans->has_intensity ? ", with intensity" : "", scans->has_time_offsets ? ", with time offsets" : "");
  return scans;
}

// Phase 2: the server, in-process (when --address is empty) or the one at
// --address.
struct ServerTarget {
  std::unique_ptr<server::PerceptionServer> in_process;
  std::string address;
};

absl::StatusOr<ServerTarget> StartOrFindServer(int sessions) {
  ServerTarget server;
  server.address = absl::GetFlag(FLAGS_address);
  if (!server.address.empty()) return server;
  server::ServerOptions options;
  options.address = "127.0.0.1:0";
  options.max_sessions = std::max(sessions, options.max_sessions);
  if (!absl::GetFlag(FLAGS_server_log)) options.log = [](absl::string_view) {};
  options.worker_threads = absl::GetFlag(FLAGS_worker_threads);
  absl::StatusOr<std::unique_ptr<server::PerceptionServer>> started = server::PerceptionServer::Start(options);
  if (!started.ok()) return started.status();
  server.in_process = *std::move(started);
  server.address = absl::StrCat("127.0.0.1:", server.in_process->port());
  return server;
}

// Phase 3: the channels, the sessions and their streams.
struct Fleet {
  std::vector<std::shared_ptr<grpc::Channel>> channels;
  std::vector<std::unique_ptr<LoadSession>> sessions;
};

absl::Status OpenSessions(const std::string& target, const LoadSettings& settings, Fleet& fleet) {
  const int n = settings.sessions;
  const int num_channels = absl::GetFlag(FLAGS_channels) == 0 ? n : std::min(n, absl::GetFlag(FLAGS_channels));
  for (int c = 0; c < num_channels; ++c) fleet.channels.push_back(MakeChannel(target, c));
  if (!fleet.channels[0]->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(5))) {
    return absl::UnavailableError(
        absl::StrCat("cannot reach a uavtrack_server at ", target, " within 5 s (is it running? --address is host:port)"));
  }
  // On a failed start, the sessions made so far must not linger on a shared
  // server until its idle expiry.
  auto abandon = [&](int index, const absl::Status& s) {
    for (auto& session : fleet.sessions) session->Close();
    return absl::Status(s.code(), absl::StrCat("session ", index, " at ", target, ": ", s.message()));
  };
  for (int i = 0; i < n; ++i) {
    fleet.sessions.push_back(std::make_unique<LoadSession>(i, fleet.channels[i % num_channels], i % num_channels));
    if (absl::Status s = fleet.sessions.back()->Create(settings.detector); !s.ok()) return abandon(i, s);
  }
  for (auto& session : fleet.sessions) {
    if (absl::Status s = session->Open(); !s.ok()) return abandon(session->index(), s);
  }
  return absl::OkStatus();
}

// Phase 4: the schedule, session i starting i/N of a period after the first
// at t0, 300 ms from now.
Schedule StartSessions(Fleet& fleet, const ScanSet& scans, const LoadSettings& settings,
                       std::shared_future<void> end_taken, Clock::time_point& t0) {
  t0 = Clock::now() + std::chrono::milliseconds(300);
  const int64_t t0_ns =
      std::chrono::duration_cast<nanoseconds>((std::chrono::system_clock::now() + std::chrono::milliseconds(300))
                                                  .time_since_epoch())
          .count();
  Schedule schedule;
  schedule.end_taken = std::move(end_taken);
  schedule.period = settings.period;
  schedule.measure_begin = t0 + absl::ToChronoNanoseconds(settings.warmup);
  schedule.stop = schedule.measure_begin + absl::ToChronoNanoseconds(settings.duration);
  const int n = settings.sessions;
  for (int i = 0; i < n; ++i) {
    const nanoseconds offset = settings.period * i / n;
    fleet.sessions[i]->Run(scans, schedule, t0 + offset, t0_ns + offset.count());
  }
  return schedule;
}

// Phase 5's progress: the figures since the previous poll, on stderr with
// --progress.
class Poller {
 public:
  Poller(std::vector<std::unique_ptr<LoadSession>>& sessions, int server_pid, Clock::time_point t0)
      : sessions_(sessions), server_pid_(server_pid), t0_(t0), last_(Take(sessions, server_pid)) {}

  void Poll(const char* what, Clock::time_point now) {
    int64_t sent = 0, received = 0;
    std::vector<double> latencies;
    for (auto& session : sessions_) session->Poll(&sent, &received, &latencies);
    std::sort(latencies.begin(), latencies.end());
    const Snapshot snap = Take(sessions_, server_pid_);
    const double wall = std::chrono::duration<double>(now - last_time_).count();
    std::string server_part;
    if (server_pid_ > 0) {
      server_part = absl::StrFormat(", server cpu %.0f%% rss %.0f MB",
                                    100 * (snap.server_cpu_s - last_.server_cpu_s) / wall, snap.server_rss_mb);
    }
    if (progress_) {
      const std::string latency_part =
          latencies.empty() ? std::string("no measured frames")
                            : absl::StrFormat("latency p50 %.2f p99 %.2f max %.2f ms", Quantile(latencies, 0.5),
                                              Quantile(latencies, 0.99), latencies.back());
      std::fprintf(stderr, "  %st=%5.0fs sent %" PRId64 " received %" PRId64 " in flight %" PRId64
                   ", last %.0fs: %s, cpu %.0f%% (of one core), rss %.0f MB%s\n",
                   what, std::chrono::duration<double>(now - t0_).count(), sent, received, sent - received, wall,
                   latency_part.c_str(), 100 * (snap.cpu_s - last_.cpu_s) / wall, snap.rss_mb, server_part.c_str());
    }
    last_ = snap;
    last_time_ = now;
  }

  const Snapshot& last() const { return last_; }

 private:
  std::vector<std::unique_ptr<LoadSession>>& sessions_;
  const int server_pid_;
  const Clock::time_point t0_;
  const bool progress_ = absl::GetFlag(FLAGS_progress);
  Snapshot last_;
  Clock::time_point last_time_ = Clock::now();
};

// The process figures at the start (after the warm-up) and the end of the
// measured interval.
struct Measurement {
  Snapshot begin, end;
  long maxrss_begin_kb = 0, maxrss_end_kb = 0;
};

// Phase 5: measure, with a progress line every 10 s; `end_taken` is set once
// the end figures are taken.
Measurement Measure(Fleet& fleet, const Schedule& schedule, Clock::time_point t0, int server_pid,
                    std::promise<void>& end_taken) {
  Poller poller(fleet.sessions, server_pid, t0);
  std::this_thread::sleep_until(schedule.measure_begin);
  poller.Poll("warm-up ", Clock::now());
  Measurement m;
  m.begin = poller.last();
  m.maxrss_begin_kb = MaxRssKb();
  for (Clock::time_point next = schedule.measure_begin + std::chrono::seconds(10); next < schedule.stop;
       next += std::chrono::seconds(10)) {
    std::this_thread::sleep_until(next);
    poller.Poll("", Clock::now());
  }
  std::this_thread::sleep_until(schedule.stop);
  m.end = Take(fleet.sessions, server_pid);
  m.maxrss_end_kb = MaxRssKb();
  end_taken.set_value();
  return m;
}

// Phase 6: every sent scan's frame, or cancel after --drain_timeout; then
// the streams end and the sessions close. Returns the sessions cancelled.
int Drain(Fleet& fleet) {
  const Clock::time_point drain_deadline = Clock::now() + absl::ToChronoNanoseconds(absl::GetFlag(FLAGS_drain_timeout));
  int cancelled = 0;
  while (true) {
    const bool all_done =
        std::all_of(fleet.sessions.begin(), fleet.sessions.end(), [](auto& s) { return s->reader_done(); });
    if (all_done) break;
    if (Clock::now() >= drain_deadline) {
      for (auto& session : fleet.sessions) {
        if (!session->reader_done()) {
          session->Cancel();
          ++cancelled;
        }
      }
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto& session : fleet.sessions) session->Finish();
  for (auto& session : fleet.sessions) session->FetchStatsAndClose();
  return cancelled;
}

// Phase 7: the sessions' results summed, their samples pooled and sorted.
struct Totals {
  int64_t sent = 0, received = 0, lost = 0, msent = 0, mreceived = 0, mlost = 0, unexpected = 0, misses = 0,
          mmisses = 0;
  std::vector<double> latency, lateness, write_time, server_p50, server_p99;
  int bad_status = 0, write_failures = 0;
  int64_t server_scans = 0, server_rejected = 0, server_late = 0;
  std::vector<std::string> csv_rows;  // one per session, for --csv
};

// A session's --csv row; r.latency_ms sorted.
std::string CsvRow(const LoadSession& session, const LoadSession::Result& r) {
  return absl::StrFormat(
      "%d,%s,%d,%d,%d,%d,%d,%d,%d,%d,%d,%d,%.3f,%.3f,%.3f,%d,%d,%.1f,%.1f,\"%s\"", session.index(), session.id(),
      session.channel_index(), r.sent, r.received, r.lost, r.measured_sent, r.measured_received, r.measured_lost,
      r.misses, r.measured_misses, r.unexpected, Quantile(r.latency_ms, 0.5), Quantile(r.latency_ms, 0.99),
      r.latency_ms.empty() ? 0.0 : r.latency_ms.back(), session.stats().scans(), session.stats().rejected_scans(),
      session.stats().processing_us_p50(), session.stats().processing_us_p99(),
      Describe(session.status()) + (session.stats_error().empty() ? "" : "; " + session.stats_error()) +
          (session.close_error().empty() ? "" : "; " + session.close_error()));
}

// The first five streams that ended badly are named on stderr.
Totals AddUp(Fleet& fleet) {
  Totals t;
  for (auto& session : fleet.sessions) {
    LoadSession::Result r = session->TakeResult();
    t.sent += r.sent;
    t.received += r.received;
    t.lost += r.lost;
    t.msent += r.measured_sent;
    t.mreceived += r.measured_received;
    t.mlost += r.measured_lost;
    t.unexpected += r.unexpected;
    t.misses += r.misses;
    t.mmisses += r.measured_misses;
    std::sort(r.latency_ms.begin(), r.latency_ms.end());
    t.latency.insert(t.latency.end(), r.latency_ms.begin(), r.latency_ms.end());
    t.lateness.insert(t.lateness.end(), r.lateness_ms.begin(), r.lateness_ms.end());
    t.write_time.insert(t.write_time.end(), r.write_ms.begin(), r.write_ms.end());
    t.bad_status += !session->status().ok();
    t.write_failures += session->write_failed();
    if (session->stats_error().empty()) {
      t.server_p50.push_back(session->stats().processing_us_p50());
      t.server_p99.push_back(session->stats().processing_us_p99());
      t.server_scans += session->stats().scans();
      t.server_rejected += session->stats().rejected_scans();
      t.server_late += session->stats().late_scans();
    }
    t.csv_rows.push_back(CsvRow(*session, r));
    if (!session->status().ok() && t.bad_status <= 5) {
      std::fprintf(stderr, "session %d: stream ended %s\n", session->index(), Describe(session->status()).c_str());
    }
  }
  for (std::vector<double>* samples : {&t.latency, &t.lateness, &t.write_time, &t.server_p50, &t.server_p99}) {
    std::sort(samples->begin(), samples->end());
  }
  return t;
}

// What the report says besides the totals.
struct RunFacts {
  const LoadSettings& settings;
  const ServerTarget& server;
  int num_channels;
  const ScanSet& scans;
  const CodecCost& codec;
  const Measurement& measurement;
  int cancelled;
};

void PrintReport(const RunFacts& f, const Totals& t) {
  const LoadSettings& s = f.settings;
  const bool in_process = f.server.in_process != nullptr;
  const double measured_s = absl::ToDoubleSeconds(s.duration);
  const Snapshot& begin = f.measurement.begin;
  const Snapshot& end = f.measurement.end;
  const double cpu = end.cpu_s - begin.cpu_s;
  const double client_cpu = end.client_cpu_s - begin.client_cpu_s;
  const double measured_scans = static_cast<double>(t.msent);
  const unsigned cores = std::thread::hardware_concurrency();

  std::printf("uavtrack_load: %d sessions x %.3g Hz, %s measured after %s warm-up, %s server at %s, %d channel(s)\n",
              s.sessions, s.rate, absl::FormatDuration(s.duration).c_str(), absl::FormatDuration(s.warmup).c_str(),
              in_process ? "in-process" : "external", f.server.address.c_str(), f.num_channels);
  std::printf("scans: scenario %s, %zu distinct, %d-%d points (mean %.0f), %.0f kB per message; detector %s\n",
              absl::GetFlag(FLAGS_scenario).c_str(), f.scans.requests.size(), f.scans.min_points, f.scans.max_points,
              f.scans.mean_points, f.scans.mean_bytes / 1e3,
              s.detector.empty() ? "(session default)" : s.detector.c_str());
  std::printf("codec per scan, one thread, before the run: protobuf serialize %.0f us, parse %.0f us, "
              "wire::DecodeScan %.0f us\n",
              f.codec.serialize_us, f.codec.parse_us, f.codec.decode_us);
  std::printf("sent %" PRId64 " (measured %" PRId64 "), frames received %" PRId64 " (measured %" PRId64
              "), lost %" PRId64 " (measured %" PRId64 "), unexpected frames %" PRId64 "\n",
              t.sent, t.msent, t.received, t.mreceived, t.lost, t.mlost, t.unexpected);
  std::printf("streams: %d not OK, %d write failures, %d cancelled after the drain timeout\n", t.bad_status,
              t.write_failures, f.cancelled);
  std::printf("send deadlines missed (> %s late): %" PRId64 " (measured %" PRId64
              "); measured send lateness p50 %.3f p99 %.3f max %.3f ms\n",
              absl::FormatDuration(absl::GetFlag(FLAGS_send_slack)).c_str(), t.misses, t.mmisses,
              Quantile(t.lateness, 0.5), Quantile(t.lateness, 0.99), t.lateness.empty() ? 0.0 : t.lateness.back());
  std::printf("time inside Write: p50 %.3f p99 %.3f max %.3f ms\n", Quantile(t.write_time, 0.5),
              Quantile(t.write_time, 0.99), t.write_time.empty() ? 0.0 : t.write_time.back());
  std::printf("throughput: %.1f scans/s, %.2f Mpoints/s\n", measured_scans / measured_s,
              measured_scans / measured_s * f.scans.mean_points / 1e6);
  std::printf("latency (scan send start to frame received, %zu frames): p50 %.2f p90 %.2f p99 %.2f max %.2f ms\n",
              t.latency.size(), Quantile(t.latency, 0.5), Quantile(t.latency, 0.9), Quantile(t.latency, 0.99),
              t.latency.empty() ? 0.0 : t.latency.back());
  std::printf("server processing (GetStats, latest <=1024 scans per session, %zu sessions): p50 median %.0f us "
              "[%.0f-%.0f], p99 median %.0f us, max %.0f us; server counted %" PRId64 " scans, %" PRId64
              " rejected, %" PRId64 " late\n",
              t.server_p50.size(), Quantile(t.server_p50, 0.5), t.server_p50.empty() ? 0.0 : t.server_p50.front(),
              t.server_p50.empty() ? 0.0 : t.server_p50.back(), Quantile(t.server_p99, 0.5),
              t.server_p99.empty() ? 0.0 : t.server_p99.back(), t.server_scans, t.server_rejected, t.server_late);
  std::printf("cpu (%s, getrusage): %.2f ms per scan, %.0f%% of one core (%u cores)\n",
              in_process ? "whole process: client and server" : "the load tool only",
              measured_scans > 0 ? 1e3 * cpu / measured_scans : 0.0, 100 * cpu / measured_s, cores);
  std::printf("  of which the sessions' writer and reader threads: %.2f ms per scan\n",
              measured_scans > 0 ? 1e3 * client_cpu / measured_scans : 0.0);
  if (s.server_pid > 0) {
    std::printf("server pid %d: cpu %.2f ms per scan, %.0f%% of one core; rss %.1f MB at start, %.1f MB at end\n",
                s.server_pid, measured_scans > 0 ? 1e3 * (end.server_cpu_s - begin.server_cpu_s) / measured_scans : 0.0,
                100 * (end.server_cpu_s - begin.server_cpu_s) / measured_s, begin.server_rss_mb, end.server_rss_mb);
  }
  std::printf("rss (%s): %.1f MB at start (after warm-up), %.1f MB at end; peak %.1f MB then %.1f MB\n",
              in_process ? "client and server" : "the load tool only", begin.rss_mb, end.rss_mb,
              f.measurement.maxrss_begin_kb / 1024.0, f.measurement.maxrss_end_kb / 1024.0);
}

absl::Status WriteCsv(const std::string& path, const std::vector<std::string>& rows) {
  std::ofstream out(path);
  out << "session,session_id,channel,sent,received,lost,measured_sent,measured_received,measured_lost,"
         "send_misses,measured_send_misses,unexpected,latency_p50_ms,latency_p99_ms,latency_max_ms,server_scans,server_rejected,"
         "server_processing_p50_us,server_processing_p99_us,status\n";
  for (const std::string& row : rows) out << row << "\n";
  if (!out) return absl::UnavailableError(absl::StrCat("--csv: cannot write \"", path, "\""));
  return absl::OkStatus();
}

absl::Status Run() {
  if (absl::Status s = CheckFlags(); !s.ok()) return s;
  const LoadSettings settings = SettingsFromFlags();
  absl::StatusOr<ScanSet> scans = SimulateScans();
  if (!scans.ok()) return scans.status();
  const CodecCost codec = MeasureCodec(*scans);
  absl::StatusOr<ServerTarget> server = StartOrFindServer(settings.sessions);
  if (!server.ok()) return server.status();
  Fleet fleet;
  if (absl::Status s = OpenSessions(server->address, settings, fleet); !s.ok()) return s;

  std::promise<void> end_taken;
  Clock::time_point t0;
  const Schedule schedule = StartSessions(fleet, *scans, settings, end_taken.get_future().share(), t0);
  const int num_channels = static_cast<int>(fleet.channels.size());
  std::fprintf(stderr, "%d sessions on %d channel(s) to %s%s, %.3g Hz each, warm-up %s, measuring %s\n",
               settings.sessions, num_channels, server->address.c_str(),
               server->in_process ? " (in-process server)" : "", settings.rate,
               absl::FormatDuration(settings.warmup).c_str(), absl::FormatDuration(settings.duration).c_str());
  const Measurement measurement = Measure(fleet, schedule, t0, settings.server_pid, end_taken);
  const int cancelled = Drain(fleet);

  const Totals totals = AddUp(fleet);
  PrintReport({settings, *server, num_channels, *scans, codec, measurement, cancelled}, totals);
  if (const std::string path = absl::GetFlag(FLAGS_csv); !path.empty()) {
    if (absl::Status s = WriteCsv(path, totals.csv_rows); !s.ok()) return s;
  }
  if (server->in_process) server->in_process->Shutdown();
  return absl::OkStatus();
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, uavtrack::kUsage);
  // As uavtrack_server does (server/main.cc): the in-process server is
  // measured as it runs in production, without absl's deadlock detection.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  if (absl::Status s = uavtrack::Run(); !s.ok()) return uavtrack::cli::ReportError(s);
  return 0;
}
