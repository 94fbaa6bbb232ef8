#include "lib/detect/detector.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/detect/consistency_validator.h"
#include "lib/detect/dbscan.h"
#include "lib/detect/geometry_validator.h"
#include "lib/detect/jump_validator.h"
#include "lib/detect/voxel_downsample.h"

namespace uavtrack::detect {

DetectorStats& DetectorStats::operator+=(const DetectorStats& o) {
  input_points += o.input_points;
  roi.non_finite += o.roi.non_finite;
  roi.no_return += o.roi.no_return;
  roi.beyond_range += o.roi.beyond_range;
  roi.self_return += o.roi.self_return;
  roi.below_floor += o.roi.below_floor;
  roi.kept += o.roi.kept;
  background_points += o.background_points;
  rejected_warmup += o.rejected_warmup;
  voxels += o.voxels;
  clusters += o.clusters;
  rejected_geometry += o.rejected_geometry;
  rejected_jump += o.rejected_jump;
  rejected_consistency += o.rejected_consistency;
  detections += o.detections;
  return *this;
}

absl::StatusOr<Detector> Detector::Create(const v1::DetectorConfig& config) {
  UAVTRACK_ASSIGN_OR_RETURN(v1::DetectorConfig resolved, config::ResolveDetectorConfig(config));
  return Detector(std::move(resolved));
}

Detector::Detector(v1::DetectorConfig config)
    : config_(std::move(config)),
      // Layer 2 needs the previous scan, Layer 3 the last k.
      history_(std::max(1, config_.consistency().k())),
      images_(config_.static_map().enabled()
                  ? std::max(config_.static_map().support_scans(), config_.static_map().hidden_window()) + 1
                  : 1) {
  if (config_.static_map().enabled()) map_.emplace(config_.static_map(), config_.roi().r_max());
}

Verdict Detector::SceneVerdict(const Eigen::Vector3d& global) const {
  if (!map_) return Verdict::kAccepted;
  const v1::StaticMapConfig& m = config_.static_map();
  if (map_->NearFloor(global, m.ground_clearance())) return Verdict::kGrounded;
  if (m.support_depth() > 0.0) {
    // Within the range noise and the bin's depth at grazing incidence.
    constexpr double kSupportMargin = 0.3;
    const Eigen::Vector3d below = global - Eigen::Vector3d(0.0, 0.0, m.support_depth());
    if (images_.Count(below, kSupportMargin, RayEvidence::kHit, 0, m.support_scans() + 1) > 0) {
      return Verdict::kSupported;
    }
  }
  if (m.hidden_scans() > 0) {
    // Beyond a UAV's size and the range noise.
    constexpr double kHiddenMargin = 1.0;
    const int window = m.hidden_window() + 1;
    if (images_.Count(global, kHiddenMargin, RayEvidence::kOccluded, 1, window) >= m.hidden_scans() &&
        images_.Count(global, kHiddenMargin, RayEvidence::kSeenThrough, 1, window) == 0) {
      return Verdict::kHidden;
    }
  }
  return Verdict::kAccepted;
}

bool Detector::WarmingUp(int64_t t_ns) const {
  return map_ && first_t_ns_ &&
         static_cast<double>(t_ns - *first_t_ns_) * 1e-9 < config_.static_map().warmup_s();
}

void Detector::SubtractStaticScene(const Scan& scan, const Pose& pose, RoiResult& roi, DetectorStats& stats) {
  // Free space comes from every return, beyond r_max and below h_min too:
  // a ray to the ground 12 m below passes through the air the targets fly
  // in. The map learns every return but the airframe's out to a margin past
  // r_max, the ground under h_min too: it knows the edge of the ROI before
  // a candidate can come from there, and what stands on the ground.
  const double learn_sq = std::pow(config_.roi().r_max() + config_.static_map().keep_margin(), 2);
  returns_.clear();
  std::vector<Eigen::Vector3d>& global = located_.points;
  global.clear();
  learned_of_input_.assign(scan.points.size(), kNotLearned);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    const Eigen::Vector3f v(p.x, p.y, p.z);
    if (!v.allFinite() || v.isZero()) continue;
    returns_.push_back(v);
    const Eigen::Vector3d q = v.cast<double>();
    if (q.squaredNorm() <= learn_sq && !InSelfExclusion(config_.roi(), q)) {
      learned_of_input_[i] = static_cast<uint32_t>(global.size());
      global.push_back(pose.ToGlobal(q));
    }
  }
  images_.StartScan().Build(returns_, pose);
  map_->Locate(located_);
  // Every ROI point lies within r_max (keep_margin >= 0) outside the
  // airframe, so it is among the located returns.
  std::vector<Eigen::Vector3f>& points = roi.points;
  size_t kept = 0;
  for (size_t j = 0; j < points.size(); ++j) {
    const bool background = map_->Explains(located_, learned_of_input_[roi.source[j]]);
    if (!background) {
      points[kept] = points[j];
      roi.source[kept++] = roi.source[j];
    }
  }
  stats.background_points = static_cast<int64_t>(points.size() - kept);
  points.resize(kept);
  roi.source.resize(kept);
}

absl::Status Detector::CheckInput(const Scan& scan) const {
  if (last_t_ns_.has_value() && scan.t_ns <= *last_t_ns_) {
    return absl::InvalidArgumentError(
        absl::StrCat("scan t_ns = ", scan.t_ns, " is not after the previous scan's ",
                     *last_t_ns_));
  }
  if (static_cast<int64_t>(scan.points.size()) > config_.max_points()) {
    return absl::ResourceExhaustedError(
        absl::StrCat("scan has ", scan.points.size(), " points, more than max_points = ",
                     config_.max_points()));
  }
  if (!scan.time_offset_ns.empty() && scan.time_offset_ns.size() != scan.points.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("scan time_offset_ns has ", scan.time_offset_ns.size(),
                     " entries for ", scan.points.size(), " points"));
  }
  return absl::OkStatus();
}

