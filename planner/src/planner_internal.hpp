#pragma once
// Helpers the planner's source files share; not part of the library's interface.

#include <chrono>
#include <optional>
#include <string>

#include "groundstar/planner/detail/graphs.hpp"
#include "groundstar/planner/detail/search.hpp"
#include "groundstar/planner/limits.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::planner::detail {

inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// "source: map of 20 x 30 x 10 cells", the start of every size error.
std::string map_of(const std::string& source, const worlds::GridSpec& g);

/// The footprint radius in cells when the vehicle needs a mask: under half a cell it covers
/// only the node's own column, which the clearance check already keeps free.
std::optional<double> footprint_radius_cells(const PlanningMap& map,
                                             const vehicles::PlannerLimits& limits);

/// The start or goal `p` checked on `map` for a vehicle with `limits` (the search's): the
/// cell it stands on, or the nearest valid one within tolerance_m. Throws InputError naming
/// `name` ("start", "goal") when outside the map or with no valid cell near.
Endpoint resolve_endpoint(const PlanningMap& map, const CellLimits& limits, const Vec3& p,
                          double tolerance_m, const std::string& name);

/// What a search with `constraints` enforces, from the vehicle's limits on the map.
CellLimits search_limits(Constraints constraints, const CellLimits& vehicle);

/// PlanningMap::build on `grid` (world.grid, a crop of it at its resolution, or a coarser
/// grid over it), with the columns `mask` closes (may be null) occupied top to bottom. With
/// `crop_headroom_cells` >= 0 the map keeps only the band of z its open columns' surfaces
/// need: from a cell under the lowest to this many cells over the highest (its grid's
/// origin moves up by what is cut below).
PlanningMap build_map(const worlds::World& world, const worlds::GridSpec& grid,
                      const worlds::ColumnMask* mask, const MapOptions& options,
                      std::int32_t crop_headroom_cells = -1);

/// build_map() of a crop of the world's grid, from `voxelizer`'s tiles.
PlanningMap build_map(const worlds::World& world, worlds::TiledVoxelizer& voxelizer,
                      const worlds::GridSpec& grid, const worlds::ColumnMask* mask,
                      const MapOptions& options, std::int32_t crop_headroom_cells = -1);

/// What both build_map()s do with the columns voxelised since `t0`.
PlanningMap finish_map(const worlds::World& world, worlds::ColumnOccupancy columns,
                       std::chrono::steady_clock::time_point t0, const worlds::ColumnMask* mask,
                       const MapOptions& options, std::int32_t crop_headroom_cells);

/// `map` with the columns `closed` marks (set in its `open` bits: the grid's size) occupied
/// top to bottom, its octree rebuilt (`threads`). Preconditions: `closed` has map's columns.
PlanningMap close_columns(const PlanningMap& map, const worlds::ColumnMask& closed, int threads);

/// The vehicle's width on `map` as plan() uses it with hard limits (walls dilated by
/// footprint_radius_m); empty when it plans as a point (a radius under half a cell).
std::optional<FootprintMask> make_footprint(const PlanningMap& map,
                                            const vehicles::PlannerLimits& limits, int threads);

/// The wall cells of `map` for the vehicle's step (a FootprintMask of radius 0).
FootprintMask make_walls(const PlanningMap& map, const vehicles::PlannerLimits& limits,
                         int threads);

/// plan() on `map` with what the vehicle was prepared with: `footprint` make_footprint's (null
/// for a point), `walls` make_walls' (null: built where the heading stage needs them). With
/// soft constraints `map` is the body space and `footprint` null.
PlanResult plan_on(const PlanningMap& map, const Vec3& start_m, const Vec3& goal_m,
                   const vehicles::PlannerLimits& limits, const PlannerParams& params,
                   const FootprintMask* footprint, const FootprintMask* walls);

/// The `reason` of a plan refused by the heading stage at `at` (metres) for `body`.
std::string too_narrow_reason(const Vec3& at, const BodyShape& body);

/// Two runs of the heading stage as one report: counts summed, the last run's route.
HeadingReport merged(const HeadingReport& a, const HeadingReport& b);

}  // namespace groundstar::planner::detail
