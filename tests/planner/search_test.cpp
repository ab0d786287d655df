#include "groundstar/planner/detail/search.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <set>

#include "groundstar/planner/detail/graphs.hpp"
#include "groundstar/planner/octree.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

// Textbook Dijkstra with a std::map, sharing nothing with the A* engine but the graph.
template <class Graph>
double dijkstra(Graph& graph, typename Graph::NodeId start, typename Graph::NodeId goal,
                double alpha) {
  using Id = typename Graph::NodeId;
  std::map<Id, double> dist{{start, 0.0}};
  using Item = std::pair<double, Id>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == goal) return d;
    graph.for_each_neighbor(u, [&](Id v, float len) {
      const double nd = d + double(len) * (1.0 + alpha * double(graph.penalty_r(v)));
      auto it = dist.find(v);
      if (it == dist.end() || nd < it->second) {
        dist[v] = nd;
        open.push({nd, v});
      }
    });
  }
  return std::numeric_limits<double>::infinity();
}

struct Case {
  worlds::World world;
  PlanningMap map;
  vehicles::PlannerLimits limits;
};

Case make_case(std::uint64_t seed) {
  testing::Rng rng(seed);
  Case c{testing::random_world(seed, {rng.uniform(8, 24), rng.uniform(8, 24), 8},
                               rng.uniform(2, 12), 5),
         {},
         {}};
  c.map = PlanningMap::build(c.world);
  c.limits.max_step_m = double(rng.uniform(1, 3));
  c.limits.clearance_m = 1.0;
  c.limits.max_slope_deg = 30.0;
  return c;
}

// Two random valid cells (on a surface), or false if the world has fewer than two.
bool pick_endpoints(const Case& c, std::uint64_t seed, CellIndex& a, CellIndex& b) {
  const CellLimits cl = CellLimits::from(c.limits, 1.0);
  std::vector<CellIndex> valid;
  const auto& g = c.world.grid;
  for (int y = 0; y < g.size_cells[1]; ++y) {
    for (int x = 0; x < g.size_cells[0]; ++x) {
      c.map.surfaces().for_each_surface(x, y, [&](const Surface& s) {
        if (s.z < g.size_cells[2] && cl.supports(x, y, s, 0)) valid.push_back({x, y, s.z});
      });
    }
  }
  if (valid.size() < 2) return false;
  testing::Rng rng(seed * 77);
  a = valid[std::size_t(rng.uniform(0, int(valid.size()) - 1))];
  b = valid[std::size_t(rng.uniform(0, int(valid.size()) - 1))];
  return !(a == b);
}

// The search's limits for a case: the vehicle's (hard), or none (the paper's soft
// constraint: every free cell with a surface below is a node, any free neighbour a move).
CellLimits limits_of(const Case& c, Constraints mode) {
  return mode == Constraints::kSoft ? CellLimits::unlimited() : CellLimits::from(c.limits, 1.0);
}

class BothModes : public ::testing::TestWithParam<Constraints> {};
INSTANTIATE_TEST_SUITE_P(Search, BothModes,
                         ::testing::Values(Constraints::kHard, Constraints::kSoft),
                         [](const auto& param_info) {
                           return std::string(to_string(param_info.param));
                         });

