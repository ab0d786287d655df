#include "groundstar/worlds/builtin_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

TEST(BuiltinScenes, PaperScenesHaveThePapersObstacleCounts) {
  const World s1 = builtin_scene("paper-s1");
  const World s2 = builtin_scene("paper-s2");
  EXPECT_EQ(s1.boxes.size(), 47u);
  EXPECT_EQ(s2.boxes.size(), 78u);
  for (const World* w : {&s1, &s2}) {
    EXPECT_EQ(w->grid.size_cells, (std::array<std::int32_t, 3>{128, 128, 128}));
    EXPECT_DOUBLE_EQ(w->grid.resolution_m, 0.5);
    EXPECT_TRUE(w->floor);
    ASSERT_TRUE(w->start_m && w->goal_m);
    const VoxelizedWorld v = voxelize(*w);
    // Start and goal rest on the free floor.
    EXPECT_FALSE(v.occupancy.occupied(w->grid.cell_of(*w->start_m)));
    EXPECT_FALSE(v.occupancy.occupied(w->grid.cell_of(*w->goal_m)));
  }
}

TEST(BuiltinScenes, SameSeedSameSceneOtherSeedOtherScene) {
  const World a = builtin_scene("paper-s2", {7});
  const World b = builtin_scene("paper-s2", {7});
  const World c = builtin_scene("paper-s2", {8});
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_NE(a.mesh.vertices, c.mesh.vertices);
}

TEST(BuiltinScenes, UnknownNameIsAnInputError) {
  EXPECT_FALSE(is_builtin_scene("paper-s3"));
  EXPECT_TRUE(::groundstar::testing::FailsWith([] { builtin_scene("paper-s3"); },
                                               {"paper-s3", "paper-s1", "yard"}));
}

using ::groundstar::testing::FailsWith;

// Height of the solid column under `p` (x, y), in cells from the floor.
int column_top(const World& w, const VoxelizedWorld& v, const Vec3& p) {
  const CellIndex c = w.grid.cell_of(p);
  int top = 0;
  for (int z = 0; z < w.grid.size_cells[2]; ++z) {
    if (v.occupancy.occupied({c.x, c.y, z})) top = z + 1;
  }
  return top;
}

// Start and goal inside the grid and in free cells resting on a surface (floor or solid).
void expect_valid_mission(const World& w, const VoxelizedWorld& v) {
  SCOPED_TRACE(w.name);
  EXPECT_TRUE(w.floor);
  EXPECT_EQ(w.vehicle, "ugv-small");
  ASSERT_TRUE(w.start_m && w.goal_m);
  for (const Vec3& p : {*w.start_m, *w.goal_m}) {
    ASSERT_TRUE(w.grid.bounds().contains(p)) << p.transpose();
    const CellIndex c = w.grid.cell_of(p + Vec3(0, 0, 1e-6));
    EXPECT_FALSE(v.occupancy.occupied(c)) << p.transpose();
    EXPECT_TRUE(c.z == 0 || v.occupancy.occupied({c.x, c.y, c.z - 1})) << p.transpose();
  }
}

TEST(BuiltinScenes, NewNamesAreListed) {
  const auto names = builtin_scene_names();
  for (const char* n : {"paper-s1", "paper-s2", "step", "ramp", "stairs", "yard"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    EXPECT_TRUE(is_builtin_scene(n)) << n;
  }
}

TEST(BuiltinScenes, ParametrisedNamesAreBuiltins) {
  for (const char* n : {"step:0.15", "ramp:20", "stairs:0.1", "step:abc", "yard:1"}) {
    EXPECT_TRUE(is_builtin_scene(n)) << n;  // a bad parameter is builtin_scene()'s to report
  }
  for (const char* n : {"steps", "step0.15", ":0.15", "", "paper-s3:1", "scene.yaml"}) {
    EXPECT_FALSE(is_builtin_scene(n)) << n;
  }
}

TEST(BuiltinScenes, StepIsOnePlatformOfTheGivenHeightAcrossTheWholeWidth) {
  for (const auto& [name, h] : {std::pair<const char*, double>{"step", 0.1}, {"step:0.15", 0.15}}) {
    SCOPED_TRACE(name);
    const World w = builtin_scene(name);
    EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.01);
    EXPECT_EQ(w.grid.size_cells[0], 600);
    EXPECT_EQ(w.grid.size_cells[1], 200);
    EXPECT_GE(w.grid.size_cells[2] * w.grid.resolution_m, h + 1.0 - 1e-9);
    ASSERT_EQ(w.boxes.size(), 1u);
    const BoxObstacle& b = w.boxes[0];
    EXPECT_DOUBLE_EQ(2 * b.half_extents_m.z(), h);
    EXPECT_DOUBLE_EQ(b.center_m.z(), h / 2);
    EXPECT_NEAR(b.center_m.x() - b.half_extents_m.x(), 2.0, 1e-12);
    EXPECT_NEAR(b.center_m.x() + b.half_extents_m.x(), 6.0, 1e-12);
    EXPECT_NEAR(2 * b.half_extents_m.y(), 2.0, 1e-12);  // no way around it
    EXPECT_EQ(w.parts.size(), 1u);
    EXPECT_DOUBLE_EQ(w.start_m->x(), 0.75);
    EXPECT_DOUBLE_EQ(w.goal_m->x(), 4.5);
    EXPECT_DOUBLE_EQ(w.goal_m->z(), h);
    const VoxelizedWorld v = voxelize(w);
    expect_valid_mission(w, v);
    EXPECT_EQ(column_top(w, v, *w.goal_m), static_cast<int>(std::lround(h / 0.01)));
    EXPECT_EQ(column_top(w, v, *w.start_m), 0);
  }
}

