// A per-sensor model of the static scene around the sensor, in the global
// frame G, learned online from the scans and their ego poses: which space
// holds static structure (walls, roofs, poles, trees, parked vehicles), so
// that the detector can call a single return a candidate when the structure
// does not explain it. The idea follows VoFOD (Vrba, Walter, Saska et al.,
// "On Onboard LiDAR-Based Flying Object Detection", IEEE T-RO 2024): learn
// the background and look for what is not part of it. The design is our own,
// for returns far sparser than VoFOD's (one or two per target and scan, a
// roof at grazing incidence hit once per square metre every few scans);
// docs/static_scene_model.md has the measurements.
//
// Storage is a sparse hash of cells (cell_size, 1 m by default; only cells
// that were hit exist). Each cell keeps the running mean and covariance of
// its returns, so it knows where within it the structure lies (a plane, a
// line, a volume of foliage), as in the Normal Distributions Transform
// (Biber & Strasser 2003): a return explained by a static cell lies within
// explain_sigmas of that cell's distribution (its covariance plus a floor).
// A cell lives through three states:
//   transient  hit, but not repeatedly enough to be structure;
//   compact    persistent (hit in persist_scans scans over persist_s, no
//              pause over gap_s), but its group of persistent cells (cells
//              joined when their two-sigma ellipsoids touch) spans no more
//              than structure_extent: a hovering UAV;
//   static     persistent and in a group larger than that, or joined to a
//              static cell: structure.
// The size test keeps a UAV that hovers for minutes in the foreground
// without asking the tracker: it never grows into structure however long it
// stays. Nothing from a tracker masks learning, so the map and the detector
// depend on the scans alone, and a confirmed false track cannot keep its own
// clutter from being learned.
//
// Forgetting: a static cell whose mean free_checks checks against the scans'
// range images found seen through, with no hit in between, is dropped (a
// vehicle that drives off); so is a static cell not hit for forget_s and any
// other cell not hit for idle_s. Cells beyond r_max + keep_margin from the
// sensor are dropped, and at most max_cells exist.
//
// Deterministic: cells live in a vector in the order they were made, the
// hash only maps keys to positions, and every pass walks the vector; the
// same scans give the same map in any process.
#ifndef UAVTRACK_DETECT_STATIC_SCENE_MAP_H_
#define UAVTRACK_DETECT_STATIC_SCENE_MAP_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "absl/container/flat_hash_map.h"
#include "absl/types/span.h"
#include "lib/detect/range_image.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

struct StaticMapStats {
  int64_t cells = 0;
  int64_t compact_cells = 0;
  int64_t static_cells = 0;
  int64_t refused_points = 0;  // not learned: max_cells reached or out of the key range
  int64_t freed_cells = 0;     // static cells dropped as seen through
  int64_t bytes = 0;           // memory held (cells, index, scratch), estimated
};

class StaticSceneMap {
 public:
  // `config` validated; `r_max` the ROI's, which the map covers.
  StaticSceneMap(const v1::StaticMapConfig& config, double r_max);

  // True when a static cell (the point's own or one of the seven that share
  // the corner of the cell nearest to the point) explains `p`. Reads the map
  // as the previous Learn left it.
  bool Explains(const Eigen::Vector3d& p) const;

  // True when the floor under `p` lies at most `depth` below it, or above
  // it: what stands on the ground (a pedestrian, a car) rather than flies.
  // The floor is the lowest static cell's mean per column of kFloorColumn;
  // under a column that never saw one, the lowest of the nearest ring of
  // columns (up to kFloorRings away) that did.
  bool NearFloor(const Eigen::Vector3d& p, double depth) const;

  // Edge of the floor's columns (m), and how far (in columns) NearFloor
  // looks for a floor: 24 m.
  static constexpr double kFloorColumn = 4.0;
  static constexpr int kFloorRings = 6;

  // Learns one scan: `points` its returns in G, `image` its range image,
  // `t_ns` its time (later than the previous), `detections` where the
  // detector found UAVs in it. Returns within mask_radius of a detection
  // that is not stationary are not learned: a UAV that flies about, patrols
  // or comes back never becomes background. A detection is stationary when
  // returns have kept coming from around it (its cell and the 26 about it)
  // for persist_s without a pause of gap_s: what stays put, a pole the map
  // has not learned yet or a UAV hovering, is learned, and the size test
  // decides.
  void Learn(absl::Span<const Eigen::Vector3d> points, const RangeImage& image, int64_t t_ns,
             absl::Span<const Eigen::Vector3d> detections);

