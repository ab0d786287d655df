#pragma once
// The planner's front door: prepare a World once, then plan any number of missions on it.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/common/contracts.hpp"
#include "groundstar/common/progress.hpp"
#include "groundstar/planner/body.hpp"
#include "groundstar/planner/drape.hpp"
#include "groundstar/planner/footprint.hpp"
#include "groundstar/planner/heading.hpp"
#include "groundstar/planner/octree.hpp"
#include "groundstar/planner/search_params.hpp"
#include "groundstar/planner/surface_index.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/voxelizer.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::planner {

/// kHierarchical: coarse-to-fine (hierarchical.hpp): the octree planner on a coarse map of
/// the whole world, then on fine maps of a corridor around its route.
enum class PlannerKind { kGrid, kOctree, kHierarchical };
/// kUnsoundPath: the octree's route has an edge no fine-grid detour near it repairs, and the
/// map is too large for the grid planner to decide instead (the path is returned for
/// inspection, but must not be driven). kCoarseNoPath: the hierarchical planner's coarse map
/// has no route; a fine one may still exist (where a coarse cell closes a narrow gap).
enum class PlanStatus {
  kOk,
  kNoPath,
  kExpansionLimit,
  kTimeout,
  kUnsoundPath,
  kMemoryLimit,
  kCoarseNoPath
};
[[nodiscard]] std::string_view to_string(PlannerKind k);
[[nodiscard]] std::string_view to_string(PlanStatus s);

/// Larger weights drown g + h in rounding (float costs); refused as input.
inline constexpr double kMaxAlpha = 1e6;
inline constexpr double kMaxHeuristicWeight = 100.0;
/// coarse_resolution_m, corridor_m and window_m beyond this (metres) are units mistakes.
inline constexpr double kMaxHierarchyLength = 1e4;

/// Checks a heuristic weight: in [1, kMaxHeuristicWeight]. Throws InputError naming `what`.
[[nodiscard]] double check_heuristic_weight(double w, std::string_view what);

/// Why `heuristic` may overestimate on `planner`'s graph, so that a route comes out longer
/// than the shortest (weights aside); empty where it is admissible. Manhattan overestimates
/// every diagonal move (it is the paper's); octile is tight on the grid's 26 directions but
/// not on the octree's edges, which run in any direction.
[[nodiscard]] std::optional<std::string> inadmissible_because(PlannerKind planner,
                                                              Heuristic heuristic);

/// Every planner setting, with its default. Loaded from YAML by parse_planner_params only.
struct PlannerParams {
  PlannerKind planner = PlannerKind::kOctree;
  /// What the search enforces: the vehicle's limits (hard, the default), only the height
  /// penalty (soft, the paper's), or the penalty over limited ground (soft+hard).
  Constraints constraints = Constraints::kHard;
  /// The search's cost (alpha, heuristic and its weight, penalty) and limits (expansions,
  /// time, bytes: the grid planner refuses maps whose dense search state would exceed
  /// max_bytes, the octree planner maps whose per-leaf slots would).
  SearchParams search;
  NeighborMode neighbors = NeighborMode::kComplete;
  /// A start or goal that is not a valid cell moves to the nearest valid one within this.
  double snap_tolerance_m = 1.0;
  bool shortcut = true;  // smooth the draped path
  /// Hierarchical planner: the coarse map's cell (a power-of-two multiple of the fine one;
  /// 0: chosen from the map's size), the corridor's full width around the coarse route and
  /// the length of route each fine window plans (0: from the coarse cell).
  double coarse_resolution_m = 0.0;
  double corridor_m = 0.0;
  double window_m = 0.0;
  /// The heading-aware stage (hard constraints, vehicles with an outline): the route's
  /// stretches the turning body does not fit are planned again with headings.
  HeadingParams heading;
  /// Worker threads for the per-plan footprint mask (0: all cores); never changes the plan.
  int threads = 0;
};

/// Parses a `planner:` mapping (YAML text) over `defaults`. Keys: planner, constraints, alpha,
/// heuristic, heuristic_weight, penalty, neighbors, max_expansions, timeout_ms,
/// snap_tolerance_m, shortcut, coarse_resolution_m, corridor_m, window_m, heading (bool: the
/// heading-aware stage).
/// Throws InputError naming `source`, field and value.
[[nodiscard]] PlannerParams parse_planner_params(const std::string& yaml_text,
                                                 const std::string& source,
                                                 PlannerParams defaults = {});