TEST(BuiltinScenes, StepSceneSpecIsHonoured) {
  StepSceneSpec spec;
  spec.height_m = 0.25;
  spec.resolution_m = 0.05;
  const World w = make_step_scene(spec);
  EXPECT_EQ(w.name, "step:0.25");
  EXPECT_EQ(w.source, "builtin:step:0.25");
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{120, 40, 25}));
  ASSERT_EQ(w.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(2 * w.boxes[0].half_extents_m.z(), 0.25);
  const VoxelizedWorld v = voxelize(w);
  EXPECT_EQ(column_top(w, v, *w.goal_m), 5);
}

TEST(BuiltinScenes, RampRisesAtTheGivenAngleToAPlatform) {
  for (const auto& [name, deg] :
       {std::pair<const char*, double>{"ramp", 15.0}, {"ramp:20", 20.0}}) {
    SCOPED_TRACE(name);
    const World w = builtin_scene(name);
    const double len = 0.4 / std::tan(deg * std::numbers::pi / 180.0);
    ASSERT_EQ(w.boxes.size(), 1u);  // the platform; the ramp is a mesh part only
    EXPECT_EQ(w.parts.size(), 2u);
    const BoxObstacle& b = w.boxes[0];
    EXPECT_DOUBLE_EQ(2 * b.half_extents_m.z(), 0.4);
    EXPECT_NEAR(b.center_m.x() - b.half_extents_m.x(), 1.5 + len, 1e-12);
    EXPECT_NEAR(b.center_m.x() + b.half_extents_m.x(), w.grid.bounds().max.x(), 1e-12);
    EXPECT_DOUBLE_EQ(w.goal_m->z(), 0.4);
    EXPECT_LT(w.start_m->x(), 1.5);
    const VoxelizedWorld v = voxelize(w);
    expect_valid_mission(w, v);
    // Halfway up the ramp the solid is about half the platform's height.
    const int mid = column_top(w, v, Vec3(1.5 + len / 2, 1.0, 0));
    EXPECT_NEAR(mid, 20, 1);
    EXPECT_EQ(column_top(w, v, *w.goal_m), 40);
  }
}

TEST(BuiltinScenes, StairsClimbToAPlatform) {
  for (const auto& [name, rise] :
       {std::pair<const char*, double>{"stairs", 0.08}, {"stairs:0.1", 0.1}}) {
    SCOPED_TRACE(name);
    const World w = builtin_scene(name);
    ASSERT_EQ(w.boxes.size(), 1u);
    EXPECT_EQ(w.parts.size(), 2u);
    EXPECT_DOUBLE_EQ(2 * w.boxes[0].half_extents_m.z(), 3 * rise);
    EXPECT_DOUBLE_EQ(w.goal_m->z(), 3 * rise);
    const VoxelizedWorld v = voxelize(w);
    expect_valid_mission(w, v);
    const int step = static_cast<int>(std::lround(rise / 0.01));
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(column_top(w, v, Vec3(1.5 + 0.5 * i + 0.25, 1.0, 0)), (i + 1) * step);
    }
    EXPECT_EQ(column_top(w, v, *w.goal_m), 3 * step);
  }
}

