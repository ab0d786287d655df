#include "groundstar/worlds/builtin_scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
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

// builtin_scene_uses_seed says what the generators do: the seed changes exactly those scenes.
TEST(BuiltinScenes, UsesSeedMatchesWhetherTheSeedChangesTheScene) {
  for (const char* name : {"paper-s1", "paper-s2", "paper-s2:small", "paper-s1:large", "yard",
                           "step:0.1", "ramp:10", "stairs:0.05"}) {
    const bool differs =
        builtin_scene(name, {1}).mesh.vertices != builtin_scene(name, {2}).mesh.vertices;
    EXPECT_EQ(builtin_scene_uses_seed(name), differs) << name;
  }
  EXPECT_TRUE(builtin_scene_uses_seed("terrain-1km"));
  EXPECT_FALSE(builtin_scene_uses_seed("scene.yaml"));
}

TEST(BuiltinScenes, UnknownNameIsAnInputError) {
  EXPECT_FALSE(is_builtin_scene("paper-s3"));
  EXPECT_TRUE(::groundstar::testing::FailsWith([] { (void)builtin_scene("paper-s3"); },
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

// The small and large scales keep the paper's layout box for box: x-y scaled by 0.15625 /
// 0.5 (large: 0.3125 / 0.5), heights by 0.03125 / 0.5 (large: 0.0625 / 0.5), and every box
// face on a cell boundary (low boxes 2, 4 or 6 cells high at both scales).
TEST(BuiltinScenes, ScaledPaperScenesKeepTheLayoutScaledForEachUgv) {
  struct Scale {
    const char* suffix;
    const char* vehicle;
    double xy, z, res;
  };
  for (const Scale& sc : {Scale{":small", "ugv-small", 0.15625, 0.03125, 1.0 / 64},
                          Scale{":large", "ugv-large", 0.3125, 0.0625, 1.0 / 32}}) {
    for (const char* base : {"paper-s1", "paper-s2"}) {
      const World paper = builtin_scene(base, {3});
      const World small = builtin_scene(std::string(base) + sc.suffix, {3});
      EXPECT_EQ(small.name, std::string(base) + sc.suffix);
      EXPECT_EQ(small.vehicle, sc.vehicle);
      EXPECT_EQ(small.grid.size_cells, (std::array<std::int32_t, 3>{1280, 1280, 160}));
      EXPECT_DOUBLE_EQ(small.grid.resolution_m, sc.res);
      ASSERT_EQ(small.boxes.size(), paper.boxes.size());
      const double xy = sc.xy / 0.5, z = sc.z / 0.5;
      for (std::size_t i = 0; i < small.boxes.size(); ++i) {
        const auto& p = paper.boxes[i];
        const auto& s = small.boxes[i];
        EXPECT_NEAR(s.center_m.x(), p.center_m.x() * xy, 1e-12) << base << " box " << i;
        EXPECT_NEAR(s.center_m.y(), p.center_m.y() * xy, 1e-12);
        EXPECT_NEAR((2 * s.half_extents_m.z()), (2 * p.half_extents_m.z()) * z, 1e-12);
        const double cells_high = (2 * s.half_extents_m.z()) / sc.res;
        EXPECT_DOUBLE_EQ(cells_high, std::round(cells_high));
      }
      ASSERT_TRUE(small.start_m && small.goal_m && paper.start_m && paper.goal_m);
      EXPECT_NEAR(small.start_m->x(), paper.start_m->x() * xy, 1e-12);
      EXPECT_NEAR(small.goal_m->y(), paper.goal_m->y() * xy, 1e-12);
    }
  }
  // The barrier's plugs in paper-s2 are 2 or 3 layout cells: 0.0625 or 0.094 m, one under
  // and one over ugv-small's 0.084 m limit.
  const World s2 = builtin_scene("paper-s2:small", {3});
  const VoxelizedWorld v = voxelize(s2);
  std::set<int> low;
  for (const auto& b : s2.boxes) {
    // Scattered boxes may overlap: the column holds the tallest box over it.
    int expected = 0;
    for (const auto& o : s2.boxes) {
      const Vec3 d = (b.center_m - o.center_m).cwiseAbs();
      if (d.x() < o.half_extents_m.x() && d.y() < o.half_extents_m.y()) {
        expected = std::max(expected, int(std::lround(2 * o.half_extents_m.z() * 64)));
      }
    }
    const int top = column_top(s2, v, b.center_m);
    EXPECT_EQ(top, expected);
    if (top <= 6) low.insert(top);
  }
  EXPECT_FALSE(low.empty());
  for (int h : low) EXPECT_TRUE(h == 2 || h == 4 || h == 6) << h;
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
        Case{"paper-s1:2", "'2'", "takes none, 'small' or 'large'"},
        Case{"paper-s2:huge", "'huge'", "is not a scale"}}) {
    EXPECT_TRUE(FailsWith([&] { (void)builtin_scene(c.name); },
                          {"builtin scene '" + std::string(c.name) + "'", c.value, c.why}))
        << c.name;
  }
}

TEST(BuiltinScenes, BadSpecsAreInputErrorsNamingTheField) {
  StepSceneSpec step;
  step.height_m = 0;
  EXPECT_TRUE(FailsWith([&] { (void)make_step_scene(step); }, {"step scene", "height_m = 0"}));
  step = {};
  step.goal_x_m = 1.0;  // before the step
  EXPECT_TRUE(FailsWith([&] { (void)make_step_scene(step); }, {"goal_x_m = 1"}));
  RampSceneSpec ramp;
  ramp.angle_deg = 75;
  EXPECT_TRUE(FailsWith([&] { (void)make_ramp_scene(ramp); }, {"ramp scene", "angle_deg = 75"}));
  ramp = {};
  ramp.resolution_m = -1;
  EXPECT_TRUE(FailsWith([&] { (void)make_ramp_scene(ramp); }, {"resolution_m = -1"}));
  StairsSceneSpec stairs;
  stairs.steps = 0;
  EXPECT_TRUE(FailsWith([&] { (void)make_stairs_scene(stairs); }, {"stairs scene", "steps = 0"}));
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
  EXPECT_TRUE(
      FailsWith([] { (void)load_world("stairs:abc"); }, {"stairs:abc", "'abc'", "not a number"}));
}

// --- terrain-1km ----------------------------------------------------------------------------

// The default terrain, built once for the tests that only read it.
const World& default_terrain() {
  static const World w = builtin_scene("terrain-1km");
  return w;
}

// Slope of a triangle in degrees (angle of its normal from +z); > 90 when it faces down.
double slope_deg(const World& w, const std::array<std::uint32_t, 3>& t) {
  const Vec3& a = w.mesh.vertices[t[0]];
  const Vec3 n = (w.mesh.vertices[t[1]] - a).cross(w.mesh.vertices[t[2]] - a);
  return std::acos(std::clamp(n.z() / n.norm(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// Height at (x, y) of the part's triangles, interpolated in the triangle that covers the
// point (found by brute force, independently of terrain_height); NaN if none does.
double mesh_height(const World& w, const MeshPart& part, double x, double y) {
  for (std::uint32_t k = part.first_triangle; k < part.first_triangle + part.triangle_count; ++k) {
    const auto& t = w.mesh.triangles[k];
    const Vec3 &a = w.mesh.vertices[t[0]], &b = w.mesh.vertices[t[1]], &c = w.mesh.vertices[t[2]];
    const double d = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    const double l1 = ((x - a.x()) * (c.y() - a.y()) - (y - a.y()) * (c.x() - a.x())) / d;
    const double l2 = ((b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x())) / d;
    const double eps = 1e-12;
    if (l1 < -eps || l2 < -eps || l1 + l2 > 1 + eps) continue;
    return a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z());
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(TerrainScene, IsABuiltinWithoutParameterThatUsesTheSeed) {
  const auto names = builtin_scene_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "terrain-1km"), names.end());
  EXPECT_TRUE(is_builtin_scene("terrain-1km"));
  const World& w = default_terrain();
  EXPECT_EQ(w.name, "terrain-1km");
  EXPECT_EQ(w.source, "builtin:terrain-1km");
  EXPECT_EQ(w.vehicle, "ugv-large");
  EXPECT_FALSE(w.floor);
  EXPECT_EQ(w.grid.origin_m, Vec3::Zero());
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.25);
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{4000, 4000, 800}));
  EXPECT_TRUE(FailsWith([] { (void)builtin_scene("terrain-1km:2"); },
                        {"builtin scene 'terrain-1km:2'", "takes no parameter"}));
  const World other = builtin_scene("terrain-1km", {2});
  EXPECT_NE(other.mesh.vertices, w.mesh.vertices);
  TerrainSceneSpec seeded;
  seeded.seed = 2;
  EXPECT_EQ(make_terrain_scene(seeded).mesh.vertices, other.mesh.vertices);
}

TEST(TerrainScene, DefaultHasAbout100kTrianglesInOneSolidHeightFieldPart) {
  const World& w = default_terrain();
  ASSERT_EQ(w.parts.size(), 5u);  // height field, bridge deck, tunnel west, east, roof
  const MeshPart& hf = w.parts[0];
  EXPECT_EQ(hf.first_triangle, 0u);
  EXPECT_EQ(hf.triangle_count, 2u * 223u * 223u);
  EXPECT_TRUE(hf.solid);
  EXPECT_NEAR(double(w.mesh.triangles.size()), 100000.0, 1000.0);
  // Shared vertices: one per grid point, not three per triangle.
  std::uint32_t max_index = 0;
  for (std::uint32_t k = 0; k < hf.triangle_count; ++k) {
    for (std::uint32_t v : w.mesh.triangles[k]) max_index = std::max(max_index, v);
  }
  EXPECT_EQ(max_index + 1, 224u * 224u);
  ASSERT_EQ(w.boxes.size(), 4u);
  for (std::size_t i = 0; i < w.boxes.size(); ++i) EXPECT_EQ(w.boxes[i].part, int(i) + 1);
}

// Its build time is measured by `groundstar bench scale`, not here.
TEST(TerrainScene, SameSpecSameMesh) {
  const World a = make_terrain_scene();
  const World b = make_terrain_scene();
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.vertices, default_terrain().mesh.vertices);
}

