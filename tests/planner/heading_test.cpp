// The heading-aware stage: the slot cases the issue names (an exact-width corridor driven
// straight, a 90 degree turn in a slot 0.1 m wider than the body refused, the same turn made
// in a room), determinism, the plan that goes round a passage the body does not fit, and the
// yard's ramp taken square between its edges.

#include "groundstar/planner/heading.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

constexpr double kPi = std::numbers::pi;

using SweepWorld = testing::WallWorld;

DrapedPath l_path() {
  DrapedPath p;
  p.points = {{0.7, 2.45, 0.0}, {3.55, 2.45, 0.0}, {3.55, 5.3, 0.0}};
  return p;
}

TEST(RefineHeadings, ACorridorExactlyAsWideAsTheBodyIsDrivenStraight) {
  const SweepWorld w(testing::box_world({60, 14, 6}, {{0, 0, 60, 4, 2}, {0, 10, 60, 14, 2}}, 0.1));
  DrapedPath path;
  path.points = {{0.6, 0.7, 0.0}, {5.4, 0.7, 0.0}};
  const HeadingResult r =
      refine_headings(path, w.map.surfaces(), w.map.grid(), w.limits, w.walls, BodyShape{0.5, 0.3});
  EXPECT_TRUE(r.report.ok());
  EXPECT_EQ(r.report.stretches, 0u);
  EXPECT_EQ(r.path.points, path.points);
  EXPECT_EQ(r.path.headings_rad, (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(r.path.pivots.empty());
}

TEST(RefineHeadings, ATurnInASlotATenthWiderThanTheBodyIsRefusedAndMadeInARoom) {
  const BodyShape body{0.6, 0.4};  // 1.2 x 0.8 m: no 0.9 m L-corridor turns it
  const SweepWorld narrow(testing::slot_world(false));
  const HeadingResult n = refine_headings(l_path(), narrow.map.surfaces(), narrow.map.grid(),
                                          narrow.limits, narrow.walls, body);
  EXPECT_FALSE(n.report.ok());
  ASSERT_TRUE(n.report.too_narrow_at.has_value());
  EXPECT_LT((n.report.too_narrow_at->head<2>() - Eigen::Vector2d(3.55, 2.45)).norm(), 1.0);
  EXPECT_EQ(n.path.points, l_path().points);  // refused: the route as it came

  const SweepWorld open(testing::slot_world(true));
  const HeadingResult o = refine_headings(l_path(), open.map.surfaces(), open.map.grid(),
                                          open.limits, open.walls, body);
  ASSERT_TRUE(o.report.ok());
  ASSERT_FALSE(o.path.pivots.empty());
  // Every segment and every turn of the refined route is clear for the body.
  const BodyChecker checker(open.walls, open.map.grid(), open.limits, body);
  const BodyReport check = check_body(o.path, checker);
  EXPECT_TRUE(check.clear()) << check.straight_hits << " " << check.turn_hits;
  EXPECT_EQ(o.path.headings_rad.size(), o.path.points.size());
  // The turn itself is in the room (x in [2.7, 4.4), y in [1.6, 3.3)).
  bool in_room = false;
  for (const Pivot& p : o.path.pivots) {
    in_room |= p.at.x() > 2.7 && p.at.x() < 4.4 && p.at.y() > 1.6 && p.at.y() < 3.3;
  }
  EXPECT_TRUE(in_room);
  EXPECT_NEAR(o.path.points.back().x(), 3.55, 1e-9);
  EXPECT_NEAR(o.path.points.back().y(), 5.3, 1e-9);
}

TEST(RefineHeadings, IsDeterministic) {
  const SweepWorld w(testing::random_world(11, {40, 40, 8}, 12, 5));
  DrapedPath path;
  path.points = {{0.5, 0.5, 0.0}, {20.0, 35.0, 0.0}, {38.0, 2.0, 0.0}};
  const BodyShape body{2.0, 1.2};
  const HeadingResult a =
      refine_headings(path, w.map.surfaces(), w.map.grid(), w.limits, w.walls, body);
  const HeadingResult b =
      refine_headings(path, w.map.surfaces(), w.map.grid(), w.limits, w.walls, body);
  EXPECT_EQ(a.path.points, b.path.points);
  EXPECT_EQ(a.path.headings_rad, b.path.headings_rad);
  EXPECT_EQ(a.report.expanded, b.report.expanded);
  EXPECT_EQ(a.report.too_narrow_at.has_value(), b.report.too_narrow_at.has_value());
}

// A corridor 1.6 m wide up the left side, an L-shaped passage 0.9 m wide out of it (in
// along x at y in [2.0, 2.9), up along y at x in [5.1, 6.0)) and a band 2 m wide along the
// top joining the corridor to the top of the L. The goal lies in the L's upright: the short
// way turns inside the L, the long one pivots in the band and drives straight down into it.
// `band`: the top band open.
worlds::World two_ways(bool band) {
  std::vector<std::array<int, 5>> boxes = {
      {16, 0, 100, 20, 3}, {16, 29, 51, 80, 3}, {60, 20, 100, 80, 3}};
  if (!band) boxes.push_back({0, 80, 51, 100, 3});
  return testing::box_world({100, 100, 6}, boxes, 0.1);
}

vehicles::PlannerLimits long_body() {
  vehicles::PlannerLimits l;
  l.max_step_m = 0.1;
  l.clearance_m = 0.4;
  l.max_slope_deg = 30.0;
  l.footprint_radius_m = 0.4;
  l.body_length_m = 1.2;
  l.body_width_m = 0.8;
  l.body_margin_m = 0.0;
  return l;
}

TEST(PlanHeadings, GoesRoundAPassageTheBodyDoesNotFit) {
  const PlanningMap map = PlanningMap::build(two_ways(true));
  const Vec3 start(0.8, 2.45, 0.0), goal(5.55, 5.0, 0.0);
  PlannerParams off;
  off.heading.enabled = false;
  const PlanResult short_way = plan(map, start, goal, long_body(), off);
  ASSERT_EQ(short_way.status, PlanStatus::kOk);
  const auto body_short = check_plan_body(map, short_way, long_body());
  ASSERT_TRUE(body_short.has_value());
  EXPECT_FALSE(body_short->clear());  // the disc fits the L, the body does not turn in it

  const PlanResult r = plan(map, start, goal, long_body(), PlannerParams{});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  ASSERT_TRUE(r.heading.has_value());
  EXPECT_GE(r.heading->rounds, 1u);
  EXPECT_GT(r.path.length_m, short_way.path.length_m + 4.0);  // round by the band
  const auto body = check_plan_body(map, r, long_body());
  ASSERT_TRUE(body.has_value());
  EXPECT_TRUE(body->clear()) << body->straight_hits << " " << body->turn_hits;
  // The route it drives never enters the L's lower leg.
  for (const Vec3& p : r.path.points) EXPECT_FALSE(p.x() > 2.0 && p.y() < 3.0) << p.transpose();
}

TEST(PlanHeadings, RefusesWithWhereWhenNoWayFits) {
  const PlanningMap map = PlanningMap::build(two_ways(false));
  const PlanResult r = plan(map, {0.8, 2.45, 0.0}, {5.55, 5.0, 0.0}, long_body(), PlannerParams{});
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  ASSERT_TRUE(r.heading.has_value());
  ASSERT_TRUE(r.heading->too_narrow_at.has_value());
  EXPECT_NE(r.reason.find("too_narrow_at ("), std::string::npos) << r.reason;
}

TEST(PlanHeadings, TakesTheYardsRampUpBetweenItsEdgesSquare) {
  // The yard's deck is reached by a ramp 1.5 m wide whose side edges drop more than a step:
  // 1.4 m of it is open to ugv-large's 1.64 x 1.34 m outline (margin included), so the body
  // must drive up it square, along +y at x 16.75 within a few centimetres. The pass up it
  // changes level at every cell, so it is swept on the levels it climbs through.
  const worlds::World w = worlds::builtin_scene("yard");
  const PlanningMap map = PlanningMap::build(w);
  const vehicles::PlannerLimits limits = vehicles::builtin_vehicle("ugv-large").limits;
  const PlanResult r = plan(map, *w.start_m, *w.goal_m, limits, PlannerParams{});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.reason;
  ASSERT_TRUE(r.heading.has_value());
  EXPECT_GE(r.heading->replanned, 1u);
  EXPECT_GT(r.heading->margin_m, 0.0);
  const auto body = check_plan_body(map, r, limits);
  ASSERT_TRUE(body.has_value());
  EXPECT_TRUE(body->clear()) << body->straight_hits << " " << body->turn_hits;
  int on_ramp = 0;
  const auto& p = r.path.points;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const auto inside = [](const Vec3& q) {
      // Where its edges stand higher than a step over the ground: from 0.82 m up the ramp.
      return q.x() > 16.0 && q.x() < 17.5 && q.y() > 14.3 && q.y() < 15.0;
    };
    if (!inside(p[i]) || !inside(p[i + 1]) || (p[i + 1] - p[i]).head<2>().norm() < 1e-9) continue;
    ++on_ramp;
    EXPECT_NEAR(r.path.headings_rad[i], kPi / 2, 0.07) << i;
    EXPECT_NEAR(p[i].x(), 16.75, 0.06) << i;
  }
  EXPECT_GE(on_ramp, 1);
}

}  // namespace
}  // namespace groundstar::planner
