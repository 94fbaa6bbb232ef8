#include "lib/track/hypothesiser.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>
#include <utility>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "lib/core/time.h"
#include "lib/track/imm_parameters.h"

namespace uavtrack::track {
namespace {

// Below this the anchor and the detection are from (nearly) the same time
// and no velocity can be read from them.
constexpr double kMinAnchorAgeS = 1e-3;

// ln N(y; 0, S) from S^-1 and ln|S|.
double GaussianLogDensity(const Eigen::Vector3d& y, const Eigen::Matrix3d& s_inverse,
                          double log_det) {
  return -0.5 * (y.dot(s_inverse * y) + log_det + 3.0 * std::log(2.0 * M_PI));
}

}  // namespace

Hypothesiser::Hypothesiser(const v1::TrackerConfig& config)
    : config_(config),
      gate_(config::ChiSquare3Quantile(config.gating().gate_probability())),
      dormant_gate_(config::ChiSquare3Quantile(config.gating().dormant_gate_probability())),
      measurement_noise_(ImmParametersFromConfig(config).measurement_noise) {}

Eigen::Matrix3d Hypothesiser::FloorCovariance(const Eigen::Matrix3d& s, double floor_sigma) {
  const double floor = floor_sigma * floor_sigma;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(s);
  Eigen::Vector3d values = eigen.eigenvalues();
  if (values.minCoeff() >= floor) return s;
  values = values.cwiseMax(floor);
  return eigen.eigenvectors() * values.asDiagonal() * eigen.eigenvectors().transpose();
}

HypothesisTable Hypothesiser::Gate(int64_t t_ns, absl::Span<const Track* const> tracks,
                                   absl::Span<const filter::ImmPrediction> predictions,
                                   absl::Span<const Eigen::Vector3d> detections) const {
  HypothesisTable table;
  table.tracks = static_cast<int>(tracks.size());
  table.detections = static_cast<int>(detections.size());
  table.gate_probability.assign(tracks.size(), config_.gating().gate_probability());
  for (int i = 0; i < table.tracks; ++i) {
    const Track& track = *tracks[i];
    const filter::ImmPrediction& prediction = predictions[i];
    const Eigen::Vector3d& z_hat = prediction.fused_measurement.z_hat;
    const Eigen::Matrix3d s = FloorCovariance(prediction.fused_measurement.innovation_covariance,
                                              config_.gating().min_innovation_sigma());
    const Eigen::Matrix3d s_inverse = s.inverse();
    // d^2 >= |y|^2 / lambda_max(S) >= |y|^2 / trace(S): a cheap rejection
    // of the far-away detections before the quadratic form.
    const double reject_beyond = gate_ * s.trace();
    const Eigen::Vector3d velocity = prediction.fused.mean.tail<3>();
    const double anchor_age_s = SecondsSince(track.anchor_t_ns, t_ns);
    for (int j = 0; j < table.detections; ++j) {
      const Eigen::Vector3d y = detections[j] - z_hat;
      if (y.squaredNorm() > reject_beyond) continue;
      const double d2 = y.dot(s_inverse * y);
      if (!(d2 <= gate_)) continue;
      Hypothesis h;
      h.track = i;
      h.detection = j;
      h.mahalanobis_squared = d2;
      h.log_likelihood = filter::ImmLogLikelihood(prediction, detections[j]);
      const Eigen::Vector3d from_anchor = detections[j] - track.anchor_position;
      h.anchor_distance = from_anchor.norm();
      h.velocity_mismatch =
          anchor_age_s > kMinAnchorAgeS ? (from_anchor / anchor_age_s - velocity).norm() : 0.0;
      table.gated.push_back(h);
    }
  }
  if (config_.association() == v1::ASSOCIATION_JPDA && config_.jpda().unresolved_distance() > 0.0) {
    table.unresolved = UnresolvedPairs(t_ns, tracks, predictions, detections, table.gated);
  }
  return table;
}

// Pairs of live tracks closer than unresolved_distance, each with an anchor
// (a confident detection of its own) at most unresolved_anchor_age old,
// nearest first, each track in one pair at most; and the detections gated
// to both tracks, scored against the pair's midpoint: z = (x_a + x_b) / 2 + v
// has the covariance (P_a + P_b) / 4 + R = (S_a + S_b) / 4 + R / 2 (the two
// estimates taken as independent).
std::vector<UnresolvedPair> Hypothesiser::UnresolvedPairs(int64_t t_ns, absl::Span<const Track* const> tracks,
                                                          absl::Span<const filter::ImmPrediction> predictions,
                                                          absl::Span<const Eigen::Vector3d> detections,
                                                          const std::vector<Hypothesis>& gated) const {
  const double distance = config_.jpda().unresolved_distance();
  const double max_anchor_age = config_.jpda().unresolved_anchor_age();
  std::vector<std::pair<double, std::pair<int, int>>> close;
  const int n = static_cast<int>(predictions.size());
  for (int a = 0; a < n; ++a) {
    if (SecondsSince(tracks[a]->anchor_t_ns, t_ns) > max_anchor_age) continue;
    for (int b = a + 1; b < n; ++b) {
      if (SecondsSince(tracks[b]->anchor_t_ns, t_ns) > max_anchor_age) continue;
      const double d =
          (predictions[a].fused_measurement.z_hat - predictions[b].fused_measurement.z_hat).norm();
      if (d < distance) close.push_back({d, {a, b}});
    }
  }
  if (close.empty()) return {};
  std::sort(close.begin(), close.end());
  std::vector<std::vector<int>> gated_to(n);
  for (const Hypothesis& h : gated) gated_to[h.track].push_back(h.detection);  // ascending
  std::vector<char> paired(n, 0);
  std::vector<UnresolvedPair> pairs;
  for (const auto& [d, ab] : close) {
    const auto [a, b] = ab;
    if (paired[a] || paired[b]) continue;
    paired[a] = paired[b] = 1;
    const filter::MeasurementPrediction& pa = predictions[a].fused_measurement;
    const filter::MeasurementPrediction& pb = predictions[b].fused_measurement;
    UnresolvedPair pair;
    pair.track_a = a;
    pair.track_b = b;
    pair.probability = 1.0 - d / distance;
    pair.half_separation = 0.5 * (pa.z_hat - pb.z_hat);
    const Eigen::Vector3d mid = 0.5 * (pa.z_hat + pb.z_hat);
    const Eigen::Matrix3d s = 0.25 * (pa.innovation_covariance + pb.innovation_covariance) + 0.5 * measurement_noise_;
    const Eigen::Matrix3d s_inverse = s.inverse();
    const double log_det = std::log(s.determinant());
    std::vector<int> both;
    std::set_intersection(gated_to[a].begin(), gated_to[a].end(), gated_to[b].begin(), gated_to[b].end(),
                          std::back_inserter(both));
    for (int j : both) {
      pair.detections.push_back(j);
      pair.log_likelihoods.push_back(GaussianLogDensity(detections[j] - mid, s_inverse, log_det));
    }
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

HypothesisTable Hypothesiser::GateDormant(int64_t t_ns, absl::Span<const Track* const> tracks,
                                          absl::Span<const Eigen::Vector3d> detections,
                                          absl::Span<const int> candidates) const {
  HypothesisTable table;
  table.tracks = static_cast<int>(tracks.size());
  table.detections = static_cast<int>(candidates.size());
  table.gate_probability.assign(tracks.size(), config_.gating().dormant_gate_probability());
  const double max_distance = config_.gating().max_dormant_distance();
  for (int i = 0; i < table.tracks; ++i) {
    const Track& track = *tracks[i];
    const filter::GaussianState last = filter::FuseImm(track.state);
    const double since_s = SecondsSince(track.last_hit_ns, t_ns);
    const double spread = config_.gating().dormant_spread_speed() * since_s;
    const Eigen::Matrix3d spread_noise = measurement_noise_ + Eigen::Matrix3d::Identity() * (spread * spread);
    // Two centres: where the target would be had it stopped, and had it
    // flown on at its last velocity for tau, with that velocity's
    // uncertainty carried along (the CV prediction's position block) and the
    // displacement capped at max_dormant_distance, so that a stale velocity
    // cannot carry the gate arbitrarily far.
    const Eigen::Vector3d stopped = last.mean.head<3>();
    const double tau = std::min(since_s, config_.gating().dormant_extrapolation_horizon());
    Eigen::Vector3d displacement = last.mean.tail<3>() * tau;
    if (displacement.norm() > max_distance) displacement *= max_distance / displacement.norm();
    const Eigen::Matrix3d p = last.covariance.topLeftCorner<3, 3>();
    const Eigen::Matrix3d pv = last.covariance.topRightCorner<3, 3>();
    const Eigen::Matrix3d vv = last.covariance.bottomRightCorner<3, 3>();
    struct Centre {
      Eigen::Vector3d position;
      Eigen::Matrix3d s_inverse;
      double log_det = 0.0;
    };
    std::vector<Centre> centres;
    for (const auto& [position, covariance] :
         {std::pair{stopped, Eigen::Matrix3d(p)},
          std::pair{Eigen::Vector3d(stopped + displacement),
                    Eigen::Matrix3d(p + tau * (pv + pv.transpose()) + tau * tau * vv)}}) {
      const Eigen::Matrix3d s = FloorCovariance(covariance + spread_noise, config_.gating().min_innovation_sigma());
      centres.push_back({position, s.inverse(), std::log(s.determinant())});
      if (tau <= 0.0) break;  // one centre
    }
    for (int k = 0; k < table.detections; ++k) {
      const Eigen::Vector3d& z = detections[candidates[k]];
      // Of the centres whose gate and distance cap the detection passes, the
      // one that explains it best.
      std::optional<Hypothesis> best;
      for (const Centre& centre : centres) {
        const Eigen::Vector3d y = z - centre.position;
        if (y.norm() > max_distance) continue;
        const double d2 = y.dot(centre.s_inverse * y);
        if (!(d2 <= dormant_gate_)) continue;
        const double log_likelihood = GaussianLogDensity(y, centre.s_inverse, centre.log_det);
        if (best && best->log_likelihood >= log_likelihood) continue;
        Hypothesis h;
        h.track = i;
        h.detection = k;
        h.mahalanobis_squared = d2;
        h.log_likelihood = log_likelihood;
        h.anchor_distance = y.norm();  // for a dormant track: from the gate's centre
        h.velocity_mismatch = 0.0;     // a dormant track's velocity is stale
        best = h;
      }
      if (best) table.gated.push_back(*best);
    }
  }
  return table;
}

}  // namespace uavtrack::track