TEST_P(BothModes, GridCostEqualsDijkstraWithAdmissibleHeuristics) {
  int found = 0, none = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Case c = make_case(seed);
    CellIndex a, b;
    if (!pick_endpoints(c, seed, a, b)) continue;
    const CellLimits cl = limits_of(c, GetParam());
    const double alpha = double(seed % 3);
    GridGraph ref(c.map.surfaces(), cl);
    ref.support(a);
    const double d = dijkstra(ref, ref.id(a), ref.id(b), alpha);
    for (Heuristic h : {Heuristic::kEuclidean, Heuristic::kOctile, Heuristic::kZero}) {
      GridGraph graph(c.map.surfaces(), cl);
      graph.support(a);
      SearchParams p;
      p.alpha = alpha;
      p.heuristic = h;
      p.penalty = PenaltyMode::kAccumulated;
      const auto r = astar(graph, graph.id(a), graph.id(b), p);
      if (std::isinf(d)) {
        EXPECT_EQ(r.status, SearchStatus::kNoPath);
        ++none;
      } else {
        ASSERT_EQ(r.status, SearchStatus::kFound) << "seed " << seed;
        EXPECT_NEAR(r.cost, d, 1e-4 * d) << "seed " << seed << " " << to_string(h);
        EXPECT_EQ(r.nodes.front(), graph.id(a));
        EXPECT_EQ(r.nodes.back(), graph.id(b));
        ++found;
      }
    }
  }
  EXPECT_GT(found, 30);
  if (GetParam() == Constraints::kHard) {
    EXPECT_GT(none, 0);  // some random worlds wall the goal off
  } else {
    EXPECT_EQ(none, 0);  // the air above the boxes joins every free cell on the floor
  }
}

