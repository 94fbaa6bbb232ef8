// Gating (paper Sec. III-C3): which detections may belong to which track,
// with the statistics each data associator needs. A pair is gated when
// d^2 = y^T S^-1 y <= gamma (eq. 10), gamma the chi-square quantile (3 dof)
// of the configured gate probability.
//
// S is the innovation covariance of the track's fused IMM prediction with
// its eigenvalues raised to at least min_innovation_sigma^2: without the
// floor, a track updated many times has S close to R and a detection
// displaced by a manoeuvre or by the 450 mm airframe's extent falls outside
// the gate. The floor widens only the gate; the likelihoods and the filter
// use the true S.
//
// Dormant tracks are gated separately, around their last known position
// with the last position covariance, R, and a spread growing with the time
// since their last hit (dormant_spread_speed), against the wider dormant
// gate and the max_dormant_distance cap.
#ifndef UAVTRACK_TRACK_HYPOTHESISER_H_
#define UAVTRACK_TRACK_HYPOTHESISER_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/types/span.h"
#include "lib/filter/imm_filter.h"
#include "lib/track/hypothesis.h"
#include "lib/track/track.h"
#include "lib/config/tracker_config.h"

namespace uavtrack::track {

class Hypothesiser {
 public:
  // `config` must be valid.
  explicit Hypothesiser(const v1::TrackerConfig& config);

  // Live tracks: tracks[k] predicted to t_ns as predictions[k].
  HypothesisTable Gate(int64_t t_ns, absl::Span<const Track* const> tracks,
                       absl::Span<const filter::ImmPrediction> predictions,
                       absl::Span<const Eigen::Vector3d> detections) const;

  // Dormant tracks at t_ns, against the detections `candidates` (indices
  // into `detections`); the table's detection indices are positions in
  // `candidates`.
  HypothesisTable GateDormant(int64_t t_ns, absl::Span<const Track* const> tracks,
                              absl::Span<const Eigen::Vector3d> detections,
                              absl::Span<const int> candidates) const;

  double gate() const { return gate_; }
  double dormant_gate() const { return dormant_gate_; }

  // S with its eigenvalues raised to at least floor^2 (exposed for tests).
  static Eigen::Matrix3d FloorCovariance(const Eigen::Matrix3d& s, double floor_sigma);

 private:
  std::vector<UnresolvedPair> UnresolvedPairs(int64_t t_ns, absl::Span<const Track* const> tracks,
                                              absl::Span<const filter::ImmPrediction> predictions,
                                              absl::Span<const Eigen::Vector3d> detections,
                                              const std::vector<Hypothesis>& gated) const;

  v1::TrackerConfig config_;
  double gate_;
  double dormant_gate_;
  Eigen::Matrix3d measurement_noise_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_HYPOTHESISER_H_
