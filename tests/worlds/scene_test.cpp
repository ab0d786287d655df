#include "groundstar/worlds/scene.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <string_view>

#include "groundstar/common/error.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;

const fs::path kMeshes = fs::path(GS_TEST_DATA_DIR) / "meshes";

using ::groundstar::testing::FailsWith;

class SceneTest : public ::groundstar::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    fs::create_directories(dir_ / "parts");
    fs::copy_file(kMeshes / "cube.obj", dir_ / "parts" / "cube.obj");
  }
  // A minimal valid scene with `extra` appended at the top level.
  fs::path scene(std::string_view extra,
                 std::string_view map = "map: {resolution_m: 0.5}\n") const {
    return write("scene.yaml", std::string(map) + "floor: true\n" + std::string(extra));
  }
  World load(std::string_view extra) const { return load_scene_file(scene(extra)); }
};

TEST_F(SceneTest, AMeshNamedAgainInThePlaceItHasAddsNothingElsewhereItAddsACopy) {
  const World once = load("meshes:\n  - &c {file: parts/cube.obj}\n");
  // YAML aliases and a second item spelled out: the same triangles in the same place.
  const World aliased = load(
      "meshes:\n  - &c {file: parts/cube.obj}\n  - *c\n  - *c\n"
      "  - {file: parts/../parts/cube.obj}\n");
  EXPECT_EQ(aliased.mesh.triangles.size(), once.mesh.triangles.size());
  EXPECT_EQ(aliased.parts.size(), once.parts.size());
  // Moved, or open instead of solid: more surface.
  const World moved = load(
      "meshes:\n  - &c {file: parts/cube.obj}\n"
      "  - {file: parts/cube.obj, translation_m: [3, 0, 0]}\n"
      "  - {file: parts/cube.obj, solid: false}\n");
  EXPECT_EQ(moved.mesh.triangles.size(), 3 * once.mesh.triangles.size());
}

TEST_F(SceneTest, FilesOutsideTheScenesFolderAreRefusedUnlessAllowed) {
  fs::create_directories(dir_ / "world");
  const fs::path f = write("world/scene.yaml",
                           "map: {resolution_m: 0.5}\nfloor: true\n"
                           "meshes: [{file: ../parts/cube.obj}]\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(f); },
                        {"world/scene.yaml: field 'meshes[0].file' = '../parts/cube.obj': outside "
                         "the folders this file may read"}));
  EXPECT_EQ(load_scene_file(f, {dir_ / "parts"}).mesh.triangles.size(), 12u);
  const fs::path v = write("world/v.yaml",
                           "map: {resolution_m: 0.5}\nfloor: true\n"
                           "vehicle: /etc/hostname.yaml\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(v); },
                        {"field 'vehicle' = '/etc/hostname.yaml': outside the folders"}));
}

