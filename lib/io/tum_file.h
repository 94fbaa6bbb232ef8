// Ego poses in the TUM trajectory format: one pose per line,
// "t_s tx ty tz qx qy qz qw" separated by spaces, time in seconds, the pose of
// the sensor frame L in the global frame G. Lines starting with '#' are
// comments.
#ifndef UAVTRACK_IO_TUM_FILE_H_
#define UAVTRACK_IO_TUM_FILE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lib/core/trajectory.h"

namespace uavtrack::io {

// Errors name the file and line: a wrong number of fields, a field that is
// not a number, a non-finite value or non-unit quaternion, a time not after
// the previous line's.
absl::StatusOr<std::vector<StampedPose>> ReadTumFile(const std::string& path);

// Time with nine decimals (exact nanoseconds); position and quaternion as
// FormatDouble writes them (they read back bit for bit).
absl::Status WriteTumFile(const std::string& path, const std::vector<StampedPose>& poses);

// One pose as a TUM line, without the newline.
std::string FormatTumLine(const StampedPose& pose);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_TUM_FILE_H_