/// Parsers for single values (CLI flags); throw InputError naming `what`.
[[nodiscard]] PlannerKind parse_planner_kind(std::string_view s, std::string_view what);
[[nodiscard]] Heuristic parse_heuristic(std::string_view s, std::string_view what);
[[nodiscard]] PenaltyMode parse_penalty(std::string_view s, std::string_view what);
[[nodiscard]] NeighborMode parse_neighbors(std::string_view s, std::string_view what);
[[nodiscard]] Constraints parse_constraints(std::string_view s, std::string_view what);

struct MapOptions {
  /// Threads, progress and memory limits of the voxelisation; threads also build the octree.
  worlds::VoxelizeOptions voxelize;
  /// Build the octree (the grid planner alone does not need it).
  bool octree = true;
  /// Maps whose estimated size exceeds this are refused before anything is allocated.
  std::uint64_t memory_limit_bytes = std::uint64_t{2} << 30;
};

/// Where a map came from: its world's source, how long its columns took, and for a
/// body_space() map the footprint radius (cells) its occupancy was grown by.
struct MapOrigin {
  std::string source;
  double voxelize_ms = 0.0;
  double body_radius_cells = 0.0;  ///< 0 for the world as it is
};

/// The voxelised world (sparse, as column runs) with its surfaces and, when built with one,
/// its octree: built once, then shared (read only) by any number of plans. Never holds a
/// dense grid, so it scales with the surfaces, not the world's volume.
class PlanningMap {
 public:
  /// An empty map (no cells, no octree), to assign a built one to.
  PlanningMap() = default;
  /// A map of `surfaces` (its grid: their columns' spec). With `with_octree`, the octree of
  /// those columns is built on `threads` (0: all cores), reported to `progress` (may be null)
  /// and timed in octree_ms().
  PlanningMap(SurfaceIndex surfaces, MapOrigin origin, bool with_octree, int threads = 0,
              Progress* progress = nullptr);

  /// Voxelises `world` and builds the map.
  /// @throws InputError for a map the planner cannot hold (naming the limit and the value).
  [[nodiscard]] static PlanningMap build(const worlds::World& world,
                                         const MapOptions& options = {});

  [[nodiscard]] const worlds::GridSpec& grid() const { return grid_; }
  /// The occupancy and what stands on it.
  [[nodiscard]] const SurfaceIndex& surfaces() const { return surfaces_; }
  [[nodiscard]] bool has_octree() const { return octree_.has_value(); }
  /// @pre has_octree() (else ContractViolation): the map was built with MapOptions::octree.
  [[nodiscard]] const Octree& octree() const {
    GS_CHECK(octree_.has_value(), "map of " + origin_.source + " was built without its octree");
    return *octree_;
  }
  [[nodiscard]] const std::string& source() const { return origin_.source; }
  [[nodiscard]] const MapOrigin& origin() const { return origin_; }
  /// Voxelisation into column runs, and building the octree from them (0 without one).
  [[nodiscard]] double voxelize_ms() const { return origin_.voxelize_ms; }
  [[nodiscard]] double octree_ms() const { return octree_ms_; }
  /// 0 for the world as it is; a body_space() map: the footprint radius (cells) its
  /// occupancy was grown by.
  [[nodiscard]] double body_radius_cells() const { return origin_.body_radius_cells; }

 private:
  worlds::GridSpec grid_;
  SurfaceIndex surfaces_;
  std::optional<Octree> octree_;
  MapOrigin origin_;
  double octree_ms_ = 0.0;
};

/// One level of a hierarchical plan: the coarse map of the whole world, or the fine maps of
/// the corridor's windows (times and leaves summed over them, bytes their largest).
struct LevelStats {
  std::string level;  // "coarse" or "fine"
  double resolution_m = 0.0;
  std::uint64_t columns = 0;  // (x, y) columns voxelised (a corridor's open ones)
  std::uint64_t leaves = 0;   // octree leaves
  double voxelize_ms = 0.0;
  double build_ms = 0.0;  // octree (and, fine, the footprint mask)
  double search_ms = 0.0;
  std::uint64_t expanded = 0;
  std::size_t structure_bytes = 0;
  std::size_t search_bytes = 0;
  double corridor_m = 0.0;        // fine: the corridor's full width (the widest used)
  double corridor_area_m2 = 0.0;  // fine: the area of the columns voxelised
  /// Fine: windows planned (re-plans included); coarse: routes searched (with the vehicle's
  /// limits, relaxed ones, and again after the fine level closed a stretch).
  std::size_t windows = 0;
  /// Fine: 64 x 64-column tiles voxelised, and taken again from the cache by a later window.
  std::uint64_t tiles_voxelized = 0;
  std::uint64_t tiles_reused = 0;
  /// Fine: windows planned again wider, each with why.
  std::vector<std::string> replans;
};