TEST(BuiltinScenes, YardIsTheDefaultMissionForUgvSmall) {
  const World w = builtin_scene("yard");
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{400, 400, 40}));
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.05);
  // Every obstacle is an exact box, plus one ramp (mesh only).
  EXPECT_EQ(w.parts.size(), w.boxes.size() + 1);
  int curbs_and_steps = 0, pallets = 0, crates = 0, walls = 0, decks = 0;
  for (const BoxObstacle& b : w.boxes) {
    ASSERT_GE(b.part, 0);  // the same box as triangles
    ASSERT_LT(std::size_t(b.part), w.parts.size());
    const double h = 2 * b.half_extents_m.z();
    if (h <= 0.1) {
      ++curbs_and_steps;
    } else if (h < 0.2) {
      ++pallets;
    } else if (h < 0.5) {
      ++decks;
    } else if (h <= 1.2 + 1e-9) {
      ++crates;
    } else {
      EXPECT_DOUBLE_EQ(h, 1.5);
      EXPECT_NEAR(std::min(b.half_extents_m.x(), b.half_extents_m.y()), 0.1, 1e-12);
      ++walls;
    }
  }
  EXPECT_GE(curbs_and_steps, 2);
  EXPECT_GE(pallets, 3);
  EXPECT_EQ(decks, 1);
  EXPECT_GE(crates, 5);
  EXPECT_GE(walls, 3);
  const VoxelizedWorld v = voxelize(w);
  expect_valid_mission(w, v);
  EXPECT_EQ(column_top(w, v, *w.goal_m), 6);  // on the deck
  // Fixed layout: the seed changes nothing.
  EXPECT_EQ(builtin_scene("yard", {5}).mesh.vertices, w.mesh.vertices);
}

TEST(BuiltinScenes, BadParametersAreInputErrorsNamingSceneAndValue) {
  struct Case {
    const char* name;
    const char* value;
    const char* why;
  };
  for (const Case& c :
       {Case{"step:abc", "'abc'", "height 'abc' is not a number"},
        Case{"step:", "''", "is not a number"}, Case{"step:0.1m", "'0.1m'", "is not a number"},
        Case{"step:nan", "'nan'", "is not a number"}, Case{"step:0", "'0'", "must be > 0"},
        Case{"step:-0.1", "'-0.1'", "must be > 0"}, Case{"step:2.5", "'2.5'", "<= 2 m"},
        Case{"step:inf", "'inf'", "<= 2 m"}, Case{"ramp:x", "'x'", "angle 'x' is not a number"},
        Case{"ramp:0", "'0'", "must be > 0"}, Case{"ramp:60", "'60'", "< 60 degrees"},
        Case{"ramp:89", "'89'", "< 60 degrees"}, Case{"stairs:1.5", "'1.5'", "<= 1 m"},
        Case{"stairs:-1", "'-1'", "rise '-1'"}, Case{"stairs:1e", "'1e'", "is not a number"},
        Case{"yard:1", "yard:1", "takes no parameter"},
        Case{"paper-s1:2", "paper-s1:2", "takes no parameter"}}) {
    EXPECT_TRUE(FailsWith([&] { builtin_scene(c.name); },
                          {"builtin scene '" + std::string(c.name) + "'", c.value, c.why}))
        << c.name;
  }
}

TEST(BuiltinScenes, BadSpecsAreInputErrorsNamingTheField) {
  StepSceneSpec step;
  step.height_m = 0;
  EXPECT_TRUE(FailsWith([&] { make_step_scene(step); }, {"step scene", "height_m = 0"}));
  step = {};
  step.goal_x_m = 1.0;  // before the step
  EXPECT_TRUE(FailsWith([&] { make_step_scene(step); }, {"goal_x_m = 1"}));
  RampSceneSpec ramp;
  ramp.angle_deg = 75;
  EXPECT_TRUE(FailsWith([&] { make_ramp_scene(ramp); }, {"ramp scene", "angle_deg = 75"}));
  ramp = {};
  ramp.resolution_m = -1;
  EXPECT_TRUE(FailsWith([&] { make_ramp_scene(ramp); }, {"resolution_m = -1"}));
  StairsSceneSpec stairs;
  stairs.steps = 0;
  EXPECT_TRUE(FailsWith([&] { make_stairs_scene(stairs); }, {"stairs scene", "steps = 0"}));
}

TEST(BuiltinScenes, LoadWorldTakesParametrisedNames) {
  const World w = load_world("step:0.15");
  ASSERT_EQ(w.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(2 * w.boxes[0].half_extents_m.z(), 0.15);
  LoadOptions coarse;
  coarse.resolution_m = 0.05;
  const World c = load_world("ramp:20", coarse);
  EXPECT_DOUBLE_EQ(c.grid.resolution_m, 0.05);
  EXPECT_GE(c.grid.bounds().max.x(), w.grid.bounds().max.x() - 1.0);
  EXPECT_TRUE(FailsWith([] { load_world("stairs:abc"); }, {"stairs:abc", "'abc'", "not a number"}));
}

}  // namespace
}  // namespace groundstar::worlds
