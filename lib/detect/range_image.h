// The nearest return in every direction around the sensor at one scan: the
// free-space evidence of a scan in a form that answers "did this scan see
// through point p?" with one lookup.
//
// An occupancy map learns free space by walking every ray through the voxels
// it crosses (3D DDA, Amanatides & Woo 1987): 20,000 rays of up to 40 m
// through 0.25 m voxels are about three million voxel visits per scan, over
// the whole time budget of the detector. The question the detector asks is
// only ever about a few points (the candidates of a scan, a share of the
// static map's voxels), so the scan is kept instead as a z-buffer: the
// directions from the sensor (in G's axes) are cut into the bins of a cube
// map, and each bin keeps the nearest return that fell into it. A point lies
// in seen-through space when the nearest return in its direction is farther
// than the point (by a margin): some ray of the bin passed it. The answer is
// approximate at the scale of a bin (1.3 degrees at the centre of a face,
// 0.64 at its edge: 0.2-0.45 m at 20 m), which is also the spacing of the
// Mid-360's pattern within one frame.
//
// Bins are in G's axes, not the sensor's, so that images of a turning or
// swaying sensor answer for the same point in the same way.
#ifndef UAVTRACK_DETECT_RANGE_IMAGE_H_
#define UAVTRACK_DETECT_RANGE_IMAGE_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "uavtrack/v1/session_state.pb.h"
#include "lib/core/pose.h"

namespace uavtrack::detect {

// What one scan says of a point.
enum class RayEvidence : uint8_t {
  kNoReturn,     // no return in the point's direction: nothing known
  kSeenThrough,  // the nearest return in its direction lies beyond it
  kHit,          // a return at the point's range (within the margin)
  kOccluded,     // the nearest return lies in front of it
};

class RangeImage {
 public:
  // Bins along each edge of a cube face.
  static constexpr int kFaceBins = 90;
  static constexpr int kBins = 6 * kFaceBins * kFaceBins;

  RangeImage() : nearest_(kBins, 0.0f) {}

  // Replaces the image with the scan's returns: `points` in the sensor frame
  // (finite, not at the origin), `pose` the scan's ego pose.
  void Build(absl::Span<const Eigen::Vector3f> points, const Pose& pose);

  // The largest angle between two directions of one bin (at the centre of
  // a face): 2 / kFaceBins radians.
  static constexpr double kBinAngle = 2.0 / kFaceBins;

  // What the scan says of `p_global`: compared with the nearest return in
  // its direction, `margin` metres either way.
  RayEvidence Classify(const Eigen::Vector3d& p_global, double margin) const;

  // The range of the nearest return in the direction of `p_global` from the
  // sensor, 0 when there is none.
  float NearestReturn(const Eigen::Vector3d& p_global) const;

  const Eigen::Vector3d& origin() const { return origin_; }
  int64_t returns() const { return returns_; }

  // The image as it is (detector_state.cc); InvalidArgument when the state
  // has another number of bins than kBins.
  void SaveState(v1::RangeImageState* state) const;
  absl::Status RestoreState(const v1::RangeImageState& state);

  // The bin of a direction (need not be unit; not zero). Exposed for tests.
  static int BinOf(const Eigen::Vector3f& direction);

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  // Per bin: the nearest return's range, 0 for none.
  std::vector<float> nearest_;
  int64_t returns_ = 0;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_RANGE_IMAGE_H_
