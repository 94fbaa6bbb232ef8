// Layer 3 of the validation, temporal consistency (eq. 3): keep a candidate
// only if at least M of the last K scans hold a candidate closer than d_cons
// and younger than T_cons. With several targets the paper's "last K
// candidates" of one target become the last K scans, each voting at most once
// (so a burst of clutter in one scan cannot outvote time).
#ifndef UAVTRACK_DETECT_CONSISTENCY_VALIDATOR_H_
#define UAVTRACK_DETECT_CONSISTENCY_VALIDATOR_H_

#include <cstdint>

#include <Eigen/Core>

#include "lib/detect/candidate_history.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

// The left-hand side of eq. 3: how many of the last k scans in `history` hold
// a candidate within d_cons of `position_global` and less than t_cons older
// than t_ns.
int CountConsistentScans(const v1::ConsistencyConfig& config,
                         const CandidateHistory& history, int64_t t_ns,
                         const Eigen::Vector3d& position_global);

// True when the layer is disabled or the count reaches m.
bool PassesConsistency(const v1::ConsistencyConfig& config,
                       const CandidateHistory& history, int64_t t_ns,
                       const Eigen::Vector3d& position_global);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_CONSISTENCY_VALIDATOR_H_
