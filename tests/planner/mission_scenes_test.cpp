// The calibration scenes (step, ramp, stairs) and the default mission (yard) planned with
// ugv-small's limits: what the planner climbs, and what it must go around.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "groundstar/planner/planner.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/primitives.hpp"

namespace groundstar::planner {
namespace {

// ugv-small's planner limits (vehicles/data/ugv-small.yaml).
vehicles::PlannerLimits ugv_small(double max_step_m = 0.12) {
  vehicles::PlannerLimits l;
  l.max_step_m = max_step_m;
  l.max_slope_deg = 25.0;
  l.clearance_m = 0.4;
  return l;
}

PlanResult plan_scene(const std::string& scene, const vehicles::PlannerLimits& limits,
                      PlannerParams params = {}) {
  const worlds::World w = worlds::builtin_scene(scene);
  const PlanningMap map = PlanningMap::build(w);
  return plan(map, *w.start_m, *w.goal_m, limits, params);
}

TEST(MissionScenes, LowStepIsClimbedOnce) {
  const PlanResult r = plan_scene("step:0.05", ugv_small());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  ASSERT_EQ(r.path.climbs.size(), 1u);
  EXPECT_NEAR(r.path.climbs[0].height_m, 0.05, 1e-9);
  EXPECT_NEAR(r.path.climbs[0].from.x(), 2.0, 0.02);
  EXPECT_NEAR(r.path.points.back().z(), 0.05, 1e-9);
  EXPECT_EQ(r.path.limit_violations, 0);
}

TEST(MissionScenes, StepAboveTheLimitHasNoWayAround) {
  EXPECT_EQ(plan_scene("step:0.2", ugv_small()).status, PlanStatus::kNoPath);
}

TEST(MissionScenes, RampWithinTheSlopeLimitIsDriven) {
  const PlanResult r = plan_scene("ramp:15", ugv_small());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(r.path.climbs.empty());  // a slope, not a step
  EXPECT_LE(r.path.max_step_m, 0.12);
  EXPECT_NEAR(r.path.points.back().z(), 0.4, 1e-9);
  // Steeper than max_slope_deg: the platform is out of reach.
  EXPECT_EQ(plan_scene("ramp:30", ugv_small()).status, PlanStatus::kNoPath);
}

TEST(MissionScenes, StairsAreThreeClimbs) {
  const PlanResult r = plan_scene("stairs", ugv_small());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  ASSERT_EQ(r.path.climbs.size(), 3u);
  for (const Climb& c : r.path.climbs) EXPECT_NEAR(c.height_m, 0.08, 1e-9);
  EXPECT_EQ(plan_scene("stairs:0.15", ugv_small()).status, PlanStatus::kNoPath);
}

// The yard is built and voxelised once for all its tests.
class Yard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = std::make_unique<worlds::World>(worlds::builtin_scene("yard"));
    map_ = std::make_unique<PlanningMap>(PlanningMap::build(*world_));
  }
  static void TearDownTestSuite() {
    map_.reset();
    world_.reset();
  }

  static PlanResult run(PlannerKind kind, double max_step_m = 0.12) {
    PlannerParams p;
    p.planner = kind;
    return plan(*map_, *world_->start_m, *world_->goal_m, ugv_small(max_step_m), p);
  }

  // Boxes ugv-small can neither climb nor drive under (pallets, crates, walls), without the
  // deck the goal stands on.
  static bool blocked(const worlds::BoxObstacle& b) {
    const Vec3& g = *world_->goal_m;
    const Vec3 lo = b.center_m - b.half_extents_m, hi = b.center_m + b.half_extents_m;
    const bool under_goal = g.x() > lo.x() && g.x() < hi.x() && g.y() > lo.y() && g.y() < hi.y();
    return 2 * b.half_extents_m.z() > 0.12 && !under_goal;
  }

  // Every point of the draped path, sampled every 1 cm, lies outside the blocked boxes'
  // footprints (shrunk by half a cell: the path may run along a box's side).
  static void expect_avoids_blocked_boxes(const DrapedPath& path) {
    const double margin = 0.5 * world_->grid.resolution_m;
    for (std::size_t i = 0; i + 1 < path.points.size(); ++i) {
      const Vec3 a = path.points[i], b = path.points[i + 1];
      const int n = 1 + static_cast<int>((b - a).norm() / 0.01);
      for (int k = 0; k <= n; ++k) {
        const Vec3 p = a + (b - a) * (double(k) / n);
        for (const worlds::BoxObstacle& box : world_->boxes) {
          if (!blocked(box)) continue;
          const Vec3 d = (p - box.center_m).cwiseAbs();
          ASSERT_FALSE(d.x() < box.half_extents_m.x() - margin &&
                       d.y() < box.half_extents_m.y() - margin)
              << "path point (" << p.transpose() << ") over the box at ("
              << box.center_m.transpose() << ")";
        }
      }
    }
  }

  static inline std::unique_ptr<worlds::World> world_;
  static inline std::unique_ptr<PlanningMap> map_;
};

