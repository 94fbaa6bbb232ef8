#include "lib/detect/point_grid.h"

#include <random>
#include <set>

#include "gtest/gtest.h"

namespace uavtrack::detect {
namespace {

std::vector<Eigen::Vector3f> Cloud(uint32_t seed, int n, float extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), 0.3f * u(rng));
  return p;
}

TEST(PointGridTest, EveryPointIsInExactlyOneCell) {
  const auto p = Cloud(1, 500, 5.0f);
  const PointGrid grid(p, 0.7);
  std::set<int> seen;
  for (int c = 0; c < grid.num_cells(); ++c) {
    for (int s = grid.cell_begin(c); s < grid.cell_end(c); ++s) {
      EXPECT_EQ(grid.cell_of(s), c);
      EXPECT_EQ(grid.x(s), p[grid.original(s)].x());
      seen.insert(grid.original(s));
    }
  }
  EXPECT_EQ(seen.size(), p.size());
}

TEST(PointGridTest, VisitNearFindsEveryPointWithinTheRadius) {
  const auto p = Cloud(2, 800, 6.0f);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-8.0f, 8.0f);  // queries also outside the cloud
  for (double side : {0.25, 1.0, 3.0}) {
    const PointGrid grid(p, side);
    for (int q = 0; q < 50; ++q) {
      const Eigen::Vector3f centre(u(rng), u(rng), u(rng));
      const double radius = 0.2 + 0.1 * q;
      std::set<int> visited;
      grid.VisitNear(centre, radius, [&](int s) {
        visited.insert(grid.original(s));
        return true;
      });
      for (size_t i = 0; i < p.size(); ++i) {
        if ((p[i] - centre).norm() <= radius) {
          EXPECT_TRUE(visited.count(i)) << side << " " << q << " " << i;
        }
      }
    }
  }
}

TEST(PointGridTest, VisitNearStopsWhenTold) {
  const auto p = Cloud(3, 100, 1.0f);
  const PointGrid grid(p, 0.5);
  int calls = 0;
  grid.VisitNear({0, 0, 0}, 5.0, [&](int) { return ++calls < 7; });
  EXPECT_EQ(calls, 7);
}

TEST(PointGridTest, NeighbourRangesHoldEveryCellWithinReach) {
  const auto p = Cloud(4, 600, 4.0f);
  for (int reach : {1, 2, 3}) {
    PointGrid grid(p, 0.4);
    grid.BuildNeighbourRanges(reach);
    for (size_t i = 0; i < p.size(); i += 7) {
      for (size_t j = 0; j < p.size(); ++j) {
        // Points closer than reach cells along every axis are in
        // neighbouring cells.
        if ((p[i] - p[j]).cwiseAbs().maxCoeff() >= reach * 0.4f) continue;
        int si = -1, sj = -1;
        for (int s = 0; s < grid.num_points(); ++s) {
          if (grid.original(s) == static_cast<int>(i)) si = s;
          if (grid.original(s) == static_cast<int>(j)) sj = s;
        }
        bool found = false;
        for (const PointGrid::CellRange& r : grid.neighbour_ranges(grid.cell_of(si))) {
          found |= grid.cell_of(sj) >= r.begin && grid.cell_of(sj) < r.end;
        }
        EXPECT_TRUE(found) << reach;
      }
    }
  }
}

}  // namespace
}  // namespace uavtrack::detect
