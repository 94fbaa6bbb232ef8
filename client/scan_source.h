// Recorded scans to replay, one at a time with their ego poses: the
// project's recorded-log format (lib/io/recorded_log.h), or a plain
// directory of PCD files beside a TUM pose file, as other tools record.
#ifndef UAVTRACK_CLIENT_SCAN_SOURCE_H_
#define UAVTRACK_CLIENT_SCAN_SOURCE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/input/open_log.h"

namespace uavtrack::client {

struct PosedScan {
  Scan scan;
  Pose pose;  // L in G at scan.t_ns
};

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual size_t size() const = 0;
  // Scan i (0 <= i < size()), in time order. Errors name the file.
  virtual absl::StatusOr<PosedScan> Read(size_t i) const = 0;
  // Time of scan i without reading its points.
  virtual int64_t TimeNs(size_t i) const = 0;
  // How the input was read (io::ScanLog::Notes): the topics of a ROS
  // recording, scans skipped; empty when there was nothing to choose.
  virtual std::vector<std::string> Notes() const { return {}; }
};

// A recorded log directory (scans.csv, scans/, poses.tum, ...).
absl::StatusOr<std::unique_ptr<ScanSource>> OpenRecordedLog(const std::string& dir);

// What the tools' --log takes (lib/input/open_log.h): a recorded log
// directory, a Mid-360 recording or a ROS recording, with `options`.
absl::StatusOr<std::unique_ptr<ScanSource>> OpenLog(const std::string& path, const input::LogOptions& options);

// Every "*.pcd" file of `pcd_dir`, its time taken from its name: an integer
// "<t_ns>.pcd", or "<seconds>.<fraction>.pcd" (as ROS bag exporters write);
// the pose at that time interpolated in the TUM file `tum_path` (the time
// must lie within it). InvalidArgument naming the file for a name that is
// no time, two files at one time, or a time outside the poses.
absl::StatusOr<std::unique_ptr<ScanSource>> OpenPcdDirectory(const std::string& pcd_dir, const std::string& tum_path);

// The same files with one pose for every scan: a static sensor, which needs
// no pose file.
absl::StatusOr<std::unique_ptr<ScanSource>> OpenPcdDirectory(const std::string& pcd_dir, const Pose& fixed_pose);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_SCAN_SOURCE_H_
