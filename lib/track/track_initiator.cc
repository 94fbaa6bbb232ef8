#include "lib/track/track_initiator.h"

#include "lib/track/imm_parameters.h"

namespace uavtrack::track {

TrackInitiator::TrackInitiator(const v1::TrackerConfig& config) : config_(config) {}

filter::ImmState TrackInitiator::StartState(const Eigen::Vector3d& position) const {
  const double sp = config_.motion().measurement_sigma();
  const double sv = config_.motion().initial_velocity_sigma();
  filter::GaussianState initial;
  initial.mean << position, Eigen::Vector3d::Zero();
  initial.covariance.setZero();
  initial.covariance.diagonal() << sp * sp, sp * sp, sp * sp, sv * sv, sv * sv, sv * sv;
  return filter::StartImm(initial, InitialModelProbabilities(config_));
}

InitiationResult TrackInitiator::Initiate(int64_t t_ns, absl::Span<const Detection> detections,
                                          absl::Span<const int> candidates,
                                          absl::Span<const Eigen::Vector3d> existing_positions,
                                          int capacity, int64_t* next_id) const {
  const auto& m = config_.management();
  const double min_sep2 = m.min_initiation_separation() * m.min_initiation_separation();
  auto far_from = [min_sep2](const Eigen::Vector3d& z, const auto& positions) {
    for (const Eigen::Vector3d& p : positions) {
      if ((z - p).squaredNorm() < min_sep2) return false;
    }
    return true;
  };
  InitiationResult result;
  std::vector<Eigen::Vector3d> started;
  for (int index : candidates) {
    const Detection& d = detections[index];
    if (d.point_count < m.min_initiation_points()) continue;
    const Eigen::Vector3d& z = d.position_global;
    if (!far_from(z, existing_positions) || !far_from(z, started)) continue;
    if (static_cast<int>(result.tracks.size()) >= capacity) {
      ++result.dropped_by_limit;
      continue;
    }
    Track track;
    track.id = (*next_id)++;
    track.status = TrackStatus::kTentative;
    track.state = StartState(z);
    track.created_ns = t_ns;
    track.last_hit_ns = t_ns;
    track.last_hit_state = track.state;
    track.last_range = d.range;
    track.steps = 1;
    track.hits = 1;
    track.window_steps = 1;
    track.window_hits = 1;
    track.anchor_position = z;
    track.anchor_t_ns = t_ns;
    result.tracks.push_back(std::move(track));
    started.push_back(z);
  }
  return result;
}

}  // namespace uavtrack::track
