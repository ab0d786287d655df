// BodySweep against the body checker (poses, straight drives, turns in place) on random
// worlds, and its disc against brute force.

#include "groundstar/planner/body_sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

using SweepWorld = testing::WallWorld;

// The whole map as a sweep's region.
Eigen::Array4i all(const SweepWorld& w) {
  return {0, 0, w.map.grid().size_cells[0], w.map.grid().size_cells[1]};
}

TEST(BodySweep, AgreesWithTheBodyCheckerOnRandomWorlds) {
  int clear = 0, blocked = 0, turns_blocked = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const SweepWorld w(testing::random_world(seed, {24, 20, 8}, 6, 5));
    const BodyShape body{1.0 + 0.4 * double(seed % 3), 0.7};
    const BodyChecker checker(w.walls, w.map.grid(), w.limits, body);
    const BodySweep sweep(w.walls, w.map.grid(), w.limits, body, all(w));
    testing::Rng rng(seed + 100);
    for (int k = 0; k < 80; ++k) {
      const Pose2 pose{{rng.uniform(20, 220) / 10.0, rng.uniform(20, 180) / 10.0},
                       rng.uniform(0, 628) / 100.0};
      const std::int32_t level = rng.uniform(0, 3);
      const bool c = sweep.clear(pose, level);
      EXPECT_EQ(c, checker.clear(pose, level)) << seed << " " << k;
      (c ? clear : blocked) += 1;
      // A straight drive along the heading: clear exactly when every pose on the way is, and
      // poses a half-length apart cover the way.
      const double len = rng.uniform(0, 40) / 10.0;
      const Eigen::Vector2d u(std::cos(pose.heading_rad), std::sin(pose.heading_rad));
      const Eigen::Vector2d end = pose.xy_m + len * u;
      const int n = std::max(1, int(std::ceil(len / (0.5 * body.half_length_m))));
      bool all = true;
      for (int i = 0; i <= n; ++i) {
        all = all && checker.clear({pose.xy_m + (len * i / n) * u, pose.heading_rad}, level);
      }
      EXPECT_EQ(sweep.straight_clear(pose.xy_m, end, pose.heading_rad, level), all)
          << seed << " " << k;
      // A turn in place: as the checker samples it.
      const double to = pose.heading_rad + rng.uniform(-300, 300) / 100.0;
      const bool turn = sweep.turn_clear(pose.xy_m, pose.heading_rad, to, level);
      EXPECT_EQ(turn, !checker.turn_hit(pose.xy_m, pose.heading_rad, to, level))
          << seed << " " << k;
      turns_blocked += !turn;
    }
  }
  EXPECT_GT(clear, 100);
  EXPECT_GT(blocked, 100);
  EXPECT_GT(turns_blocked, 100);
}

TEST(BodySweep, DiscAgreesWithBruteForce) {
  const SweepWorld w(testing::random_world(3, {30, 30, 8}, 10, 5));
  const BodySweep sweep(w.walls, w.map.grid(), w.limits, BodyShape{0.5, 0.3}, all(w));
  CellLimits bands = w.limits;
  bands.footprint = &w.walls;
  testing::Rng rng(7);
  int blocked = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector2d c(rng.uniform(0, 3000) / 100.0, rng.uniform(0, 3000) / 100.0);
    const double r = rng.uniform(10, 600) / 100.0;
    const std::int32_t level = rng.uniform(0, 3);
    // A wall column's square meets the open disc: its nearest point is nearer than r.
    bool hit = false;
    for (std::int32_t y = 0; y < 30 && !hit; ++y) {
      for (std::int32_t x = 0; x < 30 && !hit; ++x) {
        if (bands.footprint_clear(x, y, level)) continue;
        const Eigen::Vector2d q(std::clamp(c.x(), double(x), x + 1.0),
                                std::clamp(c.y(), double(y), y + 1.0));
        hit = (q - c).norm() < r - 1e-6;
      }
    }
    EXPECT_EQ(sweep.disc_clear(c, r, level), !hit) << k;
    blocked += hit;
  }
  EXPECT_GT(blocked, 50);
  EXPECT_LT(blocked, 250);
}

}  // namespace
}  // namespace groundstar::planner
