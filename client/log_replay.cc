#include "client/log_replay.h"

#include <chrono>
#include <thread>
#include <utility>

#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"

namespace uavtrack::client {
namespace {

// Waits until scan `i` is due at `options.speed` after `start` (a steady
// clock: the pace survives a wall-clock step); false when the replay was
// stopped meanwhile.
bool WaitForScan(const ScanSource& source, size_t i, const ReplayOptions& options,
                 std::chrono::steady_clock::time_point start) {
  if (options.stop != nullptr && options.stop->HasBeenNotified()) return false;
  if (options.speed <= 0) return true;
  const double offset_s = static_cast<double>(source.TimeNs(i) - source.TimeNs(0)) * 1e-9 / options.speed;
  const auto due =
      start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(offset_s));
  if (options.stop == nullptr) {
    std::this_thread::sleep_until(due);
    return true;
  }
  return !options.stop->WaitForNotificationWithTimeout(absl::FromChrono(due - std::chrono::steady_clock::now()));
}

// Frames of several sensors at one instant share one tracker step: its
// tracks once, in time order.
std::vector<TrackEstimate> TracksOf(const std::vector<v1::TrackFrame>& frames) {
  std::vector<TrackEstimate> tracks;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (k > 0 && frames[k].t_ns() == frames[k - 1].t_ns()) continue;
    for (TrackEstimate& t : wire::DecodeTracks(frames[k])) tracks.push_back(std::move(t));
  }
  return tracks;
}

}  // namespace

absl::StatusOr<ReplayResult> ReplayScans(v1::PerceptionService::Stub& stub, const SessionTicket& ticket,
                                         const ScanSource& source, const ReplayOptions& options) {
  grpc::ClientContext context;
  Authorize(context, ticket);
  std::unique_ptr<grpc::ClientReaderWriter<v1::ProcessRequest, v1::TrackFrame>> stream = stub.Process(&context);
  ReplayResult result;
  // Frames are read on their own thread: with several sensors a scan's
  // frame may come only after later scans were sent.
  absl::Notification all_read;
  std::thread reader([&] {
    v1::TrackFrame frame;
    while (stream->Read(&frame)) result.frames.push_back(frame);
    all_read.Notify();
  });
  absl::Status failure;
  v1::ProcessRequest request;
  request.mutable_session()->set_session_id(ticket.session_id);
  bool open = stream->Write(request);
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; open && i < source.size(); ++i) {
    absl::StatusOr<PosedScan> posed = source.Read(i);
    if (!posed.ok()) {
      failure = posed.status();
      break;
    }
    if (!options.sensor_id.empty()) posed->scan.sensor_id = options.sensor_id;
    if (!WaitForScan(source, i, options, start)) {
      result.interrupted = true;
      break;
    }
    *request.mutable_scan() = wire::EncodeScan(posed->scan, posed->pose);
    open = stream->Write(request);
    if (open) ++result.scans_sent;
    if (options.progress) options.progress({result.scans_sent, source.size(), 0});
  }
  if (!failure.ok()) context.TryCancel();
  stream->WritesDone();
  // The server answers the scans it has and then ends the stream; an
  // interrupted replay waits for that only so long.
  if (result.interrupted && !all_read.WaitForNotificationWithTimeout(options.drain_timeout)) context.TryCancel();
  reader.join();
  const grpc::Status status = stream->Finish();
  if (!failure.ok()) return failure;
  if (!status.ok() && !result.interrupted) {
    return FromGrpc(status, "Process (after " + std::to_string(result.scans_sent) + " scans sent)");
  }
  result.tracks = TracksOf(result.frames);
  return result;
}

}  // namespace uavtrack::client
