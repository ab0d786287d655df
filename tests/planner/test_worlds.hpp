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

/// A map with its wall cells and limits for the body checks (a 1-cell step, 4 cells of
/// clearance).
struct WallWorld {
  PlanningMap map;
  FootprintMask walls;
  CellLimits limits;
  explicit WallWorld(const worlds::World& w)
      : map(PlanningMap::build(w)),
        walls(map.surfaces(), 1, 0.0, 1),
        limits(CellLimits::from(limits_m(w.grid.resolution_m), w.grid.resolution_m)) {}
  static vehicles::PlannerLimits limits_m(double res) {
    vehicles::PlannerLimits l;
    l.max_step_m = res;
    l.clearance_m = 4.0 * res;
    return l;
  }
};

/// An L-shaped slot 0.9 m wide at 0.1 m cells, in along x at y in [2.0, 2.9), out along y at
/// x in [3.1, 4.0); `room`: its corner opened into a room x in [2.7, 4.4), y in [1.6, 3.3).
inline worlds::World slot_world(bool room) {
  if (!room) {
    return box_world({60, 60, 6}, {{0, 0, 60, 20, 3}, {0, 29, 31, 60, 3}, {40, 20, 60, 60, 3}},
                     0.1);
  }
  return box_world({60, 60, 6},
                   {{0, 0, 60, 16, 3},
                    {0, 16, 27, 20, 3},
                    {0, 29, 27, 60, 3},
                    {27, 33, 31, 60, 3},
                    {44, 16, 60, 60, 3},
                    {40, 33, 44, 60, 3}},
                   0.1);
}

}  // namespace groundstar::planner::testing