TEST_F(SceneTest, FullSceneParses) {
  const fs::path f = write("full.yaml", R"(
name: demo
map: {resolution_m: 0.25, margin_m: 0.5}
floor: false
meshes:
  - file: parts/cube.obj
    scale: [2, 2, 1]
    translation_m: [3, 0, 0]
    solid: false
primitives:
  - box: {center_m: [5, 5, 0.5], size_m: [2, 2, 1]}
  - box: {min_m: [0, 0, 0], max_m: [1, 2, 3], yaw_deg: 90}
  - ramp: {origin_m: [0, 5, 0], length_m: 3, width_m: 2, height_m: 0.5}
  - stairs: {origin_m: [8, 0, 0], steps: 4, step_height_m: 0.15, step_depth_m: 0.3, width_m: 1.2}
start_m: [1, 1, 0]
goal_m: [6, 6, 0]
vehicle: ugv-small
planner: {alpha: 2.5, heuristic: euclidean}
)");
  const World w = load_scene_file(f);
  EXPECT_EQ(w.name, "demo");
  EXPECT_EQ(w.source, f.string());
  EXPECT_FALSE(w.floor);
  ASSERT_EQ(w.parts.size(), 5u);
  EXPECT_EQ(w.parts[0].source, f.string() + ": meshes[0] (cube.obj)");
  EXPECT_FALSE(w.parts[0].solid);
  EXPECT_EQ(w.parts[2].source, f.string() + ": primitives[1] (box)");
  EXPECT_EQ(w.parts[3].source, f.string() + ": primitives[2] (ramp)");
  EXPECT_EQ(w.parts[4].source, f.string() + ": primitives[3] (stairs)");
  EXPECT_TRUE(w.parts[4].solid);
  // Parts tile the mesh in order.
  std::uint32_t next = 0;
  for (const MeshPart& p : w.parts) {
    EXPECT_EQ(p.first_triangle, next);
    next += p.triangle_count;
  }
  EXPECT_EQ(next, w.mesh.triangles.size());

  // The mesh was scaled then moved: [3,5] x [0,2] x [0,1].
  Aabb cube;
  for (std::uint32_t t = 0; t < w.parts[0].triangle_count; ++t) {
    for (auto i : w.mesh.triangles[t]) cube.extend(w.mesh.vertices[i]);
  }
  EXPECT_LT((cube.min - Vec3(3, 0, 0)).norm(), 1e-9);
  EXPECT_LT((cube.max - Vec3(5, 2, 1)).norm(), 1e-9);

  ASSERT_EQ(w.boxes.size(), 2u);
  EXPECT_LT((w.boxes[0].center_m - Vec3(5, 5, 0.5)).norm(), 1e-12);
  EXPECT_LT((w.boxes[0].half_extents_m - Vec3(1, 1, 0.5)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(w.boxes[0].yaw_rad, 0.0);
  EXPECT_LT((w.boxes[1].center_m - Vec3(0.5, 1, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(w.boxes[1].yaw_rad, std::numbers::pi / 2, 1e-12);

  ASSERT_TRUE(w.start_m && w.goal_m);
  EXPECT_EQ(*w.goal_m, Vec3(6, 6, 0));
  EXPECT_EQ(w.vehicle, "ugv-small");
  const YAML::Node planner = YAML::Load(w.planner_yaml);
  EXPECT_DOUBLE_EQ(planner["alpha"].as<double>(), 2.5);
  EXPECT_EQ(planner["heuristic"].as<std::string>(), "euclidean");

  // Fitted: all geometry plus margin, whole cells.
  const Aabb b = w.mesh.bounds();
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.25);
  EXPECT_LT((w.grid.origin_m - (b.min - Vec3::Constant(0.5))).norm(), 1e-12);
  for (int i = 0; i < 3; ++i) {
    const double need = (b.max[i] - b.min[i] + 1.0) / 0.25;
    EXPECT_GE(w.grid.size_cells[std::size_t(i)], need - 1e-9);
    EXPECT_LT(w.grid.size_cells[std::size_t(i)], need + 1.0);
  }
}

TEST_F(SceneTest, DefaultsAndExplicitGrid) {
  const World w = load_scene_file(
      scene("", "map: {resolution_m: 0.5, size_cells: [10, 20, 4], origin_m: [-1, -2, -0.5]}\n"));
  EXPECT_EQ(w.name, "scene");  // file stem
  EXPECT_TRUE(w.floor);
  EXPECT_TRUE(w.mesh.empty());
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{10, 20, 4}));
  EXPECT_EQ(w.grid.origin_m, Vec3(-1, -2, -0.5));
  EXPECT_TRUE(w.vehicle.empty());
  EXPECT_TRUE(w.planner_yaml.empty());
  EXPECT_FALSE(w.start_m.has_value());
}

TEST_F(SceneTest, FittedGridWithFloorStartsAtTheLowestPoint) {
  const World w =
      load("primitives:\n  - box: {min_m: [2, 2, 0], max_m: [4, 4, 2]}\nstart_m: [1, 1, 0]\n");
  // The floor is the grid bottom: under the box, not a margin below it.
  EXPECT_DOUBLE_EQ(w.grid.origin_m.z(), 0.0);
  EXPECT_LT((w.grid.origin_m.head<2>() - Eigen::Vector2d(0, 0)).norm(), 1e-12);  // start - 1 m
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{10, 10, 6}));        // 5 x 5 x 3 m
  EXPECT_TRUE(w.grid.bounds().contains(*w.start_m));
}

