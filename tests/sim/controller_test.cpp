#include "groundstar/sim/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace groundstar::sim {
namespace {

TEST(PathTracker, ProjectsOntoTheClosestSegmentWithArcLength) {
  PathTracker t({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}});
  EXPECT_DOUBLE_EQ(t.length_m(), 4.0);
  const auto p = t.project({1.0, 0.3, 0});
  EXPECT_NEAR(p.s_m, 1.0, 1e-12);
  EXPECT_NEAR(p.cross_track_m, 0.3, 1e-12);
  EXPECT_TRUE(t.point_at(3.0).isApprox(Vec3(2, 1, 0)));
  EXPECT_TRUE(t.point_at(-1.0).isApprox(Vec3(0, 0, 0)));
  EXPECT_TRUE(t.point_at(9.0).isApprox(Vec3(2, 2, 0)));
}

TEST(PathTracker, FollowsAHairpinInOrder) {
  // Out along y = 0 and back along y = 0.4. Early on the outbound leg, a point nearer the
  // return leg still projects onto the outbound one: the return leg's arc length there
  // (about 19 m) lies far outside the window around the previous projection.
  PathTracker t({{0, 0, 0}, {10, 0, 0}, {10, 0.4, 0}, {0, 0.4, 0}});
  for (double x = 0.0; x <= 0.75; x += 0.25) t.project({x, 0.0, 0});
  const auto p = t.project({1.0, 0.3, 0});
  EXPECT_NEAR(p.s_m, 1.0, 1e-9);
  EXPECT_NEAR(p.cross_track_m, 0.3, 1e-9);
  // Driven round the turn, the projection follows onto the return leg.
  for (double x = 1.0; x <= 9.75; x += 0.25) t.project({x, 0.0, 0});
  t.project({10.0, 0.2, 0});
  EXPECT_NEAR(t.project({9.0, 0.35, 0}).s_m, 11.4, 1e-9);
}

TEST(PathTracker, DoesNotGoBackOverATurnMade) {
  // Out along y = 0, a turn in place at (2, 0) (a lead-in's doubling back), and back along
  // y = 0.1. Back at x = 1, 4 cm off the outbound leg: within the window that leg is nearer,
  // so the projection slips back onto it (and the controller would turn round again);
  // once the turn is made, it stays on the return leg.
  const std::vector<Vec3> path{{0, 0, 0}, {2, 0, 0}, {2, 0.1, 0}, {0, 0.1, 0}};
  for (const bool keep : {false, true}) {
    PathTracker t(path);
    for (double x = 0.0; x <= 2.0; x += 0.25) t.project({x, 0.0, 0});
    t.project({2.0, 0.1, 0});
    if (keep) t.keep_beyond(2.0);
    const double s = t.project({1.0, 0.04, 0}).s_m;
    if (keep) {
      EXPECT_NEAR(s, 3.1, 1e-9);
    } else {
      EXPECT_NEAR(s, 1.0, 1e-9);
    }
  }
}

TEST(PurePursuit, SteersTowardThePathAndSlowsBeforeAClimb) {
  PathTracker path({{0, 0, 0}, {10, 0, 0}});
  PurePursuit::Config c;
  c.cruise_speed_m_s = 1.0;
  c.climb_speed_m_s = 0.3;
  c.climb_slowdown_m = 1.0;
  c.accel_m_s2 = 100.0;  // no ramp-up, to see the regulation alone
  PurePursuit pp(c, {{5.0, 0.1}});
  PlanarState s;
  s.position_m = {1.0, 0.5};  // left of the path: must turn right (negative curvature)
  s.speed_m_s = 1.0;
  const DriveCommand left = pp.update(s, 1.0, path, 0.1);
  EXPECT_LT(left.curvature_1_m, 0.0);
  EXPECT_FALSE(left.turn_in_place);
  s.position_m = {4.5, 0.0};
  const DriveCommand near_climb = pp.update(s, 4.5, path, 0.1);
  EXPECT_NEAR(near_climb.speed_m_s, 0.3, 1e-12);
  s.position_m = {2.0, 0.0};
  EXPECT_NEAR(pp.update(s, 2.0, path, 0.1).speed_m_s, 1.0, 1e-12);
}

