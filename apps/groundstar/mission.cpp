#include "mission.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"

namespace groundstar::cli {

Vec3 parse_point(const std::string& text, const std::string& what) {
  const auto bad = [&] { return InputError(what + " = '" + text + "': expected X,Y,Z in metres"); };
  double v[3];
  std::size_t pos = 0;
  for (int n = 0; n < 3; ++n) {
    const std::size_t end = n < 2 ? text.find(',', pos) : text.size();
    if (end == std::string::npos) throw bad();
    const std::string part = text.substr(pos, end - pos);
    try {
      std::size_t used = 0;
      v[n] = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v[n])) throw bad();
    } catch (const std::logic_error&) {  // invalid_argument, out_of_range
      throw bad();
    }
    pos = end + 1;
  }
  return {v[0], v[1], v[2]};
}

CLI::Validator seed_validator() {
  return CLI::Validator(
      [](const std::string& v) {
        const bool ok =
            !v.empty() && v.size() <= 19 && v.find_first_not_of("0123456789") == std::string::npos;
        return ok ? std::string() : "'" + v + "' is not a whole number from 0 to 10^19";
      },
      "SEED");
}

void add_mission_options(CLI::App& cmd, MissionArgs& args) {
  cmd.add_option("scene", args.scene, kSceneHelp)->required();
  cmd.add_option("--planner", args.planner,
                 "grid | octree | hierarchical (default: octree, hierarchical on maps one level "
                 "cannot hold within --memory-limit)");
  cmd.add_option("--coarse-resolution", args.coarse_resolution_m,
                 "Hierarchical: the coarse map's cell in metres, 2, 4, 8, ... times "
                 "--resolution (default: chosen from the map's size)");
  cmd.add_option("--corridor-m", args.corridor_m,
                 "Hierarchical: the corridor's width around the coarse route (default 16 "
                 "coarse cells, at least 4 m)");
  cmd.add_option("--window-m", args.window_m,
                 "Hierarchical: the length of route each fine window plans (default 128 coarse "
                 "cells)");
  cmd.add_option("--constraints", args.constraints,
                 "hard | soft | soft+hard: the vehicle's limits, the paper's height penalty "
                 "alone, or both (default hard)");
  cmd.add_option("--alpha", args.alpha, "Height penalty weight (default 1)");
  cmd.add_option("--heuristic", args.heuristic, "manhattan | euclidean | octile");
  cmd.add_option("--heuristic-weight", args.heuristic_weight,
                 "Weighted A*: w >= 1, cost at most w times the optimum (default 1)");
  cmd.add_option("--penalty", args.penalty, "priority | accumulated");
  cmd.add_option("--neighbors", args.neighbors, "paper | complete (octree only)");
  cmd.add_option("--heading", args.heading,
                 "on | off: plan again with headings where the vehicle's turning outline does "
                 "not fit (default on)");
  cmd.add_option("--start", args.start, "Start X,Y,Z in metres");
  cmd.add_option("--goal", args.goal, "Goal X,Y,Z in metres");
  cmd.add_option("--resolution", args.resolution_m, "Cell size in metres (re-fits the grid)");
  cmd.add_option("--up", args.up, "Up axis of a mesh file: y | z");
  cmd.add_option("--min-points", args.min_points,
                 "A point-cloud file: points a cell needs, an outlier filter (default 1)");
  cmd.add_option("--fill-depth", args.fill_depth_m,
                 "A point-cloud file: solid this deep in metres under each surface; 0: none, "
                 "the scan's shell only (default: down to the map's bottom)");
  cmd.add_option("--height-tolerance", args.height_tolerance_m,
                 "A point-cloud file: heights this close in metres above a cell's face lie on "
                 "it (default 0)");
  cmd.add_option("--voxel-filter", args.voxel_filter_m,
                 "A point-cloud file: first one point (the centroid) per cube of this side in "
                 "metres (default 0: none)");
  cmd.add_option("--vehicle", args.vehicle, "Built-in vehicle name or vehicle file");
  cmd.add_option("--seed", args.seed, "Seed of a built-in (generated) scene (default 1)")
      ->check(seed_validator());
  cmd.add_option("--threads", args.threads,
                 "Threads for voxelising and building the map (default 0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd.add_flag("-q,--quiet", args.quiet, "No progress on stderr for long work");
  add_allow_dir_option(cmd, args.allow_dirs);
  add_mkdir_flag(cmd, args.mkdir);
  cmd.add_option("--memory-limit", args.memory_limit,
                 "Refuse maps estimated above this size before building them, and stop searches "
                 "before their state grows past it: 2G (default for maps), 512M, ...");
}

std::uint64_t parse_bytes(const std::string& text, const std::string& flag) {
  const auto bad = [&] {
    return InputError(flag + " = '" + files::echo(text) +
                      "': expected a size such as 4G, 512M or 65536 (bytes), from 1M to 1024G");
  };
  if (text.empty() || text.size() > 16) throw bad();
  std::uint64_t unit = 1;
  std::string digits = text;
  switch (std::toupper(static_cast<unsigned char>(text.back()))) {
    case 'K':
      unit = 1ull << 10;
      break;
    case 'M':
      unit = 1ull << 20;
      break;
    case 'G':
      unit = 1ull << 30;
      break;
    default:
      break;
  }
  if (unit > 1) digits.pop_back();
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) throw bad();
  const double bytes = std::stod(digits) * double(unit);
  if (bytes < double(1ull << 20) || bytes > double(1ull << 40)) throw bad();
  return static_cast<std::uint64_t>(bytes);
}

