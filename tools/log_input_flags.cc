#include "tools/log_input_flags.h"

#include "absl/flags/flag.h"
#include "lib/core/status_macros.h"
#include "lib/livox/capture_log.h"

ABSL_FLAG(std::string, log, "",
          "Required. A recorded log directory (scans.csv, ego_poses.txt, ...), or a Mid-360 recording: a pcap / "
          "pcapng capture of its UDP stream or the bridge's packet file, with --poses or --fixed_pose.");
ABSL_FLAG(std::string, poses, "", "For a Mid-360 recording: TUM pose file (t x y z qx qy qz qw), interpolated.");
ABSL_FLAG(std::string, fixed_pose, "",
          "For a Mid-360 recording from a static sensor: its pose \"x y z qx qy qz qw\" (w last, as TUM).");

namespace uavtrack::tools {

absl::StatusOr<std::unique_ptr<io::ScanLog>> OpenLogFromFlags() {
  UAVTRACK_ASSIGN_OR_RETURN(
      const livox::LogInputOptions input,
      livox::LogInputOptionsFromFlags(absl::GetFlag(FLAGS_poses), absl::GetFlag(FLAGS_fixed_pose)));
  return livox::OpenScanLog(absl::GetFlag(FLAGS_log), input);
}

}  // namespace uavtrack::tools
