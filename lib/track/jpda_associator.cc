#include "lib/track/jpda_associator.h"

#include <algorithm>
#include <cmath>

#include "lib/core/status_macros.h"
#include "lib/track/hypothesis_check.h"

namespace uavtrack::track {
namespace {

// P_D N / lambda from ln N, the weight of a detection taken by a track or
// by an unresolved pair, kept below the double range: a likelihood ratio of
// e^600 is already certainty against anything else in the cluster.
double LikelihoodRatio(double pd, double log_likelihood, double clutter_density) {
  return std::exp(std::min(std::log(pd) + log_likelihood - std::log(clutter_density), 600.0));
}

}  // namespace

assign::JpdaProblem JpdaAssociator::MakeProblem(const HypothesisTable& table,
                                                const HypothesisCluster& cluster,
                                                const v1::JpdaConfig& config) {
  const double pd = config.detection_probability();
  const int n = static_cast<int>(cluster.tracks.size());
  const int m = static_cast<int>(cluster.detections.size());
  assign::JpdaProblem problem;
  problem.weight = Eigen::MatrixXd::Zero(n, m);
  problem.miss.resize(n);
  for (int a = 0; a < n; ++a) problem.miss(a) = 1.0 - pd * table.gate_probability[cluster.tracks[a]];
  for (const ClusterCell& cell : ClusterCells(table, cluster)) {
    problem.weight(cell.row, cell.col) = LikelihoodRatio(pd, cell.pair->log_likelihood, config.clutter_density());
  }
  return problem;
}

namespace {

// Past this bound on its joint events a cluster with unresolved pairs is
// solved as plain JPDA: enumeration costs about 4 ns per event of the bound
// (bench/tracker_benchmark.cc, BM_UnresolvedCluster), 0.2 ms here.
constexpr double kMaxEnumeratedEvents = 5e4;

int PositionIn(const std::vector<int>& sorted, int value) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), value);
  return it != sorted.end() && *it == value ? static_cast<int>(it - sorted.begin()) : -1;
}

}  // namespace

std::vector<ClusterPair> JpdaAssociator::UnresolvedPairsIn(const HypothesisTable& table,
                                                           const HypothesisCluster& cluster,
                                                           const v1::JpdaConfig& config,
                                                           std::vector<const UnresolvedPair*>* sources) {
  std::vector<ClusterPair> pairs;
  for (const UnresolvedPair& u : table.unresolved) {
    const int row_a = PositionIn(cluster.tracks, u.track_a);
    const int row_b = PositionIn(cluster.tracks, u.track_b);
    if (row_a < 0 || row_b < 0 || u.detections.empty()) continue;
    ClusterPair pair;
    pair.row_a = row_a;
    pair.row_b = row_b;
    pair.probability = u.probability;
    pair.weight = Eigen::VectorXd::Zero(static_cast<int>(cluster.detections.size()));
    for (size_t k = 0; k < u.detections.size(); ++k) {
      const int col = PositionIn(cluster.detections, u.detections[k]);
      if (col >= 0) {
        pair.weight(col) =
            LikelihoodRatio(config.detection_probability(), u.log_likelihoods[k], config.clutter_density());
      }
    }
    pair.miss = 1.0 - config.detection_probability() *
                          0.5 * (table.gate_probability[u.track_a] + table.gate_probability[u.track_b]);
    pairs.push_back(std::move(pair));
    sources->push_back(&u);
  }
  return pairs;
}

void JpdaAssociator::AddMarginals(const HypothesisCluster& cluster, const Eigen::MatrixXd& beta,
                                  Association& out) {
  for (size_t a = 0; a < cluster.tracks.size(); ++a) {
    for (size_t b = 0; b < cluster.detections.size(); ++b) {
      const double p = beta(a, b);
      if (p <= 0.0) continue;
      const int j = cluster.detections[b];
      out.track_weights[cluster.tracks[a]].push_back({j, p});
      out.claimed[j] += p;
    }
  }
}

// A detection the pair took updates each of its tracks at the detection
// shifted by that track's half of the predicted separation; it is claimed
// once.
void JpdaAssociator::AddPairMarginals(const HypothesisCluster& cluster, const std::vector<const UnresolvedPair*>& sources,
                                      const UnresolvedMarginals& marginals, Association& out) {
  for (size_t p = 0; p < sources.size(); ++p) {
    const int track_a = sources[p]->track_a;
    const int track_b = sources[p]->track_b;
    const Eigen::Vector3d& half = sources[p]->half_separation;
    for (size_t b = 0; b < cluster.detections.size(); ++b) {
      const double beta = marginals.paired[p](b);
      if (beta <= 0.0) continue;
      const int j = cluster.detections[b];
      out.track_weights[track_a].push_back({j, beta, half, true});
      out.track_weights[track_b].push_back({j, beta, -half, true});
      out.claimed[j] += beta;
    }
  }
}

absl::StatusOr<Association> JpdaAssociator::Associate(const HypothesisTable& table) const {
  UAVTRACK_RETURN_IF_ERROR(CheckHypothesisTable(table));
  assign::JpdaOptions options;
  options.max_exact_side = config_.max_exact_side();
  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  for (const HypothesisCluster& cluster : ClusterHypotheses(table)) {
    const assign::JpdaProblem problem = MakeProblem(table, cluster, config_);
    std::vector<const UnresolvedPair*> sources;
    const std::vector<ClusterPair> pairs = UnresolvedPairsIn(table, cluster, config_, &sources);
    const bool enumerated = !pairs.empty() && EnumerationFits(problem, pairs, kMaxEnumeratedEvents);
    if (!pairs.empty()) ++(enumerated ? out.unresolved_clusters : out.unresolved_too_large);
    if (enumerated) {
      UAVTRACK_ASSIGN_OR_RETURN(const UnresolvedMarginals marginals, EnumerateUnresolvedJpda(problem, pairs));
      AddMarginals(cluster, marginals.beta, out);
      AddPairMarginals(cluster, sources, marginals, out);
      continue;
    }
    UAVTRACK_ASSIGN_OR_RETURN(const assign::JpdaMarginals marginals, assign::ComputeJpdaMarginals(problem, options));
    AddMarginals(cluster, marginals.beta, out);
    out.error_bound = std::max(out.error_bound, marginals.error_bound);
    out.approximated_clusters += marginals.approximated_clusters;
  }
  return out;
}

}  // namespace uavtrack::track