// Weighted A* (f = g + w h) is bounded-suboptimal: its cost is at most w times Dijkstra's.
TEST(AStar, WeightedHeuristicStaysWithinItsBound) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Case c = make_case(seed);
    CellIndex a, b;
    if (!pick_endpoints(c, seed, a, b)) continue;
    const CellLimits cl = CellLimits::from(c.limits, 1.0);
    GridGraph ref(c.map.surfaces(), cl);
    ref.support(a);
    const double d = dijkstra(ref, ref.id(a), ref.id(b), 0.0);
    if (std::isinf(d)) continue;
    for (double w : {1.0, 1.1, 1.5, 3.0}) {
      GridGraph graph(c.map.surfaces(), cl);
      graph.support(a);
      SearchParams p;
      p.alpha = 0.0;
      p.heuristic_weight = w;
      const auto r = astar(graph, graph.id(a), graph.id(b), p);
      ASSERT_EQ(r.status, SearchStatus::kFound) << "seed " << seed << " w " << w;
      EXPECT_LE(r.cost, w * d * (1 + 1e-5)) << "seed " << seed << " w " << w;
      if (w == 1.0) {
        EXPECT_NEAR(r.cost, d, 1e-4 * d) << "seed " << seed;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

// An octree graph over a case's map, with the case's endpoints numbered in it.
struct OctreeCase {
  OctreeGraph graph;
  OctreeGraph::NodeId a, b;
};

// Null when the case has no two endpoints or both lie in one leaf. The endpoints rest on
// surfaces, so their leaves are supported: a failure to number them is a test failure.
std::unique_ptr<OctreeCase> octree_case(const Case& c, std::uint64_t seed,
                                        Constraints mode = Constraints::kHard) {
  CellIndex a, b;
  if (!pick_endpoints(c, seed, a, b)) return nullptr;
  const Octree& tree = c.map.octree();
  const OctreeLeaf la = tree.locate(a), lb = tree.locate(b);
  if (la.slot == lb.slot) return nullptr;
  OctreeGraph graph(tree, c.map.surfaces(), limits_of(c, mode), 1.0, NeighborMode::kComplete, mode);
  const auto ga = graph.add(la, &a), gb = graph.add(lb, &b);
  EXPECT_TRUE(ga && gb) << "seed " << seed;
  if (!ga || !gb) return nullptr;
  return std::make_unique<OctreeCase>(OctreeCase{std::move(graph), *ga, *gb});
}

SearchParams accumulated_penalty() {
  SearchParams p;
  p.alpha = 1.0;
  p.penalty = PenaltyMode::kAccumulated;
  return p;
}

TEST_P(BothModes, OctreeCostEqualsDijkstraOnTheLeafGraph) {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Case c = make_case(seed);
    const auto ref = octree_case(c, seed, GetParam()), oc = octree_case(c, seed, GetParam());
    if (!ref || !oc) continue;
    const double d = dijkstra(ref->graph, ref->a, ref->b, 1.0);
    const auto r = astar(oc->graph, oc->a, oc->b, accumulated_penalty());
    if (std::isinf(d)) {
      EXPECT_EQ(r.status, SearchStatus::kNoPath);
    } else {
      ASSERT_EQ(r.status, SearchStatus::kFound);
      EXPECT_NEAR(r.cost, d, 1e-4 * d) << "seed " << seed;
      ++found;
    }
  }
  EXPECT_GT(found, 15);
}

TEST(OctreeGraph, MeasuredEdgeLengthsHoldBothWaysAndABlockedEdgeIsGone) {
  int blocked = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Case c = make_case(seed);
    const auto oc = octree_case(c, seed);
    if (!oc) continue;
    OctreeGraph& graph = oc->graph;
    const SearchParams p = accumulated_penalty();
    const auto first = astar(graph, oc->a, oc->b, p);
    if (first.status != SearchStatus::kFound) continue;
    const auto u = first.nodes[0], v = first.nodes[1];
    const auto neighbours = [&](OctreeGraph::NodeId n) {
      std::vector<OctreeGraph::NodeId> out;
      graph.for_each_neighbor(n, [&](OctreeGraph::NodeId m, float) { out.push_back(m); });
      return out;
    };
    auto from_u = neighbours(u), from_v = neighbours(v);
    // A measured length replaces the priced one, both ways, and the last one set holds.
    const auto length = [&](OctreeGraph::NodeId x, OctreeGraph::NodeId y) {
      float out = -1.0f;
      graph.for_each_neighbor(x, [&](OctreeGraph::NodeId m, float l) {
        if (m == y) out = l;
      });
      return out;
    };
    const float priced = length(u, v);
    ASSERT_GT(priced, 0.0f);
    graph.set_edge_length(u, v, 2.0f * priced);
    graph.set_edge_length(v, u, 3.0f * priced);
    EXPECT_FLOAT_EQ(length(u, v), 3.0f * priced);
    EXPECT_FLOAT_EQ(length(v, u), 3.0f * priced);
    EXPECT_EQ(graph.measured_edges(), 1u);
    EXPECT_EQ(graph.blocked_edges(), 0u);
    graph.block_edge(u, v);
    graph.block_edge(v, u);  // the same edge
    EXPECT_EQ(graph.blocked_edges(), 1u);
    EXPECT_EQ(graph.measured_edges(), 0u);
    std::erase(from_u, v);
    std::erase(from_v, u);
    EXPECT_EQ(neighbours(u), from_u) << "seed " << seed;
    EXPECT_EQ(neighbours(v), from_v) << "seed " << seed;
    // Without the edge: Dijkstra's cost on the same graph, never below the first, and a
    // route that does not use the edge.
    const auto second = astar(graph, oc->a, oc->b, p);
    const double d = dijkstra(graph, oc->a, oc->b, 1.0);
    if (std::isinf(d)) {
      EXPECT_EQ(second.status, SearchStatus::kNoPath);
    } else {
      ASSERT_EQ(second.status, SearchStatus::kFound);
      EXPECT_NEAR(second.cost, d, 1e-4 * d) << "seed " << seed;
      EXPECT_GE(second.cost, first.cost * (1 - 1e-6));
      for (std::size_t i = 1; i < second.nodes.size(); ++i) {
        const auto x = second.nodes[i - 1], y = second.nodes[i];
        EXPECT_FALSE((x == u && y == v) || (x == v && y == u)) << "seed " << seed;
      }
    }
    ++blocked;
    if (blocked == 12) break;
  }
  EXPECT_GE(blocked, 10);
}

// Brute force over the columns: the nearest surface below cell (x, y, z), or -1.
std::int32_t level_below(const SurfaceIndex& s, std::int32_t x, std::int32_t y, std::int32_t z) {
  for (std::int32_t k = z - 1; k >= 0; --k) {
    if (s.occupied(x, y, k)) return k + 1;
  }
  return s.has_floor() ? 0 : -1;
}

