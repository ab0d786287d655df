#pragma once
// The vehicle's outline as a rectangle that turns with it. The disc footprint (FootprintMask)
// keeps walls off a vehicle whatever its heading only as far as the disc reaches; a long body
// pivoting at a corner sweeps past it. These checks take a heading: a pose, a straight drive
// and a turn in place, against the wall cells themselves, in the bands the disc uses.

#include <cstdint>
#include <optional>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/planner/drape.hpp"
#include "groundstar/planner/footprint.hpp"
#include "groundstar/planner/limits.hpp"
#include "groundstar/worlds/grid_spec.hpp"

namespace groundstar::planner {

/// A rectangle centred on the vehicle's reference point, its length along the heading.
struct BodyShape {
  double half_length_m = 0.0;  // margin included
  double half_width_m = 0.0;
  double margin_m = 0.0;  // of the half extents, the margin around the outline
  /// The vehicle's outline plus its margin on every side; empty when it states none.
  static BodyShape of(const vehicles::PlannerLimits& limits);
  bool empty() const { return half_length_m <= 0.0 || half_width_m <= 0.0; }
  /// The circle a turn in place sweeps.
  double circumradius_m() const;
};

/// A planar pose: position (metres) and heading (radians, counter-clockwise from +x).
struct Pose2 {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
};

/// The checks' shared preconditions: a body that is not empty, walls made for `grid`'s x-y
/// size. Throws ContractViolation naming the values.
void check_body_inputs(const FootprintMask& walls, const worlds::GridSpec& grid,
                       const BodyShape& body);

/// Checks a body rectangle on one map. A wall column (a column holding wall cells, see
/// FootprintMask) counts where its square meets the rectangle's interior; touching its edge
/// does not, so a body exactly as wide as a corridor fits it. Its wall cells count in the
/// bands CellLimits::footprint_clear uses for the disc: faces above a step over the vehicle's
/// surface, drop edges within a step below it.
class BodyChecker {
 public:
  /// `walls`: FootprintMask(surfaces, limits.max_step_cells, 0.0), the wall cells of the map
  /// `grid` undilated; `limits` as plan() derives them (max_step_cells, clearance_cells,
  /// footprint_drops; their own footprint is not read). Both outlive the checker.
  /// Precondition: !body.empty().
  BodyChecker(const FootprintMask& walls, const worlds::GridSpec& grid, const CellLimits& limits,
              const BodyShape& body);

  /// A wall column the body meets and how deep: how far its square reaches into the
  /// rectangle along the body's nearer axis (metres; beyond the margin it meets the outline).
  struct Hit {
    CellIndex wall;
    double depth_m = 0.0;
  };
  /// The deepest wall column the body at `pose` standing on surface `level` (cell z) meets
  /// (the first in row-major order of equal ones); empty when it meets none.
  std::optional<Hit> hit(const Pose2& pose, std::int32_t level) const;
  bool clear(const Pose2& pose, std::int32_t level) const { return !hit(pose, level); }

  /// A turn in place at `xy_m` from heading `from_rad` to `to_rad` the shorter way: the body
  /// at headings no more than kTurnStepRad apart, both ends included (a body's corner moves
  /// at most circumradius * kTurnStepRad between them); the deepest hit of them.
  std::optional<Hit> turn_hit(const Eigen::Vector2d& xy_m, double from_rad, double to_rad,
                              std::int32_t level) const;
  static constexpr double kTurnStepRad = 0.02;

  const BodyShape& body() const { return body_; }
  const worlds::GridSpec& grid() const { return grid_; }

 private:
  const FootprintMask& walls_;
  worlds::GridSpec grid_;
  CellLimits bands_;  // the limits with `walls_` as their footprint
  BodyShape body_;
};

/// The heading a vehicle driving `path` has at each point: that of the segment leaving it
/// (the last point: of the one arriving), vertical segments taking their neighbours'.
/// A path with no horizontal segment heads along +x.
[[nodiscard]] std::vector<double> path_headings(const DrapedPath& path);

/// What the body meets along a draped path driven as a polyline: straight along each segment
/// at its heading, sampled at most half a cell apart, and turning in place at every point
/// where the heading changes.
struct BodyReport {
  std::size_t poses = 0;          // body placements checked along segments
  std::size_t straight_hits = 0;  // sampled poses along segments that meet a wall column
  std::size_t turns = 0;          // turns in place checked
  std::size_t turn_hits = 0;      // of them, turns whose sweep meets a wall column
  /// Of the hits (poses and turns), those deeper than the margin: into the outline itself.
  std::size_t deep_hits = 0;
  double max_depth_m = 0.0;  // the deepest hit's depth
  /// Where the first deep hit (else the first hit) stands, metres, and the wall it meets.
  std::optional<Vec3> first_hit_at;
  std::optional<CellIndex> first_hit_wall;
  bool clear() const { return straight_hits == 0 && turn_hits == 0; }
};

/// Preconditions: `path` points lie on the checker's map, on surfaces (z = a level's top).
[[nodiscard]] BodyReport check_body(const DrapedPath& path, const BodyChecker& checker);

}  // namespace groundstar::planner