  StaticMapStats stats() const;

 private:
  enum class State : uint8_t { kTransient, kCompact, kStatic };
  // Mean and scatter relative to the cell's corner, in float: metres within
  // one cell need no more.
  struct Cell {
    uint64_t key = 0;
    int64_t first_hit_ns = 0;  // start of the current run of hits
    int64_t last_hit_ns = 0;
    uint16_t hit_scans = 0;    // scans with a hit in the run
    // The run of scans with a return in the cell, learned or masked.
    int64_t seen_first_ns = 0;
    int64_t seen_last_ns = 0;
    uint8_t free_checks = 0;   // checks that saw through it since its last hit
    State state = State::kTransient;
    float weight = 0.0f;
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    Eigen::Matrix3f scatter = Eigen::Matrix3f::Zero();     // sum of w (x - mean)(x - mean)^T
    Eigen::Matrix3f covariance = Eigen::Matrix3f::Zero();  // scatter / weight + floor
    // The inverse of the covariance, widened to the whole cell along the
    // axes the returns spread in (UpdateCovariance): what Explains uses.
    Eigen::Matrix3f information = Eigen::Matrix3f::Zero();
    Eigen::Vector3f thin_axis = Eigen::Vector3f::UnitZ();  // least variance
    float thin_sigma = 0.0f;
  };

  std::optional<uint64_t> KeyOf(const Eigen::Vector3d& p) const;
  Eigen::Vector3d CornerOf(uint64_t key) const;
  const Cell* Find(uint64_t key) const;
  // Squared Mahalanobis distance of `p` (G) from the cell's distribution.
  double Distance2(const Cell& cell, const Eigen::Vector3d& p) const;
  // The cell of `key`, made when missing (nullptr past max_cells), with the
  // scan's return counted in its seen run.
  Cell* Seen(uint64_t key, int64_t t_ns);
  // Adds a return of the scan at t_ns to the cell of `key`.
  void Hit(uint64_t key, const Eigen::Vector3d& p, int64_t t_ns);
  // Whether a detection at `p` has stayed put (see Learn).
  bool Stationary(const Eigen::Vector3d& p, int64_t t_ns) const;
  // Whether the transient cell of `key` has been hit persistently, pooled
  // with its neighbours that are not static.
  bool Persistent(uint64_t key, int64_t t_ns) const;
  void Accumulate(Cell& cell, const Eigen::Vector3d& p) const;
  void UpdateCovariance(Cell& cell) const;
  // Whether two neighbouring persistent cells belong to one structure.
  bool Touch(const Cell& a, const Cell& b) const;
  // Decides whether the persistent cell `seed` belongs to structure.
  void ResolveStructure(uint64_t seed);
  // Whether the scan's nearest return in the direction of a cell's mean lies
  // beyond it, and how many such checks in a row forget the cell.
  bool SeenThrough(const Eigen::Vector3d& mean, const RangeImage& image) const;
  int FreeChecksNeeded(const Cell& cell, const Eigen::Vector3d& mean, const RangeImage& image) const;
  // Checks up to checks_per_scan cells against the scan's range image and
  // drops the ones forgotten.
  void Sweep(const RangeImage& image, int64_t t_ns);
  void Remove(size_t index);

  v1::StaticMapConfig config_;
  double keep_radius_ = 0.0;
  double inverse_cell_ = 0.0;
  double explain2_ = 0.0;
  double learn2_ = 0.0;
  std::optional<Eigen::Vector3d> origin_;  // G position of key (0, 0, 0)'s corner
  std::vector<Cell> cells_;
  absl::flat_hash_map<uint64_t, uint32_t> index_;  // key -> position in cells_
  // Per column of kFloorColumn: the lowest mean z of a static cell seen in it.
  absl::flat_hash_map<uint64_t, float> floor_;
  uint64_t ColumnOf(const Eigen::Vector3d& p) const;
  void UpdateFloor(const Cell& cell);
  size_t cursor_ = 0;  // next cell Sweep checks
  int64_t refused_ = 0;
  int64_t freed_ = 0;
  // Scratch of Learn and ResolveStructure, kept for its capacity.
  std::vector<uint64_t> touched_;
  std::vector<uint64_t> newly_persistent_;
  std::vector<uint64_t> group_;
  std::vector<Eigen::Vector3d> masked_;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_STATIC_SCENE_MAP_H_
