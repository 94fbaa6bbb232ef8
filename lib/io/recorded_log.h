// A recorded log: a directory holding one sensor's scans, the ego poses and,
// optionally, the ground truth.
//
//   scans.csv         "index,t_ns,file", one row per scan; index and t_ns
//                     strictly increasing; file relative to the directory
//   scans/000000.pcd  the points of each scan (see pcd_file.h)
//   ego_poses.txt     TUM trajectory of L in G (see tum_file.h); a scan's
//                     pose is interpolated at its t_ns (see Trajectory::At)
//   ground_truth.csv  optional (see ground_truth_file.h); its times must be
//                     scan times
#ifndef UAVTRACK_IO_RECORDED_LOG_H_
#define UAVTRACK_IO_RECORDED_LOG_H_

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/ground_truth.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/core/trajectory.h"
#include "lib/io/scan_log.h"

namespace uavtrack::io {

inline constexpr char kScansFile[] = "scans.csv";
inline constexpr char kScansHeader[] = "index,t_ns,file";
inline constexpr char kPosesFile[] = "ego_poses.txt";
inline constexpr char kGroundTruthFile[] = "ground_truth.csv";

struct ScanEntry {
  int64_t index = 0;
  int64_t t_ns = 0;
  std::string file;  // as written in scans.csv
  int line = 0;      // its line in scans.csv, for error messages
};

class RecordedLog final : public ScanLog {
 public:
  // Reads and checks the whole index up front, so that a broken log fails
  // here and not halfway through a run: every row of scans.csv, that each
  // PCD file exists, that every scan has an ego pose, the ground truth.
  // Errors name the file and line.
  static absl::StatusOr<RecordedLog> Open(const std::string& dir);

  const std::string& dir() const { return dir_; }
  const std::string& path() const override { return dir_; }
  size_t size() const override { return scans_.size(); }
  const ScanEntry& entry(size_t i) const { return scans_[i]; }
  int64_t TimeNs(size_t i) const override { return scans_[i].t_ns; }

  // The scan's points (from its PCD file) and t_ns; sensor_id is left empty
  // (a log holds one sensor; the caller names it).
  absl::StatusOr<Scan> ReadScan(size_t i) const override;
  const Pose& PoseAt(size_t i) const override { return poses_[i]; }

  bool has_ground_truth() const override { return has_ground_truth_; }
  // The ground-truth rows of scan i: empty without ground truth, and for a
  // scan the file has no rows for (scorers skip such scans, see
  // eval::DetectorReplay::unscored_scans).
  absl::Span<const TargetTruth> TruthAt(size_t i) const override;

  // Every ground-truth row, in scan order: what tracks are scored against.
  const std::vector<TargetTruth>& AllTruth() const override { return truth_; }

 private:
  RecordedLog() = default;

  std::string dir_;
  std::vector<ScanEntry> scans_;
  std::vector<Pose> poses_;  // one per scan, at its t_ns
  bool has_ground_truth_ = false;
  std::vector<TargetTruth> truth_;
  std::vector<std::pair<size_t, size_t>> truth_range_;  // per scan, into truth_
};

// Writes a recorded log scan by scan. Each Add() writes the scan's PCD file
// and appends (and flushes) its rows, so a run cut short still leaves a
// readable log of the scans added so far.
class RecordedLogWriter {
 public:
  struct Options {
    // Replace an existing log in `dir` (its scans/ directory is emptied);
    // otherwise an existing scans.csv is an AlreadyExists error.
    bool overwrite = false;
    bool with_ground_truth = true;
  };

  static absl::StatusOr<RecordedLogWriter> Create(const std::string& dir, const Options& options);

  // InvalidArgument for a scan not later than the previous one, an invalid
  // pose, or truth rows whose t_ns is not the scan's, with a non-finite
  // position or a target listed twice.
  absl::Status Add(const Scan& scan, const Pose& pose, absl::Span<const TargetTruth> truth);

  // Closes the files; the status tells whether everything reached the disk.
  absl::Status Finish();

 private:
  RecordedLogWriter() = default;

  std::string dir_;
  bool with_ground_truth_ = true;
  std::ofstream scans_;
  std::ofstream poses_;
  std::ofstream truth_;
  int64_t next_index_ = 0;
  std::optional<int64_t> last_t_ns_;
};

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_RECORDED_LOG_H_
