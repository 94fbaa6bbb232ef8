// JPDA* marginals (Blom & Bloem 2000, "Probabilistic data association
// avoiding track coalescence", IEEE Trans. Automatic Control 45(2)): JPDA's
// joint events, except that of the events giving the same set of tracks the
// same set of measurements, which differ only in who takes which, just the
// most likely permutation is kept. Two close tracks with two detections then
// take one detection each instead of both being pulled onto their mean,
// which is how JPDA's tracks coalesce.
//
// The pruned event set is not a product over tracks, so the forward-backward
// recursion of jpda_marginals.h does not apply: the events are enumerated,
// which is meant for the small clusters a tracker sees (two to four tracks
// close together). Same problem format and weights as jpda_marginals.h.
#ifndef UAVTRACK_ASSIGN_JPDA_STAR_H_
#define UAVTRACK_ASSIGN_JPDA_STAR_H_

#include <cstdint>
#include <optional>

#include "lib/assign/jpda_marginals.h"

namespace uavtrack::assign {

// The number of feasible joint events of `problem` (each track takes no
// measurement or one gated measurement no other track takes), counting no
// further than `limit` (returns limit + 1 when there are more).
int64_t CountJointEvents(const JpdaProblem& problem, int64_t limit);

// The JPDA* marginals of a valid problem (ComputeJpdaMarginals's checks) of
// at most 30 tracks and 30 measurements with at most `max_events` joint
// events; nullopt for a larger one. Rows of [beta | beta_miss] sum to 1.
// Ties between permutations go to the one found first (tracks in order,
// each trying its measurements in ascending order), so the result is
// deterministic.
std::optional<JpdaMarginals> BestPermutationJpdaMarginals(const JpdaProblem& problem, int64_t max_events);

}  // namespace uavtrack::assign

#endif  // UAVTRACK_ASSIGN_JPDA_STAR_H_
