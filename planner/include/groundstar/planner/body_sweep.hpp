#pragma once
// Exact, fast sweeps of the vehicle's outline over a region of a map: what the heading-aware
// stage's scans and searches ask many thousand times per stretch.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "groundstar/planner/body.hpp"
#include "groundstar/planner/footprint.hpp"
#include "groundstar/planner/limits.hpp"
#include "groundstar/worlds/grid_spec.hpp"

namespace groundstar::planner {

/// Exact sweeps of a body rectangle over a region of a map, fast enough for a search: per
/// level the map's wall columns (in the bands BodyChecker counts) as row prefix sums, so a
/// rectangle costs one look per row it covers. Agrees with BodyChecker::clear.
class BodySweep {
 public:
  /// `walls`, `grid`, `limits`, `body` as for BodyChecker; they outlive the sweep. Poses
  /// whose rectangle reaches outside `region` (cells, x-y: [x0, x1) x [y0, y1)) within the
  /// grid are not clear; beyond the grid there are no walls. Precondition: !body.empty().
  BodySweep(const FootprintMask& walls, const worlds::GridSpec& grid, const CellLimits& limits,
            const BodyShape& body, const Eigen::Array4i& region);

  /// The body at `pose` standing on `level` meets no wall column.
  bool clear(const Pose2& pose, std::int32_t level) const;
  /// The body driving straight from `a` to `b` (metres) at the heading of b - a (`heading_rad`
  /// where they coincide) meets none: the rectangle it sweeps, one longer rectangle.
  bool straight_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double heading_rad,
                      std::int32_t level) const;
  /// A turn in place, sampled as BodyChecker::turn_hit samples it.
  bool turn_clear(const Eigen::Vector2d& xy, double from_rad, double to_rad,
                  std::int32_t level) const;
  /// The disc a turn in place sweeps meets no wall column: every turn there is clear.
  bool disc_clear(const Eigen::Vector2d& xy, double radius_m, std::int32_t level) const;

  const BodyShape& body() const { return body_; }

 private:
  struct Level {
    std::int32_t z = 0;
    bool empty = false;                 // no wall column counts here: nothing is built
    std::vector<std::uint32_t> prefix;  // per row: (w + 1) counts of wall columns to x
    std::vector<float> distance;        // per cell: to the nearest wall cell, cells
    int queries = 0;                    // asked without the distances so far
  };
  Level& level(std::int32_t z) const;
  // Whether `l` has its distance field: built once it has been asked often enough to pay
  // for it (a scan asks a level a few times, a search thousands).
  bool has_distances(Level& l) const;
  // The distance field at point `c` (cells); 0 outside the region.
  float distance_cells(const Level& l, const Eigen::Vector2d& c) const;
  // Whether the rectangle (`n` = 4 corners, cells, counter-clockwise) meets a wall column.
  bool polygon_clear(const Eigen::Vector2d* corners, int n, std::int32_t level) const;

  const FootprintMask& walls_;
  worlds::GridSpec grid_;
  CellLimits bands_;
  BodyShape body_;
  std::int32_t x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;  // the region, clipped to the grid
  std::int32_t nx_ = 0, ny_ = 0;                  // the grid
  std::vector<std::uint32_t> wall_columns_;       // of the region (j * w + i) holding walls
  mutable std::vector<Level> levels_;             // built on first use, a few per stretch
};

}  // namespace groundstar::planner
