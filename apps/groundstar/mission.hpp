#pragma once
// Turns CLI arguments into what the planner needs: a World, a vehicle, settings, endpoints.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/common/progress.hpp"
#include "groundstar/planner/check.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"
#include "output.hpp"

namespace groundstar::cli {

/// Options shared by commands that plan.
struct MissionArgs {
  std::string scene;
  std::string vehicle;  // empty: the scene's, else paper-robot
  std::optional<std::string> planner, constraints, heuristic, penalty, neighbors, up;
  std::optional<std::string> heading;  // "on" | "off": the heading-aware stage
  std::optional<double> alpha, resolution_m, heuristic_weight;
  std::optional<double> coarse_resolution_m, corridor_m, window_m;  // hierarchical planner
  std::optional<std::string> start, goal;                           // "X,Y,Z"
  std::uint64_t seed = 1;                                           // built-in scenes
  int threads = 0;                                                  // 0: all cores
  bool quiet = false;                                               // no progress on stderr
  std::vector<std::string> allow_dirs;  // --allow-dir: more folders a scene may read
  bool mkdir = false;                   // --mkdir: create the folders of outputs
  std::string memory_limit;             // --memory-limit: "2G" (default), "512M"
};

/// "4G", "512M", "2048K" or plain bytes -> bytes. Throws InputError naming `flag`.
std::uint64_t parse_bytes(const std::string& text, const std::string& flag);

struct Mission {
  worlds::World world;
  vehicles::VehicleSpec vehicle;
  planner::PlannerParams params;
  Vec3 start_m = Vec3::Zero();
  Vec3 goal_m = Vec3::Zero();
  std::uint64_t seed = 1;
  int threads = 0;
  std::uint64_t memory_limit_bytes = planner::MapOptions{}.memory_limit_bytes;
  /// Why the planner is not the one asked for (a map one level cannot hold), else empty.
  std::string planner_note;
};

/// Plans the mission with its planner (hierarchical plans voxelise their own maps); `check`
/// (may be null) gets the hierarchical planner's self-checks. `progress` may be null.
planner::PlanResult plan_mission(const Mission& mission, Progress* progress,
                                 planner::CheckReport* check = nullptr);

/// An octree plan whose route could not be made drivable on a map too large for the grid
/// fallback (unsound_path) is planned again coarse-to-fine, whose fine windows have it;
/// any other result is returned as it is.
planner::PlanResult rescue_unsound(const Mission& mission, planner::PlanResult result,
                                   Progress* progress, planner::CheckReport* check = nullptr);

/// Accepts a seed: a whole number from 0 to 10^19 (no wrap-around of larger ones).
CLI::Validator seed_validator();

/// Registers SCENE and the planning flags shared by every command that plans.
void add_mission_options(CLI::App& cmd, MissionArgs& args);

/// --mkdir, for a command that writes files.
void add_mkdir_flag(CLI::App& cmd, bool& mkdir);

/// --allow-dir DIR (repeatable): a folder a scene's (or sweep's) files may lie in besides
/// its own.
void add_allow_dir_option(CLI::App& cmd, std::vector<std::string>& dirs);

/// The outputs of a mission command, with the files its arguments name as inputs (the
/// scene, a vehicle file); the world's own files are added by add_world_inputs().
OutputPlan mission_outputs(const MissionArgs& args);
void add_world_inputs(OutputPlan& outputs, const worlds::World& world);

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
