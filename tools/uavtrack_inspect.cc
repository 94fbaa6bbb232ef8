// uavtrack_inspect: what an input is before a run: its format (told by
// content, as --log tells it), its scans or frames, their time span and
// rate, whether it has poses and ground truth, and the command that reads
// it.
#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/cli/command_line.h"
#include "lib/core/status_macros.h"
#include "lib/core/time.h"
#include "lib/io/recorded_log.h"
#include "lib/io/text_file.h"
#include "lib/livox/capture_log.h"
#include "lib/livox/frame_assembler.h"
#include "lib/livox/packet_file.h"
#include "lib/livox/pcap_file.h"

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_inspect PATH [PATH ...]\n\n"
    "Says what each input is, told by its content as the tools' --log tells it: a recorded log directory,\n"
    "a pcap / pcapng capture of a Mid-360's UDP stream, or the bridge's packet file. Prints its scans or\n"
    "frames, time span and rate, points per scan, whether it holds poses and ground truth, and the command\n"
    "that reads it. Exit 0 when every PATH could be read, 1 otherwise (the error names the file).";

// "N scans over S s (R Hz), first at T0 ns" from scan times in order.
std::string Span(const std::vector<int64_t>& times, const char* what) {
  if (times.empty()) return absl::StrCat("0 ", what);
  const double span = SecondsSince(times.front(), times.back());
  std::string out = absl::StrFormat("%zu %s, first at t_ns %d", times.size(), what, times.front());
  if (times.size() > 1) {
    absl::StrAppendFormat(&out, ", over %.3f s (%.2f Hz)", span, static_cast<double>(times.size() - 1) / span);
  }
  return out;
}

absl::Status InspectLogDirectory(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(const io::RecordedLog log, io::RecordedLog::Open(path));
  absl::PrintF("%s\n  format: recorded log directory (docs/formats.md#recorded-log)\n", path.c_str());
  absl::PrintF("  %s\n", Span(log.ScanTimes(), "scans").c_str());
  if (log.size() > 0) {
    UAVTRACK_ASSIGN_OR_RETURN(const Scan first, log.ReadScan(0));
    absl::PrintF("  points in the first scan: %zu%s\n", first.points.size(),
                first.time_offset_ns.empty() ? "" : ", with per-point times");
  }
  absl::PrintF("  poses: %s, one per scan\n", io::kPosesFile);
  absl::PrintF("  ground truth: %s\n", log.has_ground_truth() ? absl::StrCat(log.AllTruth().size(), " rows") : "none");
  absl::PrintF("  read with: uavtrack_track --log %s (or uavtrack_detect, uavtrack_replay)\n", path.c_str());
  return absl::OkStatus();
}

absl::Status InspectRecording(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(livox::FrameAssembler assembler, livox::FrameAssembler::Create({}));
  std::vector<Scan> frames;
  auto each = [&](absl::Span<const uint8_t> d) {
    assembler.AddDatagram(d, &frames);
    return absl::OkStatus();
  };
  absl::PrintF("%s\n", path.c_str());
  if (livox::IsPacketCapture(path)) {
    UAVTRACK_ASSIGN_OR_RETURN(const livox::CaptureCounts c, livox::ReadCaptureUdpPayloads(path, each));
    absl::PrintF("  format: packet capture (pcap / pcapng) of Mid-360 UDP (docs/formats.md#packet-captures)\n");
    absl::PrintF("  packets: %d captured, %d UDP datagrams; skipped %d other, %d IP fragments, %d cut short\n",
                c.packets, c.udp_datagrams, c.skipped, c.fragments, c.truncated);
  } else {
    UAVTRACK_RETURN_IF_ERROR(livox::ReadPacketFile(path, each));
    absl::PrintF("  format: Livox packet file (docs/formats.md#livox-packet-file)\n");
  }
  assembler.Flush(&frames);
  std::vector<int64_t> times;
  size_t points = 0;
  for (const Scan& f : frames) {
    times.push_back(f.t_ns);
    points += f.points.size();
  }
  absl::PrintF("  %s, as the bridge cuts them (100 ms)\n", Span(times, "frames").c_str());
  if (!frames.empty()) {
    absl::PrintF("  points per frame: %.1f on average\n",
                 static_cast<double>(points) / static_cast<double>(frames.size()));
  }
  absl::PrintF("  decoder: %s\n", livox::FormatCounters(assembler.counters()).c_str());
  absl::PrintF("  poses: none in the file; ground truth: none\n");
  absl::PrintF("  read with: uavtrack_track --log %s --fixed_pose \"x y z qx qy qz qw\" (or --poses FILE.tum)\n",
              path.c_str());
  return absl::OkStatus();
}

absl::Status Inspect(const std::string& path) {
  std::error_code error;
  if (livox::IsMid360Recording(path)) return InspectRecording(path);
  if (std::filesystem::is_directory(path, error)) return InspectLogDirectory(path);
  if (!std::filesystem::exists(path, error)) return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  return absl::InvalidArgumentError(absl::StrCat(path, ": not an input uavtrack reads (a recorded log directory, a "
                                                 "pcap / pcapng capture or a Livox packet file)"));
}

}  // namespace
}  // namespace uavtrack

int main(int argc, char** argv) {
  const std::vector<std::string> paths = uavtrack::cli::ParseCommandLineWithArguments(argc, argv, uavtrack::kUsage);
  if (paths.empty()) return uavtrack::cli::ReportError(absl::InvalidArgumentError("give a PATH (see --help)"));
  int status = 0;
  for (const std::string& path : paths) {
    if (absl::Status s = uavtrack::Inspect(path); !s.ok()) status = uavtrack::cli::ReportError(s);
  }
  return status;
}
