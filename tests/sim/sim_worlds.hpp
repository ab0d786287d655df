#pragma once
// Tiny worlds and paths the simulation tests drive on.

#include <algorithm>

#include "groundstar/sim/mission.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::sim::test_worlds {

/// A floor-only world, x in [0, 12], y in [0, 6], 0.1 m cells.
inline worlds::World flat_world() {
  worlds::World w;
  w.name = "flat";
  w.source = "test:flat";
  w.floor = true;
  w.grid.origin_m = Vec3::Zero();
  w.grid.resolution_m = 0.1;
  w.grid.size_cells = {120, 60, 20};
  return w;
}

/// A straight path from a to b, a point every `spacing` metres (at least the two ends).
inline MissionPath straight(const Vec3& a, const Vec3& b, double spacing = 0.1) {
  MissionPath p;
  const int n = std::max(1, int((b - a).norm() / spacing));
  for (int i = 0; i <= n; ++i) p.points.push_back(a + (b - a) * (double(i) / n));
  return p;
}

}  // namespace groundstar::sim::test_worlds
