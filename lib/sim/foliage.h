// Sparse vegetation as a LiDAR sees it: a tree crown is not a solid ball
// but many small leaf clumps with gaps between them, which move in the wind.
// Some beams meet a clump, the rest pass through to whatever lies behind,
// and which do changes from scan to scan: the flickering returns that a
// detector must not take for a small UAV.
//
// LeafClumps is the foliage of one crown at one instant (the geometry behind
// the Foliage shape, shapes.h); SwayingCrown makes it at any instant.
#ifndef UAVTRACK_SIM_FOLIAGE_H_
#define UAVTRACK_SIM_FOLIAGE_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

// Immutable clumps with a uniform grid over their bounding box, so that a
// ray tests only the clumps in the cells it crosses, nearest cell first,
// and stops at the first cell that holds a hit: a crown of a thousand
// clumps costs a ray a few dozen sphere tests. The answer is exactly the
// nearest crossing over all clumps (each clump is listed in every cell its
// slightly widened bounding box touches, so a hit is always in a cell the
// ray has visited when it is found).
//
// Clumps that sway are made once with room to move (`slack_m`): the grid
// lists each clump wherever it may go, and Moved places the clumps anew
// without rebuilding it, as a crown does every scan.
class LeafClumps {
 public:
  // InvalidArgument for no clumps, a clump that fails ValidateShape, or a
  // negative or non-finite slack.
  static absl::StatusOr<std::shared_ptr<const LeafClumps>> Create(std::vector<Sphere> clumps,
                                                                 double slack_m = 0.0);

  // The same clumps (sizes, reflectivities, grid) with their centres at
  // `centers`, one per clump in order, each within slack_m of where Create
  // put it. InvalidArgument for a wrong count, a non-finite centre or one
  // beyond the slack.
  absl::StatusOr<std::shared_ptr<const LeafClumps>> Moved(std::vector<Eigen::Vector3d> centers) const;

  // The nearest t in (t_min, t_max) at which the ray crosses any clump's
  // surface (Intersect(ray, Sphere) of each), or nothing.
  std::optional<double> Intersect(const Ray& ray, double t_min, double t_max) const;

  const std::vector<Sphere>& clumps() const { return clumps_; }
  // Encloses every clump wherever it may move within the slack.
  const BoundingSphere& bounds() const { return grid_->bounds; }

 private:
  // Where the clumps may be (their places at Create widened by the slack),
  // shared by every Moved copy: cells of `cell` metres from `lo`, `dims`
  // per axis; cell (i, j, k) lists indices[cell_start[c], cell_start[c +
  // 1]), c = i + dims_x (j + dims_y k).
  struct Grid {
    std::vector<Eigen::Vector3d> rest_centers;
    double slack_m = 0.0;
    BoundingSphere bounds;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();
    Eigen::Vector3d hi = Eigen::Vector3d::Zero();
    Eigen::Vector3d cell = Eigen::Vector3d::Ones();
    Eigen::Vector3i dims = Eigen::Vector3i::Ones();
    std::vector<int> cell_start;
    std::vector<int> indices;
  };
  static std::shared_ptr<const Grid> BuildGrid(const std::vector<Sphere>& clumps, double slack_m);

  LeafClumps(std::vector<Sphere> clumps, std::shared_ptr<const Grid> grid)
      : clumps_(std::move(clumps)), grid_(std::move(grid)) {}

  std::vector<Sphere> clumps_;
  std::shared_ptr<const Grid> grid_;
};

// A crown of leaf clumps that sways in the wind. The clumps' rest positions
// and sizes are drawn once from `seed` (portable_random.h), uniformly within
// the crown's sphere; clump i then moves by
//   a (sin(w t + p_i), sin(1.3 w t + q_i), 0.3 sin(0.7 w t + r_i)),
// w = 2 pi / sway_period_s, a = sway_amplitude_m, phases drawn per clump:
// neighbouring clumps move out of step, as leaves do, so the gaps between
// them open and close.
struct CrownOptions {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius_m = 2.5;
  // How opaque the crown is: d, the mean number of clumps a ray through the
  // crown's centre would meet. Of rays aimed evenly over the crown's disc,
  // 2 (1 - e^-d (1 + d)) / d^2 pass through it (the mean of e^(-d chord /
  // 2R)): 53 % at depth 1, 39 % at 1.5, 23 % at 2.5. The clump count
  // follows: d (2/3) R^2 / E[r^2], for clumps of radius r.
  double optical_depth = 1.0;
  double min_clump_radius_m = 0.05;
  double max_clump_radius_m = 0.15;
  double sway_amplitude_m = 0.04;
  double sway_period_s = 2.5;
  double reflectivity = 0.15;  // foliage is dark to a near-infrared LiDAR
  uint64_t seed = 1;
};

class SwayingCrown {
 public:
  // InvalidArgument naming the option: a non-finite centre, a radius,
  // depth or period that is not positive, clump radii outside (0, radius],
  // min > max, a negative amplitude, a reflectivity outside [0, 1], or more
  // than 20,000 clumps.
  static absl::StatusOr<SwayingCrown> Create(const CrownOptions& options);

  // The foliage at t_s (every clump moved by its sway); InvalidArgument for
  // a non-finite time.
  absl::StatusOr<Foliage> At(double t_s) const;

  const CrownOptions& options() const { return options_; }
  int num_clumps() const { return static_cast<int>(rest_->clumps().size()); }

 private:
  // Per clump, the phases of its three sway terms as (cos, sin) pairs: the
  // sines at time t come from three sin/cos of t shared by every clump.
  struct Phases {
    Eigen::Vector3d cos_phase;
    Eigen::Vector3d sin_phase;
  };
  SwayingCrown(CrownOptions options, std::shared_ptr<const LeafClumps> rest,
               std::shared_ptr<const std::vector<Phases>> phases)
      : options_(std::move(options)), rest_(std::move(rest)), phases_(std::move(phases)) {}

  CrownOptions options_;
  std::shared_ptr<const LeafClumps> rest_;  // with room for the sway
  std::shared_ptr<const std::vector<Phases>> phases_;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_FOLIAGE_H_
