// The footprint mask against brute force: wall cells by their definition, dilated by a disc
// scan, on random worlds of boxes and ramps.

#include "groundstar/planner/footprint.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "groundstar/planner/planner.hpp"
#include "groundstar/worlds/primitives.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

// Wall cells straight from the definition in footprint.hpp (and rise_limit for slopes).
bool is_wall(const SurfaceIndex& s, std::int32_t x, std::int32_t y, std::int32_t z,
             std::int32_t max_step) {
  if (!s.occupied(x, y, z)) return false;
  const auto runs = s.column(x, y);
  const worlds::ColumnRun* run = nullptr;
  for (const auto& r : runs) {
    if (r.z_begin <= z && z < r.z_end) run = &r;
  }
  const std::int32_t dirs[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  for (const auto& d : dirs) {
    const std::int32_t ax = x + d[0], ay = y + d[1];
    if (ax < 0 || ay < 0 || ax >= s.nx() || ay >= s.ny() || s.occupied(ax, ay, z)) continue;
    const auto below = s.below(ax, ay, z);
    if (!below) continue;
    const bool sloped = below->sloped || sloped_top(*run);
    if (run->z_end - below->z <= rise_limit(max_step, sloped)) continue;  // climbable
    if (z >= below->z + max_step) return true;
  }
  return false;
}

TEST(FootprintMask, EqualsBruteForceDilationOfTheWalls) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    testing::Rng rng(seed);
    worlds::World w = testing::random_world(seed, {24, 20, 10}, 6, 6);
    if (seed % 2 == 0) {  // a ramp: one-cell risers that are no walls
      worlds::RampSpec r;
      r.origin_m = Vec3(2.0, 2.0, 0.0);
      r.length_m = 10.0;
      r.width_m = 4.0;
      r.height_m = 3.0;
      w.add_part(worlds::make_ramp(r), "ramp");
    }
    const auto map = PlanningMap::build(w);
    const SurfaceIndex& s = map.surfaces();
    for (std::int32_t max_step : {0, 1, 2}) {
      for (double radius : {0.6, 1.3, 2.7}) {
        const FootprintMask mask(s, max_step, radius, int(seed % 3));
        const auto in_disc = [&](std::int32_t dx, std::int32_t dy) {
          const double ex = std::max(0.0, std::abs(dx) - 0.5);
          const double ey = std::max(0.0, std::abs(dy) - 0.5);
          return (dx == 0 && dy == 0) || ex * ex + ey * ey < radius * radius;
        };
        const std::int32_t reach = std::int32_t(std::ceil(radius)) + 1;
        for (std::int32_t z = 0; z < s.nz(); ++z) {
          for (std::int32_t y = 0; y < s.ny(); ++y) {
            for (std::int32_t x = 0; x < s.nx(); ++x) {
              bool expected = false;
              for (std::int32_t dy = -reach; dy <= reach && !expected; ++dy) {
                for (std::int32_t dx = -reach; dx <= reach && !expected; ++dx) {
                  const std::int32_t wx = x + dx, wy = y + dy;
                  if (wx < 0 || wy < 0 || wx >= s.nx() || wy >= s.ny() || !in_disc(dx, dy)) {
                    continue;
                  }
                  expected = is_wall(s, wx, wy, z, max_step);
                }
              }
              ASSERT_EQ(mask.any_in_band(x, y, z, z + 1), expected)
                  << "seed " << seed << " step " << max_step << " r " << radius << " at " << x
                  << "," << y << "," << z;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace groundstar::planner
