#pragma once
// Column run-length occupancy: for every (x, y) column the sorted occupied runs. It answers
// "what does a vehicle at this free cell stand on" in a few comparisons, works for any
// number of levels in a column (a bridge over a road), and stores nothing per free cell.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::planner {

/// Occupied cells [z_begin, z_end) of one column; the cell z_end (if inside the grid) is free
/// and is the first cell above this run's top surface.
struct SurfaceRun {
  std::uint16_t z_begin = 0;
  std::uint16_t z_end = 0;
  std::uint16_t top_slope_cdeg = 0;  // slope of the top cell, 0.01 degree
};

/// A surface a vehicle can stand on.
struct Surface {
  std::int32_t z = 0;         // first free cell above the surface (cell units)
  std::int32_t headroom = 0;  // free cells from z up to the next occupied cell or the map top
  float slope_rad = 0.0f;
  bool ground = false;  // the floor; without a floor, the top of a run rising from z = 0
};

class SurfaceIndex {
 public:
  SurfaceIndex() = default;
  /// `floor`: an infinite support plane under the map bottom (World::floor).
  SurfaceIndex(const worlds::VoxelizedWorld& voxels, bool floor);

  std::int32_t nx() const { return nx_; }
  std::int32_t ny() const { return ny_; }
  std::int32_t nz() const { return nz_; }
  bool has_floor() const { return floor_; }

  std::span<const SurfaceRun> column(std::int32_t x, std::int32_t y) const {
    const std::size_t c = std::size_t(y) * std::size_t(nx_) + std::size_t(x);
    return {runs_.data() + offsets_[c], runs_.data() + offsets_[c + 1]};
  }

  /// Precondition: (x, y, z) inside the grid.
  bool occupied(std::int32_t x, std::int32_t y, std::int32_t z) const {
    for (const SurfaceRun& r : column(x, y)) {
      if (z < r.z_begin) return false;
      if (z < r.z_end) return true;
    }
    return false;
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

  /// Calls f(const Surface&) for every surface of a column, bottom to top.
  template <class F>
  void for_each_surface(std::int32_t x, std::int32_t y, F&& f) const {
    const auto runs = column(x, y);
    for (std::size_t i = 0; i <= runs.size(); ++i) {
      if (const auto s = surface_at(runs, i)) f(*s);
    }
  }

  std::size_t run_count() const { return runs_.size(); }
  std::size_t memory_bytes() const {
    return offsets_.size() * sizeof(std::uint32_t) + runs_.size() * sizeof(SurfaceRun);
  }

 private:
  // The surface whose free space starts above run i-1 (i = 0: the floor), if any.
  std::optional<Surface> surface_at(std::span<const SurfaceRun> runs, std::size_t i) const {
    const std::int32_t top = i < runs.size() ? runs[i].z_begin : nz_;
    if (i == 0) {
      if (!floor_ || top == 0) return std::nullopt;
      return Surface{0, top, 0.0f, true};
    }
    const SurfaceRun& r = runs[i - 1];
    if (r.z_end >= nz_) return std::nullopt;
    return Surface{r.z_end, top - r.z_end, float(r.top_slope_cdeg) * kCdegToRad,
                   i == 1 && !floor_ && r.z_begin == 0};
  }

  static constexpr float kCdegToRad = 3.14159265358979f / 18000.0f;

  std::int32_t nx_ = 0, ny_ = 0, nz_ = 0;
  bool floor_ = false;
  std::vector<std::uint32_t> offsets_;  // nx * ny + 1
  std::vector<SurfaceRun> runs_;
};

}  // namespace groundstar::planner
