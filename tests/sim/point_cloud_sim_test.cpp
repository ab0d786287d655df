// A world scanned as a point cloud plans and drives as its mesh does.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/point_cloud.hpp"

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

TEST(PointCloudPhysics, AStepScannedAsACloudGetsTheMeshsPlanAndClimbVerdict) {
  const vehicles::VehicleSpec ugv = vehicles::resolve_vehicle("ugv-small");
  // 5 cm: within the step limit, climbed; 12 cm: over it and over what the wheels climb,
  // planned only under the paper's soft constraint, and failed either way.
  for (const auto& [scene, constraints, verdict] :
       {std::tuple{"step:0.05", planner::Constraints::kHard, ClimbOutcome::kClimbed},
        std::tuple{"step:0.12", planner::Constraints::kSoft, ClimbOutcome::kFailed}}) {
    const worlds::World mesh = worlds::builtin_scene(scene);
    const Driven a = plan_and_drive(mesh, ugv, constraints);
    for (const std::uint64_t seed : {1u}) {
      const worlds::World cloud = as_cloud(mesh, seed);
      ASSERT_GT(cloud.points.size(), 1000u);
      const Driven b = plan_and_drive(cloud, ugv, constraints);
      ASSERT_EQ(a.plan.status, planner::PlanStatus::kOk) << scene;
      ASSERT_EQ(b.plan.status, planner::PlanStatus::kOk) << scene << " seed " << seed;
      // The same climbs, and a length within 1 % (the target).
      ASSERT_EQ(a.plan.path.climbs.size(), b.plan.path.climbs.size()) << scene;
      for (std::size_t i = 0; i < a.plan.path.climbs.size(); ++i) {
        EXPECT_DOUBLE_EQ(a.plan.path.climbs[i].height_m, b.plan.path.climbs[i].height_m);
      }
      EXPECT_NEAR(b.plan.path.length_m, a.plan.path.length_m, 0.01 * a.plan.path.length_m) << scene;
      // Physics on the cloud's cells judges the climb as on the mesh.
      ASSERT_EQ(a.report.climbs.size(), b.report.climbs.size()) << scene;
      for (std::size_t i = 0; i < a.report.climbs.size(); ++i) {
        EXPECT_EQ(a.report.climbs[i].outcome, verdict) << scene;
        EXPECT_EQ(b.report.climbs[i].outcome, verdict) << scene << " seed " << seed;
      }
      EXPECT_EQ(a.report.outcome, b.report.outcome)
          << scene << " seed " << seed << ": " << b.report.reason;
    }
  }
}

}  // namespace
}  // namespace groundstar::sim
