// Scenario families: one generator per kind of place, every parameter of a
// scenario drawn from a seed, so that a detector can be tuned on some seeds
// and reported on others, and no number of the scene is ours to flatter it.
// The presets (scenario_presets.h) are five fixed scenes with targets 5-16 m
// away; real use is harder: 250-550 mm UAVs at 5-40 m give a return per scan
// or less, among buildings, walls, swaying trees, poles, pedestrians and
// cars that park and leave, seen by a sensor that drops beams and through a
// noisy ego pose.
//
// Common to every family, each drawn per scenario:
//  - 1-5 targets, each of a size class 250, 450 or 550 mm (MakeQuadrotor
//    scale 0.56, 1.0, 1.22) and a constant heading. Each flies one of the
//    three real recorded flights of data/mocap (holybro, autel, tello:
//    turned about z, moved, started at any time into the recording) or a
//    scripted patrol line, circle or figure-eight at a mean 0.5-4 m/s. Its
//    path is centred 5 m to MaxTargetRangeM of its size from the sensor
//    (40 m for the 550 mm class, 33 m for 450 mm, 18 m for 250 mm: a
//    LiDAR's returns on a target fall with (size / range)^2, so each class
//    reaches as far as gives it as many returns as the largest at 40 m,
//    about 0.2 per scan; farther, no detector sees it); a draw is kept only
//    if the target is within those ranges at t = 0, 3 m to 5 m past them at
//    every half second of the family's 120 s, within the family's heights and
//    inside the sensor's field of view (InMid360FieldOfView, from the
//    sensor's pose at that time) at least 75 % of the time.
//  - With probability 0.8 one or two targets hover once (WithHover) for
//    10-60 s, with 2-5 cm of jitter (1-3 cm in height).
//  - 2-8 pedestrians pacing 4-25 m at 0.8-1.6 m/s, 0-2 cars (park: 1-2) on
//    one straight road at 4-10 m/s that park 10-30 m from the observer for
//    20-40 s and drive away (ParkingVehicle; some were parked before the
//    scenario began), 2-8 poles 4-10 m tall.
//  - Ray dropout probability in [0, 0.15]; pose noise: white 0-3 cm and
//    0-0.2 degrees (1 sigma per axis), a slow bias of up to 5 cm and 0.2
//    degrees (patrol: all four up to twice that).
// Trees are trunks under swaying crowns of leaf clumps (foliage.h): 1.5-3.5
// m crowns on 2-4 m trunks, optical depth 0.8-2, sway 2-6 cm. Buildings are
// boxes turned any way about z. Nothing is placed under the observer, in the
// road, or where a target flies (1-2 m around its path, where the path is
// lower than the object's top plus that), except the walls that are meant
// to be there; and no wall, building or crown (taken as a solid ball) is
// placed where it would leave a target hidden behind scenery at more than
// half of its checks.
//
// Per family:
//  - urban: observer hovering (SwayingFlight about a fixed point) 8-16 m up,
//    the paper's inverted Mid-360 with landing gear; 3-6 buildings 6-20 m
//    high centred 10-36 m from the observer; 1-2 walls (0.3 m thick, 8-20 m
//    long, 4-12 m high) each with a target whose path passes 1-3 m beside
//    it (the measured minimum over the scan times); 2-5 trees.
//  - park: hovering 6-14 m up, inverted; 4-10 trees, at most one small
//    building (3-6 m high), 1-2 cars.
//  - patrol: a moving observer, inverted, 8-15 m up, cruising at 0.5-2 m/s
//    back and forth along a 10-40 m line or round a loop of 6-15 m radius,
//    with slow yaw turns; 2-5 buildings, 0-1 wall, 3-7 trees.
//  - mast: an upright Mid-360 on a static mast 1.5-4 m above the ground (no
//    airframe), targets 3-25 m up, 5-40 m away, their paths centred 3-45
//    degrees above the sensor's horizon; 2-5 buildings (6-20 m) and 2-6 trees, each kept only
//    if it stands behind or in front of at most 3 % of the targets' sampled
//    positions, so the targets are seen mostly against the sky.
#ifndef UAVTRACK_SIM_SCENARIO_FAMILY_H_
#define UAVTRACK_SIM_SCENARIO_FAMILY_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "lib/sim/scenario.h"

namespace uavtrack::sim {

// "urban", "park", "patrol", "mast", in that order.
const std::vector<std::string>& ScenarioFamilyNames();

// The farthest a target of MakeQuadrotor scale `scale` is placed: 40 m for
// the 550 mm class (scale 1.22), in proportion to the size below it.
inline double MaxTargetRangeM(double scale) { return 40.0 * scale / 1.22; }

// One line on what `family` draws, for listings; empty for an unknown name.
std::string DescribeScenarioFamily(absl::string_view family);

struct FamilyOptions {
  std::string mocap_dir;  // data/mocap: the three real flights
  // 0: the family's own length (1200 scans = 120 s); otherwise that many
  // scans of the same motion (the draw does not depend on it).
  int num_scans = 0;
};

// Every family's own length, in scans.
inline constexpr int kFamilyScans = 1200;

// What a family drew, for tests and evaluations: the spec holds it all as
// shapes and functions, this says it in numbers.
struct FamilyHover {
  double start_s = 0.0;  // WithHover's interval
  double duration_s = 0.0;
};

struct FamilyTarget {
  int64_t id = 0;
  double scale = 1.0;  // 0.56, 1.0 or 1.22
  // "holybro", "autel", "tello" (recorded) or "patrol", "circle",
  // "figure-eight" (scripted).
  std::string path_kind;
  double mean_speed_mps = 0.0;   // scripted: as drawn; recorded: measured
  double centre_range_m = 0.0;   // of the path's region, from the sensor at t = 0
  std::vector<FamilyHover> hovers;
};

struct FamilyWall {
  Box box;                    // also in spec.scenery
  int64_t target_id = 0;      // the target that flies beside it
  double gap_m = 0.0;         // drawn: the path's minimum distance from the wall
  double min_distance_m = 0.0;  // measured: target centre to box, over the family's 1200 scan times
};

struct FamilyDraw {
  double observer_height_m = 0.0;   // of the body's commanded position
  bool observer_moves = false;      // patrol
  std::vector<FamilyTarget> targets;  // in spec.targets' order
  std::vector<Box> buildings;         // also in spec.scenery
  std::vector<FamilyWall> walls;
  int trees = 0;                      // spec.crowns, each over a trunk in spec.scenery
  int poles = 0;
  // mast: the fraction of the targets' sampled positions (every 0.5 s) with
  // scenery on the line of sight behind them, within 70 m; 0 elsewhere.
  double background_fraction = 0.0;
};

struct FamilyScenario {
  ScenarioSpec spec;
  FamilyDraw draw;
};

// The scenario of `family` drawn from `seed` (deterministic: same seed,
// same spec and same frames). spec.name = "<family>-s<seed>",
// spec.description says what was drawn in one line. NotFound listing the
// families for an unknown name; InvalidArgument for num_scans < 0;
// MocapTrack errors.
absl::StatusOr<ScenarioSpec> MakeFamilyScenario(absl::string_view family, uint64_t seed,
                                                const FamilyOptions& options);

// The same, with what was drawn.
absl::StatusOr<FamilyScenario> DrawFamilyScenario(absl::string_view family, uint64_t seed,
                                                  const FamilyOptions& options);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENARIO_FAMILY_H_
