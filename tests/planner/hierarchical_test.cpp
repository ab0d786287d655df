// Coarse-to-fine planning: a route that exists is found and is as short as one level's, the
// windows stitch into one drivable path, and a failure says which level failed.

#include "groundstar/planner/hierarchical.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/body.hpp"
#include "groundstar/planner/heading.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

using testing::box_world;

vehicles::PlannerLimits small_limits() {
  vehicles::PlannerLimits l;
  l.max_step_m = 0.15;  // one 0.1 m cell, under one 0.2 m coarse cell
  l.max_slope_deg = 30.0;
  l.clearance_m = 0.3;
  l.footprint_radius_m = 0.0;
  return l;
}

// Boxes on a floor, in cells of 0.1 m: tall ones to go around, low ones to climb.
worlds::World obstacle_course(std::uint64_t seed) {
  testing::Rng rng(seed);
  std::vector<std::array<int, 5>> boxes;
  for (int i = 0; i < 14; ++i) {
    const int w = rng.uniform(2, 20), d = rng.uniform(2, 20);
    const int x0 = rng.uniform(8, 120 - w), y0 = rng.uniform(8, 120 - d);
    boxes.push_back({x0, y0, x0 + w, y0 + d, rng.uniform(0, 2) == 0 ? 1 : 12});
  }
  worlds::World w = box_world({128, 128, 24}, boxes, 0.1);
  w.start_m = Vec3(0.25, 0.25, 0.0);
  w.goal_m = Vec3(12.55, 12.45, 0.0);
  return w;
}

PlannerParams small_windows() {
  PlannerParams p;
  p.corridor_m = 1.6;
  p.window_m = 4.0;  // several windows on a 17 m route
  return p;
}

PlanResult single_level(const worlds::World& w, PlannerKind kind) {
  PlannerParams p;
  p.planner = kind;
  return plan(PlanningMap::build(w), *w.start_m, *w.goal_m, small_limits(), p);
}

TEST(Hierarchical, FindsTheRoutesOneLevelFindsAlmostAsShort) {
  // Held out from tuning: any seed; these are the first ten.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const worlds::World w = obstacle_course(seed);
    const PlanResult grid = single_level(w, PlannerKind::kGrid);
    const PlanResult h =
        plan_hierarchical(w, *w.start_m, *w.goal_m, small_limits(), small_windows());
    ASSERT_EQ(h.status, grid.status) << "seed " << seed << ": " << h.reason;
    if (grid.status != PlanStatus::kOk) continue;
    // The grid planner's route is the fine lattice's shortest; the draped paths of both are
    // shortened by line of sight, so the ratio of draped lengths can go either way a little.
    EXPECT_LT(h.path.length_m, 1.03 * grid.path.length_m) << "seed " << seed;
    EXPECT_EQ(h.path.limit_violations, 0) << "seed " << seed;
  }
}

TEST(Hierarchical, WindowsStitchIntoOneCheckedPath) {
  const worlds::World w = obstacle_course(3);
  CheckReport check;
  const PlanResult h =
      plan_hierarchical(w, *w.start_m, *w.goal_m, small_limits(), small_windows(), {}, &check);
  ASSERT_EQ(h.status, PlanStatus::kOk) << h.reason;
  EXPECT_TRUE(check.ok()) << check.violations.front();
  EXPECT_GT(check.checked, 100u);
  ASSERT_EQ(h.stats.levels.size(), 2u);
  EXPECT_EQ(h.stats.levels[0].level, "coarse");
  EXPECT_DOUBLE_EQ(h.stats.levels[0].resolution_m, 0.2);
  EXPECT_EQ(h.stats.levels[1].level, "fine");
  EXPECT_GE(h.stats.levels[1].windows, 4u);
  // The corridor is what was voxelised at the fine level: far less than the map.
  EXPECT_LT(h.stats.levels[1].corridor_area_m2, 0.8 * 12.8 * 12.8);
  EXPECT_EQ(h.planner, PlannerKind::kHierarchical);
  // One path from the start to the goal, every point once, lengths adding up.
  ASSERT_GE(h.path.points.size(), 2u);
  EXPECT_LT((h.path.points.front() - h.start.used_m).head<2>().norm(), 1e-6);
  EXPECT_LT((h.path.points.back() - h.goal.used_m).head<2>().norm(), 1e-6);
  double length = 0.0;
  for (std::size_t i = 1; i < h.path.points.size(); ++i) {
    EXPECT_GT((h.path.points[i] - h.path.points[i - 1]).norm(), 0.0) << i;
    length += (h.path.points[i] - h.path.points[i - 1]).norm();
  }
  EXPECT_NEAR(length, h.path.length_m, 1e-6);
  EXPECT_EQ(h.raw_path.size(), h.raw_levels.size());
  // The whole path re-checked on one fine map of the world.
  const PlanningMap map = PlanningMap::build(w);
  const CheckReport whole = check_plan(map, h, small_limits());
  EXPECT_TRUE(whole.ok()) << whole.violations.front();
}

