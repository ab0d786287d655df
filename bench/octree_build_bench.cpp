// Octree build on synthetic grids that are not power-of-two cubes: padding to the cube side
// must cost (almost) nothing. Part of `groundstar_microbench`.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "groundstar/planner/octree.hpp"
#include "groundstar/worlds/voxel_grid.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace {

using namespace groundstar;

// Rolling terrain (solid below a smooth height field, about a quarter of the height) plus a
// regular field of pillars: mixed nodes along every surface, as in a real map.
worlds::VoxelGrid terrain(std::int32_t nx, std::int32_t ny, std::int32_t nz) {
  worlds::GridSpec spec;
  spec.size_cells = {nx, ny, nz};
  worlds::VoxelGrid g(spec);
  for (std::int32_t y = 0; y < ny; ++y) {
    for (std::int32_t x = 0; x < nx; ++x) {
      const double h = 0.25 * nz * (1.0 + 0.5 * std::sin(0.05 * x) * std::cos(0.07 * y));
      std::int32_t top = std::int32_t(h);
      if (x % 37 < 4 && y % 41 < 4) top = nz * 3 / 4;  // pillars
      for (std::int32_t z = 0; z < std::min(top, nz); ++z) g.set({x, y, z});
    }
  }
  return g;
}

// Built once per process: the benchmark times the octree, not the grid.
const worlds::VoxelGrid& small() {
  static const worlds::VoxelGrid g = terrain(20, 13, 9);
  return g;
}
const worlds::VoxelGrid& flat() {
  static const worlds::VoxelGrid g = terrain(400, 400, 40);
  return g;
}
const worlds::VoxelGrid& large() {
  static const worlds::VoxelGrid g = terrain(1024, 1024, 128);
  return g;
}

void BM_OctreeBuildShape(benchmark::State& state, const worlds::VoxelGrid& (*grid)()) {
  const worlds::VoxelGrid& g = grid();
  for (auto _ : state) {
    planner::Octree tree(g);
    benchmark::DoNotOptimize(tree.internal_count());
  }
  state.counters["internal"] = double(planner::Octree(g).internal_count());
}

// The same trees from column runs (what PlanningMap uses on large maps), 1 and 2 threads.
void BM_OctreeBuildShapeSparse(benchmark::State& state, const worlds::VoxelGrid& (*grid)()) {
  const worlds::ColumnOccupancy cols = worlds::to_columns(worlds::VoxelizedWorld{grid(), {}});
  const int threads = int(state.range(0));
  for (auto _ : state) {
    planner::Octree tree(cols, threads);
    benchmark::DoNotOptimize(tree.internal_count());
  }
}

BENCHMARK_CAPTURE(BM_OctreeBuildShapeSparse, 400x400x40, flat)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OctreeBuildShapeSparse, 1024x1024x128, large)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OctreeBuildShape, 20x13x9, small)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildShape, 400x400x40, flat)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildShape, 1024x1024x128, large)->Unit(benchmark::kMillisecond);

}  // namespace
