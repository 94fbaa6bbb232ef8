// The input flags of every program that reads a log (uavtrack_detect,
// uavtrack_track, uavtrack_replay): --log and what a recording needs beside
// it (poses, topics, the part to read). Defined once here, so that the
// programs take the same flags with the same help text.
#ifndef UAVTRACK_INPUT_LOG_FLAGS_H_
#define UAVTRACK_INPUT_LOG_FLAGS_H_

#include <memory>
#include <string>

#include "absl/flags/declare.h"
#include "absl/status/statusor.h"
#include "lib/input/open_log.h"
#include "lib/io/scan_log.h"

ABSL_DECLARE_FLAG(std::string, log);
ABSL_DECLARE_FLAG(std::string, poses);
ABSL_DECLARE_FLAG(std::string, fixed_pose);

namespace uavtrack::input {

// The options the flags give (without --log). InvalidArgument naming the
// flag whose value does not parse.
absl::StatusOr<LogOptions> LogOptionsFromFlags();

// The log --log names, opened with LogOptionsFromFlags().
absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenLogFromFlags();

// The log's notes (io::ScanLog::Notes), one indented line each on stdout.
void PrintLogNotes(const io::ScanLog& log);

}  // namespace uavtrack::input

#endif  // UAVTRACK_INPUT_LOG_FLAGS_H_
