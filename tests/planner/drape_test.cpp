#include "groundstar/planner/drape.hpp"

#include <gtest/gtest.h>

#include "groundstar/planner/detail/graphs.hpp"
#include "groundstar/planner/detail/search.hpp"
#include "groundstar/planner/planner.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

CellLimits cells(int step, int clearance = 1) {
  CellLimits l;
  l.max_step_cells = step;
  l.max_gap_cells = std::max(0, step - 1);
  l.clearance_cells = clearance;
  l.max_slope_rad = 0.6f;
  return l;
}

TEST(Drape, LabelsGroundClimbObstacleDescent) {
  // A 2-cell box from x = 5 to 8 across the map.
  const auto world = testing::box_world({14, 4, 6}, {{5, 0, 8, 4, 2}});
  const auto map = PlanningMap::build(world);
  const std::vector<RawNode> raw = {
      {{0.5, 1.5, 0.5}, 0}, {{6.5, 1.5, 2.5}, 2}, {{13.5, 1.5, 0.5}, 0}};
  const DrapedPath d = drape(raw, map.surfaces(), map.grid(), cells(2));
  ASSERT_EQ(d.segments.size(), 5u);
  const SegmentKind kinds[] = {SegmentKind::kGround, SegmentKind::kClimb, SegmentKind::kObstacle,
                               SegmentKind::kDescent, SegmentKind::kGround};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(d.segments[i].kind, kinds[i]) << i;
  EXPECT_DOUBLE_EQ(d.segments[1].height_change_m, 2.0);
  EXPECT_DOUBLE_EQ(d.segments[3].height_change_m, -2.0);
  EXPECT_DOUBLE_EQ(d.segments[1].from.x(), 5.0);  // the climb is at the box's face
  ASSERT_EQ(d.climbs.size(), 1u);
  EXPECT_DOUBLE_EQ(d.climbs[0].at_m, 4.5);
  EXPECT_DOUBLE_EQ(d.length_m, 13.0 + 4.0);
  EXPECT_EQ(d.limit_violations, 0);
}

TEST(Drape, ShortcutsNeverCrossTallObstaclesOrAddClimbs) {
  // Raw path goes around a tall box and beside a low one; the shortcut may cut neither.
  const auto world = testing::box_world({20, 20, 10}, {{6, 6, 12, 12, 8}, {2, 13, 5, 16, 1}});
  const auto map = PlanningMap::build(world);
  std::vector<RawNode> raw;
  for (int x = 1; x <= 15; ++x) raw.push_back({{x + 0.5, 4.5, 0.5}, 0});
  for (int y = 5; y <= 15; ++y) raw.push_back({{15.5, y + 0.5, 0.5}, 0});
  const DrapedPath d = drape(raw, map.surfaces(), map.grid(), cells(1));
  EXPECT_TRUE(d.climbs.empty());
  for (const Vec3& p : d.points) EXPECT_DOUBLE_EQ(p.z(), 0.0);
  // The corner is cut, but the path stays clear of the tall box [6, 12]^2.
  EXPECT_LT(d.length_m, 14.0 + 11.0);
  for (std::size_t i = 1; i < d.points.size(); ++i) {
    for (double t = 0; t <= 1.0; t += 0.01) {
      const Vec3 p = d.points[i - 1] + t * (d.points[i] - d.points[i - 1]);
      EXPECT_FALSE(p.x() > 6 && p.x() < 12 && p.y() > 6 && p.y() < 12) << p.transpose();
    }
  }
}

TEST(Drape, ShortcutsDoNotSqueezeThroughACorner) {
  // Two pillars meet at the corner (2, 2); the raw edge through it is not drivable, and
  // densifying it for shortcuts must not hide that.
  worlds::GridSpec g;
  g.resolution_m = 1;
  g.size_cells = {5, 5, 4};
  std::vector<CellIndex> occ;
  for (int z = 0; z < 4; ++z) {
    occ.push_back({1, 2, z});
    occ.push_back({2, 1, z});
  }
  const auto v = testing::voxels_from(g, occ);
  const SurfaceIndex si(worlds::to_columns(v), true);
  const std::vector<RawNode> raw = {{{0.5, 0.5, 0.5}, 0}, {{3.5, 3.5, 0.5}, 0}};
  EXPECT_FALSE(walkable(si, cells(1), {0.5, 0.5}, {3.5, 3.5}, 0, 0));
  for (bool shortcut : {false, true}) {
    DrapeOptions o;
    o.shortcut = shortcut;
    EXPECT_EQ(drape(raw, si, g, cells(1), o).limit_violations, 1) << "shortcut " << shortcut;
  }
}