void add_mkdir_flag(CLI::App& cmd, bool& mkdir) {
  cmd.add_flag("--mkdir", mkdir, "Create missing folders of output files (else refused)");
}

void add_allow_dir_option(CLI::App& cmd, std::vector<std::string>& dirs) {
  cmd.add_option("--allow-dir", dirs,
                 "A folder the scene's files (meshes, materials, vehicle) may also lie in; "
                 "repeatable. Without it they must lie in the scene's own folder")
      ->check(CLI::ExistingDirectory)
      ->take_all();
}

OutputPlan mission_outputs(const MissionArgs& args) {
  OutputPlan outputs(args.mkdir);
  outputs.add_input(args.scene);
  if (!args.vehicle.empty()) outputs.add_input(args.vehicle);
  return outputs;
}

void add_world_inputs(OutputPlan& outputs, const worlds::World& world) {
  for (const auto& f : world.input_files) outputs.add_input(f);
}

Progress make_progress(const MissionArgs& args) {
  ProgressOptions o;
  o.enabled = !args.quiet;
  return Progress(o);
}

const experiment::SpecNames& flag_names() {
  static const experiment::SpecNames names = [] {
    experiment::SpecNames n;
    n.resolution_m = "--resolution";
    n.start_m = "--start X,Y,Z";
    n.goal_m = "--goal X,Y,Z";
    n.alpha = "--alpha";
    n.heuristic_weight = "--heuristic-weight";
    n.coarse_resolution_m = "--coarse-resolution";
    n.corridor_m = "--corridor-m";
    n.window_m = "--window-m";
    n.memory_limit = "--memory-limit";
    n.planner = "--planner";
    n.min_points = "--min-points";
    n.fill_depth_m = "--fill-depth";
    n.height_tolerance_m = "--height-tolerance";
    n.voxel_filter_m = "--voxel-filter";
    return n;
  }();
  return names;
}

experiment::MissionSpec to_spec(const MissionArgs& args) {
  experiment::MissionSpec spec;
  spec.scene = args.scene;
  spec.vehicle = args.vehicle;
  spec.seed = args.seed;
  spec.threads = args.threads;
  spec.allow_dirs = args.allow_dirs;
  if (!args.memory_limit.empty()) {
    spec.memory_limit_bytes = parse_bytes(args.memory_limit, "--memory-limit");
  }
  spec.resolution_m = args.resolution_m;
  if (args.min_points) {
    if (*args.min_points < 1 || *args.min_points > 1000000) {
      throw InputError("--min-points = " + std::to_string(*args.min_points) +
                       ": must be from 1 to 10^6");
    }
    spec.min_points = std::uint32_t(*args.min_points);
  }
  spec.fill_depth_m = args.fill_depth_m;
  spec.height_tolerance_m = args.height_tolerance_m;
  spec.voxel_filter_m = args.voxel_filter_m;
  if (args.up) {
    if (*args.up == "y") {
      spec.up_axis = worlds::UpAxis::kY;
    } else if (*args.up == "z") {
      spec.up_axis = worlds::UpAxis::kZ;
    } else {
      throw InputError("--up = '" + *args.up + "': expected y or z");
    }
  }
  if (args.planner) spec.planner = planner::parse_planner_kind(*args.planner, "--planner");
  if (args.constraints) {
    spec.constraints = planner::parse_constraints(*args.constraints, "--constraints");
  }
  if (args.heuristic) spec.heuristic = planner::parse_heuristic(*args.heuristic, "--heuristic");
  spec.heuristic_weight = args.heuristic_weight;
  if (args.penalty) spec.penalty = planner::parse_penalty(*args.penalty, "--penalty");
  if (args.heading) {
    if (*args.heading != "on" && *args.heading != "off") {
      throw InputError("--heading = '" + *args.heading + "': expected on or off");
    }
    spec.heading = *args.heading == "on";
  }
  if (args.neighbors) spec.neighbors = planner::parse_neighbors(*args.neighbors, "--neighbors");
  spec.coarse_resolution_m = args.coarse_resolution_m;
  spec.corridor_m = args.corridor_m;
  spec.window_m = args.window_m;
  spec.alpha = args.alpha;
  if (args.start) spec.start_m = parse_point(*args.start, "--start");
  if (args.goal) spec.goal_m = parse_point(*args.goal, "--goal");
  return spec;
}

Mission load_mission(const MissionArgs& args, Progress* progress) {
  return experiment::load_mission(to_spec(args), progress, flag_names());
}

}  // namespace groundstar::cli
