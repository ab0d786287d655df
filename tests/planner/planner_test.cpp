#include "groundstar/planner/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "groundstar/worlds/builtin_scenes.hpp"
#include "support/test_util.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

using ::groundstar::testing::FailsWith;

vehicles::PlannerLimits limits(double step_m, double clearance_m = 1.0) {
  vehicles::PlannerLimits l;
  l.max_step_m = step_m;
  l.clearance_m = clearance_m;
  l.max_slope_deg = 30.0;
  return l;
}

PlannerParams params(PlannerKind kind, double alpha = 1.0,
                     PenaltyMode penalty = PenaltyMode::kPriority) {
  PlannerParams p;
  p.planner = kind;
  p.search.alpha = alpha;
  p.search.penalty = penalty;
  return p;
}

class BothPlanners : public ::testing::TestWithParam<PlannerKind> {};
INSTANTIATE_TEST_SUITE_P(Planner, BothPlanners,
                         ::testing::Values(PlannerKind::kGrid, PlannerKind::kOctree),
                         [](const auto& param_info) {
                           return std::string(to_string(param_info.param));
                         });

// Every horizontal piece of the draped path lies on a surface of the columns it crosses.
void expect_on_surface(const PlanningMap& map, const DrapedPath& path) {
  const double res = map.grid().resolution_m;
  for (const PathSegment& s : path.segments) {
    if (s.kind == SegmentKind::kClimb || s.kind == SegmentKind::kDescent) continue;
    for (double t : {0.25, 0.5, 0.75}) {
      const Vec3 p = s.from + t * (s.to - s.from);
      // A point on a cell boundary may rest on either side's column.
      bool on = false;
      for (double ex : {-1e-9, 1e-9}) {
        for (double ey : {-1e-9, 1e-9}) {
          const CellIndex c = map.grid().cell_of(p + Vec3(ex, ey, 0));
          if (!map.grid().contains({c.x, c.y, 0})) continue;
          map.surfaces().for_each_surface(c.x, c.y, [&](const Surface& surf) {
            on |= std::abs(surf.z * res - (p.z() - map.grid().origin_m.z())) < 1e-6;
          });
        }
      }
      EXPECT_TRUE(on) << "point (" << p.transpose() << ") is not on a surface";
    }
  }
}

TEST_P(BothPlanners, FlatFloorGivesTheStraightLine) {
  const auto world = testing::box_world({32, 16, 8}, {});
  const auto map = PlanningMap::build(world);
  const auto r = plan(map, {0.5, 0.5, 0}, {31.5, 15.5, 0}, limits(1.0), params(GetParam()));
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_NEAR(r.path.length_m, std::hypot(31.0, 15.0), 1e-6);
  EXPECT_TRUE(r.path.climbs.empty());
  for (const Vec3& p : r.path.points) EXPECT_DOUBLE_EQ(p.z(), 0.0);
}

TEST_P(BothPlanners, ClimbsAStepUpToTheLimitAndNeverHigher) {
  // A wall across the whole map: the only way on is over it.
  for (int h = 1; h <= 4; ++h) {
    const auto world = testing::box_world({24, 12, 10}, {{10, 0, 13, 12, h}});
    const auto map = PlanningMap::build(world);
    const auto r = plan(map, {2.5, 6.5, 0}, {21.5, 6.5, 0}, limits(3.0), params(GetParam()));
    if (h <= 3) {
      ASSERT_EQ(r.status, PlanStatus::kOk) << "height " << h;
      ASSERT_EQ(r.path.climbs.size(), 1u);
      EXPECT_DOUBLE_EQ(r.path.climbs[0].height_m, double(h));
      EXPECT_EQ(r.path.limit_violations, 0);
      expect_on_surface(map, r.path);
    } else {
      EXPECT_EQ(r.status, PlanStatus::kNoPath) << "a 4 m wall must not be climbed with a 3 m limit";
    }
  }
}

