// Where a simulated UAV is at any instant: scripted paths (patrol lines,
// circles, figure-eights) and real recorded flights, composable by adding
// displacements. A scenario samples a path once per scan; the ground truth is
// the path itself, so it is exact at every scan time.
//
// The builders do not check their numbers: a zero period or speed gives
// non-finite positions, which Scene::Create rejects, naming the target, at
// the first scan that uses them.
#ifndef UAVTRACK_SIM_TARGET_PATH_H_
#define UAVTRACK_SIM_TARGET_PATH_H_

#include <functional>

#include <Eigen/Core>

#include "lib/sim/mocap_track.h"

namespace uavtrack::sim {

// A position in G (metres) as a function of the time since the scenario's
// first scan, t_s >= 0. A plain function: paths are values that scenarios
// copy, and a sum of two paths is again a path.
using TargetPath = std::function<Eigen::Vector3d(double t_s)>;

// Standing still at `position`.
TargetPath FixedPath(const Eigen::Vector3d& position);

// Back and forth between `from` and `to`, slowing down to turn around at
// each end as a multirotor must: the position along the segment follows
// (1 - cos(2 pi t / T)) / 2, T the round-trip period, so the mean speed is
// `mean_speed_mps`, the peak (mid-segment) pi / 2 times that, and the largest
// acceleration, at the ends, (pi^2 / 2) mean_speed^2 / length. At t = 0 it
// is `start_fraction` (in [0, 1]) of the way from `from` to `to`, heading
// towards `to`. (An instant reversal would be an infinite acceleration that
// no UAV flies and no constant-velocity tracker is meant to follow.)
TargetPath PatrolPath(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double mean_speed_mps,
                      double start_fraction = 0.0);

// A horizontal circle about `centre`, counter-clockwise seen from above for a
// positive period (clockwise for a negative one), at angle `phase_rad` from
// the x axis at t = 0.
TargetPath CirclePath(const Eigen::Vector3d& centre, double radius_m, double period_s,
                      double phase_rad = 0.0);

// A horizontal figure-eight (lemniscate of Gerono) about `centre`:
// x = a sin(w t + phase), y = b sin(w t + phase) cos(w t + phase), w = 2 pi /
// period; half-widths a along x and b / 2 along y. It passes through the
// centre twice per period, crossing its own track there.
TargetPath FigureEightPath(const Eigen::Vector3d& centre, double half_length_m,
                           double width_m, double period_s, double phase_rad = 0.0);

// amplitude * cos(2 pi t / period + phase): a displacement that, added to a
// shared path with opposite signs for two targets, makes them swap sides
// every half period (repeated crossings).
TargetPath Oscillation(const Eigen::Vector3d& amplitude, double period_s, double phase_rad = 0.0);

// The sum of two paths.
TargetPath Sum(TargetPath a, TargetPath b);

// `path` turned by yaw_rad about the z axis through G's origin, then moved by
// `offset`: a recorded flight or a scripted pattern placed anywhere, facing
// any way.
TargetPath Turned(TargetPath path, double yaw_rad, const Eigen::Vector3d& offset);

// How a multirotor holds a point in a hover: a few centimetres of wander per
// axis, amplitude * sin(2 pi t / period + phase), t from the hover's start.
struct HoverJitter {
  Eigen::Vector3d amplitude_m{0.03, 0.03, 0.02};
  Eigen::Vector3d period_s{2.9, 3.7, 2.3};
  Eigen::Vector3d phase_rad{0.0, 2.0, 4.0};
};

// The time a hovering path takes to slow down into the hover and to speed up
// out of it.
inline constexpr double kHoverRampS = 2.0;

// `path` with a hover from start_s to start_s + duration_s. Over the
// kHoverRampS before it, the path's own clock slows smoothly to a stop (at a
// rate of (1 + cos) / 2); during the hover the target holds the point where
// the clock stopped, `jitter` fading in over the first second and out over
// the last (over a third of the hover if shorter); over the kHoverRampS after
// it the clock speeds up again, and from then on runs duration_s +
// kHoverRampS behind the scenario's: position path(t - duration_s -
// kHoverRampS). Position and velocity stay continuous, the stop and the
// restart take the deceleration a real multirotor needs, and the path
// resumes exactly where it paused. The hover point is path(start_s -
// kHoverRampS / 2). Hovers compose: the second's times are the scenario's.
TargetPath WithHover(TargetPath path, double start_s, double duration_s, const HoverJitter& jitter = {});

// A recorded flight displaced by `offset` and started `time_shift_s` into the
// recording at t = 0, mirrored past its ends (MocapTrack::PositionAtMirrored)
// so that it is defined however long the scenario runs. Resampled at any
// time by the track's linear interpolation.
TargetPath RecordedPath(MocapTrack track, const Eigen::Vector3d& offset, double time_shift_s = 0.0);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_TARGET_PATH_H_