TEST(TerrainScene, NoHeightFieldTriangleIsSteeperThan20Degrees) {
  TerrainSceneSpec small;
  small.size_m = 100.0;
  small.resolution_m = 0.5;
  small.vertices_per_side = 64;
  TerrainSceneSpec seed7;
  seed7.seed = 7;
  for (const TerrainSceneSpec& spec : {TerrainSceneSpec{}, seed7, small}) {
    SCOPED_TRACE(spec.size_m);
    const World w = make_terrain_scene(spec);
    const MeshPart& hf = w.parts[0];
    double steepest = 0.0, lo = 1e9, hi = -1e9;
    for (std::uint32_t k = 0; k < hf.triangle_count; ++k) {
      steepest = std::max(steepest, slope_deg(w, w.mesh.triangles[k]));  // > 90 if facing down
      for (std::uint32_t v : w.mesh.triangles[k]) {
        lo = std::min(lo, w.mesh.vertices[v].z());
        hi = std::max(hi, w.mesh.vertices[v].z());
      }
    }
    EXPECT_LE(steepest, 20.0);
    if (spec.size_m == 1000.0) {
      EXPECT_GE(lo, 4.0);
      EXPECT_LE(hi, 51.0);
      EXPECT_GT(hi - lo, 25.0);
    }
  }
}

