// The self-checks hold on every built-in scene with both planners, and catch broken answers.

#include "groundstar/planner/check.hpp"

#include <gtest/gtest.h>

#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

std::string joined(const CheckReport& r) {
  std::string s;
  for (const auto& v : r.violations) s += v + "\n";
  return s;
}

std::vector<worlds::World> scenes() {
  std::vector<worlds::World> w;
  for (const auto& name : worlds::builtin_scene_names()) {
    // The kilometre worlds: the same generators, smaller, below.
    if (name == "terrain-1km" || name == "town-1km") continue;
    w.push_back(worlds::builtin_scene(name));
  }
  worlds::TownSceneSpec town;
  town.size_m = 200.0;
  town.resolution_m = 0.25;  // a kerb is a cell: ugv-small drives the dropped kerbs
  town.height_m = 12.0;
  w.push_back(worlds::make_town_scene(town));
  worlds::TerrainSceneSpec t;
  t.size_m = 160.0;
  t.resolution_m = 0.5;
  t.height_m = 70.0;
  t.vertices_per_side = 48;
  w.push_back(worlds::make_terrain_scene(t));
  return w;
}

TEST(Check, EveryBuiltinSceneAndBothPlannersPass) {
  for (const worlds::World& w : scenes()) {
    const auto map = PlanningMap::build(w);
    const CheckReport tree = check_octree(map.octree(), map.surfaces().columns());
    EXPECT_TRUE(tree.ok()) << w.name << "\n" << joined(tree);
    EXPECT_GT(tree.checked, 1u);
    const auto vehicle = vehicles::resolve_vehicle(w.vehicle);
    for (auto kind : {PlannerKind::kGrid, PlannerKind::kOctree}) {
      for (auto constraints : {Constraints::kHard, Constraints::kSoft, Constraints::kSoftHard}) {
        // The default step (0.1 m) is above ugv-small's limit: a calibration case with no
        // path but with soft constraints (which climb it). Soft+hard nodes float at any
        // height, so the grid proves that by searching the whole air (17 s): left out.
        const bool step = w.name.rfind("step", 0) == 0;
        if (step && constraints == Constraints::kSoftHard) continue;
        // Nor the grid's soft+hard search of a big map's air (the yard: 0.9 M cells, 3 s;
        // over a minute under the sanitizers): it runs on the paper scenes.
        if (kind == PlannerKind::kGrid && constraints == Constraints::kSoftHard &&
            w.grid.cell_count() > (std::uint64_t{1} << 21)) {
          continue;
        }
        // Nor its soft search of the town's air (30 M cells: past the minute's timeout under
        // the sanitizers); the octree plans it soft.
        if (kind == PlannerKind::kGrid && constraints == Constraints::kSoft &&
            w.name.rfind("town", 0) == 0) {
          continue;
        }
        PlannerParams p;
        p.planner = kind;
        p.constraints = constraints;
        const auto r = plan(map, *w.start_m, *w.goal_m, vehicle.limits, p);
        const std::string what =
            w.name + " " + std::string(to_string(kind)) + " " + std::string(to_string(constraints));
        if (step && constraints == Constraints::kHard) {
          EXPECT_EQ(r.status, PlanStatus::kNoPath) << what;
          continue;
        }
        ASSERT_EQ(r.status, PlanStatus::kOk) << what;
        const CheckReport c = check_plan(map, r, vehicle.limits);
        EXPECT_TRUE(c.ok()) << what << "\n" << joined(c);
        EXPECT_GE(c.checked, r.path.points.size());
      }
    }
  }
}

TEST(Check, CatchesAPathThroughAWallAndAPointInTheAir) {
  const worlds::World w = testing::box_world({20, 20, 10}, {{8, 0, 10, 14, 5}});
  const auto map = PlanningMap::build(w);
  auto limits = vehicles::builtin_vehicle("paper-robot").limits;
  limits.max_step_m = 1.0;
  const auto r = plan(map, {2.5, 2.5, 0}, {16.5, 2.5, 0}, limits, PlannerParams{});
  ASSERT_EQ(r.status, PlanStatus::kOk);
  ASSERT_TRUE(check_plan(map, r, limits).ok());
  // Straight through the wall instead of around it.
  PlanResult cut = r;
  cut.path.points = {r.path.points.front(), r.path.points.back()};
  const CheckReport c1 = check_plan(map, cut, limits);
  EXPECT_FALSE(c1.ok());
  EXPECT_NE(joined(c1).find("not drivable"), std::string::npos) << joined(c1);
  // A point floating a metre up.
  PlanResult air = r;
  air.path.points[1].z() += 2.0;
  const CheckReport c2 = check_plan(map, air, limits);
  EXPECT_NE(joined(c2).find("not on a surface"), std::string::npos) << joined(c2);
}

TEST(Check, HoldsASoftPlanToTheGroundAndItsLabels) {
  // A 3 m wall across the map; the vehicle steps 1 m, so the soft route climbs beyond it.
  const worlds::World w = testing::box_world({24, 6, 8}, {{10, 0, 12, 6, 3}});
  const auto map = PlanningMap::build(w);
  auto limits = vehicles::builtin_vehicle("paper-robot").limits;
  limits.max_step_m = 1.0;
  PlannerParams p;
  p.constraints = Constraints::kSoft;
  p.search.alpha = 0.0;
  const auto r = plan(map, {2.5, 2.5, 0}, {21.5, 2.5, 0}, limits, p);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  ASSERT_EQ(r.path.climbs_over_limit(), 1u);
  ASSERT_EQ(r.path.drops.size(), 1u);
  EXPECT_TRUE(check_plan(map, r, limits).ok()) << joined(check_plan(map, r, limits));
  // The same path claimed by hard limits breaks them.
  PlanResult hard = r;
  hard.constraints = Constraints::kHard;
  EXPECT_NE(joined(check_plan(map, hard, limits)).find("exceeds the step limit"),
            std::string::npos);
  // A climb above the limit that does not say so, and a drop listed as a descent.
  PlanResult hidden = r;
  hidden.path.climbs[0].exceeds_limit = false;
  EXPECT_NE(joined(check_plan(map, hidden, limits)).find("limit flag"), std::string::npos);
  PlanResult descent = r;
  for (PathSegment& seg : descent.path.segments) {
    if (seg.kind == SegmentKind::kDrop) seg.kind = SegmentKind::kDescent;
  }
  EXPECT_NE(joined(check_plan(map, descent, limits)).find("not a descent within the step"),
            std::string::npos);
  // A point in the air is still off the ground.
  PlanResult air = r;
  air.path.points[1].z() += 2.0;
  EXPECT_NE(joined(check_plan(map, air, limits)).find("not on a surface"), std::string::npos);
}

TEST(Check, CatchesAnOctreeThatDoesNotMatchTheMap) {
  const worlds::World a = testing::box_world({16, 16, 8}, {{2, 2, 6, 6, 3}});
  const worlds::World b = testing::box_world({16, 16, 8}, {{2, 2, 6, 6, 4}});
  const auto ma = PlanningMap::build(a), mb = PlanningMap::build(b);
  EXPECT_TRUE(check_octree(ma.octree(), ma.surfaces().columns()).ok());
  const CheckReport c = check_octree(ma.octree(), mb.surfaces().columns());
  EXPECT_FALSE(c.ok());
  EXPECT_NE(joined(c).find("not uniform"), std::string::npos) << joined(c);
}

}  // namespace
}  // namespace groundstar::planner
