// One realistic Mid-360 frame for benchmarking what consumes scans: an
// inverted sensor hovering in a courtyard closed by 20 m buildings, so
// nearly every one of the 20,000 beams returns (dense walls and ground),
// with five F450 targets 12.4-24.9 m away giving 0-3 points each: 3, 2, 2, 0
// and 1 at the default height, whatever the seed (the pattern's frame misses
// target 4, 22.5 m away, although it is visible).
#ifndef UAVTRACK_SIM_BENCHMARK_FRAME_H_
#define UAVTRACK_SIM_BENCHMARK_FRAME_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "lib/sim/sim_frame.h"

namespace uavtrack::sim {

// The observer's height in the flight scenario: the ground lies well below
// the detector's default h_min (-10 m), as in flight.
inline constexpr double kBenchmarkObserverHeightM = 14.0;

// `seed` drives the range noise; the scene is fixed. No input files. At
// 10 m the ground sits exactly at the default h_min and half of it passes
// the ROI filter on range noise alone: the worst case for what follows.
// InvalidArgument naming observer_height_m unless it is finite and > 0.
absl::StatusOr<SimFrame> MakeBenchmarkFrame(
    uint64_t seed, double observer_height_m = kBenchmarkObserverHeightM);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_BENCHMARK_FRAME_H_