TEST_P(BothPlanners, NoStepAboveTheLimitOnRandomWorlds) {
  int planned = 0;
  std::size_t repaired = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    const auto world = testing::random_world(seed, {28, 28, 12}, 14, 6);
    const auto map = PlanningMap::build(world);
    const double step = double(1 + seed % 3);
    PlanResult r;
    try {
      r = plan(map, {0.5, 0.5, 0}, {27.5, 27.5, 0}, limits(step), params(GetParam()));
    } catch (const InputError&) {
      continue;  // a box covers an endpoint and no cell is near enough
    }
    if (r.status != PlanStatus::kOk) continue;
    ++planned;
    repaired += r.stats.repaired_edges;
    EXPECT_LE(r.path.max_step_m, step + 1e-9) << "seed " << seed;
    EXPECT_EQ(r.path.limit_violations, 0) << "seed " << seed;
    for (const Climb& c : r.path.climbs) EXPECT_LE(c.height_m, step + 1e-9);
    expect_on_surface(map, r.path);
  }
  EXPECT_GT(planned, 10);
  // These worlds include octree edges only the fine-grid repair makes drivable.
  if (GetParam() == PlannerKind::kOctree) {
    EXPECT_GT(repaired, 0u);
  }
}

TEST(Planner, OctreeAndGridAgreeOnRandomWorlds) {
  // Both planners on the same random worlds, a point and a wide vehicle, two routes each:
  // they agree on whether a route exists, the octree's is sound, and not much longer.
  int compared = 0;
  double worst = 1.0;
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    const auto world = testing::random_world(seed, {32, 32, 8}, 10, 6);
    const auto map = PlanningMap::build(world);
    for (const double radius_m : {0.0, 1.6}) {
      auto l = limits(1.0);
      l.footprint_radius_m = radius_m;
      for (const auto& [a, b] : {std::pair{Vec3(1.5, 1.5, 0), Vec3(30.5, 30.5, 0)},
                                 std::pair{Vec3(1.5, 30.5, 0), Vec3(30.5, 1.5, 0)}}) {
        PlanResult grid, oct;
        try {
          grid = plan(map, a, b, l, params(PlannerKind::kGrid));
        } catch (const InputError&) {
          continue;  // a box covers an endpoint
        }
        oct = plan(map, a, b, l, params(PlannerKind::kOctree));
        const std::string where = "seed " + std::to_string(seed) + " radius " +
                                  std::to_string(radius_m) + " from " + std::to_string(a.y());
        ASSERT_EQ(oct.status, grid.status) << where;
        if (oct.status != PlanStatus::kOk) continue;
        EXPECT_EQ(oct.path.limit_violations, 0) << where;
        worst = std::max(worst, oct.path.length_m / grid.path.length_m);
        EXPECT_LT(oct.path.length_m, 1.2 * grid.path.length_m) << where;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 500);
  RecordProperty("worst_length_ratio", std::to_string(worst));
}

TEST(Planner, AVehicleStandsNowhereItsFootprintHangsOverADropDeeperThanAStep) {
  // A slab 10 cells wide along y = 0..10 on the floor, a 1-cell step limit, a footprint of
  // radius 1.6 cells: on a 3-cell slab the three columns nearest its edge (y = 7, 8, 9) are no
  // place to stand, the floor's two beside it neither (the slab's face is a wall from there);
  // on a 1-cell slab (a climbable kerb) all of them are.
  for (const int height : {3, 1}) {
    const auto map = PlanningMap::build(testing::box_world({40, 20, 8}, {{0, 0, 40, 10, height}}));
    auto l = limits(1.0, 4.0);
    l.footprint_radius_m = 1.6;
    const PreparedVehicle vehicle(map, l, {.threads = 1});
    ASSERT_NE(vehicle.footprint(), nullptr);
    const CellLimits cl = CellLimits::from(l, 1.0, vehicle.footprint());
    const auto stands = [&](std::int32_t y) {
      const auto s = map.surfaces().below(20, y, 7);
      return s && cl.supports(20, y, *s, 0);
    };
    for (std::int32_t y = 0; y < 20; ++y) {
      const bool near_edge = y >= 7 && y <= 11;
      EXPECT_EQ(stands(y), height == 1 || !near_edge) << "slab " << height << ", y " << y;
    }
  }
  // A route along the slab's edge keeps off it: start and goal 2.5 cells from the edge snap
  // in, and no point of the path lies within 3 cells of it.
  const auto map = PlanningMap::build(testing::box_world({40, 20, 8}, {{0, 0, 40, 10, 3}}));
  auto l = limits(1.0, 4.0);
  l.footprint_radius_m = 1.6;
  for (const PlannerKind kind : {PlannerKind::kGrid, PlannerKind::kOctree}) {
    const auto r = plan(map, {2.5, 7.5, 3}, {37.5, 7.5, 3}, l, params(kind));
    ASSERT_EQ(r.status, PlanStatus::kOk) << to_string(kind);
    for (const Vec3& p : r.path.points) EXPECT_LT(p.y(), 7.0) << to_string(kind);
  }
}

TEST(Planner, AccumulatedPenaltyTradesClimbsForDetours) {
  // A climbable 2 m wall with a gap at its end; over it is shorter, around it stays low.
  // (r is measured from node centres, so even ground nodes pay alpha * res / 2 per metre.)
  const auto world = testing::box_world({30, 30, 8}, {{14, 0, 16, 28, 2}});
  const auto map = PlanningMap::build(world);
  const Vec3 a(5.5, 22.5, 0), b(25.5, 22.5, 0);
  const auto over =
      plan(map, a, b, limits(2.0), params(PlannerKind::kGrid, 0.0, PenaltyMode::kAccumulated));
  const auto around =
      plan(map, a, b, limits(2.0), params(PlannerKind::kGrid, 20.0, PenaltyMode::kAccumulated));
  ASSERT_EQ(over.status, PlanStatus::kOk);
  ASSERT_EQ(around.status, PlanStatus::kOk);
  EXPECT_EQ(over.path.climbs.size(), 1u);
  EXPECT_TRUE(around.path.climbs.empty());
  EXPECT_GT(around.raw_length_m, over.raw_length_m);
  // With alpha = 0 the cost is the raw length: the shortest path on the graph.
  EXPECT_NEAR(over.cost, over.raw_length_m, 1e-3);
}

TEST(Planner, LargeAlphaKeepsRawNodesOnTheSurface) {
  // With alpha large, a node floats only where a climb needs it.
  const auto world = testing::box_world({30, 12, 8}, {{12, 0, 14, 12, 2}});
  const auto map = PlanningMap::build(world);
  const auto r = plan(map, {2.5, 6.5, 0}, {27.5, 6.5, 0}, limits(2.0),
                      params(PlannerKind::kGrid, 50.0, PenaltyMode::kAccumulated));
  ASSERT_EQ(r.status, PlanStatus::kOk);
  int floating = 0;
  for (const Vec3& p : r.raw_path) floating += p.z() > 0.5 + 1e-9 && (p.x() < 11 || p.x() > 15);
  EXPECT_EQ(floating, 0);
}

TEST(Planner, PaperScenarioTwoClimbsAndOneDoesNot) {
  for (auto kind : {PlannerKind::kGrid, PlannerKind::kOctree}) {
    for (const char* name : {"paper-s1", "paper-s2"}) {
      const auto world = worlds::builtin_scene(name);
      const auto map = PlanningMap::build(world);
      const auto vehicle = vehicles::builtin_vehicle("paper-robot");
      const auto r = plan(map, *world.start_m, *world.goal_m, vehicle.limits, params(kind));
      ASSERT_EQ(r.status, PlanStatus::kOk) << name;
      if (std::string_view(name) == "paper-s1") {
        EXPECT_TRUE(r.path.climbs.empty()) << to_string(kind);
      } else {
        EXPECT_FALSE(r.path.climbs.empty()) << to_string(kind);
      }
      EXPECT_LE(r.path.max_step_m, vehicle.limits.max_step_m + 1e-9);
      EXPECT_EQ(r.path.limit_violations, 0);
      expect_on_surface(map, r.path);
    }
  }
}

TEST_P(BothPlanners, UnreachableGoalIsNoPathAfterSearchingOnlyTheReachableFloor) {
  // The goal sits in a pen of walls too tall to climb: the search ends when the floor outside
  // is exhausted, so it expands at most one node per floor column (a work bound, not a time).
  const auto world = testing::box_world(
      {40, 40, 12},
      {{20, 20, 30, 21, 10}, {20, 29, 30, 30, 10}, {20, 20, 21, 30, 10}, {29, 20, 30, 30, 10}});
  const auto map = PlanningMap::build(world);
  const auto r = plan(map, {2.5, 2.5, 0}, {25.5, 25.5, 0}, limits(1.0), params(GetParam()));
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_GT(r.stats.expanded, 0u);
  EXPECT_LE(r.stats.expanded, 40u * 40u - 10u * 10u);
}

TEST_P(BothPlanners, SameInputsSamePath) {
  const auto world = worlds::builtin_scene("paper-s2");
  const auto map = PlanningMap::build(world);
  const auto l = vehicles::builtin_vehicle("paper-robot").limits;
  const auto a = plan(map, *world.start_m, *world.goal_m, l, params(GetParam()));
  const auto b = plan(map, *world.start_m, *world.goal_m, l, params(GetParam()));
  EXPECT_EQ(a.raw_path, b.raw_path);
  EXPECT_EQ(a.path.points, b.path.points);
  EXPECT_EQ(a.stats.expanded, b.stats.expanded);
}

TEST(Planner, BadEndpointsAreClearErrors) {
  const auto world = testing::box_world({20, 20, 10}, {{8, 8, 12, 12, 6}});
  const auto map = PlanningMap::build(world);
  const auto p = params(PlannerKind::kOctree);
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)plan(map, {-1, 2, 0}, {18, 18, 0}, limits(1.0), p);
      },
      {"test-world", "start", "outside the map"}));
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)plan(map, {2, 2, 0}, {18, 25, 0}, limits(1.0), p);
      },
      {"goal", "outside the map"}));
  // Deep inside the box: nothing valid within the 1 m snap tolerance.
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)plan(map, {10, 10, 1}, {18, 18, 0}, limits(1.0), p);
      },
      {"start", "inside an obstacle", "snap_tolerance_m"}));
  // Just inside its face: snapped to the floor beside it, and said so.
  const auto r = plan(map, {8.2, 10.5, 0}, {18, 18, 0}, limits(1.0), p);
  EXPECT_EQ(r.status, PlanStatus::kOk);
  EXPECT_NE(r.start.note.find("snapped"), std::string::npos);
  EXPECT_NEAR(r.start.used_m.x(), 7.5, 1e-9);
}

