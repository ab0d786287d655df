// `groundstar bench sim`: how much faster than real time a mission simulates, headless, on
// one core (the physics is single-threaded by design: determinism).

#include "bench_sim.hpp"

#include <algorithm>
#include <cstdio>

#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/worlds/scene.hpp"

namespace groundstar::cli {

BenchMission plan_bench_mission(const std::string& scene, const std::string& vehicle,
                                const std::string& bench) {
  BenchMission m{worlds::load_world(scene), {}, {}};
  m.vehicle = vehicles::resolve_vehicle(
      !vehicle.empty() ? vehicle : (m.world.vehicle.empty() ? "ugv-small" : m.world.vehicle));
  sim::require_simulable(m.vehicle);
  if (!m.world.start_m || !m.world.goal_m) {
    throw InputError(m.world.source + ": " + bench + " needs a scene with start_m and goal_m");
  }
  const auto map = planner::PlanningMap::build(m.world);
  m.plan = planner::plan(map, *m.world.start_m, *m.world.goal_m, m.vehicle.limits, {});
  if (m.plan.status != planner::PlanStatus::kOk) {
    throw InputError(m.world.source + ": no path for " + m.vehicle.name + " (" +
                     std::string(planner::to_string(m.plan.status)) + "): nothing for " + bench);
  }
  return m;
}

int run_sim_bench(const SimBenchArgs& args) {
  if (args.repeat < 1 || args.repeat > 1000) {
    throw InputError("--repeat = " + std::to_string(args.repeat) + ": must be in 1..1000");
  }
  const BenchMission mission = plan_bench_mission(args.scene, args.vehicle, "bench sim");
  const worlds::World& world = mission.world;
  // Measured once here, not in every run (the runs' wall times never included it).
  const vehicles::VehicleSpec vehicle = sim::with_effective_track(mission.vehicle);
  const planner::PlanResult& plan = mission.plan;
  const sim::MissionPath path = sim::MissionPath::from_draped(plan.path);

  nlohmann::json records = nlohmann::json::array();
  std::printf(
      "groundstar bench sim: %s, %s, %.1f m path with %zu climbs; medians of %d runs, "
      "one core, step %.5f s\n",
      world.source.c_str(), vehicle.name.c_str(), plan.path.length_m, path.climbs.size(),
      args.repeat, sim::SimParams{}.time_step_s);
  std::printf("%-16s %-10s %10s %10s %12s %14s\n", "collision", "outcome", "sim [s]", "wall [s]",
              "steps/s", "real-time x");
  for (const bool boxes : {true, false}) {
    sim::SimParams params;
    params.box_primitives = boxes;
    std::vector<double> walls;
    sim::MissionReport last;
    for (int i = 0; i < args.repeat; ++i) {
      last = sim::run_mission(world, vehicle, path, params);
      walls.push_back(last.wall_time_s);
    }
    std::sort(walls.begin(), walls.end());
    const double wall = walls[walls.size() / 2];
    const double rtf = wall > 0 ? last.sim_time_s / wall : 0.0;
    const char* name = boxes ? "boxes + mesh" : "mesh only";
    std::printf("%-16s %-10s %10.2f %10.3f %12.0f %14.0f\n", name,
                std::string(sim::to_string(last.outcome)).c_str(), last.sim_time_s, wall,
                double(last.steps) / wall, rtf);
    nlohmann::json j = experiment::report_to_json(last);
    j["collision"] = name;
    j["scene"] = world.source;
    j["vehicle"] = vehicle.name;
    j["repeat"] = args.repeat;
    j["median_wall_time_s"] = wall;
    j["real_time_factor"] = rtf;
    records.push_back(j);
  }
  if (!args.json.empty()) write_file_atomic(args.json, records.dump(1) + "\n");
  return kExitOk;
}

}  // namespace groundstar::cli
