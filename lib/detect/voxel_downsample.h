// Stage 2 of the detector (eq. 1): replace the points of every occupied voxel
// of side `leaf` by their centroid, with PCL's VoxelGrid.
//
// PCL numbers voxels with a 32-bit index over the cloud's bounding box and,
// when that would overflow, logs a warning and returns the cloud unfiltered
// (at r_max = 40 m and a 4 cm leaf it does: 2000^3 voxels > 2^31). To keep the
// result a true voxel grid at any extent, the cloud is cut into blocks of
// 1024^3 voxels on the same global grid and each block is filtered on its own;
// voxels never straddle blocks, so the output equals one unsplit VoxelGrid run.
#ifndef UAVTRACK_DETECT_VOXEL_DOWNSAMPLE_H_
#define UAVTRACK_DETECT_VOXEL_DOWNSAMPLE_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::detect {

// InvalidArgument if `leaf` is not a finite positive number. Points must be
// finite (the ROI filter guarantees it). Output order: by block, then PCL's
// voxel order.
absl::StatusOr<std::vector<Eigen::Vector3f>> VoxelDownsample(
    absl::Span<const Eigen::Vector3f> points, double leaf);

// Edge, in voxels, of the blocks the cloud is cut into. Exposed for tests.
inline constexpr int kVoxelBlockEdge = 1024;

// As VoxelDownsample, but always cutting into blocks of `block_edge` voxels
// (the test of the splitting uses a small edge).
absl::StatusOr<std::vector<Eigen::Vector3f>> VoxelDownsampleInBlocks(
    absl::Span<const Eigen::Vector3f> points, double leaf, int block_edge);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_VOXEL_DOWNSAMPLE_H_