struct PlanStats {
  double voxelize_ms = 0.0;
  double footprint_ms = 0.0;  // dilating the occupancy by the vehicle's footprint
  double build_ms = 0.0;      // the planner's structure (octree) from the voxels
  double search_ms = 0.0;
  double total_ms = 0.0;  // build + search, as the paper counts it
  double drape_ms = 0.0;
  std::uint64_t expanded = 0;
  std::uint64_t generated = 0;
  std::size_t leaves = 0;           // graph nodes: octree leaves, or grid cells
  std::size_t structure_bytes = 0;  // occupancy structure + surface index
  std::size_t search_bytes = 0;
  std::size_t repaired_edges = 0;  // octree edges re-planned on the fine grid
  /// Octree edges the fine grid found impossible (no detour near them), and those it found
  /// longer than priced (a detour): the octree searched again with what it measured.
  std::size_t blocked_edges = 0;
  std::size_t measured_edges = 0;
  /// Soft+hard: the hard limits' search that decides whether a route exists (its time and
  /// expansions are in search_ms and expanded).
  std::uint64_t hard_check_expanded = 0;
  std::size_t peak_rss_bytes = 0;  // of the whole process when the plan finished
  std::vector<LevelStats> levels;  // hierarchical plans: coarse, then fine
};

/// A start or goal after checking: where planning actually starts, and why it moved.
struct Endpoint {
  Vec3 requested_m = Vec3::Zero();
  Vec3 used_m = Vec3::Zero();  // where the vehicle stands: the middle of the cell's floor
  CellIndex cell;
  std::int32_t level = 0;
  double snapped_m = 0.0;  // distance moved by snapping (0 when the request was valid)
  std::string note;        // human-readable reason when moved
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  PlannerKind planner = PlannerKind::kOctree;
  Constraints constraints = Constraints::kHard;
  Endpoint start, goal;
  std::vector<Vec3> raw_path;            // node points, metres
  std::vector<std::int32_t> raw_levels;  // the surface level (cell z) of each raw node
  double raw_length_m = 0.0;
  DrapedPath path;
  double cost = 0.0;
  PlanStats stats;
  /// The octree's route could not be made drivable, so the grid planner answered (its path,
  /// status and cost; the stats add both searches).
  bool fell_back_to_grid = false;
  /// Soft+hard: the floating route could not be made drivable, so the hard limits' route
  /// (the same ground) answered; the stats add both searches.
  bool fell_back_to_hard = false;
  /// The octree's route on one level could not be made drivable and the map was too large
  /// for the grid planner, so the hierarchical planner answered (plan_mission in the CLI).
  bool fell_back_to_hierarchical = false;
  /// Why the plan failed, when more can be said than the status (hierarchical: which level
  /// and where); empty otherwise.
  std::string reason;
  /// What the vehicle's turning outline meets along the path, driven as a polyline (see
  /// check_plan_body); empty where it was not checked.
  std::optional<BodyReport> body;
  /// What the heading-aware stage did (hard plans of a vehicle with an outline); empty where
  /// it did not run. A route it refuses is kNoPath with its too_narrow_at in `reason`.
  std::optional<HeadingReport> heading;
};

/// What a PreparedVehicle builds: hard plans (hard and soft+hard constraints) need the
/// vehicle's footprint on the map, soft ones its body space. A vehicle with an outline also
/// gets the map's wall cells for its step (the heading stage and check_plan_body use them).
struct PrepareOptions {
  bool hard = true;
  bool soft = false;
  int threads = 0;  ///< worker threads (0: all cores); never changes what is built

  /// What plans with `params` need (their constraints, on params.threads).
  [[nodiscard]] static PrepareOptions for_plans(const PlannerParams& params) {
    const bool soft_plans = params.constraints == Constraints::kSoft;
    return {!soft_plans, soft_plans, params.threads};
  }
};

/// A vehicle's limits prepared for one map: its footprint mask, wall cells and body space,
/// each built for exactly these limits on exactly this map, once, and shared (read only) by
/// any number of plans and body checks of that vehicle there. So a mask cannot meet limits
/// or a map it was not made for. Holds a reference to `map`, which must outlive it.
class PreparedVehicle {
 public:
  /// Builds what `options` asks for (each is cheap where the vehicle plans as a point).
  PreparedVehicle(const PlanningMap& map, const vehicles::PlannerLimits& limits,
                  const PrepareOptions& options = {});

