// The sparse-LiDAR UAV detector of the paper (Sec. III-B), one scan at a time:
// ROI filter -> voxel grid -> range-adaptive DBSCAN -> Layer 1 (geometry) ->
// centroid -> Layer 2 (spatial jump) and Layer 3 (temporal consistency) in
// the global frame -> detections.
//
// One Detector follows one sensor: Layers 2 and 3 remember that sensor's
// recent candidates. It is not thread-safe; independent Detectors are.
#ifndef UAVTRACK_DETECT_DETECTOR_H_
#define UAVTRACK_DETECT_DETECTOR_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/detection.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/detect/candidate_history.h"
#include "lib/detect/cluster_shape.h"
#include "lib/detect/dbscan.h"
#include "lib/config/detector_config.h"
#include "lib/detect/range_image_history.h"
#include "lib/detect/roi_filter.h"
#include "lib/detect/static_scene_map.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::detect {

// What happened to one scan, stage by stage; every count is exact.
struct DetectorStats {
  int64_t input_points = 0;
  RoiCounts roi;
  int64_t voxels = 0;           // points after the voxel grid
  double mean_range = 0.0;      // r of eq. 2
  double eps = 0.0;             // eps(r) of eq. 2 (scan-mean mode; else eps0)
  int clusters = 0;
  int64_t background_points = 0;  // kept by the ROI, explained by the static-scene map
  int rejected_warmup = 0;      // clusters before the static-scene map has learned the scene
  int rejected_geometry = 0;    // Layer 1 (size, extent, clearance, structure below)
  int rejected_jump = 0;        // Layer 2
  int rejected_consistency = 0; // Layer 3 (only counts Layer-2 survivors)
  int detections = 0;

  // Sums the counts of `other` into this (mean_range and eps are per scan
  // and are left as they are).
  DetectorStats& operator+=(const DetectorStats& other);
};

// Why a cluster did not become a detection (kAccepted: it did).
enum class Verdict {
  kAccepted,
  kWarmup,
  kGeometry,
  kClearance,
  kGrounded,
  kSupported,
  kHidden,
  kJump,
  kConsistency,
};

// One cluster of the scan and its fate: for diagnostics ("why was my target
// not detected?") and for evaluating the layers one by one.
struct Candidate {
  // The robust centroid in G; for clusters Layer 1 rejected, the mean.
  Eigen::Vector3d position_global = Eigen::Vector3d::Zero();
  ClusterShape shape;  // in the sensor frame
  Verdict verdict = Verdict::kAccepted;
};

struct DetectorOutput {
  std::vector<Detection> detections;
  // Every cluster of the scan, in cluster order; the accepted ones are the
  // detections, in the same order.
  std::vector<Candidate> candidates;
  DetectorStats stats;
};

class Detector {
 public:
  // Resolves the preset and validates; InvalidArgument/NotFound naming the
  // offending field otherwise.
  static absl::StatusOr<Detector> Create(const v1::DetectorConfig& config);

  // Detects UAVs in `scan`, whose ego pose (L in G at scan.t_ns) is `pose`.
  // InvalidArgument, with the detector's state untouched, when: the scan is
  // not later than the previous one, the pose is not finite or its quaternion
  // not unit, time_offset_ns is neither empty nor one per point. The scan is
  // refused with ResourceExhausted when it has more than max_points points.
  // An empty scan, or one whose points are all non-finite, is valid: no
  // detections, the drops counted in the stats.
  absl::StatusOr<DetectorOutput> Process(const Scan& scan, const Pose& pose);

  const v1::DetectorConfig& config() const { return config_; }
  // The static-scene model, when the config enables it.
  const StaticSceneMap* static_map() const { return map_ ? &*map_ : nullptr; }

  // What the next Process reads from the scans before it: Layers 2 and 3's
  // candidate history, the scan times, the static-scene map and the recent
  // range images (detector_state.cc). A detector of the same config
  // restored from it continues bit for bit as this one would.
  void SaveState(v1::DetectorState* state) const;
  // InvalidArgument naming the field for a state that does not fit this
  // detector's config; the detector is then unchanged.
  absl::Status RestoreState(const v1::DetectorState& state);

 private:
  explicit Detector(v1::DetectorConfig config);

  absl::Status CheckInput(const Scan& scan) const;
  // Removes from the ROI's points the returns the static-scene map
  // explains, counted in `stats`; keeps the scan's range image and its
  // returns in G, located in the map, for the map to learn.
  void SubtractStaticScene(const Scan& scan, const Pose& pose, RoiResult& roi, DetectorStats& stats);
  bool WarmingUp(int64_t t_ns) const;
  // The static-scene tests of a candidate at `global`: kAccepted when it
  // passes them.
  Verdict SceneVerdict(const Eigen::Vector3d& global) const;
  const Clustering& Cluster(absl::Span<const Eigen::Vector3f> voxels, double mean_range, DetectorStats& stats);
  // Layer 1 and the scene tests of cluster c.
  void ValidateOne(const std::vector<Eigen::Vector3f>& voxels, const Clustering& clusters, int c, const Pose& pose,
                   Candidate& candidate, DetectorStats& stats) const;
  // Every cluster through the layers: the candidates and detections into
  // `out`, the positions of those that passed Layer 1 into `entry`.
  void Validate(const Scan& scan, const std::vector<Eigen::Vector3f>& voxels, const Clustering& clusters,
                const Pose& pose, DetectorOutput& out, ScanCandidates& entry) const;

  v1::DetectorConfig config_;
  CandidateHistory history_;
  std::optional<int64_t> last_t_ns_;
  std::optional<int64_t> first_t_ns_;
  std::optional<StaticSceneMap> map_;
  RangeImageHistory images_;  // the current scan's and the ones before
  std::vector<Eigen::Vector3f> returns_;  // scratch: the scan's valid returns
  // Scratch: the returns to learn, in G, located in the map; the position
  // among them of each input point (kNotLearned: not learned).
  StaticSceneMap::ScanReturns located_;
  std::vector<uint32_t> learned_of_input_;
  static constexpr uint32_t kNotLearned = ~uint32_t{0};
  std::vector<Eigen::Vector3d> detected_; // scratch: the detections' positions
  // Working memory kept across scans.
  DbscanClusterer clusterer_;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_DETECTOR_H_