TEST(Hierarchical, EveryWindowsPieceIsRefinedForTheTurningBody) {
  // A body 1.0 x 0.7 m (ten and seven cells) on the obstacle courses: the windows' routes are
  // refined for it in their own maps, joins included; the whole path, checked on one map of
  // the world, is clear for the outline at every pose and turn. Without the stage some are
  // not (so the stage is what clears them).
  vehicles::PlannerLimits l = small_limits();
  l.footprint_radius_m = 0.3;
  l.body_length_m = 1.0;
  l.body_width_m = 0.7;
  int planned = 0, refined = 0, hit_without = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const worlds::World w = obstacle_course(seed);
    const PlanningMap map = PlanningMap::build(w);
    const PreparedVehicle vehicle(map, l);
    const FootprintMask& walls = *vehicle.walls();
    const BodyChecker checker(walls, map.grid(), CellLimits::from(l, map.grid().resolution_m),
                              BodyShape::of(l));
    const PlanResult h = plan_hierarchical(w, *w.start_m, *w.goal_m, l, small_windows());
    if (h.status != PlanStatus::kOk) {
      // Refused only where the outline fits nowhere, and then saying where.
      EXPECT_NE(h.reason.find("too_narrow_at"), std::string::npos) << seed << ": " << h.reason;
      continue;
    }
    ++planned;
    ASSERT_TRUE(h.heading.has_value()) << seed;
    EXPECT_TRUE(h.heading->ran);
    EXPECT_EQ(h.heading->unchecked_joins, 0u) << seed;  // every join's turn checked
    refined += h.heading->replanned > 0;
    const BodyReport b = check_body(h.path, checker);
    // Into the outline never; into its margin only where a piece fit only without it.
    EXPECT_EQ(b.deep_hits, 0u) << "seed " << seed;
    if (h.heading->margin_m > 0.0) {
      EXPECT_EQ(b.straight_hits + b.turn_hits, 0u) << "seed " << seed;
    }
    ASSERT_EQ(h.path.headings_rad.size(), h.path.points.size());
    const std::vector<Pivot> pivots = find_pivots(h.path, PlannerParams{}.heading.pivot_min_rad);
    ASSERT_EQ(h.path.pivots.size(), pivots.size());
    for (std::size_t i = 0; i < pivots.size(); ++i) {
      EXPECT_DOUBLE_EQ(h.path.pivots[i].at_m, pivots[i].at_m) << i;
    }
    EXPECT_EQ(h.path.limit_violations, 0);

    PlannerParams off = small_windows();
    off.heading.enabled = false;
    const PlanResult o = plan_hierarchical(w, *w.start_m, *w.goal_m, l, off);
    EXPECT_FALSE(o.heading.has_value());
    if (o.status == PlanStatus::kOk) {
      const BodyReport ob = check_body(o.path, checker);
      hit_without += ob.straight_hits + ob.turn_hits > 0;
    }
  }
  EXPECT_GE(planned, 4);
  EXPECT_GE(refined, 1);
  EXPECT_GE(hit_without, 1);
}

TEST(Hierarchical, SameInputsSamePathForAnyThreadCount) {
  const worlds::World w = obstacle_course(5);
  std::vector<Vec3> first;
  for (int threads : {1, 2, 3}) {
    PlannerParams p = small_windows();
    p.threads = threads;
    MapOptions mo;
    mo.voxelize.threads = threads;
    const PlanResult h = plan_hierarchical(w, *w.start_m, *w.goal_m, small_limits(), p, mo);
    ASSERT_EQ(h.status, PlanStatus::kOk);
    if (first.empty()) first = h.path.points;
    EXPECT_EQ(h.path.points, first) << threads;
  }
}

