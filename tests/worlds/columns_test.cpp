// ColumnOccupancy's documented preconditions, checked where it is built.

#include "groundstar/worlds/columns.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <utility>

#include "groundstar/common/contracts.hpp"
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

// Random columns of up to three runs each over a small grid.
ColumnOccupancy random_columns(std::uint32_t seed, std::int32_t n, std::int32_t nz) {
  GridSpec g;
  g.resolution_m = 0.05;
  g.size_cells = {n, n, nz};
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int32_t> height(0, nz), runs(0, 3);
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

}  // namespace
}  // namespace groundstar::worlds
