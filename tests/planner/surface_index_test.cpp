#include "groundstar/planner/surface_index.hpp"

#include <gtest/gtest.h>

#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

using testing::Rng;

worlds::GridSpec spec(std::int32_t nx, std::int32_t ny, std::int32_t nz) {
  worlds::GridSpec g;
  g.resolution_m = 1.0;
  g.size_cells = {nx, ny, nz};
  return g;
}

TEST(SurfaceIndex, BridgeOverRoadHasTwoLevels) {
  // Column (1, 0): road on the floor, a deck occupying z = 5..6 above it.
  const auto v = testing::voxels_from(spec(3, 1, 12), {{1, 0, 5}, {1, 0, 6}});
  const SurfaceIndex s(worlds::to_columns(v), /*floor=*/true);
  ASSERT_EQ(s.column(1, 0).size(), 1u);
  std::vector<std::int32_t> levels;
  s.for_each_surface(1, 0, [&](const Surface& surf) { levels.push_back(surf.z); });
  EXPECT_EQ(levels, (std::vector<std::int32_t>{0, 7}));
  // Under the deck the vehicle stands on the road, with 5 cells of headroom.
  const auto under = s.below(1, 0, 2);
  ASSERT_TRUE(under);
  EXPECT_EQ(under->z, 0);
  EXPECT_EQ(under->headroom, 5);
  EXPECT_TRUE(under->ground);
  // Above it, on the deck.
  const auto over = s.below(1, 0, 9);
  ASSERT_TRUE(over);
  EXPECT_EQ(over->z, 7);
  EXPECT_EQ(over->headroom, 5);
  EXPECT_FALSE(over->ground);
  EXPECT_TRUE(s.occupied(1, 0, 6));
  EXPECT_FALSE(s.occupied(1, 0, 7));
}

TEST(SurfaceIndex, WithoutFloorOnlyGeometrySupports) {
  const auto v = testing::voxels_from(spec(2, 1, 6), {{0, 0, 0}, {0, 0, 1}});
  const SurfaceIndex s(worlds::to_columns(v), /*floor=*/false);
  EXPECT_FALSE(s.below(1, 0, 3).has_value());  // nothing under column 1
  const auto t = s.below(0, 0, 4);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->z, 2);
  EXPECT_TRUE(t->ground);  // a run rising from the map bottom is ground
}

TEST(SurfaceIndex, MatchesBruteForceOnRandomGrids) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    const worlds::GridSpec g = spec(rng.uniform(1, 70), rng.uniform(1, 9), rng.uniform(1, 40));
    std::vector<CellIndex> occ;
    const int density = rng.uniform(0, 60);
    for (int z = 0; z < g.size_cells[2]; ++z)
      for (int y = 0; y < g.size_cells[1]; ++y)
        for (int x = 0; x < g.size_cells[0]; ++x)
          if (rng.uniform(0, 99) < density) occ.push_back({x, y, z});
    const auto v = testing::voxels_from(g, occ);
    const bool floor = seed % 2 == 0;
    const SurfaceIndex s(worlds::to_columns(v), floor);
    for (int y = 0; y < g.size_cells[1]; ++y) {
      for (int x = 0; x < g.size_cells[0]; ++x) {
        for (int z = 0; z < g.size_cells[2]; ++z) {
          const bool o = v.occupancy.occupied({x, y, z});
          ASSERT_EQ(s.occupied(x, y, z), o);
          if (o) continue;
          // Brute force: scan down to the first occupied cell (or the floor).
          int zs = z;
          while (zs > 0 && !v.occupancy.occupied({x, y, zs - 1})) --zs;
          const bool supported = zs > 0 || floor;
          int top = zs;
          while (top < g.size_cells[2] && !v.occupancy.occupied({x, y, top})) ++top;
          const auto b = s.below(x, y, z);
          ASSERT_EQ(b.has_value(), supported) << seed << ": " << x << "," << y << "," << z;
          if (b) {
            EXPECT_EQ(b->z, zs);
            EXPECT_EQ(b->headroom, top - zs);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace groundstar::planner