TEST(Hierarchical, AGapOnlyTheFineLevelShowsIsStillTaken) {
  // A tall wall across the map at y = 6 m with a 0.5 m door at x = 3.1 m, for a vehicle 0.3 m
  // wide: at 0.2 m cells the door may be two cells or less, and the wall a cell thicker, so
  // the coarse limits keep the vehicle a cell narrower; the route takes the door.
  worlds::World w = box_world({128, 128, 24}, {{0, 60, 31, 62, 12}, {36, 60, 128, 62, 12}}, 0.1);
  vehicles::PlannerLimits l = small_limits();
  l.footprint_radius_m = 0.15;
  const Vec3 start(1.05, 1.05, 0.0), goal(1.05, 11.05, 0.0);
  const PlanResult h = plan_hierarchical(w, start, goal, l, small_windows());
  ASSERT_EQ(h.status, PlanStatus::kOk) << h.reason;
  bool through = false;
  for (const Vec3& p : h.path.points) through = through || (p.y() > 5.9 && p.y() < 6.3);
  EXPECT_TRUE(through);
  // The wall is 12 m long: going round it would be far longer than the door.
  EXPECT_LT(h.path.length_m, 14.0);
}

TEST(Hierarchical, AGoalWalledInIsCoarseNoPath) {
  // A tall ring around the goal: no route at either level, and the coarse one says so first.
  const worlds::World w = box_world({128, 128, 24},
                                    {{80, 80, 110, 84, 12},
                                     {80, 106, 110, 110, 12},
                                     {80, 84, 84, 106, 12},
                                     {106, 84, 110, 106, 12}},
                                    0.1);
  const PlanResult h = plan_hierarchical(w, Vec3(1.05, 1.05, 0.0), Vec3(9.55, 9.55, 0.0),
                                         small_limits(), small_windows());
  EXPECT_EQ(h.status, PlanStatus::kCoarseNoPath);
  EXPECT_EQ(to_string(h.status), "coarse_no_path");
  EXPECT_NE(h.reason.find("coarse map"), std::string::npos) << h.reason;
  EXPECT_TRUE(h.path.points.empty());
  EXPECT_EQ(h.stats.levels.size(), 1u);
}

TEST(Hierarchical, AStepOnlyTheCoarseLevelClimbsFailsAtTheFineLevelSayingWhere) {
  // A wall 0.2 m high across the whole map: one coarse cell, which the coarse limits let a
  // vehicle climb (a 0.15 m step can span two 0.1 m cells at an unlucky offset), two fine
  // cells, which it cannot. There is no route; the fine level says where it failed.
  worlds::World w = box_world({128, 128, 24}, {{0, 60, 128, 64, 2}}, 0.1);
  w.start_m = Vec3(1.05, 1.05, 0.0);
  w.goal_m = Vec3(1.05, 11.05, 0.0);
  const PlanResult h = plan_hierarchical(w, *w.start_m, *w.goal_m, small_limits(), small_windows());
  EXPECT_EQ(h.status, PlanStatus::kNoPath);
  EXPECT_NE(h.reason.find("fine level"), std::string::npos) << h.reason;
  ASSERT_EQ(h.stats.levels.size(), 2u);
  // Each failing stretch: as wide, twice, four times; then closed on the coarse map and
  // routed again, a bounded number of times, until no coarse route is left.
  const auto& replans = h.stats.levels[1].replans;
  const auto closed = std::count_if(replans.begin(), replans.end(), [](const std::string& s) {
    return s.find("coarse route closed") != std::string::npos;
  });
  EXPECT_GE(closed, 1);
  EXPECT_LE(closed, 8);
  // The last closing left no coarse route, or the one it left failed again.
  EXPECT_TRUE(replans.size() == std::size_t(4 * closed) ||
              replans.size() == std::size_t(4 * closed + 3))
      << replans.size() << " " << closed;
  EXPECT_EQ(h.stats.levels[0].windows, std::size_t(2 * (closed + 1)));  // limits, relaxed
  EXPECT_DOUBLE_EQ(h.stats.levels[1].corridor_m, 4 * 1.6);
  // One level agrees there is none.
  EXPECT_EQ(single_level(w, PlannerKind::kGrid).status, PlanStatus::kNoPath);
}

