// What the offline tools replay: scans in time order, each with the ego
// pose at its time and, when the input has it, ground truth. A recorded log
// directory is one (recorded_log.h); a Mid-360 packet capture is another
// (lib/livox/capture_log.h). The tools open either with one --log flag.
#ifndef UAVTRACK_IO_SCAN_LOG_H_
#define UAVTRACK_IO_SCAN_LOG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/ground_truth.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"

namespace uavtrack::io {

class ScanLog {
 public:
  virtual ~ScanLog() = default;

  // What was opened, for messages.
  virtual const std::string& path() const = 0;
  virtual size_t size() const = 0;
  // Scan i's time without reading its points.
  virtual int64_t TimeNs(size_t i) const = 0;
  // Scan i's points and t_ns; sensor_id is left empty (the caller names
  // it). Errors name the file.
  virtual absl::StatusOr<Scan> ReadScan(size_t i) const = 0;
  virtual const Pose& PoseAt(size_t i) const = 0;

  virtual bool has_ground_truth() const = 0;
  // Scan i's ground-truth rows (empty without ground truth or for a scan
  // the truth has no rows for).
  virtual absl::Span<const TargetTruth> TruthAt(size_t i) const = 0;
  // Every ground-truth row, in scan order.
  virtual const std::vector<TargetTruth>& AllTruth() const = 0;

  // What a user should know about how the input was read (the topics a
  // ROS recording's scans and poses come from, scans skipped), one
  // sentence each; empty for inputs that leave nothing to choose.
  virtual std::vector<std::string> Notes() const { return {}; }

  // Every scan's t_ns, in order: the steps of a tracker replay.
  std::vector<int64_t> ScanTimes() const {
    std::vector<int64_t> times;
    times.reserve(size());
    for (size_t i = 0; i < size(); ++i) times.push_back(TimeNs(i));
    return times;
  }
};

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_SCAN_LOG_H_