TEST_P(BothPlanners, BridgeOverARoadIsPlannedOnBothLevels) {
  // A deck at z in [3, 4) over x in [8, 24) on two piers at y in [6, 8); three one-metre
  // stairs at y in [4, 8) lead up to its west end.
  worlds::World world = testing::box_world(
      {32, 8, 10},
      {{8, 6, 9, 8, 3}, {23, 6, 24, 8, 3}, {7, 4, 8, 8, 3}, {6, 4, 7, 8, 2}, {5, 4, 6, 8, 1}});
  worlds::BoxSpec deck;
  deck.center_m = Vec3(16, 4, 3.5);
  deck.size_m = Vec3(16, 8, 1);
  world.add_part(worlds::make_box(deck), "deck");
  const auto map = PlanningMap::build(world);
  const auto l = limits(1.0);
  // Under the deck: the road (z = 0), through the 3 m gap below it.
  const auto under = plan(map, {2.5, 1.5, 0}, {30.5, 1.5, 0}, l, params(GetParam()));
  ASSERT_EQ(under.status, PlanStatus::kOk);
  for (const Vec3& p : under.path.points) EXPECT_DOUBLE_EQ(p.z(), 0.0);
  // On the deck: a start and goal given above it stand on the deck (z = 4).
  const auto over = plan(map, {10.5, 3.5, 4.2}, {21.5, 5.5, 4.2}, l, params(GetParam()));
  ASSERT_EQ(over.status, PlanStatus::kOk);
  for (const Vec3& p : over.path.points) EXPECT_DOUBLE_EQ(p.z(), 4.0);
  // From the road onto the deck: up the stairs, three one-metre climbs.
  const auto up = plan(map, {2.5, 6.5, 0}, {20.5, 6.5, 4.2}, l, params(GetParam()));
  ASSERT_EQ(up.status, PlanStatus::kOk);
  EXPECT_EQ(up.path.climbs.size(), 4u);  // three stairs, then the deck's last metre
  EXPECT_DOUBLE_EQ(up.path.points.back().z(), 4.0);
}

