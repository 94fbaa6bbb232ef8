// The shape checks every data associator applies to its input table.
#ifndef UAVTRACK_TRACK_HYPOTHESIS_CHECK_H_
#define UAVTRACK_TRACK_HYPOTHESIS_CHECK_H_

#include "absl/status/status.h"
#include "lib/track/hypothesis.h"

namespace uavtrack::track {

// InvalidArgument when a pair's indices are out of range or repeated, a
// statistic is not finite (or negative where it cannot be), or
// gate_probability does not have one entry in (0, 1] per track.
absl::Status CheckHypothesisTable(const HypothesisTable& table);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_HYPOTHESIS_CHECK_H_
