// The Livox Mid-360's non-repetitive scan pattern as modelled here, in the
// sensor frame L: z is the sensor's axis of rotation, azimuth is measured in
// the x-y plane from x, elevation from that plane towards +z.
//
// Four emitters (the "lines" the Livox driver numbers point index % 4) fire
// in turn, one shot every 5 us: 200,000 directions per second, 20,000 per
// 100 ms frame. They turn together about z at 10 revolutions per second,
// 90 degrees apart, so in every frame each emitter sweeps the full 360
// degrees of azimuth once. Meanwhile each emitter's elevation swings between
// -7 and +52 degrees as a triangle wave (constant angular speed, hence equal
// density at every elevation) at about 451.5 Hz, a quarter period apart from
// one emitter to the next. Within a frame the four zig-zags interleave into a
// lattice about 1 degree apart in azimuth: about one direction per 1 x 1
// degree cell (20,000 directions, 21,240 cells). The elevation frequency is
// not a multiple of the frame rate: each frame the lattice moves by 0.618
// (the golden ratio's fraction) of its own period, so successive frames fall
// between the earlier ones and the coverage fills in with integration time,
// as on the real sensor. A small object, a fraction of a square degree, is
// therefore hit in some frames and missed in others.
#ifndef UAVTRACK_SIM_MID360_PATTERN_H_
#define UAVTRACK_SIM_MID360_PATTERN_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace uavtrack::sim {

// The data sheet gives angles in degrees; the simulator turns them into
// radians with this one factor.
inline constexpr double kDegToRad = M_PI / 180.0;

inline constexpr double kMid360MinElevationDeg = -7.0;
inline constexpr double kMid360MaxElevationDeg = 52.0;
inline constexpr int kMid360PointsPerFrame = 20'000;
inline constexpr int64_t kMid360FramePeriodNs = 100'000'000;

// Whether a point (sensor frame L) lies within the elevation band the sensor
// scans; every azimuth is scanned.
bool InMid360FieldOfView(const Eigen::Vector3d& p_sensor);

struct PatternDirection {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit, frame L
  uint32_t time_offset_ns = 0;  // firing time after the frame's start
};

// Stateful: each call continues the pattern where the previous frame ended.
class Mid360Pattern {
 public:
  // The next frame's kMid360PointsPerFrame directions, in firing order.
  std::vector<PatternDirection> NextFrame();

 private:
  int64_t frames_emitted_ = 0;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_MID360_PATTERN_H_