const Clustering& Detector::Cluster(absl::Span<const Eigen::Vector3f> voxels, double mean_range,
                                    DetectorStats& stats) {
  const auto& clustering = config_.clustering();
  if (clustering.eps_mode() == v1::EPS_PER_POINT_RANGE) {
    std::vector<float> eps(voxels.size());
    for (size_t i = 0; i < voxels.size(); ++i) {
      eps[i] = static_cast<float>(AdaptiveEps(clustering, voxels[i].norm()));
    }
    stats.eps = clustering.eps0();
    return clusterer_.RunPerPointEps(voxels, eps, clustering.min_pts());
  }
  stats.eps = AdaptiveEps(clustering, mean_range);
  return clusterer_.Run(voxels, static_cast<float>(stats.eps), clustering.min_pts());
}

void Detector::ValidateOne(const std::vector<Eigen::Vector3f>& voxels, const Clustering& clusters, int c,
                           const Pose& pose, Candidate& candidate, DetectorStats& stats) const {
  candidate.shape = MeasureCluster(voxels, clusters.cluster(c));
  ClusterShape& shape = candidate.shape;
  if (!PassesGeometry(config_.geometry(), shape)) {
    candidate.position_global = pose.ToGlobal(shape.centroid);  // the mean
    candidate.verdict = Verdict::kGeometry;
    ++stats.rejected_geometry;
    return;
  }
  shape.centroid = RobustCentroid(voxels, clusters.cluster(c));
  candidate.position_global = pose.ToGlobal(shape.centroid);
  // The clustering's own grid answers the clearance query.
  if (!PassesClearance(config_.geometry(), clusterer_.grid(), clusters.label, c, shape.centroid)) {
    candidate.verdict = Verdict::kClearance;
    ++stats.rejected_geometry;
    return;
  }
  if (const Verdict scene = SceneVerdict(candidate.position_global); scene != Verdict::kAccepted) {
    candidate.verdict = scene;
    ++stats.rejected_geometry;
  }
}

void Detector::Validate(const Scan& scan, const std::vector<Eigen::Vector3f>& voxels, const Clustering& clusters,
                        const Pose& pose, DetectorOutput& out, ScanCandidates& entry) const {
  // Layer 1 and the scene tests for all clusters first: Layers 2 and 3 of
  // each candidate read the history, not this scan's others.
  DetectorStats& stats = out.stats;
  out.candidates.resize(clusters.num_clusters());
  for (int c = 0; c < clusters.num_clusters(); ++c) {
    ValidateOne(voxels, clusters, c, pose, out.candidates[c], stats);
    if (out.candidates[c].verdict == Verdict::kAccepted) entry.positions.push_back(out.candidates[c].position_global);
  }
  const bool warming_up = WarmingUp(scan.t_ns);
  for (Candidate& candidate : out.candidates) {
    if (candidate.verdict != Verdict::kAccepted) continue;
    const Eigen::Vector3d& global = candidate.position_global;
    if (warming_up) {
      candidate.verdict = Verdict::kWarmup;
      ++stats.rejected_warmup;
    } else if (!PassesJump(config_.jump(), history_, scan.t_ns, global)) {
      candidate.verdict = Verdict::kJump;
      ++stats.rejected_jump;
    } else if (!PassesConsistency(config_.consistency(), history_, scan.t_ns, global)) {
      candidate.verdict = Verdict::kConsistency;
      ++stats.rejected_consistency;
    } else {
      Detection& d = out.detections.emplace_back();
      d.t_ns = scan.t_ns;
      d.sensor_id = scan.sensor_id;
      d.position_sensor = candidate.shape.centroid;
      d.position_global = global;
      d.point_count = candidate.shape.count;
      d.extent = candidate.shape.extent;
      d.range = candidate.shape.centroid.norm();
    }
  }
}

absl::StatusOr<DetectorOutput> Detector::Process(const Scan& scan, const Pose& raw_pose) {
  UAVTRACK_RETURN_IF_ERROR(CheckInput(scan));
  UAVTRACK_ASSIGN_OR_RETURN(const Pose pose, ValidatePose(raw_pose));

  DetectorOutput out;
  DetectorStats& stats = out.stats;
  stats.input_points = static_cast<int64_t>(scan.points.size());
  RoiResult roi = ApplyRoiFilter(config_.roi(), scan.points, pose.orientation);
  stats.roi = roi.counts;
  stats.mean_range = roi.mean_range;
  if (!first_t_ns_) first_t_ns_ = scan.t_ns;
  if (map_) SubtractStaticScene(scan, pose, roi, stats);

  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<Eigen::Vector3f> voxels,
                            VoxelDownsample(roi.points, config_.clustering().voxel_size()));
  stats.voxels = static_cast<int64_t>(voxels.size());
  const Clustering& clusters = Cluster(voxels, roi.mean_range, stats);
  stats.clusters = clusters.num_clusters();

  ScanCandidates history_entry{scan.t_ns, {}};
  Validate(scan, voxels, clusters, pose, out, history_entry);
  stats.detections = static_cast<int>(out.detections.size());

  history_.Push(std::move(history_entry));
  // Learned last: every test of this scan read the map as the scans before
  // it left it.
  if (map_) {
    detected_.clear();
    for (const Detection& d : out.detections) detected_.push_back(d.position_global);
    map_->Learn(located_, images_.latest(), scan.t_ns, detected_);
  }
  last_t_ns_ = scan.t_ns;
  return out;
}

}  // namespace uavtrack::detect
