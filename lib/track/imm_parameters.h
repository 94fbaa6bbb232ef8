// The IMM filter's parameters from a tracker config (paper Sec. III-C: the
// three CV models' q, the Markov transition matrix Pi, the measurement
// noise R) and a new track's model probabilities.
#ifndef UAVTRACK_TRACK_IMM_PARAMETERS_H_
#define UAVTRACK_TRACK_IMM_PARAMETERS_H_

#include <Eigen/Core>

#include "lib/config/tracker_config.h"
#include "lib/filter/imm_filter.h"

namespace uavtrack::track {

// Pi, q and R of a valid config.
filter::ImmParameters ImmParametersFromConfig(const v1::TrackerConfig& config);
// mu of a new track.
Eigen::Vector3d InitialModelProbabilities(const v1::TrackerConfig& config);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_IMM_PARAMETERS_H_
