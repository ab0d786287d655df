#pragma once
// The vehicle's width in the plan: the faces of obstacles too tall to climb, dilated in x-y
// by a disc, so "does a wall stand within the footprint of this column" is a look at a few
// z intervals instead of a disc scan. Stored as runs per column, like the map.

#include <cstdint>
#include <span>
#include <vector>

#include "groundstar/planner/surface_index.hpp"

namespace groundstar::planner {

class FootprintMask {
 public:
  /// Marks the wall cells of the map: occupied cells beside a free cell (in x or y) whose
  /// surface lies more than a climbable rise below the occupied cell's top, i.e. the faces a
  /// vehicle cannot climb from there. A ramp's one-cell risers and a curb are not walls; a
  /// crate's side is. Then dilates them by every column whose nearest point lies within
  /// `radius_cells` of a column's centre (the disc a vehicle centred there covers).
  /// `threads` (0: all cores) does not change the result. Precondition: radius_cells >= 0.
  FootprintMask(const SurfaceIndex& surfaces, std::int32_t max_step_cells, double radius_cells,
                int threads = 1);

  /// A step limit below every face: with it the mask marks every occupied cell beside a free
  /// one (but a ramp's one-cell risers), so the mask is the occupancy grown by the disc in
  /// x-y (with the occupied cells themselves): the vehicle's configuration space.
  static constexpr std::int32_t kEveryFace = -(std::int32_t{1} << 24);

  /// A column's dilated wall cells, as sorted, disjoint runs.
  struct Run {
    std::uint16_t z_begin, z_end;
  };
  /// Precondition: (x, y) inside the grid.
  std::span<const Run> column(std::int32_t x, std::int32_t y) const {
    const std::size_t c = std::size_t(y) * std::size_t(nx_) + std::size_t(x);
    return {walls_.data() + offsets_[c], walls_.data() + offsets_[c + 1]};
  }

  /// Whether a wall cell lies within the footprint of column (x, y) at any z in
  /// [z_begin, z_end). Preconditions: (x, y) inside the grid.
  bool any_in_band(std::int32_t x, std::int32_t y, std::int32_t z_begin, std::int32_t z_end) const {
    const std::size_t c = std::size_t(y) * std::size_t(nx_) + std::size_t(x);
    for (std::uint32_t i = offsets_[c]; i < offsets_[c + 1]; ++i) {
      if (walls_[i].z_begin >= z_end) return false;
      if (walls_[i].z_end > z_begin) return true;
    }
    return false;
  }

  std::size_t wall_runs() const { return walls_.size(); }
  /// What it was built for.
  std::int32_t nx() const { return nx_; }
  std::int32_t ny() const { return ny_; }
  std::int32_t max_step_cells() const { return max_step_cells_; }
  double radius_cells() const { return radius_cells_; }
  std::size_t memory_bytes() const {
    return offsets_.size() * sizeof(std::uint32_t) + walls_.size() * sizeof(Run);
  }

 private:
  std::int32_t nx_ = 0, ny_ = 0;
  std::int32_t max_step_cells_ = 0;
  double radius_cells_ = 0.0;
  std::vector<std::uint32_t> offsets_;  // per column, row-major, + 1
  std::vector<Run> walls_;              // dilated wall cells, sorted and merged per column
};

}  // namespace groundstar::planner