TEST_F(SceneTest, VehiclePathIsRelativeToTheScene) {
  write("robots/bot.yaml", "name: bot\n");
  const std::string box = "primitives:\n  - box: {center_m: [0, 0, 0.5], size_m: [1, 1, 1]}\n";
  const World w = load(box + "vehicle: robots/bot.yaml\n");
  EXPECT_EQ(fs::path(w.vehicle), dir_ / "robots" / "bot.yaml");
  EXPECT_EQ(load(box + "vehicle: paper-robot\n").vehicle, "paper-robot");
  EXPECT_TRUE(FailsWith([&] { load(box + "vehicle: robots/nope.yaml\n"); },
                        {"scene.yaml: field 'vehicle' = 'robots/nope.yaml'", "cannot open file"}));
}

// --- bad scene files -----------------------------------------------------------------------

TEST_F(SceneTest, UnknownFields) {
  EXPECT_TRUE(FailsWith([&] { load("colour: red\n"); },
                        {"scene.yaml: field 'colour': unknown field (allowed: name, map"}));
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(scene("", "map: {resolutoin_m: 0.5}\n")); },
                        {"scene.yaml: field 'map.resolutoin_m': unknown field", "resolution_m"}));
  EXPECT_TRUE(FailsWith(
      [&] { load("primitives:\n  - box: {center_m: [1, 1, 1], size_m: [1, 1, 1], colour: 1}\n"); },
      {"field 'primitives[0].box.colour': unknown field"}));
  EXPECT_TRUE(FailsWith([&] { load("meshes:\n  - {file: parts/cube.obj, scael: 2}\n"); },
                        {"field 'meshes[0].scael': unknown field"}));
}

TEST_F(SceneTest, WrongTypes) {
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(scene("", "map: {resolution_m: \"abc\"}\n")); },
                        {"scene.yaml: field 'map.resolution_m' = 'abc': expected a number"}));
  const fs::path f = write("floor.yaml", "map: {resolution_m: 0.5}\nfloor: maybe\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(f); },
                        {"floor.yaml: field 'floor' = 'maybe': expected true or false"}));
  EXPECT_TRUE(
      FailsWith([&] { load("start_m: [1, 2]\n"); }, {"field 'start_m' = ", "expected [x, y, z]"}));
  EXPECT_TRUE(FailsWith([&] { load("meshes: parts/cube.obj\n"); },
                        {"field 'meshes' = 'parts/cube.obj': expected a list"}));
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)load_scene_file(scene("", "map: {resolution_m: 1, size_cells: [10, 10.5, 2]}\n"));
      },
      {"field 'map.size_cells'", "whole numbers"}));
  EXPECT_TRUE(FailsWith([&] { load("planner: fast\n"); }, {"field 'planner' = 'fast'", "mapping"}));
}