TEST(TerrainScene, RoadRunsInAFlatValleyAcrossTheMap) {
  const TerrainSceneSpec spec;
  const TerrainLandmarks m = terrain_landmarks(spec);
  const TerrainHeightField hf = make_terrain_height_field(spec);
  EXPECT_NEAR(m.road_center_x_m, 500.0, 1e-9);
  EXPECT_NEAR(m.road_width_m, 8.0, 1e-9);
  for (double y : {0.0, 123.4, 500.0, 877.7, 1000.0}) {
    SCOPED_TRACE(y);
    for (double dx : {-4.0, -2.0, 0.0, 3.3, 4.0}) {
      EXPECT_NEAR(hf.height_at(m.road_center_x_m + dx, y), m.road_z_m, 1e-9);
    }
    for (double side : {-1.0, 1.0}) {
      EXPECT_NEAR(hf.height_at(m.road_center_x_m + side * 0.5 * m.valley_width_m, y),
                  m.bank_top_z_m, 1e-9);
    }
  }
  EXPECT_GE(m.bank_top_z_m - m.road_z_m, 6.0);
  EXPECT_NEAR(terrain_height(spec, 500.0, 321.0), m.road_z_m, 1e-9);
}

TEST(TerrainScene, BridgeDeckIsLevelWithTheBanksAndClearsTheRoad) {
  const TerrainSceneSpec spec;
  const World& w = default_terrain();
  const TerrainLandmarks m = terrain_landmarks(spec);
  const TerrainHeightField hf = make_terrain_height_field(spec);
  const BoxObstacle& deck = w.boxes[0];
  EXPECT_TRUE(deck.center_m.isApprox(m.bridge_deck_center_m));
  EXPECT_TRUE((2 * deck.half_extents_m).isApprox(m.bridge_deck_size_m));
  EXPECT_NEAR(m.bridge_deck_size_m.y(), 6.0, 1.0);
  EXPECT_NEAR(m.bridge_deck_size_m.z(), 1.0, 0.25);
  const Vec3 lo = deck.center_m - deck.half_extents_m, hi = deck.center_m + deck.half_extents_m;
  // Spans the valley; its ends lie on the rim, flush with the terrain there.
  EXPECT_LT(lo.x(), m.road_center_x_m - 0.5 * m.valley_width_m);
  EXPECT_GT(hi.x(), m.road_center_x_m + 0.5 * m.valley_width_m);
  for (double y : {lo.y(), deck.center_m.y(), hi.y()}) {
    for (double x : {lo.x(), lo.x() + 0.5, hi.x() - 0.5, hi.x()}) {
      EXPECT_NEAR(hf.height_at(x, y), hi.z(), 0.3) << x << ", " << y;
    }
    // Clearance over the road and the banks' lower halves.
    for (double dx = -10.0; dx <= 10.0; dx += 0.5) {
      EXPECT_GE(lo.z() - hf.height_at(m.road_center_x_m + dx, y), 5.0) << dx;
    }
  }
}