TEST(Hierarchical, EndpointsAreCheckedLikeOneLevelsAre) {
  const worlds::World w = box_world({64, 64, 24}, {{20, 20, 40, 40, 12}}, 0.1);
  const auto fails_with = [&](const Vec3& start, const std::string& what) {
    PlannerParams p;
    p.snap_tolerance_m = 0.2;  // the coarse level snaps farther (two cells); the fine does not
    try {
      (void)plan_hierarchical(w, start, Vec3(6.0, 6.0, 0.0), small_limits(), p);
    } catch (const InputError& e) {
      const bool found = std::string(e.what()).find(what) != std::string::npos;
      if (!found) ADD_FAILURE() << e.what();
      return found;
    }
    return false;
  };
  EXPECT_TRUE(fails_with(Vec3(-1.0, 1.0, 0.0), "start (-1, 1, 0) m is outside the map"));
  EXPECT_TRUE(fails_with(Vec3(3.0, 3.0, 0.5),
                         "start (3, 3, 0.5) m lies inside an obstacle and no valid cell lies "
                         "within 0.2 m"));
}

// A small town at the cell its kerbs need: both UGVs reach the far corner, ugv-large over
// kerbs ugv-small must go round, and the checks hold in every window.
TEST(Hierarchical, TheTownsKerbsPartTheTwoUgvsAtFiveCentimetres) {
  worlds::TownSceneSpec spec;
  spec.size_m = 300.0;
  spec.height_m = 12.0;
  const worlds::World w = worlds::make_town_scene(spec);
  const PlannerParams p = parse_planner_params(w.planner_yaml, w.source);
  std::vector<PlanResult> plans;
  for (const char* name : {"ugv-small", "ugv-large"}) {
    const auto vehicle = vehicles::builtin_vehicle(name);
    CheckReport check;
    plans.push_back(plan_hierarchical(w, *w.start_m, *w.goal_m, vehicle.limits, p, {}, &check));
    const PlanResult& h = plans.back();
    ASSERT_EQ(h.status, PlanStatus::kOk) << name << ": " << h.reason;
    EXPECT_TRUE(check.ok()) << name << ": " << check.violations.front();
    for (const Climb& c : h.path.climbs) {
      EXPECT_LE(c.height_m, vehicle.limits.max_step_m + 1e-9) << name << " at " << c.at_m;
    }
    EXPECT_LT(h.path.length_m, 1.25 * std::sqrt(2.0) * 295.0) << name;
  }
  double highest_small = 0.0, highest_large = 0.0;
  for (const Climb& c : plans[0].path.climbs) highest_small = std::max(highest_small, c.height_m);
  for (const Climb& c : plans[1].path.climbs) highest_large = std::max(highest_large, c.height_m);
  EXPECT_LE(highest_small, 0.05 + 1e-9);  // one cell: the 0.04 m kerbs
  EXPECT_GT(highest_large, 0.084);        // a kerb ugv-small may not climb
  EXPECT_NE(plans[0].path.points, plans[1].path.points);
}

TEST(Hierarchical, TheCoarseCellIsAPowerOfTwoOfTheFineOne) {
  worlds::GridSpec g;
  g.resolution_m = 0.05;
  g.size_cells = {20000, 20000, 4000};  // terrain-1km at 5 cm
  PlannerParams p;
  EXPECT_EQ(coarse_factor(g, p), 8);  // 2500^2 columns, under kAutoCoarseColumns
  g.size_cells = {100, 100, 10};
  EXPECT_EQ(coarse_factor(g, p), 2);
  p.coarse_resolution_m = 0.4;
  EXPECT_EQ(coarse_factor(g, p), 8);
  for (double bad : {0.05, 0.3, 0.15, 6.4}) {
    p.coarse_resolution_m = bad;
    EXPECT_THROW((void)coarse_factor(g, p), InputError) << bad;
  }
  EXPECT_TRUE(single_level_fits(g, std::uint64_t{1} << 30));
  g.size_cells = {20000, 20000, 4000};
  EXPECT_FALSE(single_level_fits(g, std::uint64_t{2} << 30));
}

}  // namespace
}  // namespace groundstar::planner