TEST_F(SceneTest, BadValues) {
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(scene("", "map: {resolution_m: -1}\n")); },
                        {"scene.yaml: field 'map.resolution_m' = -1: must be > 0"}));
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)load_scene_file(scene("", "map: {resolution_m: 0.5, size_cells: [0, 4, 4]}\n"));
      },
      {"field 'map.size_cells'", "between 1 and"}));
  EXPECT_TRUE(FailsWith(
      [&] { (void)load_scene_file(scene("", "map: {resolution_m: 0.5, origin_m: [0, 0, 0]}\n")); },
      {"field 'map.origin_m'", "size_cells"}));
  EXPECT_TRUE(FailsWith(
      [&] { (void)load_scene_file(scene("", "map: {resolution_m: 0.5, margin_m: -2}\n")); },
      {"field 'map.margin_m' = -2: must be >= 0"}));
  EXPECT_TRUE(
      FailsWith([&] { load("primitives:\n  - box: {center_m: [0, 0, 0], size_m: [1, 0, 1]}\n"); },
                {"field 'primitives[0].box.size_m' = [1, 0, 1]", "> 0"}));
  EXPECT_TRUE(
      FailsWith([&] { load("primitives:\n  - box: {min_m: [0, 0, 0], max_m: [1, 1, 0]}\n"); },
                {"field 'primitives[0].box.max_m' = [1, 1, 0]", "min_m"}));
  EXPECT_TRUE(
      FailsWith([&] { load("primitives:\n  - box: {center_m: [0, 0, 0], max_m: [1, 1, 1]}\n"); },
                {"field 'primitives[0].box'", "either center_m + size_m or min_m + max_m"}));
  EXPECT_TRUE(FailsWith(
      [&] {
        load(
            "primitives:\n  - stairs: {origin_m: [0,0,0], steps: 0, step_height_m: 0.1, "
            "step_depth_m: 0.3, width_m: 1}\n");
      },
      {"field 'primitives[0].stairs.steps' = 0"}));
  EXPECT_TRUE(FailsWith(
      [&] {
        load(
            "primitives:\n  - ramp: {origin_m: [0,0,0], length_m: 3, width_m: 2, height_m: "
            "-0.5}\n");
      },
      {"field 'primitives[0].ramp.height_m' = -0.5: must be > 0"}));
  EXPECT_TRUE(FailsWith([&] { load("meshes:\n  - {file: parts/cube.obj, scale: -2}\n"); },
                        {"field 'meshes[0].scale' = '-2': must be > 0"}));
  EXPECT_TRUE(FailsWith([&] { load("meshes:\n  - {file: parts/cube.obj, up_axis: x}\n"); },
                        {"field 'meshes[0].up_axis' = 'x': expected z or y"}));
}

TEST_F(SceneTest, PrimitiveWithTwoKinds) {
  EXPECT_TRUE(FailsWith(
      [&] {
        load(
            "primitives:\n  - box: {center_m: [0, 0, 0], size_m: [1, 1, 1]}\n"
            "    ramp: {origin_m: [0,0,0], length_m: 3, width_m: 2, height_m: 0.5}\n");
      },
      {"scene.yaml: field 'primitives[0]' has box and ramp", "exactly one of box, ramp, stairs"}));
  EXPECT_TRUE(
      FailsWith([&] { load("primitives:\n  - {}\n"); }, {"field 'primitives[0]' has nothing"}));
}

TEST_F(SceneTest, MissingMeshFile) {
  EXPECT_TRUE(FailsWith([&] { load("meshes:\n  - file: nope.obj\n"); },
                        {"scene.yaml: field 'meshes[0].file' = 'nope.obj': cannot open file"}));
}

TEST_F(SceneTest, BrokenMeshFileNamesSceneAndMesh) {
  write("parts/bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
  EXPECT_TRUE(FailsWith([&] { load("meshes:\n  - file: parts/bad.obj\n"); },
                        {"scene.yaml: field 'meshes[0].file' = 'parts/bad.obj': ", "bad.obj"}));
}

TEST_F(SceneTest, TooLargeMap) {
  EXPECT_TRUE(FailsWith(
      [&] {
        (void)load_scene_file(
            scene("", "map: {resolution_m: 0.01, size_cells: [300000, 300000, 400]}\n"));
      },
      {"scene.yaml: map of 300000 x 300000 x 400 cells has 9.0e10 columns",
       "exceeds the limit of 6.9e10 columns; use a coarser map.resolution_m"}));
}

TEST_F(SceneTest, StartOrGoalOutsideTheMap) {
  const std::string map = "map: {resolution_m: 0.5, size_cells: [20, 20, 4]}\n";
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(scene("start_m: [100, 1, 0]\n", map)); },
                        {"scene.yaml: field 'start_m' = [100, 1, 0]: outside the map", "x 0..10"}));
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(scene("goal_m: [1, 1, -0.1]\n", map)); },
                        {"field 'goal_m' = [1, 1, -0.1]: outside the map"}));
}

