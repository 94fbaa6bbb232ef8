#include "client/log_replay.h"

#include <chrono>
#include <thread>
#include <utility>

#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"

namespace uavtrack::client {

absl::StatusOr<ReplayResult> ReplayScans(v1::PerceptionService::Stub& stub, const SessionTicket& ticket,
                                         const ScanSource& source, const ReplayOptions& options) {
  grpc::ClientContext context;
  Authorize(context, ticket);
  std::unique_ptr<grpc::ClientReaderWriter<v1::ProcessRequest, v1::TrackFrame>> stream = stub.Process(&context);
  ReplayResult result;
  // Frames are read on their own thread: with several sensors a scan's
  // frame may come only after later scans were sent.
  std::thread reader([&] {
    v1::TrackFrame frame;
    while (stream->Read(&frame)) result.frames.push_back(frame);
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
    if (options.speed > 0) {
      const double offset_s = static_cast<double>(source.TimeNs(i) - source.TimeNs(0)) * 1e-9 / options.speed;
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double>(offset_s)));
    }
    *request.mutable_scan() = wire::EncodeScan(posed->scan, posed->pose);
    open = stream->Write(request);
    if (open) ++result.scans_sent;
    if (options.progress) options.progress({result.scans_sent, source.size(), 0});
  }
  if (!failure.ok()) context.TryCancel();
  stream->WritesDone();
  reader.join();
  const grpc::Status status = stream->Finish();
  if (!failure.ok()) return failure;
  if (!status.ok()) {
    return FromGrpc(status, "Process (after " + std::to_string(result.scans_sent) + " scans sent)");
  }
  // Frames of several sensors at one instant share one tracker step: its
  // tracks once.
  for (size_t k = 0; k < result.frames.size(); ++k) {
    if (k > 0 && result.frames[k].t_ns() == result.frames[k - 1].t_ns()) continue;
    for (TrackEstimate& t : wire::DecodeTracks(result.frames[k])) result.tracks.push_back(std::move(t));
  }
  return result;
}

}  // namespace uavtrack::client