TEST_F(Yard, UgvSmallClimbsTheLowObstaclesAndGoesAroundTheRest) {
  for (PlannerKind kind : {PlannerKind::kOctree, PlannerKind::kGrid}) {
    SCOPED_TRACE(std::string(to_string(kind)));
    const PlanResult r = run(kind);
    ASSERT_EQ(r.status, PlanStatus::kOk);
    EXPECT_FALSE(r.fell_back_to_grid);
    EXPECT_EQ(r.path.limit_violations, 0);
    // The curb in the barrier's east gap and the low step across the yard.
    EXPECT_EQ(r.path.climbs.size(), 2u);
    for (const Climb& c : r.path.climbs) {
      EXPECT_GT(c.height_m, 0.0);
      EXPECT_LE(c.height_m, 0.12);
    }
    EXPECT_LE(r.path.max_step_m, 0.12);
    // Up the ramp onto the deck.
    EXPECT_NEAR(r.path.points.back().z(), 0.3, 1e-9);
    expect_avoids_blocked_boxes(r.path);
    // Nothing but the floor, the curb and step tops (0.10 m in cells), the ramp and the deck.
    for (const Vec3& p : r.path.points) EXPECT_LE(p.z(), 0.3 + 1e-9);
  }
}

TEST_F(Yard, AVehicleThatClimbsPalletsTakesTheShorterGap) {
  const PlanResult small = run(PlannerKind::kOctree);
  const PlanResult big = run(PlannerKind::kOctree, 0.16);  // 3 cells: a pallet, not the deck
  ASSERT_EQ(small.status, PlanStatus::kOk);
  ASSERT_EQ(big.status, PlanStatus::kOk);
  EXPECT_LT(big.path.length_m, small.path.length_m - 0.5);
  bool climbs_pallet = false;
  for (const Climb& c : big.path.climbs) climbs_pallet |= std::abs(c.height_m - 0.15) < 1e-9;
  EXPECT_TRUE(climbs_pallet);
}

// The yard is laid out for vehicles with a width, not only for points: with everything a
// vehicle cannot climb grown by its footprint radius (ugv-small 0.355 m, ugv-large 0.65 m),
// a point still finds a route of the same kind. At 0.1 m cells, to keep this quick: the
// curb and the low step are still 1 cell, within both vehicles' step (1 and 2 cells), the
// pallets 2 cells (only ugv-large's) and the deck 3 (neither's).
//
// Only the search is asserted (a route exists, and what it climbs), not that the draped path
// is sound: the grown boxes' corners fall off the grid's cell planes, and there the drape
// counts a limit violation wherever a diagonal move passes an obstacle's corner (graph points
// are floats, so 8.075 m lands 4e-6 cells off the exact corner the walk tests with 1e-9), so
// both planners may report kUnsoundPath. Tighten to kOk once the drape tolerates that.
TEST_F(Yard, PassagesLeaveRoomForTheVehiclesWidth) {
  const auto grown = [](double radius_m, double max_step_m) {
    worlds::World w = *world_;
    w.grid.resolution_m = 0.1;
    w.grid.size_cells = {200, 200, 20};
    for (const worlds::BoxObstacle& b : world_->boxes) {
      if (!blocked(b) || 2 * b.half_extents_m.z() <= max_step_m) continue;
      worlds::BoxSpec s;
      s.center_m = b.center_m;
      s.size_m = 2 * b.half_extents_m + Vec3(2 * radius_m, 2 * radius_m, 0);
      w.add_part(worlds::make_box(s), "grown box");
    }
    return w;
  };
  PlannerParams grid;  // the octree would fall back to it anyway (see above)
  grid.planner = PlannerKind::kGrid;
  const auto route_found = [](const PlanResult& r) {
    return (r.status == PlanStatus::kOk || r.status == PlanStatus::kUnsoundPath) &&
           !r.raw_path.empty();
  };
  // Whether the route climbs into the barrier's gap plugged by pallets (x 6..8 at y = 7).
  const auto climbs_pallet_gap = [](const PlanResult& r) {
    bool found = false;
    for (const Climb& c : r.path.climbs) {
      found |= c.from.x() > 6.0 && c.from.x() < 8.0 && std::abs(c.from.y() - 7.0) < 0.7;
    }
    return found;
  };
  {
    const worlds::World w = grown(0.355, 0.12);
    const PlanResult r = plan(PlanningMap::build(w), *w.start_m, *w.goal_m, ugv_small(), grid);
    ASSERT_TRUE(route_found(r)) << to_string(r.status);
    EXPECT_EQ(r.path.climbs.size(), 2u);  // the curb and the low step
    for (const Climb& c : r.path.climbs) EXPECT_NEAR(c.height_m, 0.1, 1e-9);
    EXPECT_FALSE(climbs_pallet_gap(r));
  }
  {
    vehicles::PlannerLimits large;  // ugv-large
    large.max_step_m = 0.25;
    large.max_slope_deg = 25;
    large.clearance_m = 0.8;
    const worlds::World w = grown(0.65, large.max_step_m);
    const PlanResult r = plan(PlanningMap::build(w), *w.start_m, *w.goal_m, large, grid);
    ASSERT_TRUE(route_found(r)) << to_string(r.status);
    EXPECT_TRUE(climbs_pallet_gap(r));
  }
}

}  // namespace
}  // namespace groundstar::planner
