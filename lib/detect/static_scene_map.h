// A per-sensor model of the static scene around the sensor, in the global
// frame G, learned online from the scans and their ego poses: which space
// holds static structure (walls, roofs, poles, trees, parked cars), so that
// the detector can call a single return a candidate when the structure does
// not explain it. The idea follows VoFOD (Vrba, Walter, Saska et al., "On
// Onboard LiDAR-Based Flying Object Detection", IEEE T-RO 2024): learn the
// background and look for what is not part of it. The design is our own,
// for returns far sparser than VoFOD's (one or two per target and scan, a
// facade 35 m away hit once per square metre every few seconds);
// docs/static_scene_model.md has the measurements behind it.
//
// Storage is a sparse hash of cells (cell_size, 1 m by default; only cells
// that had returns exist). Each cell keeps its returns as a normal
// distribution (cell_gaussian.h), so it knows where within it the structure
// lies (a plane, a line, a volume of foliage), and the 100 ms slots of the
// last 6.4 s in which it was hit (slot_window.h). A cell lives through three
// states:
//   transient  hit, but not persistently;
//   compact    persistent: it and its 26 neighbours not yet static were hit
//              in persist_scans slots, the oldest persist_s ago. Its group
//              of persistent cells (joined when their two-sigma ellipsoids
//              come within touch_gap) spans, among the cells hit within
//              coactive_s, no more than structure_extent: a hovering UAV;
//   static     persistent and in a larger group, or joined to a static
//              cell: structure. A return within explain_sigmas of a static
//              cell (Explains) is background.
// The size test keeps a UAV that hovers for minutes in the foreground: it
// never grows into structure however long it stays; the coactive test keeps
// the trail of a slow UAV, each cell hit for a while in turn, from looking
// like a wall. The detector masks its moving detections from learning
// (Learn), so a UAV that flies about or patrols never becomes background;
// nothing from a tracker is asked, and the map and the detector depend on
// the scans alone.
//
// Forgetting: a persistent cell whose mean enough checks against the scans'
// range images found seen through, with no hit in between, is dropped (a
// car that drives off); so is a static cell not hit for forget_s and any
// other not hit for idle_s; a compact cell not hit for gap_s is transient
// again. Cells beyond r_max + keep_margin from the sensor are dropped, and
// at most max_cells exist.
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
#include "lib/detect/cell_gaussian.h"
#include "lib/detect/floor_map.h"
#include "lib/detect/range_image.h"
#include "lib/detect/slot_window.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

struct StaticMapStats {
  int64_t cells = 0;
  int64_t compact_cells = 0;
  int64_t static_cells = 0;
  int64_t refused_points = 0;  // not learned: max_cells reached or out of the key range
  int64_t freed_cells = 0;     // persistent cells dropped as seen through
  int64_t bytes = 0;           // memory held (cells, index, floor, scratch), estimated
};

class StaticSceneMap {
 public:
  // `config` validated; `r_max` the ROI's, which the map covers.
  StaticSceneMap(const v1::StaticMapConfig& config, double r_max);

  // One scan's returns in G and the cells they fall in, looked up once for
  // both the background test and learning: at 20,000 returns a scan, the
  // lookups are most of the map's time.
  struct ScanReturns {
    std::vector<Eigen::Vector3d> points;
    std::vector<uint64_t> keys;   // kNoKey: outside the key range, or no Learn yet
    std::vector<uint32_t> cells;  // the cell's position; kNoCell: none yet
  };
  static constexpr uint64_t kNoKey = ~uint64_t{0};
  static constexpr uint32_t kNoCell = ~uint32_t{0};
  // Fills `returns.keys` and `returns.cells` for `returns.points`.
  void Locate(ScanReturns& returns) const;

  // True when a static cell (the point's own or one of the seven that share
  // the corner of the cell nearest to the point) explains `p`. Reads the map
  // as the previous Learn left it.
  bool Explains(const Eigen::Vector3d& p) const;
  // The same for the located return i.
  bool Explains(const ScanReturns& returns, size_t i) const;

  // True when the floor (floor_map.h) under `p` lies at most `depth` below
  // it: what stands on the ground (a pedestrian, a car) rather than flies.
  bool NearFloor(const Eigen::Vector3d& p, double depth) const;

