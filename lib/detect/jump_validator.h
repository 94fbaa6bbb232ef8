// Layer 2 of the validation (Sec. III-B2): reject a candidate that would mean
// a physically impossible jump. The paper's single-target rule
// ||z_k - z_{k-1}|| <= max(tau_min, v_max dt) becomes, for several targets:
// keep a candidate that lies within max(tau_min, v_max dt) of at least one
// candidate of the previous scan (dt the time between the two scans).
// When the previous scan had no candidate, or there is no previous scan, the
// rule has no reference and keeps every candidate, as the single-target rule
// does for its first measurement. Positions are compared in the global frame
// so that the observer's own motion does not look like a target's jump.
#ifndef UAVTRACK_DETECT_JUMP_VALIDATOR_H_
#define UAVTRACK_DETECT_JUMP_VALIDATOR_H_

#include <cstdint>

#include <Eigen/Core>

#include "lib/detect/candidate_history.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

// True when the layer is disabled or the rule above keeps `position_global`,
// a candidate of the scan at t_ns; `history` holds the scans before it.
bool PassesJump(const v1::JumpConfig& config, const CandidateHistory& history,
                int64_t t_ns, const Eigen::Vector3d& position_global);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_JUMP_VALIDATOR_H_
