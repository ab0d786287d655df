#pragma once
// Turns CLI arguments into a mission (experiment::MissionSpec, then a loaded Mission).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/common/output_files.hpp"
#include "groundstar/common/progress.hpp"
#include "groundstar/experiment/mission.hpp"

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
  // A bare point-cloud file's cells (worlds::CloudOptions).
  std::optional<std::int64_t> min_points;
  std::optional<double> fill_depth_m, height_tolerance_m, voxel_filter_m;
};

/// "4G", "512M", "2048K" or plain bytes -> bytes. Throws InputError naming `flag`.
std::uint64_t parse_bytes(const std::string& text, const std::string& flag);

using experiment::Mission;
using experiment::plan_mission;
using experiment::PlanMissionOptions;

/// The flags as a typed spec: every string parsed (planner names, points, sizes) here, once.
/// Throws InputError naming the flag and the value.
experiment::MissionSpec to_spec(const MissionArgs& args);

/// How the CLI's messages name a spec's fields: by their flags.
const experiment::SpecNames& flag_names();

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

/// Loads and checks everything (to_spec, then experiment::load_mission with flag_names());
/// throws InputError for bad input. `progress` (may be null) reports a slow load.
Mission load_mission(const MissionArgs& args, Progress* progress = nullptr);

/// Progress on stderr for long work, silent with --quiet.
Progress make_progress(const MissionArgs& args);

/// Parses "X,Y,Z" (metres). Throws InputError naming `what`.
Vec3 parse_point(const std::string& text, const std::string& what);

}  // namespace groundstar::cli
