// Independent clusters of a step's gated pairs: tracks and detections
// connected through gates. Association decisions in one cluster cannot
// affect another, so both associators solve cluster by cluster; found with
// union-find in O(tracks + detections + pairs), never a dense tracks x
// detections matrix (a cluttered scene has thousands of detections).
#ifndef UAVTRACK_TRACK_HYPOTHESIS_CLUSTERS_H_
#define UAVTRACK_TRACK_HYPOTHESIS_CLUSTERS_H_

#include <vector>

#include "lib/track/hypothesis.h"

namespace uavtrack::track {

struct HypothesisCluster {
  std::vector<int> tracks;      // ascending
  std::vector<int> detections;  // ascending
  std::vector<int> pairs;       // indices into HypothesisTable::gated, ascending
};

// Clusters with at least one gated pair, ordered by their smallest track.
// Tracks and detections without a gated pair belong to none. `table` must
// pass CheckHypothesisTable.
std::vector<HypothesisCluster> ClusterHypotheses(const HypothesisTable& table);

// Where each of the cluster's pairs sits in its weight problem: (row, column)
// = (position of the pair's track in cluster.tracks, of its detection in
// cluster.detections), in cluster.pairs order.
struct ClusterCell {
  int row = 0;
  int col = 0;
  const Hypothesis* pair = nullptr;
};
std::vector<ClusterCell> ClusterCells(const HypothesisTable& table, const HypothesisCluster& cluster);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_HYPOTHESIS_CLUSTERS_H_