TEST(TerrainScene, TunnelRoofClearsTheRoadUnderARidgeAboveTheBanks) {
  const TerrainSceneSpec spec;
  const World& w = default_terrain();
  const TerrainLandmarks m = terrain_landmarks(spec);
  const TerrainHeightField hf = make_terrain_height_field(spec);
  const BoxObstacle& roof = w.boxes[3];
  EXPECT_TRUE(roof.center_m.isApprox(m.tunnel_roof_center_m));
  EXPECT_TRUE((2 * roof.half_extents_m).isApprox(m.tunnel_roof_size_m));
  const Vec3 lo = roof.center_m - roof.half_extents_m, hi = roof.center_m + roof.half_extents_m;
  EXPECT_GT(std::abs(roof.center_m.y() - m.bridge_deck_center_m.y()), 50.0);
  for (double y : {lo.y(), roof.center_m.y(), hi.y()}) {
    for (double x = lo.x(); x <= hi.x(); x += 1.0) {
      EXPECT_GE(lo.z() - hf.height_at(x, y), 5.0) << x << ", " << y;
    }
  }
  EXPECT_NEAR(hi.z(), m.tunnel_ridge_top_z_m, 1e-9);
  EXPECT_GT(m.tunnel_ridge_top_z_m, m.bank_top_z_m + 1.0);
  // Side blocks flank the road up to the ridge top and reach past the bank tops.
  for (int i : {1, 2}) {
    const BoxObstacle& b = w.boxes[std::size_t(i)];
    const Vec3 blo = b.center_m - b.half_extents_m, bhi = b.center_m + b.half_extents_m;
    EXPECT_NEAR(bhi.z(), m.tunnel_ridge_top_z_m, 1e-9);
    EXPECT_LE(blo.z(), m.road_z_m);
    EXPECT_NEAR(blo.y(), lo.y(), 1e-9);
    EXPECT_NEAR(bhi.y(), hi.y(), 1e-9);
    const double inner = i == 1 ? bhi.x() : blo.x(), outer = i == 1 ? blo.x() : bhi.x();
    EXPECT_NEAR(std::abs(inner - m.road_center_x_m), 0.5 * m.road_width_m, 1e-9);
    EXPECT_GT(std::abs(outer - m.road_center_x_m), 0.5 * m.valley_width_m);
  }
}