TEST(Planner, OctreeRoutesOverANarrowTrenchFallBackToTheGrid) {
  // A 2-cell trench (floor removed: the map has no floor, a slab is the ground) splits the
  // map; one bridge crosses it far away. Leaves on either side meet across it, but the
  // vehicle cannot cross: each crossing is blocked and searched around, and after as many
  // searches as the planner allows (the trench is long) the grid decides.
  worlds::World w;
  w.name = w.source = "trench";
  w.grid.resolution_m = 1.0;
  w.grid.size_cells = {64, 64, 16};
  const auto slab = [&](double x0, double x1, double y0, double y1) {
    worlds::BoxSpec b;
    b.center_m = Vec3((x0 + x1) / 2, (y0 + y1) / 2, 1.0);
    b.size_m = Vec3(x1 - x0, y1 - y0, 2.0);
    w.add_part(worlds::make_box(b), "slab");
  };
  slab(0, 31, 0, 64);
  slab(33, 64, 0, 64);
  slab(31, 33, 56, 60);  // the bridge
  const auto map = PlanningMap::build(w);
  const auto l = limits(1.0);
  const auto grid = plan(map, {20.5, 10.5, 2}, {44.5, 10.5, 2}, l, params(PlannerKind::kGrid));
  const auto oct = plan(map, {20.5, 10.5, 2}, {44.5, 10.5, 2}, l, params(PlannerKind::kOctree));
  ASSERT_EQ(grid.status, PlanStatus::kOk);
  ASSERT_EQ(oct.status, PlanStatus::kOk);
  EXPECT_EQ(oct.path.limit_violations, 0);
  EXPECT_GT(oct.path.length_m, 90.0);  // around by the bridge, not across the trench
  EXPECT_NEAR(oct.path.length_m, grid.path.length_m, 0.02 * grid.path.length_m);
  EXPECT_GE(oct.stats.blocked_edges, 1u);
  EXPECT_TRUE(oct.fell_back_to_grid);
  // Without the bridge the octree finds nothing once the edges over the trench are blocked,
  // and a blocked edge might have been drivable by a wider detour, so the grid confirms.
  worlds::World cut = w;
  cut.parts.pop_back();
  cut.mesh.triangles.resize(cut.parts.back().first_triangle + cut.parts.back().triangle_count);
  const auto cut_map = PlanningMap::build(cut);
  const auto none =
      plan(cut_map, {20.5, 10.5, 2}, {44.5, 10.5, 2}, l, params(PlannerKind::kOctree));
  EXPECT_EQ(none.status, PlanStatus::kNoPath);
  EXPECT_GE(none.stats.blocked_edges, 1u);
  EXPECT_TRUE(none.fell_back_to_grid);
  // Start and goal in one leaf across the trench from each other: no path.
  EXPECT_EQ(plan(cut_map, {29.5, 40.5, 2}, {34.5, 40.5, 2}, l, params(PlannerKind::kOctree)).status,
            PlanStatus::kNoPath);
}

