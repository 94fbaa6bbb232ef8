// P_D by range, learned online from the tracks that are known to exist.
//
// A target at range r gives a Poisson number of returns whose mean falls
// with r^2 (a fixed cross-section under a fixed angular ray spacing), so the
// prior is P_D(r) = 1 - exp(-mu (r_ref / r)^2) with P_D(r_ref) the
// configured prior. The detector's validation, occlusion and the scan
// pattern change that in ways no model here knows, so the tracker counts:
// per range bin, the confirmed tracks' steps (opportunities) and their
// association probabilities (detections, fractional as JIPDA gives them).
// The estimate is the Beta posterior mean with the prior worth prior_weight
// steps; each bin's counts are scaled down once they pass memory_steps, so
// that it follows a change of scene and stays bounded.
#ifndef UAVTRACK_TRACK_RANGE_DETECTION_PROBABILITY_H_
#define UAVTRACK_TRACK_RANGE_DETECTION_PROBABILITY_H_

#include <vector>

#include "absl/status/status.h"
#include "uavtrack/v1/session_state.pb.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

class RangeDetectionProbability {
 public:
  // `config` must be valid (config::ValidateTrackerConfig).
  explicit RangeDetectionProbability(const v1::JipdaConfig& config);

  // P_D at `range_m` (>= 0; beyond max_range the last bin), clamped to
  // [min_detection_probability, max_detection_probability].
  double At(double range_m) const;
  // The prior alone at `range_m`, clamped the same way.
  double Prior(double range_m) const;

  // One step of a track known to exist at `range_m`, visible with
  // probability `visible` and detected with probability `detected`, both in
  // [0, 1] (`visible` counts as the opportunity).
  void Observe(double range_m, double visible, double detected);

  int bins() const { return static_cast<int>(opportunities_.size()); }

  // The learned counts per bin (tracker_state.cc); InvalidArgument when
  // the state has another number of bins than the config gives.
  void SaveState(v1::TrackerState* state) const;
  absl::Status RestoreState(const v1::TrackerState& state);

 private:
  int Bin(double range_m) const;
  double Clamp(double p) const;

  v1::JipdaConfig config_;
  double mu_;  // prior's mean returns at reference_range
  std::vector<double> opportunities_, detections_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_RANGE_DETECTION_PROBABILITY_H_