TEST(TerrainScene, StartAndGoalLieOnTheTriangulatedSurfaceInOppositeCorners) {
  const World& w = default_terrain();
  ASSERT_TRUE(w.start_m && w.goal_m);
  EXPECT_NEAR(w.start_m->x(), 20.0, 1e-9);
  EXPECT_NEAR(w.start_m->y(), 20.0, 1e-9);
  EXPECT_NEAR(w.goal_m->x(), 980.0, 1e-9);
  EXPECT_NEAR(w.goal_m->y(), 980.0, 1e-9);
  for (const Vec3& p : {*w.start_m, *w.goal_m}) {
    EXPECT_NEAR(p.z(), mesh_height(w, w.parts[0], p.x(), p.y()), 1e-9) << p.transpose();
    EXPECT_NEAR(p.z(), terrain_height({}, p.x(), p.y()), 1e-12);
    EXPECT_TRUE(w.grid.bounds().contains(p));
  }
  // terrain_height is the mesh's surface elsewhere too, including off the vertices.
  const TerrainHeightField hf = make_terrain_height_field();
  for (const auto& [x, y] : {std::pair{123.45, 678.9}, {497.0, 400.0}, {1000.0, 0.0}}) {
    EXPECT_NEAR(hf.height_at(x, y), mesh_height(w, w.parts[0], x, y), 1e-9) << x << ", " << y;
  }
}

TEST(TerrainScene, BadSpecsAreInputErrorsNamingTheField) {
  struct Case {
    TerrainSceneSpec spec;
    std::vector<std::string> pieces;
  };
  std::vector<Case> cases;
  const auto add = [&](auto edit, std::vector<std::string> pieces) {
    TerrainSceneSpec s;
    edit(s);
    cases.push_back({s, std::move(pieces)});
  };
  add([](auto& s) { s.size_m = 0; }, {"terrain scene", "size_m = 0", "> 0"});
  add([](auto& s) { s.size_m = 20000; }, {"size_m = 20000", "<= 10000"});
  add([](auto& s) { s.size_m = std::nan(""); }, {"size_m = nan"});
  add([](auto& s) { s.resolution_m = -1; }, {"resolution_m = -1", "> 0"});
  add([](auto& s) { s.resolution_m = 0.01; }, {"resolution_m = 0.01", "65536 cells across"});
  add([](auto& s) { s.height_m = 0; }, {"height_m = 0", "> 0"});
  add([](auto& s) { s.height_m = 30; }, {"height_m = 30", "headroom"});
  add(
      [](auto& s) {
        s.size_m = 100;
        s.resolution_m = 0.002;
      },
      {"resolution_m = 0.002", "65535 cells high"});
  add([](auto& s) { s.vertices_per_side = 1; }, {"vertices_per_side = 1", "between 2 and 4096"});
  add([](auto& s) { s.vertices_per_side = 5000; }, {"vertices_per_side = 5000"});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pieces[0]);
    for (const auto& fn : {+[](const TerrainSceneSpec& s) { (void)make_terrain_scene(s); },
                           +[](const TerrainSceneSpec& s) { (void)terrain_landmarks(s); },
                           +[](const TerrainSceneSpec& s) { (void)terrain_height(s, 1.0, 1.0); }}) {
      const auto r = FailsWith([&] { fn(c.spec); }, {});
      EXPECT_TRUE(r);
      for (const std::string& p : c.pieces) {
        EXPECT_NE(std::string(r.message()).find(p), std::string::npos) << r.message();
      }
    }
  }
}

