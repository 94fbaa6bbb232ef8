#include "lib/io/recorded_log.h"

#include <algorithm>
#include <filesystem>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "lib/core/status_macros.h"
#include "lib/io/ground_truth_file.h"
#include "lib/io/pcd_file.h"
#include "lib/io/text_file.h"
#include "lib/io/tum_file.h"

namespace uavtrack::io {
namespace {

namespace fs = std::filesystem;

std::string Join(const std::string& dir, const std::string& file) {
  return (fs::path(dir) / file).string();
}

absl::StatusOr<std::vector<ScanEntry>> ReadScanIndex(const std::string& dir) {
  const std::string path = Join(dir, kScansFile);
  UAVTRACK_ASSIGN_OR_RETURN(const std::string text, ReadTextFile(path));
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<TextLine> lines, CsvRows(path, text, kScansHeader));
  std::vector<ScanEntry> scans;
  for (const TextLine& line : lines) {
    const std::vector<absl::string_view> f = absl::StrSplit(line.text, ',');
    if (f.size() != 3) return LineError(path, line.number, absl::StrCat("expected 3 fields, got ", f.size()));
    ScanEntry e;
    absl::StatusOr<int64_t> index = ParseInt64("index", f[0]);
    if (!index.ok()) return LineError(path, line.number, index.status().message());
    absl::StatusOr<int64_t> t = ParseInt64("t_ns", f[1]);
    if (!t.ok()) return LineError(path, line.number, t.status().message());
    e.index = *index;
    e.t_ns = *t;
    e.line = line.number;
    e.file = std::string(absl::StripAsciiWhitespace(f[2]));
    if (e.file.empty()) return LineError(path, line.number, "file: empty");
    if (!scans.empty() && e.index <= scans.back().index) {
      return LineError(path, line.number, absl::StrCat("index ", e.index, " is not after ", scans.back().index));
    }
    if (!scans.empty() && e.t_ns <= scans.back().t_ns) {
      return LineError(path, line.number,
                       absl::StrCat("t_ns ", e.t_ns, " is not after the previous scan's ", scans.back().t_ns));
    }
    std::error_code ec;
    if (!fs::is_regular_file(Join(dir, e.file), ec)) {
      return LineError(path, line.number, absl::StrCat(e.file, ": no such file"));
    }
    scans.push_back(std::move(e));
  }
  return scans;
}

}  // namespace

absl::StatusOr<RecordedLog> RecordedLog::Open(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return absl::NotFoundError(absl::StrCat(dir, ": not a directory"));
  RecordedLog log;
  log.dir_ = dir;
  UAVTRACK_ASSIGN_OR_RETURN(log.scans_, ReadScanIndex(dir));

  const std::string poses_path = Join(dir, kPosesFile);
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<StampedPose> stamped, ReadTumFile(poses_path));
  UAVTRACK_ASSIGN_OR_RETURN(const Trajectory trajectory, Trajectory::Create(std::move(stamped)));
  log.poses_.reserve(log.scans_.size());
  for (const ScanEntry& e : log.scans_) {
    absl::StatusOr<Pose> pose = trajectory.At(e.t_ns);
    if (!pose.ok()) {
      return LineError(Join(dir, kScansFile), e.line,
                       absl::StrCat("scan ", e.index, ": ", pose.status().message(), " in ", poses_path));
    }
    log.poses_.push_back(*pose);
  }

  const std::string truth_path = Join(dir, kGroundTruthFile);
  log.truth_range_.assign(log.scans_.size(), {0, 0});
  if (fs::exists(truth_path, ec)) {
    log.has_ground_truth_ = true;
    std::vector<int> truth_lines;
    UAVTRACK_ASSIGN_OR_RETURN(log.truth_, ReadGroundTruthFile(truth_path, &truth_lines));
    // Rows are sorted by time; each run of equal times belongs to one scan.
    size_t scan = 0;
    for (size_t begin = 0; begin < log.truth_.size();) {
      const int64_t t = log.truth_[begin].t_ns;
      size_t end = begin;
      while (end < log.truth_.size() && log.truth_[end].t_ns == t) ++end;
      while (scan < log.scans_.size() && log.scans_[scan].t_ns < t) ++scan;
      if (scan == log.scans_.size() || log.scans_[scan].t_ns != t) {
        return LineError(truth_path, truth_lines[begin], absl::StrCat("t_ns ", t, " is not the time of any scan"));
      }
      log.truth_range_[scan] = {begin, end};
      begin = end;
    }
  }
  return log;
}

