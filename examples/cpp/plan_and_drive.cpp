// Load a scene, plan a route for a vehicle, drive it with the physics vehicle and print what
// happened at every climb.
//
//   plan_and_drive [SCENE [VEHICLE]]     (defaults: the built-in yard, ugv-small)
//
// SCENE is a scene file, a mesh file or a built-in scene name; VEHICLE a built-in vehicle or a
// vehicle file. Exit status: 0 reached the goal, 1 did not, 2 bad input.

#include <cstdio>
#include <exception>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"

namespace gs = groundstar;

int main(int argc, char** argv) {
  const std::string scene = argc > 1 ? argv[1] : "yard";
  const std::string vehicle_name = argc > 2 ? argv[2] : "ugv-small";
  try {
    const gs::worlds::World world = gs::worlds::load_world(scene);
    if (!world.start_m || !world.goal_m) {
      std::fprintf(stderr, "error: %s has no start and goal\n", world.source.c_str());
      return 2;
    }
    const gs::vehicles::VehicleSpec vehicle = gs::vehicles::resolve_vehicle(vehicle_name);

    // The map is built once; the vehicle's limits are bound to it once; then any number of
    // plans (here two penalty weights) share both.
    const gs::planner::PlanningMap map = gs::planner::PlanningMap::build(world);
    const gs::planner::PreparedVehicle prepared(map, vehicle.limits);
    gs::planner::PlannerParams params;
    gs::planner::PlanResult best;
    for (const double alpha : {1.0, 5.0}) {
      params.search.alpha = alpha;
      gs::planner::PlanResult r =
          gs::planner::plan(prepared, *world.start_m, *world.goal_m, params);
      std::printf("plan     alpha %.0f: %s, %.2f m, %zu climbs, %llu expanded\n", alpha,
                  std::string(to_string(r.status)).c_str(), r.path.length_m, r.path.climbs.size(),
                  static_cast<unsigned long long>(r.stats.expanded));
      if (alpha == 1.0) best = std::move(r);
    }
    if (best.status != gs::planner::PlanStatus::kOk) {
      std::printf("no route: %s\n", best.reason.c_str());
      return 1;
    }

    const gs::sim::MissionReport report = gs::sim::run_mission(
        world, vehicle, gs::sim::MissionPath::from_draped(best.path), gs::sim::SimParams{});
    std::printf("sim      %s in %.1f s (%s)\n", std::string(to_string(report.outcome)).c_str(),
                report.sim_time_s, report.reason.c_str());
    for (const gs::sim::ClimbVerdict& c : report.climbs) {
      std::printf("climb    at %.2f m, %.3f m high: %s\n", c.at_m, c.planned_height_m,
                  std::string(to_string(c.outcome)).c_str());
    }
    return report.outcome == gs::sim::MissionOutcome::kReached ? 0 : 1;
  } catch (const gs::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