  // Learns one scan: `points` its returns in G, `image` its range image,
  // `t_ns` its time (later than the previous), `detections` where the
  // detector found UAVs in it. Returns within mask_radius of a detection
  // that is not stationary are not learned: a UAV that flies about, patrols
  // or comes back never becomes background. A detection is stationary when
  // returns came from around it (its cell and the 26 about it) in
  // persist_scans slots, the oldest persist_s ago: what stays put, a pole the
  // map has not learned yet or a UAV hovering, is learned, and the size test
  // decides.
  // `returns` located since the previous Learn (a stale cell position is
  // looked up again, so it costs time, never correctness).
  void Learn(const ScanReturns& returns, const RangeImage& image, int64_t t_ns,
             absl::Span<const Eigen::Vector3d> detections);

  StaticMapStats stats() const;

  // What the map holds at `p` (for diagnostics and tests).
  enum class CellState { kNone, kTransient, kCompact, kStatic };
  struct CellReport {
    CellState state = CellState::kNone;
    float weight = 0.0f;      // returns learned, faded
    int hit_slots = 0;        // of the last 64
  };
  CellReport ReportAt(const Eigen::Vector3d& p, int64_t t_ns) const;

  // The map as it is, cells in their order (the sweep's), for a checkpoint
  // (detector_state.cc). RestoreState replaces this map's contents with the
  // state's; InvalidArgument naming the field for a malformed one (a key
  // twice, a state or field out of range, more than max_cells), the map
  // unchanged.
  void SaveState(v1::StaticSceneMapState* state) const;
  absl::Status RestoreState(const v1::StaticSceneMapState& state);

 private:
  enum class State : uint8_t { kTransient, kCompact, kStatic };
  struct Cell {
    uint64_t key = 0;
    int64_t last_hit_ns = 0;   // of the last learned return; 0 before one
    int64_t last_seen_ns = 0;  // of the last return, learned or masked
    SlotWindow hits;           // slots with a learned return
    SlotWindow seen;           // slots with a return, learned or masked
    uint8_t free_checks = 0;   // checks that saw through it since its last hit
    State state = State::kTransient;
    CellGaussian shape;        // in the cell's frame (metres from its corner)
  };

  std::optional<uint64_t> KeyOf(const Eigen::Vector3d& p) const;
  Eigen::Vector3d CornerOf(uint64_t key) const;
  Eigen::Vector3f Local(const Cell& cell, const Eigen::Vector3d& p) const;
  Eigen::Vector3d MeanOf(const Cell& cell) const;
  const Cell* Find(uint64_t key) const;
  // The cell of `key`, found at `hint` when it is there.
  const Cell* Find(uint64_t key, uint32_t hint) const;
  bool ExplainsAt(const Eigen::Vector3d& p, uint64_t key, const Cell* own) const;
  // The cell of `key` (at `hint` when it is there), made when missing
  // (nullptr past max_cells), with the scan's return counted as seen.
  Cell* Seen(uint64_t key, uint32_t hint, int64_t t_ns);
  // Learns a return of the scan at t_ns in `cell`.
  void Hit(Cell& cell, const Eigen::Vector3d& p, int64_t t_ns);
  // The slots marked in `window` of the cell of `key` and of its 26
  // neighbours (static ones too when `with_static`), as of t_ns.
  uint64_t PooledSlots(uint64_t key, int64_t t_ns, SlotWindow Cell::*window, bool with_static) const;
  bool Persistent(uint64_t key, int64_t t_ns) const;
  bool Stationary(const Eigen::Vector3d& p, int64_t t_ns) const;
  // Whether two neighbouring persistent cells belong to one structure.
  bool Touch(const Cell& a, const Cell& b) const;
  // Decides whether the persistent cell `seed` belongs to structure.
  void ResolveStructure(uint64_t seed, int64_t t_ns);
  // Whether the scan's nearest return in the direction of a cell's mean lies
  // beyond it, and how many such checks in a row forget the cell.
  bool SeenThrough(const Eigen::Vector3d& mean, const RangeImage& image) const;
  int FreeChecksNeeded(const Cell& cell, const Eigen::Vector3d& mean, const RangeImage& image) const;
  // Checks up to checks_per_scan cells and drops the ones forgotten.
  void Sweep(const RangeImage& image, int64_t t_ns);
  void Remove(size_t index);

  v1::StaticMapConfig config_;
  CellShapeOptions shape_options_;
  double keep_radius_ = 0.0;
  double inverse_cell_ = 0.0;
  std::optional<Eigen::Vector3d> origin_;  // G position of key (0, 0, 0)'s corner
  std::vector<Cell> cells_;
  absl::flat_hash_map<uint64_t, uint32_t> index_;  // key -> position in cells_
  FloorMap floor_;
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
