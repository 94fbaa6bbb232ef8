// What a simulated recording turned out to be, measured from its frames: how
// often each target was visible, how far away, how many returns it gave, and
// how close the targets came to each other. Scenario presets promise these
// properties; this is how the tools print them and the tests check them.
#ifndef UAVTRACK_SIM_SCENARIO_STATS_H_
#define UAVTRACK_SIM_SCENARIO_STATS_H_

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "lib/sim/sim_frame.h"

namespace uavtrack::sim {

struct TargetStats {
  int64_t target_id = 0;
  int64_t scans = 0;
  int64_t visible_scans = 0;
  std::map<int, int64_t> returns_histogram;  // returns per visible scan -> scans
  // Sensor (its true pose) to centre, over visible scans.
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  // Runs of consecutive scans without visibility, between visible scans
  // (not at the start or the end of the recording): the detection gaps.
  std::vector<int64_t> gap_lengths_scans;

  double mean_returns() const;  // per visible scan; 0 without one
  // The visible scans by returns, in six bins: 0, 1, 2, 3, 4, 5 or more.
  std::array<int64_t, 6> binned_returns() const;
  // The fraction of visible scans with at least one return: how often a
  // detector has anything of the target at all; 0 without a visible scan.
  double hit_fraction() const;
  // The shortest and longest gap in seconds; 0 without gaps.
  double shortest_gap_s() const;
  double longest_gap_s() const;
};

struct SeparationStats {
  int64_t scans = 0;  // scans with at least two targets
  double min_m = 0.0;
  double max_m = 0.0;
  int64_t scans_below_3m = 0;
  int64_t scans_above_5m = 0;
  // The closest approaches: the number of times the closest pair came within
  // 1 m, counted once per approach (a run of scans below 1 m).
  int64_t approaches_within_1m = 0;
};

class ScenarioStats {
 public:
  // Frames in time order, every frame with the same targets in the same
  // order (as a Scenario makes them).
  void Add(const SimFrame& frame);

  const std::vector<TargetStats>& targets() const { return targets_; }
  const SeparationStats& separation() const { return separation_; }

  // Human-readable lines: one per target, then the separation, then per
  // target and over all targets the binned returns per visible scan, the
  // fraction of visible scans with a return and the range span.
  std::string Format() const;

 private:
  std::vector<TargetStats> targets_;
  std::vector<int64_t> current_gap_;  // per target, scans since last visible (-1: never seen)
  SeparationStats separation_;
  bool within_1m_ = false;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENARIO_STATS_H_
