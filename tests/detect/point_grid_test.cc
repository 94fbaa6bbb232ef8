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

// The cell holding input point i.
int CellOf(const PointGrid& grid, int i) {
  for (int c = 0; c < grid.num_cells(); ++c)
    for (int s = grid.cell_begin(c); s < grid.cell_end(c); ++s)
      if (grid.original(s) == i) return c;
  return -1;
}

TEST(PointGridTest, EveryPointIsInExactlyOneCell) {
  const auto p = Cloud(1, 500, 5.0f);
  const PointGrid grid(p, 0.7);
  std::set<int> seen;
  for (int c = 0; c < grid.num_cells(); ++c) {
    for (int s = grid.cell_begin(c); s < grid.cell_end(c); ++s) {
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
        const int ci = CellOf(grid, static_cast<int>(i)), cj = CellOf(grid, static_cast<int>(j));
        bool found = false;
        for (const PointGrid::CellRange& r : grid.neighbour_ranges(ci)) found |= cj >= r.begin && cj < r.end;
        EXPECT_TRUE(found) << reach;
      }
    }
  }
}

TEST(PointGridTest, NeighbourRangesHoldOnlyCellsWithinReach) {
  const auto p = Cloud(5, 400, 4.0f);
  PointGrid grid(p, 0.5);
  grid.BuildNeighbourRanges(1);
  for (int c = 0; c < grid.num_cells(); ++c) {
    const Eigen::Vector3f a(grid.x(grid.cell_begin(c)), grid.y(grid.cell_begin(c)), grid.z(grid.cell_begin(c)));
    for (const PointGrid::CellRange& r : grid.neighbour_ranges(c)) {
      for (int other = r.begin; other < r.end; ++other) {
        // Any point of a neighbouring cell is less than 2 cells away per axis.
        const int s = grid.cell_begin(other);
        const Eigen::Vector3f b(grid.x(s), grid.y(s), grid.z(s));
        EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 2 * 0.5f + 1e-4f) << c << " " << other;
      }
    }
  }
}

TEST(PointGridTest, ClearEmptiesTheGrid) {
  PointGrid grid(Cloud(6, 50, 1.0f), 0.5);
  ASSERT_GT(grid.num_points(), 0);
  grid.Clear();
  EXPECT_EQ(grid.num_points(), 0);
  EXPECT_EQ(grid.num_cells(), 0);
  int visits = 0;
  grid.VisitNear({0, 0, 0}, 10.0, [&](int) { return ++visits > 0; });
  EXPECT_EQ(visits, 0);
}

}  // namespace
}  // namespace uavtrack::detect
