#pragma once
// One mission as typed values, loaded, planned and driven: what `groundstar plan`, `sim`,
// `sweep` and the Python module share. The CLI turns its flags into a MissionSpec; a sweep
// turns each case into one; Python builds one from keyword arguments.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/common/progress.hpp"
#include "groundstar/planner/check.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/mission.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"

namespace groundstar::experiment {

/// What to load and how to plan it. Unset optionals take the scene's own settings (its
/// `planner:` section, start and goal), then the libraries' defaults.
struct MissionSpec {
  std::string scene;  ///< a built-in scene name, a scene file (.yaml) or a mesh file
  std::string
      vehicle;  ///< a built-in vehicle or a vehicle file; empty: the scene's, else paper-robot
  std::uint64_t seed = 1;                 ///< built-in generated scenes
  std::optional<double> resolution_m;     ///< re-fits the grid (> 0)
  std::optional<worlds::UpAxis> up_axis;  ///< a mesh file's up axis
  /// A bare point-cloud file's cells: worlds::CloudOptions' fields (none: its default).
  /// Refused for any other scene (a scene file sets them per cloud item).
  std::optional<std::uint32_t> min_points;
  std::optional<double> fill_depth_m, height_tolerance_m, voxel_filter_m;
  std::optional<Vec3> start_m, goal_m;  ///< metres; none: the scene's
  std::optional<planner::PlannerKind>
      planner;  ///< none: the scene's, hierarchical if one level cannot hold the map
  std::optional<planner::Constraints> constraints;
  std::optional<double> alpha;  ///< height penalty weight, [0, kMaxAlpha]
  std::optional<planner::Heuristic> heuristic;
  std::optional<double> heuristic_weight;  ///< weighted A*, >= 1
  std::optional<planner::PenaltyMode> penalty;
  std::optional<planner::NeighborMode> neighbors;
  std::optional<bool> heading;                                      ///< the heading-aware stage
  std::optional<double> coarse_resolution_m, corridor_m, window_m;  ///< hierarchical planner
  std::optional<double> max_step_m;      ///< replaces the vehicle's step limit (> 0)
  std::optional<double> max_step_scale;  ///< multiplies it (> 0; exclusive with max_step_m)
  int threads = 0;                       ///< voxelising, the octree, the vehicle; 0: all cores
  /// Refuse maps estimated above this before building them, and stop searches whose state
  /// grows past it; none: planner::MapOptions' default for maps, SearchParams' for searches.
  std::optional<std::uint64_t> memory_limit_bytes;
  std::vector<std::string> allow_dirs;  ///< more folders the scene's files may lie in
};

/// How messages name the spec's fields: the CLI gives its flags (`--alpha`), Python and
/// sweeps the field names (the defaults).
struct SpecNames {
  std::string resolution_m = "resolution_m";
  std::string start_m = "start_m";
  std::string goal_m = "goal_m";
  std::string alpha = "alpha";
  std::string heuristic_weight = "heuristic_weight";
  std::string coarse_resolution_m = "coarse_resolution_m";
  std::string corridor_m = "corridor_m";
  std::string window_m = "window_m";
  std::string max_step_m = "max_step_m";
  std::string max_step_scale = "max_step_scale";
  std::string memory_limit = "memory_limit_bytes";
  std::string planner = "planner";
  std::string min_points = "min_points";  // CloudOptions' fields
  std::string fill_depth_m = "fill_depth_m";
  std::string height_tolerance_m = "height_tolerance_m";
  std::string voxel_filter_m = "voxel_filter_m";
};

/// A loaded mission: immutable inputs of one plan (and its drive).
struct Mission {
  std::shared_ptr<const worlds::World> world;  ///< never null once loaded
  vehicles::VehicleSpec vehicle;               ///< with the spec's step-limit override applied
  planner::PlannerParams params;
  Vec3 start_m = Vec3::Zero();
  Vec3 goal_m = Vec3::Zero();
  std::uint64_t seed = 1;
  /// How the scene was read beyond its seed and cell size (a mesh file's up axis, a bare
  /// cloud's options), so a plan file can say (its `load` field) and a figure read it alike.
  std::optional<worlds::UpAxis> up_axis;
  worlds::CloudOptions cloud;
  int threads = 0;
  std::uint64_t memory_limit_bytes = planner::MapOptions{}.memory_limit_bytes;
  /// Why the planner is not the one asked for (a map one level cannot hold), or why its
  /// heuristic is inadmissible; else empty.
  std::string planner_note;
};

/// Loads the world and the vehicle and applies the spec. Throws InputError naming the file,
/// the field (as `names` says) and the value for anything wrong. `progress` may be null.
[[nodiscard]] Mission load_mission(const MissionSpec& spec, Progress* progress = nullptr,
                                   const SpecNames& names = {});

/// The same on a world already loaded (the spec's scene, seed, resolution and up axis are
/// not read): the vehicle is resolved, the scene's settings and the spec's applied.
[[nodiscard]] Mission make_mission(std::shared_ptr<const worlds::World> world,
                                   const MissionSpec& spec, const SpecNames& names = {});
/// As above with a vehicle already resolved (the spec's `vehicle` is not read).
[[nodiscard]] Mission make_mission(std::shared_ptr<const worlds::World> world,
                                   vehicles::VehicleSpec vehicle, const MissionSpec& spec,
                                   const SpecNames& names = {});

/// How the mission's map is built: its threads and memory limit, `progress` (may be null).
[[nodiscard]] planner::MapOptions map_options(const Mission& mission, Progress* progress);

/// What a plan of a mission may reuse, and where it reports.
struct PlanMissionOptions {
  Progress* progress = nullptr;
  /// Gets the hierarchical planner's self-checks; may be null.
  planner::CheckReport* check = nullptr;
  /// A map of the mission's world to plan on; null: one is built for the plan.
  const planner::PlanningMap* map = nullptr;
  /// The mission's vehicle prepared on `map` (or on its own map) for the plan's constraints
  /// (PrepareOptions::for_plans); null: prepared for the plan.
  const planner::PreparedVehicle* vehicle = nullptr;
  /// Plan an unsound octree route again coarse-to-fine (rescue_unsound); false: return it.
  bool rescue = true;
};

/// Plans the mission as `groundstar plan` does: with its planner (hierarchical plans
/// voxelise their own windows), the turning outline checked along the route
/// (PlanResult::body), and an octree route that could not be made drivable on a map too
/// large for the grid fallback (kUnsoundPath) planned again coarse-to-fine. A result that
/// is not ok is a status, never an exception; bad endpoints throw InputError.
[[nodiscard]] planner::PlanResult plan_mission(const Mission& mission,
                                               const PlanMissionOptions& options = {});

/// An octree plan whose route could not be made drivable on a map too large for the grid
/// fallback (kUnsoundPath) planned again coarse-to-fine (fell_back_to_hierarchical), whose
/// fine windows have it; any other result as it is. Only options.progress and options.check
/// are used.
[[nodiscard]] planner::PlanResult rescue_unsound(const Mission& mission, planner::PlanResult result,
                                                 const PlanMissionOptions& options = {});

/// The physics settings of the mission's world (its `sim:` section). Throws InputError.
[[nodiscard]] sim::SimParams sim_params(const Mission& mission);

/// How drive() runs: its physics settings, what it writes besides the report, and a
/// steering measurement to reuse.
struct DriveOptions {
  std::optional<sim::SimParams> params;  ///< none: sim_params(mission)
  sim::SimOutputs outputs;               ///< telemetry, replay log (each may be null)
  /// The vehicle's effective track (sim::with_effective_track) when it is known already for
  /// these settings; none: measured for this drive.
  std::optional<double> effective_track_m;
};

/// Drives `path` (a plan of the mission, or one read from a file) in the Bullet simulation
/// and judges every planned climb and drop (sim::run_mission). Throws InputError for a
/// vehicle that cannot be simulated or a bad `sim:` section.
[[nodiscard]] sim::MissionReport drive(const Mission& mission, const sim::MissionPath& path,
                                       const DriveOptions& options = {});

}  // namespace groundstar::experiment