// Both planners from a to b: both find a route, and the octree's is sound, found without
// the grid planner and within 3 % of the grid's length. Returns the octree's.
PlanResult octree_near_grid(const PlanningMap& map, const vehicles::PlannerLimits& l, const Vec3& a,
                            const Vec3& b) {
  const auto grid = plan(map, a, b, l, params(PlannerKind::kGrid));
  auto oct = plan(map, a, b, l, params(PlannerKind::kOctree));
  EXPECT_EQ(grid.status, PlanStatus::kOk);
  EXPECT_EQ(oct.status, PlanStatus::kOk);
  EXPECT_FALSE(oct.fell_back_to_grid);
  EXPECT_EQ(oct.path.limit_violations, 0);
  EXPECT_NEAR(oct.path.length_m, grid.path.length_m, 0.03 * grid.path.length_m);
  return oct;
}

TEST(Planner, OctreeEdgesThroughAGapNarrowerThanTheVehicleAreSearchedAround) {
  // Random boxes and a vehicle 3.2 cells wide. Leaves meet across gaps it cannot pass, the
  // fine grid finds no detour near them, and the octree searches again without those edges.
  const auto map = PlanningMap::build(testing::random_world(3182, {32, 32, 8}, 10, 6));
  auto l = limits(1.0);
  l.footprint_radius_m = 1.6;
  const Vec3 start(1.5, 30.5, 0), goal(30.5, 1.5, 0);
  const auto oct = octree_near_grid(map, l, start, goal);
  EXPECT_GE(oct.stats.blocked_edges, 1u);
  // The same searches give the same route.
  const auto again = plan(map, start, goal, l, params(PlannerKind::kOctree));
  EXPECT_EQ(again.path.points, oct.path.points);
  EXPECT_EQ(again.stats.blocked_edges, oct.stats.blocked_edges);
}