TEST(TerrainScene, SmallSpecVoxelisesWithTheDeckAboveTheRoad) {
  TerrainSceneSpec spec;
  spec.size_m = 100.0;
  spec.resolution_m = 0.5;
  spec.vertices_per_side = 64;
  spec.height_m = 20.0;
  const World w = make_terrain_scene(spec);
  EXPECT_EQ(w.name, "terrain-100m");
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{200, 200, 40}));
  EXPECT_EQ(w.parts[0].triangle_count, 2u * 63u * 63u);
  const TerrainLandmarks m = terrain_landmarks(spec);
  const VoxelizedWorld v = voxelize(w);
  // Occupied runs [from, to) of the column under (x, y).
  const auto runs = [&](double x, double y) {
    const CellIndex c = w.grid.cell_of(Vec3(x, y, 0.0));
    std::vector<std::pair<int, int>> out;
    for (int z = 0; z < w.grid.size_cells[2]; ++z) {
      if (!v.occupancy.occupied({c.x, c.y, z})) continue;
      if (out.empty() || out.back().second != z) out.push_back({z, z});
      out.back().second = z + 1;
    }
    return out;
  };
  const double r = spec.resolution_m;
  const int road = static_cast<int>(std::lround(m.road_z_m / r));
  const int deck0 = static_cast<int>(std::lround((m.bank_top_z_m - m.bridge_deck_size_m.z()) / r));
  const int deck1 = static_cast<int>(std::lround(m.bank_top_z_m / r));
  const auto bridge = runs(m.road_center_x_m + 0.1, m.bridge_deck_center_m.y() + 0.1);
  ASSERT_EQ(bridge.size(), 2u);
  EXPECT_EQ(bridge[0], std::make_pair(0, road));  // the road: solid ground up to its surface
  EXPECT_EQ(bridge[1], std::make_pair(deck0, deck1));
  EXPECT_GT(deck0 - road, 2);  // free cells between
  // Away from the bridge the road's column is ground only; under the roof, road and roof.
  const auto open = runs(m.road_center_x_m + 0.1, 20.1);
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0], std::make_pair(0, road));
  EXPECT_EQ(runs(m.road_center_x_m + 0.1, m.tunnel_roof_center_m.y() + 0.1).size(), 2u);
  // Start and goal are on the ground: the solid under them ends within a cell or so of their
  // z (the surface's cells reach up as far as its slope takes it across the cell).
  for (const Vec3& p : {*w.start_m, *w.goal_m}) {
    EXPECT_NEAR(column_top(w, v, p) * r, p.z(), 1.5 * r) << p.transpose();
  }
}

