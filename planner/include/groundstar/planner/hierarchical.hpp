#pragma once
// Coarse-to-fine planning for maps one level cannot hold: a kilometre at the few centimetres
// a step limit needs. The octree planner routes over a coarse map of the whole world; fine
// maps are then voxelised only in a corridor around that route, one window of it at a time,
// and planned with the vehicle's real limits. Memory grows with the corridor, not the world.

#include <cstdint>

#include "groundstar/planner/check.hpp"
#include "groundstar/planner/planner.hpp"

namespace groundstar::planner {

/// The coarse map's cell as a multiple of world.grid's: params.coarse_resolution_m rounded
/// to a power of two (InputError when it is not one, within 1 %, or under 2), else the
/// smallest power of two from 2 to 64 whose map has at most kAutoCoarseColumns columns.
[[nodiscard]] std::int32_t coarse_factor(const worlds::GridSpec& fine, const PlannerParams& params);
inline constexpr std::uint64_t kAutoCoarseColumns = std::uint64_t{1} << 23;

/// Whether a single-level map of `grid` fits `memory_limit_bytes` by the peak a map and an
/// octree plan on it take per column (24 bytes on terrain-1km); the CLI plans larger maps
/// hierarchically unless told otherwise.
[[nodiscard]] bool single_level_fits(const worlds::GridSpec& grid,
                                     std::uint64_t memory_limit_bytes);

/// Plans from start to goal on `world` at world.grid's resolution (the fine level).
///  1. Coarse: the octree planner on the world voxelised at coarse_factor() times the cell,
///     with limits relaxed so that what the vehicle can drive at the fine level stays open
///     (a step rounded up a coarse cell, footprint and clearance shrunk by one). No route
///     there is PlanStatus::kCoarseNoPath.
///  2. Fine: windows of params.window_m along the coarse route, each voxelised only within
///     params.corridor_m / 2 of it (and cropped in z to its surfaces), planned with the
///     octree planner (grid fallback) and the real limits from where the last window's
///     route was committed to the route's point at the window's end; the first three
///     quarters of each window's route are kept. A window without a route is planned again
///     twice as wide, up to 4 times the corridor, its reasons in stats.levels; then the
///     plan fails with the fine window's status and `reason` says where.
/// The stats sum both levels (bytes: the largest held at once) and list them in `levels`.
/// With `check` not null, every window's octree and its piece of the path are checked
/// (check_octree, check_plan) and the reports added to it.
/// Start and goal are in metres, in the world frame; any constraints (hard, soft, soft+hard).
/// @throws InputError for a start or goal outside the map or with no valid cell near it (at
///   the coarse or the fine level).
[[nodiscard]] PlanResult plan_hierarchical(const worlds::World& world, const Vec3& start_m,
                                           const Vec3& goal_m,
                                           const vehicles::PlannerLimits& limits,
                                           const PlannerParams& params,
                                           const MapOptions& map_options = {},
                                           CheckReport* check = nullptr);

}  // namespace groundstar::planner