TEST(SoftGraphs, NodesAndPenaltiesAreThePapersOnBothGraphs) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Case c = make_case(seed);
    const SurfaceIndex& s = c.map.surfaces();
    GridGraph grid(s, CellLimits::unlimited());
    for (std::int32_t z = 0; z < s.nz(); ++z) {
      for (std::int32_t y = 0; y < s.ny(); ++y) {
        for (std::int32_t x = 0; x < s.nx(); ++x) {
          const Support sup = grid.support({x, y, z});
          EXPECT_EQ(sup.valid, !s.occupied(x, y, z) && level_below(s, x, y, z) >= 0);
          if (!sup.valid) continue;
          // r: the cell centre's height above the nearest surface below it.
          EXPECT_FLOAT_EQ(grid.penalty_r(grid.id({x, y, z})),
                          float(z) + 0.5f - float(level_below(s, x, y, z)));
        }
      }
    }
    // Every free leaf is a node, its point is its centre and r is the centre's height above
    // the highest surface under the (up to four) columns that meet there.
    OctreeGraph graph(c.map.octree(), s, CellLimits::unlimited(), 1.0, NeighborMode::kComplete,
                      Constraints::kSoft);
    int leaves = 0;
    c.map.octree().for_each_leaf([&](const OctreeLeaf& leaf) {
      const OctreeKey& k = leaf.key;
      if (leaf.occupied) {
        EXPECT_FALSE(graph.add(leaf));
        return;
      }
      const auto id = graph.add(leaf);
      ASSERT_TRUE(id) << "a free leaf on a floor is a node";
      const float h = 0.5f * float(k.size());
      EXPECT_EQ(graph.point(*id), Eigen::Vector3f(float(k.x) + h, float(k.y) + h, float(k.z) + h));
      std::int32_t level = -1;
      const std::int32_t lo = k.size() > 1 ? -1 : 0;
      for (std::int32_t dy = lo; dy <= 0; ++dy) {
        for (std::int32_t dx = lo; dx <= 0; ++dx) {
          const std::int32_t x = k.x + k.size() / 2 + dx, y = k.y + k.size() / 2 + dy;
          if (x < s.nx() && y < s.ny()) level = std::max(level, level_below(s, x, y, k.z));
        }
      }
      EXPECT_FLOAT_EQ(graph.penalty_r(*id), float(k.z) + h - float(level));
      ++leaves;
    });
    EXPECT_GT(leaves, 10);
  }
}

// Soft octree neighbours are every free leaf that meets the leaf's one-cell shell.
TEST(SoftGraphs, OctreeNeighboursAreEveryFreeLeafTouching) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Case c = make_case(seed);
    const Octree& tree = c.map.octree();
    OctreeGraph graph(tree, c.map.surfaces(), CellLimits::unlimited(), 1.0, NeighborMode::kComplete,
                      Constraints::kSoft);
    std::vector<OctreeLeaf> free_leaves;
    tree.for_each_leaf([&](const OctreeLeaf& l) {
      if (!l.occupied) free_leaves.push_back(l);
    });
    const auto touches = [](const OctreeKey& a, const OctreeKey& b) {
      const auto overlap = [](std::int32_t a0, std::int32_t as, std::int32_t b0, std::int32_t bs) {
        return a0 - 1 < b0 + bs && b0 < a0 + as + 1;
      };
      return overlap(a.x, a.size(), b.x, b.size()) && overlap(a.y, a.size(), b.y, b.size()) &&
             overlap(a.z, a.size(), b.z, b.size());
    };
    for (std::size_t i = 0; i < free_leaves.size(); i += 7) {
      const auto u = graph.add(free_leaves[i]);
      ASSERT_TRUE(u);
      std::set<std::pair<std::int32_t, std::int32_t>> got, want;
      graph.for_each_neighbor(*u, [&](OctreeGraph::NodeId v, float) {
        got.insert(
            {graph.key(v).x * 4096 + graph.key(v).y, graph.key(v).z * 64 + graph.key(v).level});
      });
      for (const OctreeLeaf& l : free_leaves) {
        if (l.slot != free_leaves[i].slot && touches(free_leaves[i].key, l.key)) {
          want.insert({l.key.x * 4096 + l.key.y, l.key.z * 64 + l.key.level});
        }
      }
      EXPECT_EQ(got, want) << "seed " << seed << " leaf " << i;
    }
  }
}

