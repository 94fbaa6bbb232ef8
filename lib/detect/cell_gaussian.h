// The returns one cell of the static-scene map has had, as a normal
// distribution (the Normal Distributions Transform of Biber & Strasser 2003):
// where in the cell the structure lies, and whether a new return belongs to
// it. Running mean and scatter with exponential forgetting (Welford's update
// with the weights of the oldest returns shrinking), in the cell's own frame
// (metres from its corner, float: a cell is a metre or so).
#ifndef UAVTRACK_DETECT_CELL_GAUSSIAN_H_
#define UAVTRACK_DETECT_CELL_GAUSSIAN_H_

#include <cmath>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::detect {

struct CellShapeOptions {
  // Added to the covariance on every axis: range noise, pose error, the
  // thickness of real surfaces.
  float floor_variance = 0.01f;
  // Along the axes in which the returns already spread, the structure is
  // taken to continue with at least this variance (see Update).
  float surface_variance = 1.0f;
};

class CellGaussian {
 public:
  // Adds a return; the statistics weigh about the last `max_weight` ones.
  void Add(const Eigen::Vector3f& x, float max_weight);

  // Recomputes the covariance and what depends on it; call after Adds and
  // before the queries below. Needs at least one return.
  void Update(const CellShapeOptions& options);
  // Whether enough returns came since the last Update to move the shape:
  // any while the cell holds few, a sixteenth of its weight once it holds
  // many. A saturated cell's moments move by 1/max_weight a return, and the
  // eigen decomposition of every hit cell in every scan would be a third of
  // the map's time.
  bool Stale() const { return pending_ > 0 && (weight_ <= 32.0f || pending_ * 16.0f >= weight_); }

  // Squared Mahalanobis distance of x from the structure as Update widened
  // it: the test of whether the cell explains a return.
  float Distance2(const Eigen::Vector3f& x) const { return (x - mean_).dot(information_ * (x - mean_)); }
  // Distance of x from the mean across the thinnest axis.
  float AcrossDistance(const Eigen::Vector3f& x) const { return std::abs(thin_axis_.dot(x - mean_)); }
  // The standard deviation along unit direction u.
  float SigmaAlong(const Eigen::Vector3f& u) const { return std::sqrt(u.dot(covariance_ * u)); }
  // The two-sigma width across unit direction u, the narrower way: how
  // much of a ray's neighbourhood the structure fills.
  float WidthAcross(const Eigen::Vector3f& u) const;

  float weight() const { return weight_; }
  const Eigen::Vector3f& mean() const { return mean_; }
  // A plane (a wall, a roof: much thinner one way than the next) rather
  // than a volume (foliage) or a line.
  bool surface() const { return surface_; }
  const Eigen::Vector3f& thin_axis() const { return thin_axis_; }

  // Every member as it is, derived ones too: Update runs only when the
  // shape is Stale, so recomputing them would not give the same cell
  // (detector_state.cc).
  void SaveState(v1::SceneCellState* state) const;
  absl::Status RestoreState(const v1::SceneCellState& state);

 private:
  float weight_ = 0.0f;
  Eigen::Vector3f mean_ = Eigen::Vector3f::Zero();
  Eigen::Matrix3f scatter_ = Eigen::Matrix3f::Zero();  // sum of w (x - mean)(x - mean)^T
  Eigen::Matrix3f covariance_ = Eigen::Matrix3f::Identity();
  Eigen::Matrix3f information_ = Eigen::Matrix3f::Identity();
  Eigen::Vector3f thin_axis_ = Eigen::Vector3f::UnitZ();
  bool surface_ = false;
  int pending_ = 0;  // Adds since the last Update
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_CELL_GAUSSIAN_H_
