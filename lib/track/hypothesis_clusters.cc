#include "lib/track/hypothesis_clusters.h"

#include <algorithm>
#include <numeric>
#include <utility>

namespace uavtrack::track {
namespace {

// Nodes 0..tracks-1 are tracks, tracks..tracks+detections-1 detections.
class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int v) {
    while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
    return v;
  }
  // The smaller root wins, so that a cluster's root is its smallest node:
  // a track whenever the cluster has one.
  void Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace

std::vector<HypothesisCluster> ClusterHypotheses(const HypothesisTable& table) {
  const int n = table.tracks;
  UnionFind sets(n + table.detections);
  for (const Hypothesis& h : table.gated) sets.Join(h.track, n + h.detection);
  // Every gated pair's root is the smallest track of its cluster.
  std::vector<int> cluster_of_root(n, -1);
  std::vector<HypothesisCluster> clusters;
  std::vector<char> detection_seen(table.detections, 0);
  for (size_t k = 0; k < table.gated.size(); ++k) {
    const Hypothesis& h = table.gated[k];
    const int root = sets.Find(h.track);
    if (cluster_of_root[root] < 0) {
      cluster_of_root[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    HypothesisCluster& c = clusters[cluster_of_root[root]];
    // Pairs are ordered by track: each track's pairs are contiguous.
    if (c.tracks.empty() || c.tracks.back() != h.track) c.tracks.push_back(h.track);
    if (!detection_seen[h.detection]) {
      detection_seen[h.detection] = 1;
      c.detections.push_back(h.detection);
    }
    c.pairs.push_back(static_cast<int>(k));
  }
  for (HypothesisCluster& c : clusters) std::sort(c.detections.begin(), c.detections.end());
  return clusters;
}

std::vector<ClusterCell> ClusterCells(const HypothesisTable& table, const HypothesisCluster& cluster) {
  std::vector<ClusterCell> cells;
  cells.reserve(cluster.pairs.size());
  // Pairs are ordered by track, then detection, as are the cluster's lists.
  int row = 0;
  for (int k : cluster.pairs) {
    const Hypothesis& h = table.gated[k];
    while (cluster.tracks[row] != h.track) ++row;
    const int col = static_cast<int>(
        std::lower_bound(cluster.detections.begin(), cluster.detections.end(), h.detection) -
        cluster.detections.begin());
    cells.push_back({row, col, &h});
  }
  return cells;
}

}  // namespace uavtrack::track