TEST(AStar, ExpansionLimitStopsTheSearch) {
  const Case c = make_case(3);
  CellIndex a, b;
  ASSERT_TRUE(pick_endpoints(c, 3, a, b));
  GridGraph graph(c.map.surfaces(), CellLimits::from(c.limits, 1.0));
  graph.support(a);
  SearchParams p;
  p.max_expansions = 2;
  const auto r = astar(graph, graph.id(a), graph.id(b), p);
  EXPECT_EQ(r.status, SearchStatus::kExpansionLimit);
  EXPECT_LE(r.expanded, 2u);
}

TEST(AStar, AMemoryBudgetStopsTheSearchBeforeItsStateGrowsPastIt) {
  int stopped = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Case c = make_case(seed);
    const auto free_run = octree_case(c, seed), capped = octree_case(c, seed),
               idle = octree_case(c, seed);
    if (!free_run || !capped || !idle) continue;
    const auto full = astar(free_run->graph, free_run->a, free_run->b, accumulated_penalty());
    SearchParams none = accumulated_penalty();
    none.max_expansions = 0;  // what the search holds before it grows
    const auto start = astar(idle->graph, idle->a, idle->b, none);
    if (full.status != SearchStatus::kFound || full.expanded < 10 ||
        full.search_bytes <= start.search_bytes) {
      continue;
    }
    // Half way between: it must stop, saying why, within the budget.
    SearchParams p = accumulated_penalty();
    p.max_bytes = (start.search_bytes + full.search_bytes) / 2;
    const auto r = astar(capped->graph, capped->a, capped->b, p);
    EXPECT_EQ(r.status, SearchStatus::kMemoryLimit) << "seed " << seed;
    EXPECT_LE(r.search_bytes, p.max_bytes) << "seed " << seed;
    EXPECT_LT(r.expanded, full.expanded) << "seed " << seed;
    ++stopped;
  }
  EXPECT_GT(stopped, 0);
}

TEST(AStar, ExpansionLimitCountsExpandedNodes) {
  // A straight 1 x 4 corridor: the goal is reached after expanding the 3 cells before it.
  const auto world = testing::box_world({4, 1, 3}, {});
  const auto map = PlanningMap::build(world);
  vehicles::PlannerLimits l;
  l.clearance_m = 1.0;
  for (std::uint64_t limit : {3u, 2u}) {
    GridGraph graph(map.surfaces(), CellLimits::from(l, 1.0));
    graph.support({0, 0, 0});
    SearchParams p;
    p.max_expansions = limit;
    const auto r = astar(graph, graph.id({0, 0, 0}), graph.id({3, 0, 0}), p);
    EXPECT_EQ(r.status, limit == 3 ? SearchStatus::kFound : SearchStatus::kExpansionLimit);
    EXPECT_LE(r.expanded, limit);
  }
}

TEST(Heuristics, OctileIsExactOnTheGridAndManhattanOverestimates) {
  const Eigen::Vector3f a(0, 0, 0), b(3, 2, 1);
  EXPECT_NEAR(heuristic_distance(Heuristic::kOctile, a, b), 1 + std::sqrt(2.0f) + std::sqrt(3.0f),
              1e-5);
  EXPECT_NEAR(heuristic_distance(Heuristic::kEuclidean, a, b), std::sqrt(14.0f), 1e-5);
  EXPECT_FLOAT_EQ(heuristic_distance(Heuristic::kManhattan, a, b), 6.0f);
  EXPECT_GT(heuristic_distance(Heuristic::kManhattan, a, b),
            heuristic_distance(Heuristic::kOctile, a, b));
}

}  // namespace
}  // namespace groundstar::planner
