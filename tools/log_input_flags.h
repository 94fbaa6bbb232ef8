// The input flags uavtrack_detect and uavtrack_track share: --log (a recorded
// log directory or a Mid-360 recording, told apart by content) and, for a
// recording, its poses (--poses or --fixed_pose).
#ifndef UAVTRACK_TOOLS_LOG_INPUT_FLAGS_H_
#define UAVTRACK_TOOLS_LOG_INPUT_FLAGS_H_

#include <memory>
#include <string>

#include "absl/flags/declare.h"
#include "absl/status/statusor.h"
#include "lib/io/scan_log.h"

ABSL_DECLARE_FLAG(std::string, log);

namespace uavtrack::tools {

// The log --log names, with the poses the flags give (livox::OpenScanLog).
absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenLogFromFlags();

}  // namespace uavtrack::tools

#endif  // UAVTRACK_TOOLS_LOG_INPUT_FLAGS_H_