TEST(TownScene, IsABuiltinWithoutParameterThatUsesTheSeed) {
  const auto names = builtin_scene_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "town-1km"), names.end());
  EXPECT_TRUE(builtin_scene_uses_seed("town-1km"));
  const World w = builtin_scene("town-1km");
  EXPECT_EQ(w.name, "town-1km");
  EXPECT_EQ(w.source, "builtin:town-1km");
  EXPECT_EQ(w.vehicle, "ugv-small");
  EXPECT_TRUE(w.floor);
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.05);
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{20000, 20000, 640}));
  EXPECT_TRUE(FailsWith([] { (void)builtin_scene("town-1km:2"); },
                        {"builtin scene 'town-1km:2'", "takes no parameter"}));
  const World again = builtin_scene("town-1km");
  EXPECT_EQ(again.mesh.vertices, w.mesh.vertices);
  EXPECT_EQ(again.mesh.triangles, w.mesh.triangles);
  const World other = builtin_scene("town-1km", {2});
  EXPECT_NE(other.mesh.vertices, w.mesh.vertices);
  // Start and goal on the floor of opposite corner streets.
  ASSERT_TRUE(w.start_m && w.goal_m);
  EXPECT_EQ(w.start_m->z(), 0.0);
  EXPECT_LT(w.start_m->head<2>().norm(), 8.0);
  EXPECT_LT((w.goal_m->head<2>() - Eigen::Vector2d(1000, 1000)).norm(), 8.0);
}

TEST(TownScene, HasEveryKindOfBlockKerbsUnderACoarseCellAndABridgeOverAStreet) {
  const TownLandmarks l = town_landmarks();
  ASSERT_EQ(l.blocks_per_side, 10);
  ASSERT_EQ(l.blocks.size(), 100u);
  int kinds[3] = {0, 0, 0};
  bool climbable_small = false, only_large = false;
  for (const TownBlock& b : l.blocks) {
    ++kinds[b.kind];
    EXPECT_GE(b.kerb_m, 0.04);
    EXPECT_LE(b.kerb_m, 0.15);
    if (b.kind == TownBlock::kBuilding) continue;
    climbable_small = climbable_small || b.kerb_m < 0.05;  // one 0.05 m cell
    only_large = only_large || b.kerb_m > 0.1;             // over ugv-small's, under ugv-large's
    // A street all round it.
    EXPECT_GE(b.min_m.x(), 0.5 * kTownStreetM - 1e-9);
    EXPECT_LE(b.max_m.x(), 1000.0 - 0.5 * kTownStreetM + 1e-9);
  }
  EXPECT_GT(kinds[TownBlock::kBuilding], 20);
  EXPECT_GT(kinds[TownBlock::kSquare], 10);
  EXPECT_GT(kinds[TownBlock::kTerrace], 2);
  EXPECT_TRUE(climbable_small);
  EXPECT_TRUE(only_large);
  // The bridge spans the street between its two squares, high above it.
  const TownBlock& west = l.blocks[std::size_t(l.bridge_blocks[0])];
  const TownBlock& east = l.blocks[std::size_t(l.bridge_blocks[1])];
  EXPECT_EQ(west.kind, TownBlock::kSquare);
  EXPECT_EQ(east.kind, TownBlock::kSquare);
  const Vec3 lo = l.bridge_deck_center_m - 0.5 * l.bridge_deck_size_m;
  const Vec3 hi = l.bridge_deck_center_m + 0.5 * l.bridge_deck_size_m;
  EXPECT_LT(lo.x(), west.max_m.x());
  EXPECT_GT(hi.x(), east.min_m.x());
  EXPECT_GE(lo.z(), 4.0);  // the underpass's clearance over the street
  const World w = make_town_scene();
  EXPECT_GT(w.boxes.size(), 300u);  // buildings, slabs, walls, bollards, planters, the deck
  TownSceneSpec bad;
  bad.size_m = 50.0;
  EXPECT_TRUE(
      FailsWith([&] { (void)make_town_scene(bad); }, {"town scene: size_m = 50", "[200, 4000]"}));
}

}  // namespace
}  // namespace groundstar::worlds
