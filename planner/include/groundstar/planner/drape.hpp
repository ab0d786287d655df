#pragma once
// Paths a vehicle drives: the raw node path lowered onto the surface, shortened by
// line-of-sight shortcuts that never cut through obstacles, never climb a step above the
// limit and never add a climb the search did not choose, then labelled segment by segment.

#include <optional>
#include <string_view>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/planner/limits.hpp"
#include "groundstar/planner/surface_index.hpp"
#include "groundstar/worlds/grid_spec.hpp"

namespace groundstar::planner {

/// kDrop: a descent taller than the vehicle's step limit (a fall off an edge), which only a
/// route planned with soft constraints takes.
enum class SegmentKind { kGround, kObstacle, kClimb, kDescent, kDrop };
[[nodiscard]] std::string_view to_string(SegmentKind k);

struct PathSegment {
  SegmentKind kind = SegmentKind::kGround;
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  double height_change_m = 0.0;
};

struct Climb {
  double at_m = 0.0;  // arc length along the draped path where the climb starts
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  double height_m = 0.0;
  /// Taller than the vehicle's step limit: only soft constraints plan such a climb.
  bool exceeds_limit = false;
  /// Heading-aware routes: the approach's angle off the edge's normal (radians), and how far
  /// before the climb the route runs straight within 0.2 rad of it (metres; see heading.hpp).
  double approach_rad = 0.0;
  double lead_in_m = 0.0;
};

/// A fall off an edge taller than the step limit (a kDrop segment); height_m > 0.
struct Drop {
  double at_m = 0.0;
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  double height_m = 0.0;
};

/// A turn in place a heading-aware route makes (see heading.hpp).
struct Pivot {
  double at_m = 0.0;  // arc length along the draped path
  Vec3 at = Vec3::Zero();
  double from_rad = 0.0;  // the heading arriving
  double to_rad = 0.0;    // the heading leaving
};

struct DrapedPath {
  std::vector<Vec3> points;  // on the surface, metres
  std::vector<PathSegment> segments;
  std::vector<Climb> climbs;
  std::vector<Drop> drops;
  double length_m = 0.0;
  double max_step_m = 0.0;  // tallest vertical change along the path
  /// Raw edges the surface walk could not follow (0 when sound); with soft constraints,
  /// stretches of the route with no surface under them.
  int limit_violations = 0;
  /// How far before the obstacle's face its climbs and drops lie, metres: 0, or for a soft
  /// plan made on the vehicle's body space the footprint radius (where the vehicle's centre
  /// is when its front meets the face).
  double face_lead_m = 0.0;
  /// A heading-aware route (refine_headings): the heading leaving each point (radians), and
  /// where the vehicle turns in place. Empty for a route planned by position only.
  std::vector<double> headings_rad;
  std::vector<Pivot> pivots;
  std::size_t climbs_over_limit() const;
};

/// A raw path node: where it is (metres) and the surface level it stands on (cell z).
struct RawNode {
  Vec3 point_m = Vec3::Zero();
  std::int32_t level = 0;
};

struct DrapeOptions {
  /// Soft constraints: the route floats, so it is dropped onto the surface under its own
  /// height (each raw node's z; a point inside an obstacle lands on its top) instead of
  /// walked within the limits. Only stretches the limits allow are shortened (one round);
  /// the rest keeps the route's own climbs and drops.
  bool follow_route_height = false;
  bool shortcut = true;
  /// A level change of one cell onto or off a surface at least this steep is a slope
  /// (a voxelised ramp), not a climb.
  double ramp_min_slope_deg = 5.0;
};

/// A node point (metres) in cells (x-y), on the half-cell lattice node points lie on: they
/// arrive a hair off it (single-precision anchors; 1.525 / 0.05 = 30.4999...), which would
/// make a diagonal move through a cell corner miss the corner rule of the surface walk.
[[nodiscard]] Eigen::Vector2d node_xy_cells(const Vec3& point_m, const worlds::GridSpec& grid);

/// The level a vehicle standing on `level_a` at `a` arrives on when it drives the straight
/// line to `b` (cells, x-y) over surfaces within the limits; empty when it cannot.
[[nodiscard]] std::optional<std::int32_t> walk_end_level(const SurfaceIndex& surfaces,
                                                         const CellLimits& limits,
                                                         const Eigen::Vector2d& a,
                                                         const Eigen::Vector2d& b,
                                                         std::int32_t level_a);

/// Whether a vehicle standing on `level_a` at `a` can drive the straight line to `b` (cells,
/// x-y) over surfaces within the limits and arrive on `level_b`.
[[nodiscard]] bool walkable(const SurfaceIndex& surfaces, const CellLimits& limits,
                            const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                            std::int32_t level_a, std::int32_t level_b);

/// Drapes `raw` (at least one node). `limits` are the vehicle's: what the surface walk keeps
/// to, and what labels a vertical change (a climb taller than its step exceeds the limit, a
/// descent taller than it is a drop). Preconditions: every node lies inside the grid.
[[nodiscard]] DrapedPath drape(const std::vector<RawNode>& raw, const SurfaceIndex& surfaces,
                               const worlds::GridSpec& grid, const CellLimits& limits,
                               const DrapeOptions& options = {});

}  // namespace groundstar::planner