TEST_F(SceneTest, NoGeometryNoFloor) {
  const fs::path f = write("void.yaml", "map: {resolution_m: 0.5}\nstart_m: [0, 0, 0]\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(f); }, {"void.yaml", "no geometry"}));
}

TEST_F(SceneTest, FloorOnlyNeedsAnExtent) {
  EXPECT_TRUE(FailsWith([&] { load(""); }, {"field 'map'", "size_cells"}));
}

TEST_F(SceneTest, SyntaxErrorAndEmptyFile) {
  const fs::path f = write("broken.yaml", "map: {resolution_m: 0.5\n");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_scene_file(f); }, {"broken.yaml: YAML syntax error at line"}));
  const fs::path e = write("empty.yaml", "");
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(e); }, {"empty.yaml", "must be a mapping"}));
  EXPECT_TRUE(FailsWith([&] { (void)load_scene_file(dir_ / "absent.yaml"); },
                        {"absent.yaml", "cannot open file"}));
}

// --- load_world ------------------------------------------------------------------------------

TEST_F(SceneTest, LoadWorldBuiltin) {
  const std::string name = builtin_scene_names().front();
  const World w = load_world(name);
  EXPECT_EQ(w.source, "builtin:" + name);
  EXPECT_GT(w.grid.cell_count(), 0u);
}

TEST_F(SceneTest, LoadWorldUnknownNameOrFile) {
  EXPECT_TRUE(FailsWith([&] { (void)load_world("xyz"); },
                        {"unknown scene 'xyz': not a built-in (", builtin_scene_names().front(),
                         ") and no such file"}));
  const std::string missing = (dir_ / "missing.obj").string();
  EXPECT_TRUE(FailsWith([&] { (void)load_world(missing); }, {missing, "no such file"}));
  const std::string missing_yaml = (dir_ / "missing.yaml").string();
  EXPECT_TRUE(FailsWith([&] { (void)load_world(missing_yaml); }, {missing_yaml, "no such file"}));
}

TEST_F(SceneTest, LoadWorldSceneFile) {
  const fs::path f =
      scene("", "map: {resolution_m: 0.5, size_cells: [10, 10, 4], origin_m: [1, 2, 3]}\n");
  const World w = load_world(f.string());
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{10, 10, 4}));

  // An override keeps the origin (and floor) and the extent.
  LoadOptions o;
  o.resolution_m = 0.25;
  const World fine = load_world(f.string(), o);
  EXPECT_EQ(fine.grid.origin_m, Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(fine.grid.resolution_m, 0.25);
  EXPECT_EQ(fine.grid.size_cells, (std::array<std::int32_t, 3>{20, 20, 8}));
  o.resolution_m = 2.0;
  EXPECT_EQ(load_world(f.string(), o).grid.size_cells, (std::array<std::int32_t, 3>{3, 3, 1}));
}

TEST_F(SceneTest, LoadWorldResolutionOverrideRescuesAHugeScene) {
  const fs::path f = scene("", "map: {resolution_m: 0.0001, size_cells: [300000, 300000, 1000]}\n");
  EXPECT_TRUE(
      FailsWith([&] { (void)load_world(f.string()); }, {"exceeds the limit", "map.resolution_m"}));
  LoadOptions o;
  o.resolution_m = 0.5;
  const World w = load_world(f.string(), o);
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{60, 60, 1}));
}

TEST_F(SceneTest, LoadWorldMaxCells) {
  LoadOptions o;
  o.max_cells = 1000;
  const fs::path f = scene("", "map: {resolution_m: 0.5, size_cells: [10, 10, 11]}\n");
  EXPECT_TRUE(FailsWith([&] { (void)load_world(f.string(), o); },
                        {"map of 10 x 10 x 11 cells (1100 cells", "limit of 1000 cells"}));
  const std::string mesh = (dir_ / "parts" / "cube.obj").string();
  EXPECT_TRUE(
      FailsWith([&] { (void)load_world(mesh, o); }, {mesh, "exceeds the limit of 1000 cells"}));
  EXPECT_TRUE(FailsWith([&] { (void)load_world(builtin_scene_names().front(), o); },
                        {"exceeds the limit"}));
}

