// The tracker's configuration: validation, loading from files, association
// names and the chi-square gate quantile. The message is defined in
// proto/uavtrack/v1/tracker_config.proto, where each default is explained;
// the IMM's parameters derived from it are lib/track/imm_parameters.h.
#ifndef UAVTRACK_CONFIG_TRACKER_CONFIG_H_
#define UAVTRACK_CONFIG_TRACKER_CONFIG_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::config {

using ::uavtrack::v1::TrackerConfig;

// OK when every field is in range; otherwise InvalidArgument naming the
// first offending field, e.g. "motion.q_low = 0: must be > 0" or
// "motion.transition row 1 sums to 0.9: must sum to 1".
absl::Status ValidateTrackerConfig(const TrackerConfig& config);

// The defaults with the fields of a protobuf text or JSON file on top,
// validated; errors name the file.
absl::StatusOr<TrackerConfig> LoadTrackerConfig(const std::string& path);

// "hungarian", "jpda", "jipda" or "jipda_star": the names tools, files and reports use ("unknown"
// for a value outside the enum).
absl::string_view AssociationMethodName(v1::AssociationMethod method);
// The inverse; InvalidArgument naming the accepted names.
absl::StatusOr<v1::AssociationMethod> ParseAssociationMethod(absl::string_view name);

// The quantile of the chi-square distribution with 3 degrees of freedom:
// the gate gamma with P(d^2 <= gamma) = probability for a correct
// hypothesis. `probability` in (0, 1).
double ChiSquare3Quantile(double probability);

}  // namespace uavtrack::config

#endif  // UAVTRACK_CONFIG_TRACKER_CONFIG_H_
