// uavtrack_inspect: what an input is before a run: its format (told by
// content, as --log tells it), its scans or frames, their time span and
// rate, whether it has poses and ground truth, and the command that reads
// it.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "lib/cli/command_line.h"
#include "lib/cli/terminal.h"
#include "lib/core/status_macros.h"
#include "lib/core/time.h"
#include "lib/io/recorded_log.h"
#include "lib/input/open_log.h"
#include "lib/livox/capture_log.h"
#include "lib/rosbag/open_store.h"
#include "lib/rosbag/topic_roles.h"
#include "lib/rosmsg/decode.h"

namespace uavtrack {
namespace {

constexpr char kUsage[] =
    "uavtrack_inspect PATH [PATH ...]\n\n"
    "Says what each input is, told by its content as the tools' --log tells it: a recorded log directory;\n"
    "a pcap / pcapng capture of a Mid-360's UDP stream, an LVX2 file or the bridge's packet file; a ROS 1\n"
    "bag, a ROS 2 bag (sqlite3 or MCAP) or an MCAP file. Prints its scans or frames, time span and rate,\n"
    "points per scan, whether it holds poses and ground truth, and the command that reads it; for a ROS\n"
    "recording its topics, types, counts and rates, and which topics the tools would use. Exit 0 when every\n"
    "PATH could be read, 1 otherwise (the error names the file).";

// Prints "  text", wrapped at spaces to fit the width, continuation lines
// indented further.
void Say(const std::string& text) {
  // 80 columns, or the terminal's when it is narrower (a split pane).
  static const size_t kWidth = [] {
    const int columns = cli::TerminalColumns(STDOUT_FILENO);
    return columns > 20 && columns <= 80 ? static_cast<size_t>(columns - 1) : size_t{79};
  }();
  std::string line = "  ";
  for (absl::string_view word : absl::StrSplit(text, ' ', absl::SkipEmpty())) {
    if (line.size() > 6 && line.size() + 1 + word.size() > kWidth) {
      absl::PrintF("%s\n", line);
      line = "      ";
    } else if (line.size() > 2 && line != "      ") {
      line += ' ';
    }
    absl::StrAppend(&line, word);
  }
  absl::PrintF("%s\n", line);
}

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
  absl::PrintF("%s\n", path);
  Say("format: recorded log directory (docs/formats.md#recorded-log)");
  Say(Span(log.ScanTimes(), "scans"));
  if (log.size() > 0) {
    UAVTRACK_ASSIGN_OR_RETURN(const Scan first, log.ReadScan(0));
    Say(absl::StrCat("points in the first scan: ", first.points.size(),
                     first.time_offset_ns.empty() ? "" : ", with per-point times"));
  }
  Say(absl::StrCat("poses: ", io::kPosesFile, ", one per scan"));
  Say(absl::StrCat("ground truth: ", log.has_ground_truth() ? absl::StrCat(log.AllTruth().size(), " rows") : "none"));
  Say(absl::StrCat("read with: uavtrack_track --log ", path, " (or uavtrack_detect, uavtrack_replay)"));
  return absl::OkStatus();
}

absl::Status InspectRecording(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(const livox::AssembledRecording recording, livox::AssembleMid360Recording(path, {}));
  absl::PrintF("%s\n", path);
  if (recording.capture) {
    Say("format: packet capture (pcap / pcapng) of Mid-360 UDP (docs/formats.md#packet-captures)");
    Say(livox::FormatCaptureCounts(*recording.capture));
  } else if (recording.lvx2) {
    Say("format: LVX2 recording (Livox Viewer 2), its first Mid-360 (docs/formats.md#lvx2-recordings)");
    Say(livox::FormatLvx2Counts(*recording.lvx2));
  } else {
    Say("format: Livox packet file (docs/formats.md#livox-packet-file)");
  }
  std::vector<int64_t> times;
  size_t points = 0;
  for (const Scan& f : recording.frames) {
    times.push_back(f.t_ns);
    points += f.points.size();
  }
  Say(absl::StrCat(Span(times, "frames"), ", as the bridge cuts them (100 ms)"));
  if (!recording.frames.empty()) {
    Say(absl::StrFormat("points per frame: %.1f on average",
                        static_cast<double>(points) / static_cast<double>(recording.frames.size())));
  }
  Say(absl::StrCat("decoder: ", livox::FormatCounters(recording.counters)));
  Say("poses: none in the file; ground truth: none");
  Say(absl::StrCat("read with: uavtrack_track --log ", path, " --fixed_pose \"x y z qx qy qz qw\" (or --poses FILE.tum)"));
  return absl::OkStatus();
}

// "N messages over S s (R Hz)" of one topic.
std::string TopicLine(const rosbag::Topic& topic) {
  std::string out = absl::StrFormat("%s: %s, %d messages", topic.name, topic.type, topic.message_count);
  if (topic.message_count > 1 && topic.last_ns > topic.first_ns) {
    const double span = SecondsSince(topic.first_ns, topic.last_ns);
    absl::StrAppendFormat(&out, " over %.3f s (%.2f Hz)", span, static_cast<double>(topic.message_count - 1) / span);
  }
  const rosmsg::MessageKind kind = rosmsg::KindOfType(topic.type);
  if (rosmsg::IsPointsKind(kind)) absl::StrAppend(&out, ": points");
  if (rosmsg::IsPoseKind(kind)) absl::StrAppend(&out, ": a pose");
  return out;
}

absl::Status InspectRosRecording(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<rosbag::MessageStore> store, rosbag::OpenMessageStore(path));
  absl::PrintF("%s\n", path);
  Say(absl::StrCat("format: ", std::string(store->format()), " (docs/formats.md#ros-recordings)"));
  int64_t first = INT64_MAX;
  int64_t last = INT64_MIN;
  for (const rosbag::Topic& topic : store->topics()) {
    Say(TopicLine(topic));
    if (topic.message_count == 0) continue;
    first = std::min(first, topic.first_ns);
    last = std::max(last, topic.last_ns);
  }
  if (first <= last) Say(absl::StrFormat("time span: %.3f s from t_ns %d", SecondsSince(first, last), first));
  const absl::StatusOr<rosbag::ChosenTopics> chosen = rosbag::ChooseTopics(*store, {}, false);
  if (!chosen.ok()) {
    Say(absl::StrCat("the tools need flags: ", chosen.status().message()));
    Say(absl::StrCat("read with: uavtrack_track --log ", path, " --points_topic T (--pose_topic T | --fixed_pose "
                     "\"x y z qx qy qz qw\")"));
    return absl::OkStatus();
  }
  const std::vector<rosbag::Topic>& topics = store->topics();
  std::string use = absl::StrCat("the tools use: points ", topics[chosen->points].name, ", pose ",
                                 chosen->pose_from_tf ? "tf" : topics[chosen->pose.front()].name);
  for (size_t i = 0; i < chosen->truth.size(); ++i) {
    absl::StrAppend(&use, i == 0 ? ", ground truth " : ", ", topics[chosen->truth[i]].name);
  }
  Say(use);
  for (const std::string& note : chosen->notes) Say(note);
  Say(absl::StrCat("read with: uavtrack_track --log ", path, " (or uavtrack_detect, uavtrack_replay)"));
  return absl::OkStatus();
}

absl::Status Inspect(const std::string& path) {
  std::error_code error;
  switch (input::DetectLogKind(path)) {
    case input::LogKind::kRosRecording:
      return InspectRosRecording(path);
    case input::LogKind::kMid360Recording:
      return InspectRecording(path);
    case input::LogKind::kLogDirectory:
      return InspectLogDirectory(path);
    case input::LogKind::kNone:
      break;
  }
  if (!std::filesystem::exists(path, error)) return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  return absl::InvalidArgumentError(absl::StrCat(
      path, ": not an input uavtrack reads (a recorded log directory; a pcap / pcapng capture, an LVX2 file or a "
            "Livox packet file; a ROS 1 bag, a ROS 2 bag or an MCAP file)"));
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
