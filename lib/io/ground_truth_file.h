// Ground truth of a recorded log, ground_truth.csv: a header line
// "t_ns,target_id,x,y,z,visible", then one row per target per scan, position
// of the target's centre in G (metres), visible 1 or 0 (inside the sensor's
// field of view and range and not occluded).
//
// The reader also takes the plain MOT ground truth, header
// "t_ns,target_id,x,y,z" and the same columns without `visible`: truth that
// comes from elsewhere (a simulation, a hand-made case) and knows nothing of
// the sensor. Its rows read as visible, so every row counts as a target.
// The writer always writes the six-column form.
#ifndef UAVTRACK_IO_GROUND_TRUTH_FILE_H_
#define UAVTRACK_IO_GROUND_TRUTH_FILE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/ground_truth.h"

namespace uavtrack::io {

inline constexpr char kGroundTruthHeader[] = "t_ns,target_id,x,y,z,visible";
inline constexpr char kPlainGroundTruthHeader[] = "t_ns,target_id,x,y,z";

// Rows in file order, from either header (kGroundTruthHeader or
// kPlainGroundTruthHeader; plain rows have visible = true). Errors name the
// file and line: a missing or wrong header, a wrong field count, a bad
// number, visible not 0/1, a time earlier than the previous row's, a target
// listed twice for the same time.
// `lines`, when given, receives each row's line number in the file.
absl::StatusOr<std::vector<TargetTruth>> ReadGroundTruthFile(const std::string& path,
                                                             std::vector<int>* lines = nullptr);

// The checks ReadGroundTruthFile applies to the rows of one scan, for
// writers: finite positions, each target at most once. InvalidArgument
// naming the target otherwise.
absl::Status CheckScanTruth(absl::Span<const TargetTruth> rows);

absl::Status WriteGroundTruthFile(const std::string& path, const std::vector<TargetTruth>& rows);

// One row as written, without the newline; positions as FormatDouble writes
// them (they read back bit for bit).
std::string FormatGroundTruthRow(const TargetTruth& row);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_GROUND_TRUTH_FILE_H_
