#pragma once
// Tiny worlds built in memory for planner tests.

#include <cstdint>
#include <vector>

#include "groundstar/common/rng.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/worlds/primitives.hpp"

namespace groundstar::planner::testing {

using Rng = SplitMix64;

/// A world of `size` cells at `res` with a floor and boxes given in cells:
/// {x0, y0, x1, y1, height} (half-open, from the floor).
inline worlds::World box_world(std::array<std::int32_t, 3> size,
                               const std::vector<std::array<int, 5>>& boxes, double res = 1.0) {
  worlds::World w;
  w.name = w.source = "test-world";
  w.grid.resolution_m = res;
  w.grid.size_cells = size;
  w.floor = true;
  for (const auto& b : boxes) {
    worlds::BoxSpec s;
    s.size_m = Vec3(b[2] - b[0], b[3] - b[1], b[4]) * res;
    s.center_m = Vec3(b[0] + b[2], b[1] + b[3], b[4]) * (0.5 * res);
    w.add_part(worlds::make_box(s), "box");
  }
  return w;
}

/// Random boxes (some low, some tall) on a floor.
inline worlds::World random_world(std::uint64_t seed, std::array<std::int32_t, 3> size, int count,
                                  int max_height) {
  Rng rng(seed);
  std::vector<std::array<int, 5>> boxes;
  for (int i = 0; i < count; ++i) {
    const int w = rng.uniform(1, std::max(1, size[0] / 4)),
              d = rng.uniform(1, std::max(1, size[1] / 4));
    const int x0 = rng.uniform(0, size[0] - w), y0 = rng.uniform(0, size[1] - d);
    boxes.push_back({x0, y0, x0 + w, y0 + d, rng.uniform(1, max_height)});
  }
  return box_world(size, boxes);
}

/// Occupancy set cell by cell, for structures no mesh makes easily.
inline worlds::VoxelizedWorld voxels_from(const worlds::GridSpec& spec,
                                          const std::vector<CellIndex>& occupied) {
  worlds::VoxelizedWorld v{worlds::VoxelGrid(spec), {}};
  for (const CellIndex& c : occupied) v.occupancy.set(c);
  return v;
}

}  // namespace groundstar::planner::testing
