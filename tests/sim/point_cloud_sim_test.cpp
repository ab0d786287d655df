// A world scanned as a point cloud, or written as an OctoMap and read back, plans and drives
// as its mesh does.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>

#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/octomap.hpp"
#include "groundstar/worlds/point_cloud.hpp"
#include "groundstar/worlds/raster.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::sim {
namespace {

// The same scene with its obstacles as a scan (points on every triangle, many per cell, a
// millimetre of noise) instead of triangles; the floor stays the plane under the map.
worlds::World as_cloud(const worlds::World& mesh_world, std::uint64_t seed) {
  worlds::World w = mesh_world;
  w.mesh = {};
  w.parts.clear();
  w.boxes.clear();
  worlds::SurfaceSampleOptions o;
  // About twenty points per cell of the map's top faces, a millimetre of noise.
  o.points_per_m2 = 20.0 / (mesh_world.grid.resolution_m * mesh_world.grid.resolution_m);
  o.noise_m = 0.001;
  o.seed = seed;
  o.floor = false;
  // Heights within 5 mm (the noise's 5 sigma) above a cell's face count as on it.
  w.add_points(worlds::sample_surface(mesh_world, o), "scan of " + mesh_world.source, 1,
               std::numeric_limits<double>::infinity(), 0.005);
  return w;
}

// The same scene as the .bt `groundstar export` writes of it (its voxelisation, the floor a
// layer of occupied cells under the grid) read back: blocks, no triangles, no floor plane;
// or (`floor_plane`) on the mesh's own grid over its floor plane, the floor's layer under it.
worlds::World as_octomap(const worlds::World& mesh_world, bool floor_plane = false) {
  worlds::OctoMapWriteOptions wo;
  wo.floor = mesh_world.floor;
  const std::string bt =
      worlds::octomap_bytes(worlds::voxelize_columns(mesh_world), /*binary=*/true, wo);
  worlds::World w = mesh_world;
  w.mesh = {};
  w.parts.clear();
  w.boxes.clear();
  w.blocks = worlds::parse_octomap(bt, "step.bt").blocks;
  if (!floor_plane) {
    w.floor = false;
    w.grid.origin_m.z() -= w.grid.resolution_m;  // the floor's layer
    ++w.grid.size_cells[2];
  }
  return w;
}

// The same scene as the elevation raster `groundstar export` writes of it (the top of each
// column at its centre, the map's own cells) read back: a height field, nothing else.
worlds::World as_raster(const worlds::World& mesh_world, const std::filesystem::path& file) {
  worlds::RasterWriteOptions ro;
  ro.floor = mesh_world.floor;
  worlds::write_raster(file, worlds::voxelize_columns(mesh_world), ro);
  worlds::World w = mesh_world;
  w.mesh = {};
  w.parts.clear();
  w.boxes.clear();
  w.floor = false;
  w.fields.push_back(worlds::read_raster(file, files::Reach::of_file(file), file.string()));
  // Columns between samples, as a fitted grid has them (each column one quad of the
  // surface), and ground under the floor's height.
  const double r = w.grid.resolution_m;
  w.grid.origin_m += Vec3(0.5 * r, 0.5 * r, -0.5);
  w.grid.size_cells[2] += int(std::lround(0.5 / r));
  return w;
}

struct Driven {
  planner::PlanResult plan;
  MissionReport report;
};

Driven plan_and_drive(const worlds::World& world, const vehicles::VehicleSpec& vehicle,
                      planner::Constraints constraints) {
  const planner::PlanningMap map = planner::PlanningMap::build(world);
  planner::PlannerParams params;
  params.constraints = constraints;
  params.search.alpha = 0.0;
  Driven d;
  d.plan = planner::plan(map, *world.start_m, *world.goal_m, vehicle.limits, params);
  if (d.plan.status == planner::PlanStatus::kOk) {
    d.report = run_mission(world, vehicle, MissionPath::from_draped(d.plan.path), SimParams{});
  }
  return d;
}

struct Case {
  const char* scene;
  planner::Constraints constraints;
  ClimbOutcome verdict;  // every climb's
};

// Plans and drives step:0.05 (within the step limit: climbed) and step:0.12 (over it and
// over what the wheels climb: planned only under the paper's soft constraint, and failed),
// or `cases`, as meshes and as `convert` makes them: the same climbs, a length within 1 % (the
// issue's target), the same verdicts from physics on the converted map's cells.
template <class Convert>
void expect_the_meshs_plan_and_verdicts(
    Convert&& convert, std::initializer_list<Case> cases = {
                           {"step:0.05", planner::Constraints::kHard, ClimbOutcome::kClimbed},
                           {"step:0.12", planner::Constraints::kSoft, ClimbOutcome::kFailed}}) {
  const vehicles::VehicleSpec ugv = vehicles::resolve_vehicle("ugv-small");
  for (const auto& [scene, constraints, verdict] : cases) {
    const worlds::World mesh = worlds::builtin_scene(scene);
    const Driven a = plan_and_drive(mesh, ugv, constraints);
    const worlds::World other = convert(mesh);
    ASSERT_TRUE(other.mesh.empty());
    const Driven b = plan_and_drive(other, ugv, constraints);
    ASSERT_EQ(a.plan.status, planner::PlanStatus::kOk) << scene;
    ASSERT_EQ(b.plan.status, planner::PlanStatus::kOk) << scene;
    ASSERT_EQ(a.plan.path.climbs.size(), b.plan.path.climbs.size()) << scene;
    for (std::size_t i = 0; i < a.plan.path.climbs.size(); ++i) {
      EXPECT_NEAR(a.plan.path.climbs[i].height_m, b.plan.path.climbs[i].height_m, 1e-9);
    }
    EXPECT_NEAR(b.plan.path.length_m, a.plan.path.length_m, 0.01 * a.plan.path.length_m) << scene;
    ASSERT_EQ(a.report.climbs.size(), b.report.climbs.size()) << scene;
    for (std::size_t i = 0; i < a.report.climbs.size(); ++i) {
      EXPECT_EQ(a.report.climbs[i].outcome, verdict) << scene;
      EXPECT_EQ(b.report.climbs[i].outcome, verdict) << scene;
    }
    EXPECT_EQ(a.report.outcome, b.report.outcome) << scene << ": " << b.report.reason;
  }
}

TEST(PointCloudPhysics, AStepScannedAsACloudGetsTheMeshsPlanAndClimbVerdict) {
  expect_the_meshs_plan_and_verdicts([](const worlds::World& mesh) {
    worlds::World cloud = as_cloud(mesh, 1);
    EXPECT_GT(cloud.points.size(), 1000u);
    return cloud;
  });
}

TEST(OctoMapPhysics, AStepWrittenAsAnOctoMapGetsTheMeshsPlanAndClimbVerdict) {
  expect_the_meshs_plan_and_verdicts([](const worlds::World& mesh) {
    worlds::World map = as_octomap(mesh);
    EXPECT_GT(map.blocks.size(), 100u);
    return map;
  });
}

TEST(OctoMapPhysics, TheYardWrittenAsAnOctoMapGetsTheMeshsClimbsAndIsDriven) {
  // And ramp:20 at 1 cm (no climbs: its foot a kink no window's plane fits, its half's does).
  // The yard's 11 degree ramp arrives as a staircase of six one-cell rises (an OctoMap has no
  // slopes): read as a ramp, not as six climbs; its kerbs stay the mesh's two climbs, and
  // the vehicle drives them on the map's cells (a kerb failed on merged faces whose edges
  // passed a neighbour's corner, before those were split). On the mesh's own grid: the
  // octree's leaves follow the grid's origin, and one cell lower moves its route by 1.1 %
  // (the uniform grid's route by 0.03 %).
  expect_the_meshs_plan_and_verdicts(
      [](const worlds::World& mesh) { return as_octomap(mesh, /*floor_plane=*/true); },
      {{"yard", planner::Constraints::kHard, ClimbOutcome::kClimbed},
       {"ramp:20", planner::Constraints::kHard, ClimbOutcome::kClimbed}});
}

TEST(RasterPhysics, AStepWrittenAsARasterGetsTheMeshsPlanAndClimbVerdict) {
  // At the map's own 1 cm the kerb is a riser between two samples a centimetre apart; on
  // Bullet's height field as on the mesh.
  const auto file = std::filesystem::temp_directory_path() /
                    ("gs_raster_physics_" + std::to_string(::getpid()) + ".tif");
  expect_the_meshs_plan_and_verdicts([&](const worlds::World& mesh) {
    worlds::World dem = as_raster(mesh, file);
    EXPECT_EQ(dem.fields.size(), 1u);
    return dem;
  });
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace groundstar::sim