TEST_F(SceneTest, LoadWorldBareMesh) {
  const std::string mesh = (dir_ / "parts" / "cube.obj").string();
  const World w = load_world(mesh);
  EXPECT_EQ(w.name, "cube");
  EXPECT_EQ(w.source, mesh);
  EXPECT_FALSE(w.floor);
  ASSERT_EQ(w.parts.size(), 1u);
  EXPECT_TRUE(w.parts[0].solid);
  EXPECT_EQ(w.mesh.triangles.size(), 12u);
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.01);  // 1 m / 256, rounded up, at least 1 cm
  EXPECT_EQ(w.grid.origin_m, Vec3::Constant(-1.0));
  EXPECT_EQ(w.grid.size_cells, (std::array<std::int32_t, 3>{300, 300, 300}));

  LoadOptions o;
  o.resolution_m = 0.5;
  o.margin_m = 0.5;
  o.up_axis = UpAxis::kY;
  const World y = load_world(mesh, o);
  EXPECT_EQ(y.grid.size_cells, (std::array<std::int32_t, 3>{4, 4, 4}));
  EXPECT_EQ(y.grid.origin_m, Vec3(-0.5, -1.5, -0.5));  // the y-up cube spans y in [-1, 0]

  EXPECT_TRUE(FailsWith(
      [&] {
        LoadOptions bad;
        bad.resolution_m = -1;
        (void)load_world(mesh, bad);
      },
      {"resolution", "-1", "> 0"}));
}

TEST(FitGrid, CoversBoundsPlusMargin) {
  Aabb b;
  b.extend(Vec3(0, 0, 0));
  b.extend(Vec3(2, 1.1, 0));
  const GridSpec g = fit_grid(b, 0.1, 1.0, "t");
  EXPECT_EQ(g.origin_m, Vec3(-1, -1, -1));
  // 4 m and 3.1 m at 0.1 m must not gain a cell to rounding; a flat axis still gets 2 m.
  EXPECT_EQ(g.size_cells, (std::array<std::int32_t, 3>{40, 31, 20}));
  EXPECT_EQ(fit_grid(b, 0.3, 0.0, "t").size_cells, (std::array<std::int32_t, 3>{7, 4, 1}));
}

TEST(FitGrid, RejectsBadInput) {
  Aabb b;
  b.extend(Vec3(0, 0, 0));
  EXPECT_TRUE(FailsWith([&] { (void)fit_grid(b, 0.0, 1.0, "src.yaml"); },
                        {"src.yaml", "resolution_m = 0", "> 0"}));
  EXPECT_TRUE(FailsWith([&] { (void)fit_grid(Aabb{}, 0.5, 1.0, "src.yaml"); },
                        {"src.yaml", "nothing to fit"}));
  EXPECT_TRUE(
      FailsWith([&] { (void)fit_grid(b, 1e-12, 1.0, "src.yaml"); }, {"src.yaml", "coarser"}));
}

TEST(DefaultMeshResolution, NiceValues) {
  auto res = [](double side) {
    Aabb b;
    b.extend(Vec3::Zero());
    b.extend(Vec3(side, side / 2, 0));
    return default_mesh_resolution(b);
  };
  EXPECT_DOUBLE_EQ(res(1.0), 0.01);   // floor of 1 cm
  EXPECT_DOUBLE_EQ(res(10.0), 0.05);  // 0.039 -> 0.05
  EXPECT_DOUBLE_EQ(res(100.0), 0.5);  // 0.39 -> 0.5
  EXPECT_DOUBLE_EQ(res(40.0), 0.2);   // 0.156 -> 0.2
  EXPECT_DOUBLE_EQ(res(256.0), 1.0);  // exact
}

TEST_F(SceneTest, DuplicateAndNonTextKeysAreErrors) {
  EXPECT_TRUE(FailsWith([&] { load("floor: false\n"); }, {"scene.yaml", "'floor'", "twice"}));
  EXPECT_TRUE(FailsWith([&] { load("? [a, b]\n: 1\n"); }, {"scene.yaml", "not a field name"}));
}

}  // namespace
}  // namespace groundstar::worlds