TEST(PurePursuit, TurnsInPlaceWhenFacingAway) {
  PathTracker path({{0, 0, 0}, {10, 0, 0}});
  PurePursuit pp(PurePursuit::Config{}, {});
  PlanarState s;
  s.yaw_rad = std::numbers::pi;  // facing -x
  const DriveCommand cmd = pp.update(s, 0.0, path, 0.1);
  EXPECT_TRUE(cmd.turn_in_place);
  EXPECT_DOUBLE_EQ(cmd.speed_m_s, 0.0);
}

// A kinematic unicycle driven by the controller along an L: the largest distance from the
// polyline, and where it ends.
struct Drive {
  double max_off_m = 0.0;
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  double end_yaw = 0.0;
  std::size_t pivots_done = 0;
};
Drive drive_l(std::vector<PlannedPivot> pivots) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {3, 0, 0}, {3, 3, 0}};
  PathTracker path(pts);
  PurePursuit pp(PurePursuit::Config{}, {}, std::move(pivots));
  PlanarState s;
  Drive d;
  constexpr double dt = 1.0 / 60.0;
  for (int i = 0; i < 60 * 60; ++i) {
    const auto pr = path.project({s.position_m.x(), s.position_m.y(), 0.0});
    const DriveCommand cmd = pp.update(s, pr.s_m, path, dt);
    const double w = cmd.turn_in_place ? cmd.yaw_rate_rad_s : cmd.speed_m_s * cmd.curvature_1_m;
    const double v = cmd.turn_in_place ? 0.0 : cmd.speed_m_s;
    s.position_m += v * dt * Eigen::Vector2d(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
    s.yaw_rad += w * dt;
    s.speed_m_s = v;
    // Distance to the polyline.
    const Eigen::Vector2d p = s.position_m;
    const double off = std::min(std::hypot(p.y(), std::max({0.0, p.x() - 3.0, -p.x()})),
                                std::hypot(p.x() - 3.0, std::max({0.0, p.y() - 3.0, -p.y()})));
    d.max_off_m = std::max(d.max_off_m, off);
    if (path.length_m() - pr.s_m < 0.05) break;
  }
  d.end = s.position_m;
  d.end_yaw = s.yaw_rad;
  d.pivots_done = pp.pivots_done();
  return d;
}

TEST(PurePursuit, StopsAndTurnsInPlaceWhereThePlanSaysInsteadOfCuttingTheCorner) {
  const Drive curve = drive_l({});
  const Drive pivot = drive_l({{3.0, std::numbers::pi / 2}});
  EXPECT_GT(curve.max_off_m, 0.1);   // pure pursuit rounds the corner off
  EXPECT_LT(pivot.max_off_m, 0.04);  // drives to it, turns there, drives on
  EXPECT_EQ(pivot.pivots_done, 1u);
  EXPECT_NEAR(pivot.end.x(), 3.0, 0.03);
  EXPECT_GT(pivot.end.y(), 2.9);
}

TEST(SkidSteer, WheelSpeedsFromSpeedAndCurvature) {
  DriveCommand cmd;
  cmd.speed_m_s = 1.0;
  cmd.curvature_1_m = 0.5;  // turning left: right side faster
  const WheelSpeeds w = skid_steer_wheel_speeds(cmd, 0.5, 0.1, 100.0);
  EXPECT_NEAR(w.left_rad_s, (1.0 - 0.5 * 0.25) / 0.1, 1e-12);
  EXPECT_NEAR(w.right_rad_s, (1.0 + 0.5 * 0.25) / 0.1, 1e-12);
  // Capped together: the ratio (the curvature) survives.
  const WheelSpeeds capped = skid_steer_wheel_speeds(cmd, 0.5, 0.1, 5.0);
  EXPECT_NEAR(capped.right_rad_s, 5.0, 1e-12);
  EXPECT_NEAR(capped.left_rad_s / capped.right_rad_s, w.left_rad_s / w.right_rad_s, 1e-12);
}

}  // namespace
}  // namespace groundstar::sim
