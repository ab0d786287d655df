#pragma once
// The simulation benchmark behind `groundstar bench sim`.

#include <string>

#include "commands.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::cli {

struct SimBenchArgs {
  std::string scene = "yard";
  std::string vehicle;  // empty: the scene's
  int repeat = 5;
  std::string json;
};

/// The mission a bench drives: the scene, its vehicle (`vehicle` if given, else the scene's,
/// else ugv-small) and the plan from its start to its goal.
struct BenchMission {
  worlds::World world;
  vehicles::VehicleSpec vehicle;
  planner::PlanResult plan;
};

/// Throws InputError when the vehicle cannot be simulated, or naming the scene when it has
/// no start and goal or no path between them; `bench` names the benchmark ("bench sim").
BenchMission plan_bench_mission(const std::string& scene, const std::string& vehicle,
                                const std::string& bench);

/// Plans the scene's mission once, simulates it `repeat` times with exact boxes and with
/// the mesh alone, prints the real-time factor. Returns the exit code.
int run_sim_bench(const SimBenchArgs& args);

}  // namespace groundstar::cli
