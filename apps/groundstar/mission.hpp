#pragma once
// Turns CLI arguments into what the planner needs: a World, a vehicle, settings, endpoints.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "groundstar/common/progress.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"

namespace groundstar::cli {

/// Options shared by commands that plan.
struct MissionArgs {
  std::string scene;
  std::string vehicle;  // empty: the scene's, else paper-robot
  std::optional<std::string> planner, constraints, heuristic, penalty, neighbors, up;
  std::optional<double> alpha, resolution_m, heuristic_weight;
  std::optional<std::string> start, goal;  // "X,Y,Z"
  std::uint64_t seed = 1;                  // built-in scenes
  int threads = 0;                         // 0: all cores
  bool quiet = false;                      // no progress on stderr
};

struct Mission {
  worlds::World world;
  vehicles::VehicleSpec vehicle;
  planner::PlannerParams params;
  Vec3 start_m = Vec3::Zero();
  Vec3 goal_m = Vec3::Zero();
  std::uint64_t seed = 1;
  int threads = 0;
};

/// Accepts a seed: a whole number from 0 to 10^19 (no wrap-around of larger ones).
CLI::Validator seed_validator();

/// Registers SCENE and the planning flags shared by every command that plans.
void add_mission_options(CLI::App& cmd, MissionArgs& args);

/// Loads and checks everything; throws InputError for bad input. `progress` (may be null)
/// reports a slow load.
Mission load_mission(const MissionArgs& args, Progress* progress = nullptr);

/// How to build the mission's map: its threads, `progress` (may be null).
planner::MapOptions map_options(const Mission& mission, Progress* progress);

/// Progress on stderr for long work, silent with --quiet.
Progress make_progress(const MissionArgs& args);

/// Parses "X,Y,Z" (metres). Throws InputError naming `what`.
Vec3 parse_point(const std::string& text, const std::string& what);

}  // namespace groundstar::cli
