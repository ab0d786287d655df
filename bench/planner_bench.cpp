// Micro-benchmarks on the paper scenes: `build/bench/groundstar_microbench`.
// The end-to-end table is `groundstar bench paper`.

#include <benchmark/benchmark.h>

#include "groundstar/planner/octree.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace {

using namespace groundstar;

struct Scene {
  worlds::World world;
  planner::PlanningMap map;
  vehicles::VehicleSpec vehicle;
};

const Scene& scene(const char* name) {
  // Built once per process: benchmarks time the planner, not scene generation.
  static const Scene s1{worlds::builtin_scene("paper-s1"),
                        planner::PlanningMap::build(worlds::builtin_scene("paper-s1")),
                        vehicles::builtin_vehicle("paper-robot")};
  static const Scene s2{worlds::builtin_scene("paper-s2"),
                        planner::PlanningMap::build(worlds::builtin_scene("paper-s2")),
                        vehicles::builtin_vehicle("paper-robot")};
  return std::string_view(name) == "paper-s1" ? s1 : s2;
}

// The dense build (bit pyramid over a VoxelGrid) against the sparse one (column runs) that
// PlanningMap uses; both give the same tree.
void BM_OctreeBuildDense(benchmark::State& state, const char* name) {
  const Scene& s = scene(name);
  const worlds::VoxelizedWorld dense = worlds::voxelize(s.world);
  for (auto _ : state) {
    planner::Octree tree(dense.occupancy);
    benchmark::DoNotOptimize(tree.internal_count());
  }
}

void BM_OctreeBuildSparse(benchmark::State& state, const char* name) {
  const Scene& s = scene(name);
  for (auto _ : state) {
    planner::Octree tree(s.map.surfaces.columns(), 1);
    benchmark::DoNotOptimize(tree.internal_count());
  }
}

void BM_Plan(benchmark::State& state, const char* name, planner::PlannerKind kind) {
  const Scene& s = scene(name);
  planner::PlannerParams p;
  p.planner = kind;
  for (auto _ : state) {
    auto r = planner::plan(s.map, *s.world.start_m, *s.world.goal_m, s.vehicle.limits, p);
    benchmark::DoNotOptimize(r.cost);
    state.counters["expanded"] = double(r.stats.expanded);
  }
}

BENCHMARK_CAPTURE(BM_OctreeBuildDense, s1, "paper-s1")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildDense, s2, "paper-s2")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildSparse, s1, "paper-s1")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildSparse, s2, "paper-s2")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Plan, s1_grid, "paper-s1", planner::PlannerKind::kGrid)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s1_octree, "paper-s1", planner::PlannerKind::kOctree)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s2_grid, "paper-s2", planner::PlannerKind::kGrid)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s2_octree, "paper-s2", planner::PlannerKind::kOctree)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
