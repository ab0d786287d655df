// ColumnOccupancy's documented preconditions, checked where it is built.

#include "groundstar/worlds/columns.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "groundstar/common/contracts.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "groundstar/worlds/world.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

using groundstar::testing::contract_violation;

TEST(Contracts, ColumnRunsThatBreakTheirPreconditionsAreRefused) {
  GridSpec g;
  g.size_cells = {2, 1, 10};
  using Runs = std::vector<ColumnRun>;
  // Good: two columns, the second with two runs.
  EXPECT_EQ(contract_violation([&] {
              ColumnOccupancy(g, {0, 1, 3}, Runs{{0, 2}, {0, 1}, {3, 5}});
            }),
            "");
  EXPECT_NE(contract_violation([&] {
              ColumnOccupancy(g, {0, 1}, Runs{{0, 2}});
            }).find("offsets.size() = 2, nx * ny + 1 = 3"),
            std::string::npos);
  EXPECT_NE(contract_violation([&] {
              ColumnOccupancy(g, {0, 1, 2}, Runs{{0, 2}});
            }).find("runs = 1"),
            std::string::npos);
  // Touching runs, a run past nz, an empty run: checked where contracts are asserted.
#ifndef NDEBUG
  for (const Runs& bad : {Runs{{0, 2}, {2, 4}}, Runs{{0, 2}, {4, 11}}, Runs{{0, 2}, {5, 5}}}) {
    EXPECT_NE(contract_violation([&] {
                ColumnOccupancy(g, {0, 0, 2}, bad);
              }).find("column 1 run"),
              std::string::npos);
  }
#endif
}

// Random columns of up to three runs each over a small grid, under its top (a face there would
// lie on the grid's edge, which voxelising leaves out).
ColumnOccupancy random_columns(std::uint32_t seed, std::int32_t n, std::int32_t nz) {
  GridSpec g;
  g.resolution_m = 0.05;
  g.size_cells = {n, n, nz};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int32_t> height(0, nz - 1), runs(0, 3);
  std::vector<std::uint32_t> offsets{0};
  std::vector<ColumnRun> out;
  for (std::int32_t c = 0; c < n * n; ++c) {
    std::vector<std::int32_t> z;
    for (std::int32_t i = 0, k = runs(rng); i < 2 * k; ++i) z.push_back(height(rng));
    std::sort(z.begin(), z.end());
    z.erase(std::unique(z.begin(), z.end()), z.end());
    std::int32_t above = -1;
    for (std::size_t i = 0; i + 1 < z.size(); i += 2) {
      if (z[i] <= above) continue;  // runs must not touch
      out.push_back({std::uint16_t(z[i]), std::uint16_t(z[i + 1])});
      above = z[i + 1];
    }
    offsets.push_back(std::uint32_t(out.size()));
  }
  return ColumnOccupancy(g, std::move(offsets), std::move(out));
}

TEST(SurfaceMesh, EveryEdgeIsSharedByExactlyTwoTrianglesSoPhysicsKnowsItsSeams) {
  // Merged faces meet neighbours merged differently; an edge passing a neighbour's corner
  // (a T-junction) is shared by no triangle, and a wheel catches on it. So: every directed
  // edge has its reverse as often as itself (twice where two cells meet along an edge only),
  // but on the map's bottom (no underside is drawn there).
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const ColumnOccupancy columns = random_columns(seed, 12, 6);
    std::vector<std::uint8_t> open;
    if (seed % 2 == 0) {  // a mask: the surface of the open columns closes on its own
      open.assign(12 * 12, 0);
      std::mt19937 rng(seed);
      for (auto& o : open) o = rng() % 4 != 0;
    }
    const TriangleMesh mesh = surface_mesh(columns, open);
    ASSERT_FALSE(mesh.triangles.empty());
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& t : mesh.triangles) {
      for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
    }
    for (const auto& [edge, count] : edges) {
      const Vec3& a = mesh.vertices[edge.first];
      const Vec3& b = mesh.vertices[edge.second];
      if (a.z() == 0.0 && b.z() == 0.0) continue;
      const auto back = edges.find({edge.second, edge.first});
      ASSERT_TRUE(back != edges.end() && back->second == count)
          << "seed " << seed << ": edge " << a.transpose() << " -> " << b.transpose();
    }
  }
}

// The directed edges of a mesh that have no reverse as often as themselves, off the bottom.
std::size_t unpaired_edges(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
  }
  std::size_t n = 0;
  for (const auto& [edge, count] : edges) {
    if (mesh.vertices[edge.first].z() == 0.0 && mesh.vertices[edge.second].z() == 0.0) continue;
    const auto back = edges.find({edge.second, edge.first});
    n += back == edges.end() || back->second != count;
  }
  return n;
}

TEST(SurfaceMesh, ASurfaceBuiltInPiecesWeldsAcrossThemAndEnclosesTheSameCells) {
  // Pieces of 16 x 16 columns, each with a column around it: their faces merge within the
  // piece, but corners weld and edges split across pieces, so the whole is as closed as one
  // surface_mesh() and re-voxelises to the same cells.
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const ColumnOccupancy all = random_columns(seed, 40, 6);
    const GridSpec& g = all.spec();
    CellSurface pieces(g);
    for (std::int32_t y0 = 0; y0 < 40; y0 += 16) {
      for (std::int32_t x0 = 0; x0 < 40; x0 += 16) {
        const std::int32_t x1 = std::min(40, x0 + 16), y1 = std::min(40, y0 + 16);
        const std::int32_t cx0 = std::max(0, x0 - 1), cy0 = std::max(0, y0 - 1);
        const std::int32_t cx1 = std::min(40, x1 + 1), cy1 = std::min(40, y1 + 1);
        GridSpec crop = g;
        crop.origin_m += g.resolution_m * Vec3(cx0, cy0, 0);
        crop.size_cells = {cx1 - cx0, cy1 - cy0, g.size_cells[2]};
        std::vector<std::uint32_t> offsets{0};
        std::vector<ColumnRun> runs;
        for (std::int32_t y = cy0; y < cy1; ++y) {
          for (std::int32_t x = cx0; x < cx1; ++x) {
            for (const ColumnRun& r : all.column(x, y)) runs.push_back(r);
            offsets.push_back(std::uint32_t(runs.size()));
          }
        }
        pieces.add(ColumnOccupancy(crop, std::move(offsets), std::move(runs)), {},
                   {x0 - cx0, y0 - cy0, x1 - cx0, y1 - cy0});
      }
    }
    const TriangleMesh mesh = pieces.mesh();
    EXPECT_EQ(unpaired_edges(mesh), 0u) << "seed " << seed;
    World shell;
    shell.source = "shell";
    shell.grid = g;
    shell.add_part(mesh, "shell", true);
    const ColumnOccupancy again = voxelize_columns(shell);
    for (std::int32_t y = 0; y < 40; ++y) {
      for (std::int32_t x = 0; x < 40; ++x) {
        const auto a = all.column(x, y), b = again.column(x, y);
        ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end(),
                               [](const ColumnRun& l, const ColumnRun& r) {
                                 return l.z_begin == r.z_begin && l.z_end == r.z_end;
                               }))
            << "seed " << seed << ": column " << x << " " << y;
      }
    }
  }
}

}  // namespace
}  // namespace groundstar::worlds