  [[nodiscard]] const PlanningMap& map() const { return *map_; }
  [[nodiscard]] const vehicles::PlannerLimits& limits() const { return limits_; }
  /// Whether plans with constraints `c` can use it (hard and soft+hard need
  /// PrepareOptions::hard, soft needs PrepareOptions::soft).
  [[nodiscard]] bool prepared_for(Constraints c) const;
  /// Its width on map(): the walls dilated by footprint_radius_m; null where it plans as a
  /// point (a radius under half a cell) or was not prepared for hard plans.
  [[nodiscard]] const FootprintMask* footprint() const {
    return footprint_ ? &*footprint_ : nullptr;
  }
  /// The wall cells of map() for its step (a radius-0 mask); null for a vehicle without an
  /// outline or not prepared for hard plans.
  [[nodiscard]] const FootprintMask* walls() const { return walls_ ? &*walls_ : nullptr; }
  /// The map soft plans search: body_space(map(), limits()), or map() itself for a point.
  /// @pre prepared_for(Constraints::kSoft) (else ContractViolation).
  [[nodiscard]] const PlanningMap& soft_map() const;
  /// Building the footprint and the walls, and the body space; both (PlanStats::footprint_ms).
  [[nodiscard]] double footprint_ms() const { return footprint_ms_; }
  [[nodiscard]] double body_space_ms() const { return body_space_ms_; }
  [[nodiscard]] double build_ms() const { return footprint_ms_ + body_space_ms_; }

 private:
  const PlanningMap* map_;
  vehicles::PlannerLimits limits_;
  PrepareOptions options_;
  std::optional<FootprintMask> footprint_, walls_;
  std::optional<PlanningMap> body_space_;
  double footprint_ms_ = 0.0, body_space_ms_ = 0.0;
};

/// Plans from start to goal for `vehicle` on its map.
/// @pre vehicle.prepared_for(params.constraints), params.planner is not kHierarchical
///   (plan_hierarchical plans a World) and, for the octree planner, the map has its octree
///   (else ContractViolation).
/// @throws InputError when start or goal lies outside the map, or in an obstacle or
///   unsupported with no valid cell within params.snap_tolerance_m, or (grid planner) when
///   the map's dense search state would exceed params.search.max_bytes.
/// An unreachable goal is PlanStatus::kNoPath, never an exception. The vehicle's build
/// times are not in the stats.
[[nodiscard]] PlanResult plan(const PreparedVehicle& vehicle, const Vec3& start_m,
                              const Vec3& goal_m, const PlannerParams& params);

/// As above, preparing the vehicle for this one plan (PrepareOptions::for_plans; its build
/// time in stats.footprint_ms).
[[nodiscard]] PlanResult plan(const PlanningMap& map, const Vec3& start_m, const Vec3& goal_m,
                              const vehicles::PlannerLimits& limits, const PlannerParams& params);

/// The vehicle's outline (BodyShape::of(limits)) along an ok plan's draped path on its map
/// (check_body): straight along each segment, turning in place at each vertex. Empty for a
/// vehicle without an outline, a plan that is not ok, or soft constraints (whose path rests
/// on the body space).
/// @pre for a plan it would check, vehicle.prepared_for(Constraints::kHard).
[[nodiscard]] std::optional<BodyReport> check_plan_body(const PreparedVehicle& vehicle,
                                                        const PlanResult& result);
/// As above, building the map's wall cells for this one check.
[[nodiscard]] std::optional<BodyReport> check_plan_body(const PlanningMap& map,
                                                        const PlanResult& result,
                                                        const vehicles::PlannerLimits& limits);

/// The vehicle's configuration space for soft constraints: `map` with every obstacle grown
/// in x-y by footprint_radius_m (a ramp's one-cell risers excepted), its octree too when
/// `map` has one. The paper plans for a point; on this map a point keeps the vehicle's width
/// from everything it passes, and meets what it climbs where the vehicle's front meets it.
/// Empty when the vehicle plans as a point. Depends on the map and footprint_radius_m only.
[[nodiscard]] std::optional<PlanningMap> body_space(const PlanningMap& map,
                                                    const vehicles::PlannerLimits& limits,
                                                    int threads = 0);

}  // namespace groundstar::planner
