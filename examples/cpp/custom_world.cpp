// Build a world in code (a floor, a kerb the vehicle can climb and a wall it cannot), plan
// across it and check, with physics, that the planned climb is driven.
//
//   custom_world        Exit status: 0 the vehicle climbed the kerb and reached the goal.

#include <cstdio>
#include <string>

#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/world.hpp"

namespace gs = groundstar;

int main() {
  const gs::vehicles::VehicleSpec vehicle = gs::vehicles::builtin_vehicle("ugv-small");

  // 12 x 6 m at 2 cm cells, on a floor. Across the middle: a kerb at half the vehicle's step
  // limit, with a wall too tall to climb on either side of it, so the only route climbs.
  gs::worlds::World world;
  world.name = "kerb";
  world.source = "example:custom_world";
  world.floor = true;
  world.grid.origin_m = gs::Vec3::Zero();
  world.grid.resolution_m = 0.02;
  world.grid.size_cells = {600, 300, 50};
  const double kerb_m = 0.5 * vehicle.limits.max_step_m;
  world.add_box({6.0, 3.0, kerb_m / 2}, {1.0, 6.0, kerb_m}, 0.0, "kerb");
  world.add_box({6.0, 0.75, 0.4}, {1.0, 1.5, 0.8}, 0.0, "wall south");
  world.add_box({6.0, 5.25, 0.4}, {1.0, 1.5, 0.8}, 0.0, "wall north");
  world.start_m = gs::Vec3(1.5, 3.0, 0.0);
  world.goal_m = gs::Vec3(10.5, 3.0, 0.0);

  const gs::planner::PlanningMap map = gs::planner::PlanningMap::build(world);
  const gs::planner::PlanResult plan =
      gs::planner::plan(map, *world.start_m, *world.goal_m, vehicle.limits, {});
  std::printf("plan     %s, %.2f m, %zu climbs\n", std::string(to_string(plan.status)).c_str(),
              plan.path.length_m, plan.path.climbs.size());
  if (plan.status != gs::planner::PlanStatus::kOk || plan.path.climbs.empty()) return 1;

  const gs::sim::MissionReport report = gs::sim::run_mission(
      world, vehicle, gs::sim::MissionPath::from_draped(plan.path), gs::sim::SimParams{});
  std::printf("sim      %s (%s)\n", std::string(to_string(report.outcome)).c_str(),
              report.reason.c_str());
  bool climbed = !report.climbs.empty();
  for (const gs::sim::ClimbVerdict& c : report.climbs) {
    std::printf("climb    %.3f m: %s\n", c.planned_height_m,
                std::string(to_string(c.outcome)).c_str());
    climbed = climbed && c.outcome == gs::sim::ClimbOutcome::kClimbed;
  }
  return report.outcome == gs::sim::MissionOutcome::kReached && climbed ? 0 : 1;
}
