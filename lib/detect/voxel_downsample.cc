#include "lib/detect/voxel_downsample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "absl/strings/str_cat.h"

namespace uavtrack::detect {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Appends VoxelGrid(points) to `out`.
void FilterWithPcl(absl::Span<const Eigen::Vector3f> points, float leaf,
                   std::vector<Eigen::Vector3f>* out) {
  auto cloud = std::make_shared<Cloud>();
  cloud->points.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->points.emplace_back(p.x(), p.y(), p.z());
  cloud->width = static_cast<uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = true;

  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(cloud);
  grid.setLeafSize(leaf, leaf, leaf);
  Cloud filtered;
  grid.filter(filtered);
  for (const pcl::PointXYZ& p : filtered.points) out->emplace_back(p.x, p.y, p.z);
}

int64_t FloorDiv(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

absl::Status CheckLeaf(double leaf) {
  if (!std::isfinite(leaf) || leaf <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("voxel leaf size = ", leaf, ": must be a finite number > 0"));
  }
  return absl::OkStatus();
}

// Voxel index along one axis exactly as PCL computes it (float arithmetic),
// so that block boundaries fall on PCL's own voxel boundaries.
struct VoxelIndexer {
  float inverse_leaf;
  int64_t operator()(float v) const {
    return static_cast<int64_t>(std::floor(v * inverse_leaf));
  }
};

absl::StatusOr<std::vector<Eigen::Vector3f>> Blocked(
    absl::Span<const Eigen::Vector3f> points, float leaf, int block_edge) {
  const VoxelIndexer index{1.0f / leaf};
  std::vector<Eigen::Vector3i> block(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const int64_t b = FloorDiv(index(points[i][a]), block_edge);
      if (b < std::numeric_limits<int>::min() || b > std::numeric_limits<int>::max()) {
        return absl::InvalidArgumentError("voxel grid: point too far from the origin");
      }
      block[i][a] = static_cast<int>(b);
    }
  }
  std::vector<uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  auto block_less = [&](uint32_t l, uint32_t r) {
    return std::lexicographical_compare(block[l].data(), block[l].data() + 3,
                                        block[r].data(), block[r].data() + 3);
  };
  std::sort(order.begin(), order.end(), block_less);
  // The points in block order, so that each block is one span.
  std::vector<Eigen::Vector3f> sorted(points.size());
  for (size_t k = 0; k < order.size(); ++k) sorted[k] = points[order[k]];

  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  size_t begin = 0;
  while (begin < order.size()) {
    size_t end = begin + 1;
    while (end < order.size() && block[order[end]] == block[order[begin]]) ++end;
    FilterWithPcl(absl::MakeConstSpan(sorted).subspan(begin, end - begin), leaf, &out);
    begin = end;
  }
  return out;
}

}  // namespace

absl::StatusOr<std::vector<Eigen::Vector3f>> VoxelDownsampleInBlocks(
    absl::Span<const Eigen::Vector3f> points, double leaf, int block_edge) {
  if (absl::Status s = CheckLeaf(leaf); !s.ok()) return s;
  if (block_edge < 1) return absl::InvalidArgumentError("block edge must be >= 1");
  return Blocked(points, static_cast<float>(leaf), block_edge);
}

absl::StatusOr<std::vector<Eigen::Vector3f>> VoxelDownsample(
    absl::Span<const Eigen::Vector3f> points, double leaf) {
  if (absl::Status s = CheckLeaf(leaf); !s.ok()) return s;
  if (points.empty()) return std::vector<Eigen::Vector3f>{};
  const float leaf_f = static_cast<float>(leaf);

  // PCL's own overflow test, on the same float bounding box.
  Eigen::Vector3f lo = points[0], hi = points[0];
  for (const Eigen::Vector3f& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const float inverse_leaf = 1.0f / leaf_f;
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a) {
    voxels *= std::floor(static_cast<double>((hi[a] - lo[a]) * inverse_leaf)) + 1.0;
  }
  // Half of int32's range: a margin for the float rounding of the extent.
  if (voxels <= std::numeric_limits<int32_t>::max() / 2) {
    std::vector<Eigen::Vector3f> out;
    out.reserve(points.size());
    FilterWithPcl(points, leaf_f, &out);
    return out;
  }
  return Blocked(points, leaf_f, kVoxelBlockEdge);
}

}  // namespace uavtrack::detect
