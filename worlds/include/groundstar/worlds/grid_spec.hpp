#pragma once
// Where the planning grid sits in the world.

#include <array>
#include <cmath>
#include <cstdint>

#include "groundstar/common/geometry.hpp"

namespace groundstar::worlds {

/// A regular grid of cubic cells. Cell (0,0,0) spans [origin, origin + resolution).
struct GridSpec {
  Vec3 origin_m = Vec3::Zero();
  double resolution_m = 0.5;
  std::array<std::int32_t, 3> size_cells{128, 128, 128};

  std::uint64_t cell_count() const {
    return std::uint64_t(size_cells[0]) * std::uint64_t(size_cells[1]) *
           std::uint64_t(size_cells[2]);
  }
  bool contains(const CellIndex& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < size_cells[0] && c.y < size_cells[1] &&
           c.z < size_cells[2];
  }
  /// The cell containing `p` (may lie outside the grid).
  CellIndex cell_of(const Vec3& p) const {
    const Vec3 q = (p - origin_m) / resolution_m;
    return {static_cast<std::int32_t>(std::floor(q.x())),
            static_cast<std::int32_t>(std::floor(q.y())),
            static_cast<std::int32_t>(std::floor(q.z()))};
  }
  Vec3 cell_center(const CellIndex& c) const {
    return origin_m + resolution_m * Vec3(c.x + 0.5, c.y + 0.5, c.z + 0.5);
  }
  Aabb bounds() const {
    Aabb b;
    b.min = origin_m;
    b.max = origin_m + resolution_m * Vec3(size_cells[0], size_cells[1], size_cells[2]);
    return b;
  }
};

}  // namespace groundstar::worlds