TEST(Planner, OctreeRoutesWhoseMovesNeedLongDetoursAreSearchedAgainWithTheirLengths) {
  // Random boxes, a point vehicle. Priced by their points' distance, the octree's cheapest
  // route has moves between leaves that only long fine-grid detours drive (the route came
  // out 38 % longer than the grid's); searched again with the detours' lengths it takes
  // another way.
  const auto map = PlanningMap::build(testing::random_world(1032, {32, 32, 8}, 10, 6));
  const auto oct = octree_near_grid(map, limits(1.0), {1.5, 30.5, 0}, {30.5, 1.5, 0});
  EXPECT_GE(oct.stats.measured_edges, 1u);
}

TEST(Planner, GridPlannerRefusesMapsItsSearchStateCannotFit) {
  const auto world = testing::box_world({64, 64, 32}, {});
  const auto map = PlanningMap::build(world);
  PlannerParams p = params(PlannerKind::kGrid);
  p.search.max_bytes = 1 << 20;
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)plan(map, {1, 1, 0}, {60, 60, 0}, limits(1.0), p);
      },
      {"test-world", "grid planner needs", "GiB", "64 x 64 x 32"}));
  p.planner = PlannerKind::kOctree;  // the octree needs no dense search state
  EXPECT_EQ(plan(map, {1, 1, 0}, {60, 60, 0}, limits(1.0), p).status, PlanStatus::kOk);
}

TEST(Planner, OctreeSearchStopsAtItsMemoryLimit) {
  const auto map = PlanningMap::build(testing::random_world(1032, {32, 32, 8}, 10, 6));
  PlannerParams p = params(PlannerKind::kOctree);
  const auto full = plan(map, {1.5, 30.5, 0}, {30.5, 1.5, 0}, limits(1.0), p);
  ASSERT_EQ(full.status, PlanStatus::kOk);
  // One byte less than it used: the search stops before growing past it, and says so.
  p.search.max_bytes = full.stats.search_bytes - 1;
  const auto capped = plan(map, {1.5, 30.5, 0}, {30.5, 1.5, 0}, limits(1.0), p);
  EXPECT_EQ(capped.status, PlanStatus::kMemoryLimit);
  EXPECT_EQ(to_string(capped.status), "memory_limit");
  EXPECT_LT(capped.stats.expanded, full.stats.expanded);
}

TEST(Planner, OctreeSearchMemoryGrowsWithTheRouteNotTheMap) {
  // A short route on a wide floor: the search pays for the pages of the slot table it
  // touches, not for a slot per leaf of the map.
  std::vector<std::array<int, 5>> pillars;  // 1-cell posts every 4 cells: many small leaves
  for (int y = 2; y < 512; y += 4) {
    for (int x = 2; x < 512; x += 4) pillars.push_back({x, y, x + 1, y + 1, 2});
  }
  const auto map = PlanningMap::build(testing::box_world({512, 512, 4}, pillars));
  const std::size_t per_leaf = map.octree().slot_count() * sizeof(std::uint32_t);
  ASSERT_GT(per_leaf, std::size_t{1} << 20);
  const auto r =
      plan(map, {250.5, 250.5, 0}, {270.5, 260.5, 0}, limits(1.0), params(PlannerKind::kOctree));
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_LT(r.stats.search_bytes, per_leaf / 4) << per_leaf;  // it was >= per_leaf
}

TEST(Planner, FineResolutionOctreeRoutesAreSound) {
  // 0.2 m cells: the paper robot floats up to 6 cells, more than the repair's first margin.
  // This scene used to need one fine-grid repair; since repair and drape walk the same
  // lattice-snapped node points it needs none, and the route must still be sound. (Repairs
  // themselves are exercised on the random worlds above.)
  worlds::World world = worlds::builtin_scene("paper-s2");
  world.grid.resolution_m = 0.2;
  world.grid.size_cells = {320, 320, 160};
  const auto map = PlanningMap::build(world);
  const auto l = vehicles::builtin_vehicle("paper-robot").limits;
  const auto r = plan(map, *world.start_m, *world.goal_m, l, params(PlannerKind::kOctree));
  EXPECT_EQ(r.status, PlanStatus::kOk);
  EXPECT_FALSE(r.fell_back_to_grid);
  EXPECT_EQ(r.path.limit_violations, 0);
}

