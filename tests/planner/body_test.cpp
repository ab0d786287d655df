// The body rectangle against brute force, and the cases the heading-aware checks exist for:
// a corridor exactly as wide as the body, a pivot at a slot's corner.

#include "groundstar/planner/body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "groundstar/planner/planner.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

constexpr double kPi = std::numbers::pi;

using BodyWorld = testing::WallWorld;

// Whether a point (cells) lies in the rectangle of `pose` grown by `grow` cells.
bool inside(const Pose2& pose, const BodyShape& body, double res, double grow,
            const Eigen::Vector2d& q_cells) {
  const Eigen::Vector2d d = q_cells - pose.xy_m / res;
  const Eigen::Vector2d u(std::cos(pose.heading_rad), std::sin(pose.heading_rad));
  return std::abs(d.dot(u)) < body.half_length_m / res + grow &&
         std::abs(d.x() * -u.y() + d.y() * u.x()) < body.half_width_m / res + grow;
}

// Brute force: a wall column counts when a sample point of its square on a 1/20-cell lattice
// lies in the rectangle grown by `grow` cells (a rectangle that meets a square's interior
// holds a sample once grown by 0.05).
bool brute_hit(const BodyWorld& w, const Pose2& pose, const BodyShape& body, std::int32_t level,
               double grow) {
  const double res = w.map.grid().resolution_m;
  CellLimits bands = w.limits;
  bands.footprint = &w.walls;
  const Eigen::Vector2d c = pose.xy_m / res;
  const double reach = body.circumradius_m() / res + 1.0;
  for (std::int32_t y = 0; y < w.map.grid().size_cells[1]; ++y) {
    for (std::int32_t x = 0; x < w.map.grid().size_cells[0]; ++x) {
      if (std::abs(x + 0.5 - c.x()) > reach || std::abs(y + 0.5 - c.y()) > reach) continue;
      if (bands.footprint_clear(x, y, level)) continue;
      for (int i = 0; i < 20; ++i) {
        for (int j = 0; j < 20; ++j) {
          if (inside(pose, body, res, grow, {x + (i + 0.5) / 20.0, y + (j + 0.5) / 20.0})) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

TEST(BodyChecker, AgreesWithBruteForceOnRandomWorlds) {
  int hits = 0, clears = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const BodyWorld w(testing::random_world(seed, {24, 20, 8}, 6, 5));
    const BodyShape body{1.0 + 0.4 * double(seed % 3), 0.7};
    const BodyChecker checker(w.walls, w.map.grid(), w.limits, body);
    testing::Rng rng(seed);
    for (int k = 0; k < 60; ++k) {
      const Pose2 pose{{rng.uniform(20, 220) / 10.0, rng.uniform(20, 180) / 10.0},
                       rng.uniform(0, 628) / 100.0};
      const std::int32_t level = rng.uniform(0, 3);
      const bool hit = !checker.clear(pose, level);
      // Sound: what brute force sees inside the rectangle, the checker sees; and the checker
      // sees nothing brute force misses on a rectangle a hair larger.
      if (brute_hit(w, pose, body, level, -0.02)) {
        EXPECT_TRUE(hit) << seed << " " << k;
      }
      if (hit) {
        EXPECT_TRUE(brute_hit(w, pose, body, level, 0.05)) << seed << " " << k;
      }
      (hit ? hits : clears) += 1;
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(clears, 50);
}

TEST(BodyChecker, ACorridorExactlyAsWideAsTheBodyIsDrivenStraight) {
  // Walls 2 cells tall along y = [0, 4) and [10, 14) at 0.1 m cells: a corridor 0.6 m wide.
  const BodyWorld w(testing::box_world({60, 14, 6}, {{0, 0, 60, 4, 2}, {0, 10, 60, 14, 2}}, 0.1));
  const BodyShape body{0.5, 0.3};
  const BodyChecker checker(w.walls, w.map.grid(), w.limits, body);
  EXPECT_TRUE(checker.clear({{3.0, 0.7}, 0.0}, 0));
  EXPECT_TRUE(checker.clear({{3.0, 0.7}, kPi}, 0));
  EXPECT_FALSE(checker.clear({{3.0, 0.71}, 0.0}, 0));  // a centimetre off the axis
  EXPECT_NEAR(checker.hit({{3.0, 0.71}, 0.0}, 0)->depth_m, 0.01, 1e-6);  // that deep
  EXPECT_FALSE(checker.clear({{3.0, 0.7}, 0.02}, 0));                    // a degree off the heading
  // Driven along the corridor, the whole path is clear.
  DrapedPath path;
  path.points = {{0.6, 0.7, 0.0}, {5.4, 0.7, 0.0}};
  EXPECT_TRUE(check_body(path, checker).clear());
}

TEST(BodyChecker, APivotAtASlotsCornerIsTurnedOnlyWhereItsCircleFits) {
  // An L-shaped slot 0.1 m wider than the body (0.9 m for 1.2 x 0.8 m) at 0.1 m cells: in
  // along x, out along y. Pivoting in the corner square the body's ends swing into the walls.
  // With the corner opened to a room its circle fits in, the same turn is clear.
  const BodyShape body{0.6, 0.4};
  // Cells of 0.1 m: the x leg is y in [20, 29), the y leg x in [31, 40).
  const BodyWorld narrow(testing::slot_world(false));
  // The same with a room x in [27, 44), y in [16, 33) around the corner.
  const BodyWorld open(testing::slot_world(true));
  const BodyChecker nc(narrow.walls, narrow.map.grid(), narrow.limits, body);
  const BodyChecker oc(open.walls, open.map.grid(), open.limits, body);
  const Eigen::Vector2d corner(3.55, 2.45);      // the centre of the corner square
  EXPECT_TRUE(nc.clear({{3.4, 2.45}, 0.0}, 0));  // as far into the x leg as it goes
  EXPECT_FALSE(nc.clear({{3.41, 2.45}, 0.0}, 0));
  EXPECT_TRUE(nc.clear({{3.55, 2.6}, kPi / 2}, 0));  // as low in the y leg as it goes
  EXPECT_FALSE(nc.clear({{3.55, 2.59}, kPi / 2}, 0));
  EXPECT_TRUE(nc.turn_hit(corner, 0.0, kPi / 2, 0));  // no place to pivot: refused
  EXPECT_FALSE(oc.turn_hit(corner, 0.0, kPi / 2, 0));
  EXPECT_FALSE(oc.turn_hit(corner, kPi / 2, 0.0, 0));
  // check_body on the L path: the pivot in the slot hits, in the room the path is clear.
  DrapedPath path;
  path.points = {{0.7, 2.45, 0.0}, {3.55, 2.45, 0.0}, {3.55, 5.3, 0.0}};
  const BodyReport r = check_body(path, nc);
  EXPECT_EQ(r.turns, 1u);
  EXPECT_EQ(r.turn_hits, 1u);
  EXPECT_FALSE(r.clear());
  EXPECT_EQ(r.deep_hits, r.straight_hits + r.turn_hits);  // no margin: every hit is deep
  EXPECT_TRUE(r.first_hit_at.has_value());
  const BodyReport ro = check_body(path, oc);
  EXPECT_TRUE(ro.clear()) << ro.straight_hits << " " << ro.turn_hits;
  EXPECT_EQ(ro.turns, 1u);
}

TEST(BodyChecker, ATurnTheEndsClearButTheSweepDoesNotIsTheFirstHitInPathOrder) {
  // A room 1.3 m square between an x leg and a y leg (0.9 m wide, the y leg closed at 5.5 m),
  // a 1.2 x 0.8 m body: it stands in the room's middle along x and along y, but turning there
  // its corners reach 0.71 m out. The path pivots there, then drives into the closed leg's end.
  const BodyWorld w(testing::box_world({60, 60, 6},
                                       {{0, 0, 60, 18, 3},
                                        {0, 18, 31, 20, 3},
                                        {0, 29, 31, 60, 3},
                                        {44, 18, 60, 60, 3},
                                        {31, 31, 33, 60, 3},
                                        {42, 31, 44, 60, 3},
                                        {33, 55, 42, 60, 3}},
                                       0.1));
  const BodyShape body{0.6, 0.4};
  const BodyChecker checker(w.walls, w.map.grid(), w.limits, body);
  const Eigen::Vector2d middle(3.75, 2.45);
  EXPECT_TRUE(checker.clear({middle, 0.0}, 0));
  EXPECT_TRUE(checker.clear({middle, kPi / 2}, 0));
  EXPECT_FALSE(checker.clear({middle, kPi / 4}, 0));
  DrapedPath path;
  path.points = {{1.0, 2.45, 0.0}, {3.75, 2.45, 0.0}, {3.75, 5.2, 0.0}};
  const BodyReport r = check_body(path, checker);
  EXPECT_EQ(r.turns, 1u);
  EXPECT_EQ(r.turn_hits, 1u);
  EXPECT_GT(r.straight_hits, 0u);  // the front in the leg's end
  ASSERT_TRUE(r.first_hit_at.has_value());
  EXPECT_NEAR((*r.first_hit_at - Vec3(3.75, 2.45, 0.0)).norm(), 0.0, 1e-9);
}

TEST(PathHeadings, VerticalSegmentsTakeTheirNeighboursHeading) {
  DrapedPath p;
  p.points = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0.1}, {1, 1, 0.1}};
  const auto h = path_headings(p);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_DOUBLE_EQ(h[0], 0.0);
  EXPECT_DOUBLE_EQ(h[1], 0.0);  // leaving it: the vertical segment, which takes the one before
  EXPECT_DOUBLE_EQ(h[2], kPi / 2);
  EXPECT_DOUBLE_EQ(h[3], kPi / 2);
  DrapedPath up;
  up.points = {{2, 2, 0}, {2, 2, 0.1}, {2, 3, 0.1}};
  EXPECT_DOUBLE_EQ(path_headings(up)[0], kPi / 2);  // at the start: the one after
}

TEST(BodyShape, IsTheOutlinePlusItsMargin) {
  vehicles::PlannerLimits l;
  EXPECT_TRUE(BodyShape::of(l).empty());
  l.body_length_m = 1.5;
  l.body_width_m = 1.2;
  l.body_margin_m = 0.05;
  const BodyShape b = BodyShape::of(l);
  EXPECT_DOUBLE_EQ(b.half_length_m, 0.8);
  EXPECT_DOUBLE_EQ(b.half_width_m, 0.65);
  EXPECT_DOUBLE_EQ(b.circumradius_m(), std::hypot(0.8, 0.65));
}

}  // namespace
}  // namespace groundstar::planner
