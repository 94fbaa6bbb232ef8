// The simulated Mid-360 as an instrument: it fires the scan pattern into a
// scene and reports the returns as the real sensor would, in its own frame L,
// with range noise, a blind zone, a reach that depends on how bright the
// surface is, and no point at all for a beam that hits nothing.
#ifndef UAVTRACK_SIM_LIDAR_MODEL_H_
#define UAVTRACK_SIM_LIDAR_MODEL_H_

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/portable_random.h"
#include "lib/sim/scene.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

// The farthest range at which a surface of the given reflectivity in [0, 1]
// still returns: 40 m at 10 % and 70 m at 80 % (the Mid-360's data sheet),
// joined by the power law 40 m * (reflectivity / 0.1)^k with
// k = ln(70 / 40) / ln 8 = 0.269. It passes through both data-sheet points,
// grows with reflectivity and gives nothing from a perfectly black surface.
double MaxRangeForReflectivity(double reflectivity);

struct LidarOptions {
  // Of the range noise. The noise is one draw of the standard library's
  // std::normal_distribution per beam that reaches a surface within range, in
  // firing order, so a point's noise depends on which beams before it
  // returned (a change to the scene shifts the noise of every later point),
  // and the standard leaves normal_distribution's algorithm to the library:
  // the same seed gives the same scans with the same build, not across
  // standard libraries.
  uint64_t seed = 1;
  // Gaussian range noise along the beam, 1 sigma (the data sheet's 2 cm).
  double range_noise_stddev_m = 0.02;
  // The blind zone: surfaces nearer than this give no return, and neither
  // does a return whose noisy range falls to this or below.
  double min_range_m = 0.1;
  std::string sensor_id = "mid360-sim";
  // The observer's own airframe (landing gear, arms) in frame L: it moves
  // with the sensor, so it is placed there rather than in the scene.
  std::vector<Shape> airframe;
  // The probability, in [0, 1], that a beam returns nothing, whatever it
  // would have hit (a weak echo, a wet or dark spot, the sensor's own
  // losses), independently per beam. When it is above 0, every beam of the
  // pattern takes one draw (portable_random.h's UnitUniform), in firing
  // order, from a stream of its own (kDropoutStream): the dropout does
  // not depend on the scene, and the range noise of the beams that return
  // is drawn as before from the main stream. At 0 nothing is drawn.
  double dropout_probability = 0.0;
};

struct RenderedScan {
  Scan scan;
  // One entry per target of the scene, in Scene::targets() order: how many of
  // the scan's points are returns from that target, from the ray caster's
  // exact labels.
  std::vector<int> returns_per_target;
};

class LidarModel {
 public:
  // InvalidArgument naming the offending option: a negative or non-finite
  // noise or minimum range, a dropout probability outside [0, 1], or an
  // airframe shape that fails ValidateShape.
  static absl::StatusOr<LidarModel> Create(LidarOptions options);

  // The next frame of the pattern seen from `sensor_pose` (L in G: a point
  // p_L lies at orientation * p_L + position, a beam fired along d_L travels
  // along orientation * d_L), stamped t_ns. Every beam is cast from that one
  // pose into that one scene, both frozen at t_ns, while each point's
  // time_offset_ns is its nominal firing time within the 100 ms frame, as the
  // real sensor reports it: the points carry no motion within the frame, and
  // de-skewing them by their offsets would move them away from where they
  // were rendered. InvalidArgument, without using up a frame of the pattern,
  // when ValidatePose (core/pose.h) rejects the pose; its quaternion is
  // normalised otherwise.
  absl::StatusOr<RenderedScan> Render(const Scene& scene,
                                      const Pose& sensor_pose, int64_t t_ns);

  double min_range_m() const { return options_.min_range_m; }

 private:
  LidarModel(LidarOptions options, Scene airframe)
      : options_(std::move(options)),
        airframe_(std::move(airframe)),
        rng_(options_.seed),
        dropout_rng_(DeriveSeed(options_.seed, kDropoutStream)) {}

  LidarOptions options_;
  Scene airframe_;  // static shapes in frame L
  Mid360Pattern pattern_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  std::mt19937_64 dropout_rng_;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_LIDAR_MODEL_H_
