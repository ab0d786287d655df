// Micro-benchmarks on the paper scenes: `build/bench/groundstar_microbench`.
// The end-to-end table is `groundstar bench paper`.

#include <benchmark/benchmark.h>

#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "groundstar/planner/detail/graphs.hpp"
#include "groundstar/planner/detail/search.hpp"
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
    planner::Octree tree(s.map.surfaces().columns(), 1);
    benchmark::DoNotOptimize(tree.internal_count());
  }
}

// What a small planning map used to do instead: a dense bit grid from the columns, then
// the dense build.
void BM_OctreeBuildViaDense(benchmark::State& state, const char* name) {
  const Scene& s = scene(name);
  for (auto _ : state) {
    planner::Octree tree(worlds::to_dense(s.map.surfaces().columns()));
    benchmark::DoNotOptimize(tree.internal_count());
  }
}

// `bench paper`'s two settings: ours (hard constraints, euclidean, complete neighbours) and
// the paper's (soft constraints, manhattan, its 26 probes).
planner::PlannerParams settings(planner::PlannerKind kind, bool paper) {
  planner::PlannerParams p;
  p.planner = kind;
  if (paper) {
    p.constraints = planner::Constraints::kSoft;
    p.search.heuristic = planner::Heuristic::kManhattan;
    p.neighbors = planner::NeighborMode::kPaper;
  }
  return p;
}

void BM_Plan(benchmark::State& state, const char* name, planner::PlannerKind kind,
             bool paper = false) {
  const Scene& s = scene(name);
  const planner::PlannerParams p = settings(kind, paper);
  for (auto _ : state) {
    auto r = planner::plan(s.map, *s.world.start_m, *s.world.goal_m, s.vehicle.limits, p);
    benchmark::DoNotOptimize(r.cost);
    state.counters["expanded"] = double(r.stats.expanded);
  }
}

// The uniform-grid baseline's engine against A* as public implementations usually write it
// (std::priority_queue with lazy deletion, g and parent in std::unordered_map, a closed
// std::unordered_set), on the same GridGraph and the same cost, so only the engine differs.
// Both must find the same cost; the ratio of the two says whether the baseline is tuned.
// Priority penalty and w = 1 only (the bench's settings). Returns the cost (-1: no path) and
// the path's node count through `nodes`, as a caller would rebuild the path.
float textbook_astar(planner::GridGraph& graph, planner::GridGraph::NodeId start,
                     planner::GridGraph::NodeId goal, const planner::SearchParams& p,
                     std::size_t& expanded, std::size_t& nodes) {
  using NodeId = planner::GridGraph::NodeId;
  using Item = std::pair<float, NodeId>;  // f, node
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::unordered_map<NodeId, float> g;
  std::unordered_map<NodeId, NodeId> parent;
  std::unordered_set<NodeId> closed;
  const Eigen::Vector3f goal_p = graph.point(goal);
  const auto f = [&](NodeId v, float gv) {
    return gv + planner::heuristic_distance(p.heuristic, graph.point(v), goal_p) +
           float(p.alpha) * graph.penalty_r(v);
  };
  g[start] = 0.0f;
  parent[start] = start;
  open.push({f(start, 0.0f), start});
  expanded = 0;
  while (!open.empty()) {
    const NodeId u = open.top().second;
    open.pop();
    if (!closed.insert(u).second) continue;
    if (u == goal) {
      nodes = 1;
      for (NodeId v = goal; v != start; v = parent[v]) ++nodes;
      return g[u];
    }
    ++expanded;
    const float gu = g[u];
    graph.for_each_neighbor(u, [&](NodeId v, float length) {
      if (closed.count(v)) return;
      const float gv = gu + length;
      const auto it = g.find(v);
      if (it != g.end() && gv >= it->second) return;
      g[v] = gv;
      parent[v] = u;
      open.push({f(v, gv), v});
    });
  }
  return -1.0f;
}

// The endpoints' cells as plan() resolves them, the vehicle's cell limits and search settings.
struct GridProblem {
  planner::CellLimits limits;
  CellIndex start, goal;
  planner::SearchParams search;
};

GridProblem grid_problem(const Scene& s) {
  planner::PlannerParams p;
  p.planner = planner::PlannerKind::kGrid;
  const auto r = planner::plan(s.map, *s.world.start_m, *s.world.goal_m, s.vehicle.limits, p);
  GridProblem g;
  // paper-robot plans as a point (footprint_radius_m: 0), so no footprint mask.
  g.limits = planner::CellLimits::from(s.vehicle.limits, s.map.grid().resolution_m);
  g.start = r.start.cell;
  g.goal = r.goal.cell;
  g.search = p.search;
  return g;
}

// One search on a fresh graph (as plan() makes one per plan, endpoints evaluated first):
// its cost and expansions.
std::pair<double, std::size_t> grid_search(const Scene& s, const GridProblem& gp, bool textbook) {
  planner::GridGraph graph(s.map.surfaces(), gp.limits);
  graph.support(gp.start);
  graph.support(gp.goal);
  const auto start = graph.id(gp.start), goal = graph.id(gp.goal);
  if (textbook) {
    std::size_t expanded = 0, nodes = 0;
    const float cost = textbook_astar(graph, start, goal, gp.search, expanded, nodes);
    benchmark::DoNotOptimize(nodes);
    return {cost, expanded};
  }
  const auto r = planner::astar(graph, start, goal, gp.search);
  benchmark::DoNotOptimize(r.nodes.size());
  return {r.cost, r.expanded};
}

void BM_GridEngine(benchmark::State& state, const char* name, bool textbook) {
  const Scene& s = scene(name);
  const GridProblem gp = grid_problem(s);
  const double ours_cost = grid_search(s, gp, false).first;
  for (auto _ : state) {
    const auto [cost, expanded] = grid_search(s, gp, textbook);
    if (!(std::abs(cost - ours_cost) <= 1e-3 * ours_cost)) {
      state.SkipWithError("the two engines found different costs");
      break;
    }
    state.counters["expanded"] = double(expanded);
  }
}

BENCHMARK_CAPTURE(BM_OctreeBuildDense, s1, "paper-s1")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildDense, s2, "paper-s2")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildSparse, s1, "paper-s1")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildSparse, s2, "paper-s2")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildViaDense, s1, "paper-s1")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_OctreeBuildViaDense, s2, "paper-s2")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Plan, s1_grid, "paper-s1", planner::PlannerKind::kGrid)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s1_octree, "paper-s1", planner::PlannerKind::kOctree)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s2_grid, "paper-s2", planner::PlannerKind::kGrid)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s2_octree, "paper-s2", planner::PlannerKind::kOctree)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s1_grid_paper, "paper-s1", planner::PlannerKind::kGrid, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s1_octree_paper, "paper-s1", planner::PlannerKind::kOctree, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s2_grid_paper, "paper-s2", planner::PlannerKind::kGrid, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, s2_octree_paper, "paper-s2", planner::PlannerKind::kOctree, true)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(BM_GridEngine, s1_ours, "paper-s1", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridEngine, s1_textbook, "paper-s1", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridEngine, s2_ours, "paper-s2", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GridEngine, s2_textbook, "paper-s2", true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