TEST(Planner, FarAwayGeometryAndHugeTolerancesAreHandled) {
  // A slab 2000 km wide under a small map is still the ground (cells far off the grid must
  // not overflow); one beyond 1e7 m is refused as a units mistake.
  worlds::World w;
  w.name = w.source = "far";
  w.grid.resolution_m = 1.0;
  w.grid.size_cells = {20, 20, 10};
  worlds::BoxSpec b;
  b.center_m = Vec3(0, 0, 0.5);
  b.size_m = Vec3(2e10, 2e10, 1.0);
  EXPECT_TRUE(FailsWith([&] { w.add_part(worlds::make_box(b), "huge slab"); },
                        {"huge slab", "beyond 1e7 m"}));
  b.size_m = Vec3(2e6, 2e6, 1.0);
  w.add_part(worlds::make_box(b), "slab");
  const auto map = PlanningMap::build(w);
  PlannerParams p = params(PlannerKind::kOctree);
  const auto r = plan(map, {2.5, 2.5, 1}, {17.5, 17.5, 1}, limits(1.0), p);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_DOUBLE_EQ(r.path.points.front().z(), 1.0);
  // A start deep inside the slab with an absurd tolerance: bounded search, clear answer.
  p.snap_tolerance_m = 1e10;
  const auto s = plan(map, {2.5, 2.5, 0.2}, {17.5, 17.5, 1}, limits(1.0), p);
  EXPECT_NE(s.start.note.find("snapped"), std::string::npos);
  EXPECT_NEAR(s.start.snapped_m, 0.8, 1e-9);
}

TEST(Planner, MapsTooLargeToPlanNameTheirSize) {
  worlds::World w = testing::box_world({70000, 1, 2}, {});
  EXPECT_TRUE(
      FailsWith([&] { (void)PlanningMap::build(w); }, {"test-world", "70000 x 1 x 2", "65536"}));
}

TEST(PlannerParams, SaysWhereAHeuristicMayOverestimate) {
  using PK = PlannerKind;
  for (const PK k : {PK::kGrid, PK::kOctree, PK::kHierarchical}) {
    EXPECT_FALSE(inadmissible_because(k, Heuristic::kEuclidean));
    EXPECT_FALSE(inadmissible_because(k, Heuristic::kZero));
    const auto manhattan = inadmissible_because(k, Heuristic::kManhattan);
    ASSERT_TRUE(manhattan);
    EXPECT_NE(manhattan->find("diagonal"), std::string::npos);
  }
  EXPECT_FALSE(inadmissible_because(PK::kGrid, Heuristic::kOctile));
  for (const PK k : {PK::kOctree, PK::kHierarchical}) {
    const auto octile = inadmissible_because(k, Heuristic::kOctile);
    ASSERT_TRUE(octile);
    EXPECT_NE(octile->find("grid only"), std::string::npos);
  }
}

TEST(PlannerParams, ParsesYamlAndRejectsBadFields) {
  const auto p = parse_planner_params("{planner: grid, alpha: 2.5, heuristic: octile}", "s.yaml");
  EXPECT_EQ(p.planner, PlannerKind::kGrid);
  EXPECT_DOUBLE_EQ(p.search.alpha, 2.5);
  EXPECT_EQ(p.search.heuristic, Heuristic::kOctile);
  EXPECT_TRUE(FailsWith([] { (void)parse_planner_params("{alpha: -1}", "s.yaml"); },
                        {"s.yaml", "planner.alpha", "-1"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_planner_params("{heuristic: astar}", "s.yaml"); },
                        {"s.yaml", "planner.heuristic", "astar"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_planner_params("{alpah: 1}", "s.yaml"); },
                        {"s.yaml", "planner.alpah", "unknown"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_planner_params("{max_expansions: 0.5}", "s.yaml"); },
                        {"s.yaml", "planner.max_expansions", "whole number"}));
  EXPECT_DOUBLE_EQ(
      parse_planner_params("{heuristic_weight: 1.25}", "s.yaml").search.heuristic_weight, 1.25);
  EXPECT_TRUE(FailsWith([] { (void)parse_planner_params("{heuristic_weight: 0.9}", "s.yaml"); },
                        {"s.yaml", "planner.heuristic_weight", "0.9", "[1, 100]"}));
}

}  // namespace
}  // namespace groundstar::planner