TEST(Drape, ACornerIsPassedAsTheGridsDiagonalMovePassesIt) {
  // Off a 1-cell box (x < 3) down to the floor, diagonally past the corner (3, 3) of a
  // 2-cell box (x >= 3, y >= 3). Either side column is within a step of the start, but only
  // the floor's (2, 2) leads on to (3, 2): the grid planner takes this diagonal move, so the
  // walk must too, or every grid route that takes it would be reported undrivable.
  const auto world = testing::box_world({6, 6, 4}, {{0, 3, 3, 6, 1}, {3, 3, 6, 6, 2}});
  const auto map = PlanningMap::build(world);
  EXPECT_TRUE(walkable(map.surfaces(), cells(1), {2.5, 3.5}, {3.5, 2.5}, 1, 0));
  GridGraph grid(map.surfaces(), cells(1));
  const auto from = grid.id({2, 3, 1});
  ASSERT_TRUE(grid.support({2, 3, 1}).valid);
  bool diagonal = false;
  grid.for_each_neighbor(from, [&](GridGraph::NodeId v, float) {
    diagonal |= grid.cell(v) == CellIndex{3, 2, 0};
  });
  EXPECT_TRUE(diagonal);
  // Through the corner straight between two boxes too tall to pass by: still refused.
  const auto walls = testing::box_world({6, 6, 4}, {{0, 3, 3, 6, 3}, {3, 0, 6, 3, 3}});
  const auto walled = PlanningMap::build(walls);
  EXPECT_FALSE(walkable(walled.surfaces(), cells(1), {2.5, 2.5}, {3.5, 3.5}, 0, 0));
}

TEST(Drape, LongStraightRouteBecomesOneSegment) {
  // 20000 collinear raw nodes (the case that was quadratic before the shortcut search
  // doubled and bisected; its cost is a benchmark matter, not asserted here).
  const auto world = testing::box_world({20000, 1, 2}, {});
  const auto map = PlanningMap::build(world);
  std::vector<RawNode> raw;
  for (int x = 0; x < 20000; ++x) raw.push_back({{x + 0.5, 0.5, 0.5}, 0});
  const DrapedPath d = drape(raw, map.surfaces(), map.grid(), cells(1));
  EXPECT_EQ(d.segments.size(), 1u);
  EXPECT_DOUBLE_EQ(d.length_m, 19999.0);
}

TEST(Drape, RampStaircaseIsASlopeNotAClimb) {
  worlds::World w;
  w.source = "ramp";
  w.grid.resolution_m = 0.1;
  w.grid.size_cells = {60, 10, 10};
  w.floor = true;
  worlds::RampSpec r;
  r.origin_m = Vec3(1.0, 0.5, 0.0);
  r.length_m = 3.0;
  r.width_m = 1.0;
  r.height_m = 0.5;
  w.add_part(worlds::make_ramp(r), "ramp");
  const auto map = PlanningMap::build(w);
  vehicles::PlannerLimits l;
  l.max_step_m = 0.1;
  l.clearance_m = 0.2;
  l.max_slope_deg = 20;
  PlannerParams p;
  p.planner = PlannerKind::kGrid;
  const auto res = plan(map, {0.25, 0.55, 0}, {3.95, 0.55, 0.5}, l, p);
  ASSERT_EQ(res.status, PlanStatus::kOk);
  EXPECT_TRUE(res.path.climbs.empty());
  EXPECT_NEAR(res.path.points.back().z(), 0.5, 0.11);
}

}  // namespace
}  // namespace groundstar::planner
