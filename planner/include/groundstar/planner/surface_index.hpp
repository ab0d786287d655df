#pragma once
// The surfaces of a map, read from its column runs (worlds::ColumnOccupancy, which it owns):
// "what does a vehicle at this free cell stand on" in a few comparisons, for any number of
// levels in a column (a bridge over a road), storing nothing per free cell.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "groundstar/worlds/columns.hpp"

namespace groundstar::planner {

/// Occupied cells [z_begin, z_end) of one column; the cell z_end (if inside the grid) is free
/// and is the first cell above this run's top surface.
using SurfaceRun = worlds::ColumnRun;

/// Whether a run's top is a slope: tilted, and touched by nothing steeper than 45 degrees. A
/// one-cell riser onto or off it comes from the grid cutting a ramp or a hill into steps, not
/// from a wall (whose edge cell its steep face touches), and may be driven even when the step
/// limit is under a cell (terrain at 0.25 m for a 0.16 m step limit).
[[nodiscard]] inline bool sloped_top(const worlds::ColumnRun& r) {
  return r.top_slope_cdeg > 0 && r.top_steepest_cdeg <= 4500;
}

/// The tallest level change (cells) a vehicle with `max_step_cells` may drive between two
/// neighbouring surfaces: one cell when either is a slope (the foot or the brow of a ramp),
/// else the step limit.
[[nodiscard]] inline std::int32_t rise_limit(std::int32_t max_step_cells, bool either_sloped) {
  return either_sloped && max_step_cells < 1 ? 1 : max_step_cells;
}

/// A surface a vehicle can stand on.
struct Surface {
  std::int32_t z = 0;         // first free cell above the surface (cell units)
  std::int32_t headroom = 0;  // free cells from z up to the next occupied cell or the map top
  float slope_rad = 0.0f;
  bool ground = false;  // the floor; without a floor, the top of a run rising from z = 0
  bool sloped = false;  // sloped_top() of its run
};

class SurfaceIndex {
 public:
  SurfaceIndex() = default;
  /// `floor`: an infinite support plane under the map bottom (World::floor).
  SurfaceIndex(worlds::ColumnOccupancy columns, bool floor)
      : columns_(std::move(columns)),
        nx_(columns_.nx()),
        ny_(columns_.ny()),
        nz_(columns_.nz()),
        floor_(floor) {}

  const worlds::ColumnOccupancy& columns() const { return columns_; }
  std::int32_t nx() const { return nx_; }
  std::int32_t ny() const { return ny_; }
  std::int32_t nz() const { return nz_; }
  bool has_floor() const { return floor_; }

  /// Precondition: (x, y) inside the grid.
  std::span<const SurfaceRun> column(std::int32_t x, std::int32_t y) const {
    return columns_.column(x, y);
  }

  /// Precondition: (x, y, z) inside the grid.
  bool occupied(std::int32_t x, std::int32_t y, std::int32_t z) const {
    return columns_.occupied({x, y, z});
  }

  /// The surface under the free cell (x, y, z): the nearest one below it, so on a bridge it
  /// is the deck and under it the road. Empty when nothing supports the column there.
  /// Precondition: the cell is inside the grid and free.
  std::optional<Surface> below(std::int32_t x, std::int32_t y, std::int32_t z) const {
    const auto runs = column(x, y);
    std::size_t i = 0;
    while (i < runs.size() && runs[i].z_end <= z) ++i;
    return surface_at(runs, i);
  }

  /// below() for a cell that may be occupied: empty when it is, or when nothing supports it.
  /// One scan of the column. Precondition: the cell is inside the grid.
  std::optional<Surface> free_below(std::int32_t x, std::int32_t y, std::int32_t z) const {
    const auto runs = column(x, y);
    std::size_t i = 0;
    while (i < runs.size() && runs[i].z_end <= z) ++i;
    if (i < runs.size() && runs[i].z_begin <= z) return std::nullopt;
    return surface_at(runs, i);
  }

  /// Calls f(const Surface&) for every surface of a column, bottom to top.
  template <class F>
  void for_each_surface(std::int32_t x, std::int32_t y, F&& f) const {
    const auto runs = column(x, y);
    for (std::size_t i = 0; i <= runs.size(); ++i) {
      if (const auto s = surface_at(runs, i)) f(*s);
    }
  }

  std::size_t run_count() const { return columns_.run_count(); }
  std::size_t memory_bytes() const { return columns_.memory_bytes(); }

 private:
  // The surface whose free space starts above run i-1 (i = 0: the floor), if any.
  std::optional<Surface> surface_at(std::span<const SurfaceRun> runs, std::size_t i) const {
    const std::int32_t top = i < runs.size() ? runs[i].z_begin : nz_;
    if (i == 0) {
      if (!floor_ || top == 0) return std::nullopt;
      return Surface{0, top, 0.0f, true, false};
    }
    const SurfaceRun& r = runs[i - 1];
    if (r.z_end >= nz_) return std::nullopt;
    return Surface{r.z_end, top - r.z_end, float(r.top_slope_cdeg) * kCdegToRad,
                   i == 1 && !floor_ && r.z_begin == 0, sloped_top(r)};
  }

  static constexpr float kCdegToRad = 3.14159265358979f / 18000.0f;

  worlds::ColumnOccupancy columns_;
  std::int32_t nx_ = 0, ny_ = 0, nz_ = 0;
  bool floor_ = false;
};

}  // namespace groundstar::planner
