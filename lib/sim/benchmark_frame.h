// One realistic Mid-360 frame for benchmarking what consumes scans: an
// inverted sensor hovering 10 m up in a courtyard closed by 20 m buildings,
// so nearly every one of the 20,000 beams returns (dense walls and ground),
// with five F450 targets 10-24 m away giving a few points each.
#ifndef UAVTRACK_SIM_BENCHMARK_FRAME_H_
#define UAVTRACK_SIM_BENCHMARK_FRAME_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "lib/sim/sim_frame.h"

namespace uavtrack::sim {

// `seed` drives the range noise; the scene is fixed. No input files.
absl::StatusOr<SimFrame> MakeBenchmarkFrame(uint64_t seed);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_BENCHMARK_FRAME_H_
