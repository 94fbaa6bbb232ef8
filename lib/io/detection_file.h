// Detections as CSV, one row per detection: the detector tool's output and a
// tracker's input. Header:
//   t_ns,sensor_id,x,y,z,x_sensor,y_sensor,z_sensor,points,extent_x,extent_y,extent_z,range
// x,y,z in the global frame G and *_sensor in the sensor frame L (metres);
// points: cluster size after the voxel grid; extent in L; range from the
// sensor. Rows are in non-decreasing t_ns.
#ifndef UAVTRACK_IO_DETECTION_FILE_H_
#define UAVTRACK_IO_DETECTION_FILE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lib/core/detection.h"

namespace uavtrack::io {

inline constexpr char kDetectionHeader[] =
    "t_ns,sensor_id,x,y,z,x_sensor,y_sensor,z_sensor,points,extent_x,extent_y,extent_z,range";

// The row for `d`, without the newline. InvalidArgument if the sensor id
// holds a comma, quote or line break (the format has no quoting).
absl::StatusOr<std::string> FormatDetectionRow(const Detection& d);

absl::Status WriteDetectionFile(const std::string& path, const std::vector<Detection>& detections);

// Errors name the file and line.
absl::StatusOr<std::vector<Detection>> ReadDetectionFile(const std::string& path);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_DETECTION_FILE_H_
