// One realistic Mid-360 frame for benchmarking what consumes scans: an
// inverted sensor hovering in a courtyard closed by 20 m buildings, so
// nearly every one of the 20,000 beams returns (dense walls and ground),
// with five F450 targets 10-24 m away giving a few points each.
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
absl::StatusOr<SimFrame> MakeBenchmarkFrame(uint64_t seed,
                                            double observer_height_m = kBenchmarkObserverHeightM);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_BENCHMARK_FRAME_H_
