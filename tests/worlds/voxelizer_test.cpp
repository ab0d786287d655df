#include "groundstar/worlds/voxelizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "groundstar/common/rng.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/primitives.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

World empty_world(std::array<std::int32_t, 3> size, double res = 0.5) {
  World w;
  w.source = "test";
  w.grid.resolution_m = res;
  w.grid.size_cells = size;
  return w;
}

std::uint64_t count_in(const VoxelGrid& g, CellIndex lo, CellIndex hi) {
  std::uint64_t n = 0;
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) n += g.occupied({x, y, z});
  return n;
}

// A 120 m terrain of 48 x 48 vertices at `resolution_m`: every kind of triangle, small.
TerrainSceneSpec small_terrain_spec(double resolution_m) {
  TerrainSceneSpec s;
  s.size_m = 120.0;
  s.resolution_m = resolution_m;
  s.height_m = 60.0;
  s.vertices_per_side = 48;
  return s;
}

TEST(TriangleBoxOverlap, SeparatesAndTouches) {
  const Vec3 c(0, 0, 0), h(0.5, 0.5, 0.5);
  // A triangle through the box centre overlaps.
  EXPECT_TRUE(triangle_box_overlap(c, h, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
  // Entirely above it does not.
  EXPECT_FALSE(triangle_box_overlap(c, h, {-1, -1, 0.6}, {1, -1, 0.6}, {0, 1, 0.6}));
  // A tilted triangle passing beside the corner: only the edge-cross axes separate it.
  EXPECT_FALSE(triangle_box_overlap(c, h, {0.9, 0.9, -1}, {0.9, 0.9, 1}, {2, -0.5, 0}));
  // Touching a face counts as overlap for the exact test.
  EXPECT_TRUE(triangle_box_overlap(c, h, {0.5, -1, -1}, {0.5, 1, -1}, {0.5, 0, 1}));
}

TEST(Voxelize, GridAlignedBoxFillsExactlyItsCells) {
  World w = empty_world({10, 10, 10});
  BoxSpec b;
  b.center_m = Vec3(2.0, 1.5, 0.75);  // [1, 3] x [1, 2] x [0, 1.5]
  b.size_m = Vec3(2.0, 1.0, 1.5);
  w.add_part(make_box(b), "box");
  const VoxelizedWorld v = voxelize(w);
  EXPECT_EQ(v.occupancy.count_occupied(), 4u * 2u * 3u);
  EXPECT_EQ(count_in(v.occupancy, {2, 2, 0}, {6, 4, 3}), 24u);
  EXPECT_TRUE(v.slopes.empty());  // flat and vertical faces only
}

TEST(Voxelize, UnalignedBoxIsConservative) {
  World w = empty_world({8, 8, 8});
  BoxSpec b;
  b.center_m = Vec3(1.05, 1.05, 1.05);  // [0.8, 1.3]^3 touches cells 1 and 2 on each axis
  b.size_m = Vec3(0.5, 0.5, 0.5);
  w.add_part(make_box(b), "box");
  const VoxelizedWorld v = voxelize(w);
  EXPECT_EQ(v.occupancy.count_occupied(), 8u);
  EXPECT_EQ(count_in(v.occupancy, {1, 1, 1}, {3, 3, 3}), 8u);
}

TEST(Voxelize, SolidPartsAreFilledAndShellsStayHollow) {
  BoxSpec b;
  b.center_m = Vec3(2.5, 2.5, 2.5);  // [0.5, 4.5]^3 at 0.5 m: cells 1..8
  b.size_m = Vec3(4.0, 4.0, 4.0);
  World solid = empty_world({10, 10, 10});
  solid.add_part(make_box(b), "box", /*solid=*/true);
  EXPECT_EQ(voxelize(solid).occupancy.count_occupied(), 8u * 8u * 8u);

  World shell = empty_world({10, 10, 10});
  shell.add_part(make_box(b), "box", /*solid=*/false);
  // Faces on grid planes mark no cell: a hollow grid-aligned shell leaves nothing.
  EXPECT_EQ(voxelize(shell).occupancy.count_occupied(), 0u);

  BoxSpec off = b;
  off.center_m = Vec3(2.6, 2.6, 2.6);  // faces inside cells: a one-cell-thick shell
  World shell2 = empty_world({12, 12, 12});
  shell2.add_part(make_box(off), "box", false);
  const VoxelizedWorld v = voxelize(shell2);
  // Cells 1..9 on each axis touched by faces at 0.6 and 4.6 -> shell of the 9^3 block.
  EXPECT_EQ(v.occupancy.count_occupied(), 9u * 9u * 9u - 7u * 7u * 7u);
  EXPECT_FALSE(v.occupancy.occupied({5, 5, 5}));
}

TEST(Voxelize, OpenHeightSurfaceIsSolidUnderneath) {
  // A single up-facing quad at z = 1.2 m: terrain. Everything under it is solid.
  World w = empty_world({6, 6, 6});
  TriangleMesh quad;
  quad.vertices = {{0, 0, 1.2}, {3, 0, 1.2}, {3, 3, 1.2}, {0, 3, 1.2}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  w.add_part(quad, "terrain", true);
  const VoxelizedWorld v = voxelize(w);
  for (int x = 0; x < 6; ++x) {
    for (int y = 0; y < 6; ++y) {
      for (int z = 0; z < 6; ++z) {
        EXPECT_EQ(v.occupancy.occupied({x, y, z}), z <= 2) << x << "," << y << "," << z;
      }
    }
  }
}

TEST(Voxelize, RampCellsCarryTheirSlope) {
  World w = empty_world({40, 10, 10}, 0.1);
  RampSpec r;
  r.origin_m = Vec3(0.5, 0.5, 0.0);
  r.length_m = 2.0;
  r.width_m = 0.4;
  r.height_m = 0.5;
  w.add_part(make_ramp(r), "ramp");
  const VoxelizedWorld v = voxelize(w);
  ASSERT_FALSE(v.slopes.empty());
  const float expected = float(std::atan2(0.5, 2.0));
  int ramp_cells = 0;
  for (const CellSlope& s : v.slopes) {
    EXPECT_TRUE(v.occupancy.occupied({int(s.cell % 40), int(s.cell / 40 % 10), int(s.cell / 400)}));
    if (std::abs(s.slope_rad - expected) < 1e-3f) ++ramp_cells;
  }
  EXPECT_GT(ramp_cells, 20);
}

TEST(Voxelize, RefusesGridsTooLargeForMemory) {
  World w = empty_world({100000, 100000, 1000});
  EXPECT_TRUE(
      ::groundstar::testing::FailsWith([&] { (void)voxelize(w); }, {"test", "GiB", "100000"}));
}

// The sparse voxeliser (what the planner uses) gives exactly the dense reference's cells and
// top slopes, on every built-in scene and whatever the thread count; tiles cut through boxes,
// ramps and the terrain's triangles.
TEST(VoxelizeColumns, EqualsTheDenseReference) {
  const TerrainSceneSpec small_terrain = small_terrain_spec(0.5);
  std::vector<World> worlds{make_terrain_scene(small_terrain)};
  for (const char* name : {"paper-s1", "paper-s2", "yard", "ramp", "stairs", "step"}) {
    worlds.push_back(builtin_scene(name));
  }
  for (const World& w : worlds) {
    const ColumnOccupancy reference = to_columns(voxelize(w));
    for (int threads : {1, 2, 3}) {
      VoxelizeOptions o;
      o.threads = threads;
      const ColumnOccupancy sparse = voxelize_columns(w, o);
      EXPECT_TRUE(sparse == reference) << w.name << " threads " << threads;
      EXPECT_EQ(sparse.count_occupied(), reference.count_occupied()) << w.name;
    }
  }
}

// A crop of the grid with a mask: its open columns are the whole map's at the same place,
// its closed ones occupied top to bottom (the corridor windows of the hierarchical planner).
TEST(VoxelizeColumns, ACroppedMaskedGridHoldsTheWholeMapsOpenColumns) {
  const TerrainSceneSpec small_terrain = small_terrain_spec(0.5);
  for (const World& w : {make_terrain_scene(small_terrain), builtin_scene("yard")}) {
    const ColumnOccupancy whole = voxelize_columns(w);
    GridSpec crop = w.grid;
    const std::int32_t dx = w.grid.size_cells[0] / 5, dy = w.grid.size_cells[1] / 3;
    crop.origin_m += w.grid.resolution_m * Vec3(dx, dy, 0.0);
    crop.size_cells[0] = w.grid.size_cells[0] / 2;
    crop.size_cells[1] = w.grid.size_cells[1] / 2;
    // A diagonal band, open across several 64-column tiles and closed in whole ones.
    ColumnMask mask(crop.size_cells[0], crop.size_cells[1]);
    for (std::int32_t y = 0; y < mask.ny; ++y) {
      for (std::int32_t x = 0; x < mask.nx; ++x) {
        if (std::abs(x - y) < 9) mask.set_open(x, y);
      }
    }
    for (int threads : {1, 3}) {
      VoxelizeOptions o;
      o.threads = threads;
      const ColumnOccupancy part = voxelize_columns(w, crop, &mask, o);
      ASSERT_EQ(part.nx(), crop.size_cells[0]);
      for (std::int32_t y = 0; y < mask.ny; ++y) {
        for (std::int32_t x = 0; x < mask.nx; ++x) {
          const auto got = part.column(x, y);
          if (mask.is_open(x, y)) {
            const auto want = whole.column(x + dx, y + dy);
            ASSERT_TRUE(std::equal(got.begin(), got.end(), want.begin(), want.end()))
                << w.name << " column " << x << ", " << y;
          } else {
            ASSERT_EQ(got.size(), 1u);
            EXPECT_EQ(got[0].z_begin, 0);
            EXPECT_EQ(got[0].z_end, part.nz());
          }
        }
      }
    }
  }
  const World w = builtin_scene("yard");
  ColumnMask wrong(3, 3);
  EXPECT_THROW(voxelize_columns(w, w.grid, &wrong), std::logic_error);
}

// Windows voxelised tile by tile, from a bounded cache, hold the whole map's columns.
TEST(TiledVoxelizer, WindowsHoldTheWholeMapsColumnsFromABoundedCache) {
  const TerrainSceneSpec small_terrain = small_terrain_spec(0.25);
  const World w = make_terrain_scene(small_terrain);  // 480 x 480 columns: 8 x 8 tiles
  const ColumnOccupancy whole = voxelize_columns(w);
  for (const std::size_t cache : {std::size_t{1} << 30, std::size_t{1}}) {
    TiledVoxelizer tiles(w, {}, cache);
    std::uint64_t reused_before = 0;
    for (int i = 0; i < 4; ++i) {
      // Overlapping windows along a diagonal, each a band of open columns.
      GridSpec want = w.grid;
      want.origin_m += w.grid.resolution_m * Vec3(70 * i + 5, 60 * i + 3, 0.0);
      want.size_cells[0] = 150;
      want.size_cells[1] = 170;
      const GridSpec& g = want;  // across tiles, cutting some
      ColumnMask mask(g.size_cells[0], g.size_cells[1]);
      for (std::int32_t y = 0; y < mask.ny; ++y) {
        for (std::int32_t x = 0; x < mask.nx; ++x) {
          if (std::abs(x - y) < 40) mask.set_open(x, y);
        }
      }
      const ColumnOccupancy part = tiles.voxelize(g, &mask);
      const auto dx = std::int32_t(std::lround(g.origin_m.x() / w.grid.resolution_m));
      const auto dy = std::int32_t(std::lround(g.origin_m.y() / w.grid.resolution_m));
      for (std::int32_t y = 0; y < mask.ny; ++y) {
        for (std::int32_t x = 0; x < mask.nx; ++x) {
          const auto got = part.column(x, y);
          if (mask.is_open(x, y)) {
            const auto expect = whole.column(x + dx, y + dy);
            ASSERT_TRUE(std::equal(got.begin(), got.end(), expect.begin(), expect.end()))
                << "window " << i << " column " << x << ", " << y;
          } else {
            ASSERT_EQ(got.size(), 1u);
            EXPECT_EQ(got[0].z_end, part.nz());
          }
        }
      }
      if (i > 0 && cache > 1) {
        EXPECT_GT(tiles.tiles_reused(), reused_before) << i;
      }
      reused_before = tiles.tiles_reused();
      EXPECT_LE(tiles.cache_bytes(), cache);
    }
    if (cache == 1) {
      EXPECT_EQ(tiles.tiles_reused(), 0u);  // every tile evicted at once
    }
  }
  TiledVoxelizer tiles(w);
  GridSpec off = w.grid;
  off.origin_m.x() += w.grid.resolution_m * 0.5;  // not on a cell
  off.size_cells = {10, 10, w.grid.size_cells[2]};
  EXPECT_THROW(tiles.voxelize(off, nullptr), std::logic_error);
  off.origin_m.x() = w.grid.origin_m.x() + w.grid.resolution_m * 475;  // beyond the grid
  EXPECT_THROW(tiles.voxelize(off, nullptr), std::logic_error);
}

// Surface cells are exactly the cells the separating-axis test says a triangle overlaps
// (cells touched only on their boundary excepted), however they are found: random gentle,
// steep and tiny triangles against a brute-force test of every cell.
TEST(Voxelize, SurfaceCellsAreExactlyTheOverlappingCells) {
  SplitMix64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    World w = empty_world({12, 12, 12}, 1.0);
    TriangleMesh m;
    const auto point = [&] {
      return Vec3(rng.uniform(0, 12000) / 1000.0, rng.uniform(0, 12000) / 1000.0,
                  rng.uniform(0, 12000) / 1000.0);
    };
    const Vec3 a = point();
    Vec3 b = point(), c = point();
    if (trial % 2 == 0) {  // gentle: most columns lie inside it
      b.z() = a.z() + (b.z() - a.z()) * 0.1;
      c.z() = a.z() + (c.z() - a.z()) * 0.1;
    }
    m.vertices = {a, b, c};
    m.triangles = {{0, 1, 2}};
    w.add_part(m, "triangle", /*solid=*/false);
    const VoxelizedWorld v = voxelize(w);
    const Vec3 half = Vec3::Constant(0.5 - 1e-7);
    for (int z = 0; z < 12; ++z) {
      for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 12; ++x) {
          const bool expected =
              triangle_box_overlap(Vec3(x + 0.5, y + 0.5, z + 0.5), half, a, b, c);
          ASSERT_EQ(v.occupancy.occupied({x, y, z}), expected)
              << trial << ": " << x << "," << y << "," << z;
        }
      }
    }
  }
}

