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
    if (name == "terrain-1km") continue;  // the same generator, smaller, below
    w.push_back(worlds::builtin_scene(name));
  }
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
    const CheckReport tree = check_octree(map.octree, map.surfaces.columns());
    EXPECT_TRUE(tree.ok()) << w.name << "\n" << joined(tree);
    EXPECT_GT(tree.checked, 1u);
    const auto vehicle = vehicles::resolve_vehicle(w.vehicle);
    for (auto kind : {PlannerKind::kGrid, PlannerKind::kOctree}) {
      PlannerParams p;
      p.planner = kind;
      const auto r = plan(map, *w.start_m, *w.goal_m, vehicle.limits, p);
      // The default step (0.1 m) is above ugv-small's limit: a calibration case, no path.
      if (w.name.rfind("step", 0) == 0) continue;
      ASSERT_EQ(r.status, PlanStatus::kOk) << w.name << " " << to_string(kind);
      const CheckReport c = check_plan(map, r, vehicle.limits);
      EXPECT_TRUE(c.ok()) << w.name << " " << to_string(kind) << "\n" << joined(c);
      EXPECT_GE(c.checked, r.path.points.size());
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

TEST(Check, CatchesAnOctreeThatDoesNotMatchTheMap) {
  const worlds::World a = testing::box_world({16, 16, 8}, {{2, 2, 6, 6, 3}});
  const worlds::World b = testing::box_world({16, 16, 8}, {{2, 2, 6, 6, 4}});
  const auto ma = PlanningMap::build(a), mb = PlanningMap::build(b);
  EXPECT_TRUE(check_octree(ma.octree, ma.surfaces.columns()).ok());
  const CheckReport c = check_octree(ma.octree, mb.surfaces.columns());
  EXPECT_FALSE(c.ok());
  EXPECT_NE(joined(c).find("not uniform"), std::string::npos) << joined(c);
}

}  // namespace
}  // namespace groundstar::planner