absl::StatusOr<Scan> RecordedLog::ReadScan(size_t i) const {
  Scan scan;
  scan.t_ns = scans_[i].t_ns;
  UAVTRACK_RETURN_IF_ERROR(ReadPcdFile(Join(dir_, scans_[i].file), &scan));
  return scan;
}

absl::Span<const TargetTruth> RecordedLog::TruthAt(size_t i) const {
  const auto [begin, end] = truth_range_[i];
  return absl::MakeConstSpan(truth_).subspan(begin, end - begin);
}

absl::StatusOr<RecordedLogWriter> RecordedLogWriter::Create(const std::string& dir,
                                                            const Options& options) {
  std::error_code ec;
  const std::string scans_path = Join(dir, kScansFile);
  if (fs::exists(scans_path, ec) && !options.overwrite) {
    return absl::AlreadyExistsError(absl::StrCat(dir, ": already holds a log (", kScansFile, ")"));
  }
  fs::create_directories(dir, ec);
  if (options.overwrite) {
    fs::remove_all(Join(dir, "scans"), ec);
    fs::remove(Join(dir, kGroundTruthFile), ec);
  }
  fs::create_directories(Join(dir, "scans"), ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat(dir, ": cannot create: ", ec.message()));

  RecordedLogWriter w;
  w.dir_ = dir;
  w.with_ground_truth_ = options.with_ground_truth;
  w.scans_.open(scans_path, std::ios::trunc);
  w.poses_.open(Join(dir, kPosesFile), std::ios::trunc);
  if (w.with_ground_truth_) w.truth_.open(Join(dir, kGroundTruthFile), std::ios::trunc);
  if (!w.scans_ || !w.poses_ || (w.with_ground_truth_ && !w.truth_)) {
    return absl::PermissionDeniedError(absl::StrCat(dir, ": cannot create the log files"));
  }
  w.scans_ << kScansHeader << "\n";
  w.poses_ << "# t_s tx ty tz qx qy qz qw (pose of the sensor frame L in G)\n";
  if (w.with_ground_truth_) w.truth_ << kGroundTruthHeader << "\n";
  return w;
}

absl::Status RecordedLogWriter::Add(const Scan& scan, const Pose& pose,
                                    absl::Span<const TargetTruth> truth) {
  if (last_t_ns_.has_value() && scan.t_ns <= *last_t_ns_) {
    return absl::InvalidArgumentError(
        absl::StrCat("scan t_ns ", scan.t_ns, " is not after the previous scan's ", *last_t_ns_));
  }
  UAVTRACK_RETURN_IF_ERROR(CheckPose(pose));
  for (const TargetTruth& row : truth) {
    if (row.t_ns != scan.t_ns) {
      return absl::InvalidArgumentError(
          absl::StrCat("truth row t_ns ", row.t_ns, " is not the scan's ", scan.t_ns));
    }
  }
  // What the reader would refuse, the writer refuses first.
  UAVTRACK_RETURN_IF_ERROR(CheckScanTruth(truth));
  const std::string file = absl::StrFormat("scans/%06d.pcd", next_index_);
  UAVTRACK_RETURN_IF_ERROR(WritePcdFile(Join(dir_, file), scan));
  scans_ << next_index_ << "," << scan.t_ns << "," << file << "\n" << std::flush;
  poses_ << FormatTumLine({scan.t_ns, pose}) << "\n" << std::flush;
  if (with_ground_truth_) {
    for (const TargetTruth& row : truth) truth_ << FormatGroundTruthRow(row) << "\n";
    truth_ << std::flush;
  }
  if (!scans_ || !poses_ || (with_ground_truth_ && !truth_)) {
    return absl::DataLossError(absl::StrCat(dir_, ": writing the log failed"));
  }
  ++next_index_;
  last_t_ns_ = scan.t_ns;
  return absl::OkStatus();
}

absl::Status RecordedLogWriter::Finish() {
  scans_.close();
  poses_.close();
  if (with_ground_truth_) truth_.close();
  if (!scans_ || !poses_ || (with_ground_truth_ && !truth_)) {
    return absl::DataLossError(absl::StrCat(dir_, ": closing the log failed"));
  }
  return absl::OkStatus();
}

}  // namespace uavtrack::io