TEST(VoxelizeColumns, SolidsFillAndShellsStayHollowAsInTheReference) {
  for (bool solid : {true, false}) {
    World w = empty_world({12, 12, 12});
    BoxSpec b;
    b.center_m = Vec3(2.6, 3.1, 2.2);  // off the grid planes: the shell marks cells
    b.size_m = Vec3(3.3, 2.2, 2.9);
    w.add_part(make_box(b), "box", solid);
    const ColumnOccupancy c = voxelize_columns(w);
    EXPECT_TRUE(c == to_columns(voxelize(w))) << solid;
    // A cell in the middle of the box: filled only when solid.
    EXPECT_EQ(c.occupied(c.spec().cell_of(b.center_m)), solid);
  }
}

TEST(VoxelizeColumns, ColumnsNeedNoDenseGrid) {
  // 8192 x 8192 x 60000 cells: 470 GB as dense bits; the columns take 270 MB, the box's runs
  // a few bytes.
  World w = empty_world({8192, 8192, 60000}, 0.1);
  BoxSpec b;
  b.center_m = Vec3(25, 25, 1000);  // [24, 26]^2 x [999, 1001]: 20^3 cells
  b.size_m = Vec3(2, 2, 2);
  w.add_part(make_box(b), "box");
  const ColumnOccupancy c = voxelize_columns(w);
  EXPECT_EQ(c.count_occupied(), 20u * 20u * 20u);
  EXPECT_EQ(c.run_count(), 20u * 20u);
}

TEST(VoxelizeColumns, RefusesRunsBeyondTheLimit) {
  World w = empty_world({64, 64, 64});
  BoxSpec b;
  b.center_m = Vec3(16, 16, 16);
  b.size_m = Vec3(30, 30, 30);
  w.add_part(make_box(b), "box");
  VoxelizeOptions o;
  o.max_sparse_bytes = 1000;
  EXPECT_TRUE(::groundstar::testing::FailsWith([&] { (void)voxelize_columns(w, o); },
                                               {"test", "column runs", "limit"}));
}

}  // namespace
}  // namespace groundstar::worlds
