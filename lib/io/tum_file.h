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
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "lib/core/trajectory.h"

namespace uavtrack::io {

// Errors name the file and line: a wrong number of fields, a field that is
// not a number, a non-finite value or non-unit quaternion, a time not after
// the previous line's.
absl::StatusOr<std::vector<StampedPose>> ReadTumFile(const std::string& path);

// Time with nine decimals (exact nanoseconds); position and quaternion as
// FormatDouble writes them (they read back bit for bit).
absl::Status WriteTumFile(const std::string& path, const std::vector<StampedPose>& poses);

// A pose as the seven numbers after a TUM line's time, "tx ty tz qx qy qz qw"
// (separated by spaces, tabs or commas; the quaternion x y z w, w last as in
// every pose of every program): what --fixed_pose takes. Checked, not
// normalised (core/pose.h). InvalidArgument naming the field that is wrong.
absl::StatusOr<Pose> ParseTumPose(absl::string_view text);

// The same from the seven fields already split (tx ty tz qx qy qz qw): what
// ReadTumFile, ParseTumPose and the bridge's pose feeds share.
absl::StatusOr<Pose> PoseFromTumFields(absl::Span<const absl::string_view> fields);

// One pose as a TUM line, without the newline.
std::string FormatTumLine(const StampedPose& pose);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_TUM_FILE_H_
