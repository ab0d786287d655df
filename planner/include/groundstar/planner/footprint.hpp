#pragma once
// The vehicle's width in the plan: the faces of obstacles too tall to climb, dilated in x-y
// by a disc, so "does a wall stand within the footprint of this column" is a few bit tests
// instead of a disc scan.

#include <cstdint>
#include <vector>

#include "groundstar/planner/surface_index.hpp"
#include "groundstar/worlds/voxel_grid.hpp"

namespace groundstar::planner {

class FootprintMask {
 public:
  /// Marks the wall cells of `occupancy`: occupied cells beside a free cell (in x or y) whose
  /// surface lies more than `max_step_cells` below the occupied cell's top, i.e. the faces a
  /// vehicle cannot climb from there. A ramp's one-cell risers and a curb are not walls; a
  /// crate's side is. Then dilates them by every column whose nearest point lies within
  /// `radius_cells` of a column's centre (the disc a vehicle centred there covers).
  /// Preconditions: radius_cells >= 0; `surfaces` built from `occupancy`.
  FootprintMask(const worlds::VoxelGrid& occupancy, const SurfaceIndex& surfaces,
                std::int32_t max_step_cells, double radius_cells);

  /// Whether a wall cell lies within the footprint of column (x, y) at any z in
  /// [z_begin, z_end) (clamped to the grid). Preconditions: (x, y) inside the grid.
  bool any_in_band(std::int32_t x, std::int32_t y, std::int32_t z_begin, std::int32_t z_end) const {
    if (z_begin < 0) z_begin = 0;
    if (z_end > nz_) z_end = nz_;
    for (std::int32_t z = z_begin; z < z_end; ++z) {
      const std::uint64_t w =
          words_[(std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * std::size_t(wpr_) +
                 std::size_t(x >> 6)];
      if ((w >> (x & 63)) & 1u) return true;
    }
    return false;
  }

  std::size_t memory_bytes() const { return words_.size() * sizeof(std::uint64_t); }

 private:
  std::int32_t nx_ = 0, ny_ = 0, nz_ = 0, wpr_ = 0;
  std::vector<std::uint64_t> words_;  // same layout as VoxelGrid: x-fastest rows of words
};

}  // namespace groundstar::planner
