// Tracks as a CSV file a person can check by hand: a header line
// "t_ns,track_id,x,y,z,vx,vy,vz,status", then one row per reported track per
// step, position (m) and velocity (m/s) in G, status one of tentative,
// confirmed, dormant (TrackStatusName). Rows are in time order; within one
// time a track id appears at most once. Only these columns are stored: a
// track read back has its covariance, model probabilities and counters at
// their defaults.
//
// The tracker tool writes this file and the MOT tool (tools/uavtrack_mot)
// scores it against ground truth, so the reader is strict: a file that reads
// back is one the metrics can take as it is.
#ifndef UAVTRACK_IO_TRACK_FILE_H_
#define UAVTRACK_IO_TRACK_FILE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lib/core/track_estimate.h"

namespace uavtrack::io {

inline constexpr char kTrackHeader[] = "t_ns,track_id,x,y,z,vx,vy,vz,status";

// Errors name the file and line: a missing or wrong header, a wrong field
// count, a bad number or status, a non-finite value, a time earlier than the
// previous row's, a track id twice at one time. NotFound when the file cannot
// be opened.
absl::StatusOr<std::vector<TrackEstimate>> ReadTrackFile(const std::string& path);

// Written atomically (a reader never sees half a file). InvalidArgument,
// naming the file and the row (0-based), for rows ReadTrackFile would refuse
// (non-finite values, time going back, a track id twice at one time), so that
// every file written reads back; nothing is written then.
absl::Status WriteTrackFile(const std::string& path, const std::vector<TrackEstimate>& rows);

// One row as written, without the newline; positions and velocities as
// FormatDouble writes them (they read back bit for bit).
std::string FormatTrackRow(const TrackEstimate& row);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_TRACK_FILE_H_
