// The calibration scenes (step, ramp, stairs) and the default mission (yard) planned with
// ugv-small's limits: what the planner climbs, and what it must go around.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/primitives.hpp"

namespace groundstar::planner {
namespace {

// ugv-small's planner limits (vehicles/data/ugv-small.yaml), planned as a point.
constexpr double kSmallStep = 0.084;
vehicles::PlannerLimits ugv_small(double max_step_m = kSmallStep) {
  vehicles::PlannerLimits l;
  l.max_step_m = max_step_m;
  l.max_slope_deg = 35.5;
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
  EXPECT_LE(r.path.max_step_m, kSmallStep);
  EXPECT_NEAR(r.path.points.back().z(), 0.4, 1e-9);
  // Steeper than max_slope_deg: the platform is out of reach.
  EXPECT_EQ(plan_scene("ramp:40", ugv_small()).status, PlanStatus::kNoPath);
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

  static PlanResult run(PlannerKind kind, double max_step_m = kSmallStep) {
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
    return 2 * b.half_extents_m.z() > kSmallStep && !under_goal;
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
      EXPECT_LE(c.height_m, kSmallStep);
    }
    EXPECT_LE(r.path.max_step_m, kSmallStep);
    // Up the ramp onto the deck.
    EXPECT_NEAR(r.path.points.back().z(), 0.3, 1e-9);
    expect_avoids_blocked_boxes(r.path);
    // Nothing but the floor, the curb and step tops (0.05 m), the ramp and the deck.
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

// The yard is laid out for vehicles with a width: with the built-in vehicles' footprints,
// both planners find sound routes, and every point of the draped path keeps the footprint
// radius (less a cell of quantisation) from everything the vehicle cannot climb.
TEST_F(Yard, RoutesKeepTheVehiclesFootprintOffObstacles) {
  for (const char* name : {"ugv-small", "ugv-large"}) {
    const vehicles::PlannerLimits limits = vehicles::builtin_vehicle(name).limits;
    ASSERT_GT(limits.footprint_radius_m, 0.3) << name;
    for (const PlannerKind kind : {PlannerKind::kOctree, PlannerKind::kGrid}) {
      PlannerParams params;
      params.planner = kind;
      params.heading.enabled = false;  // the disc's route (ugv-large's outline fits none)
      const PlanResult r = plan(*map_, *world_->start_m, *world_->goal_m, limits, params);
      ASSERT_EQ(r.status, PlanStatus::kOk) << name << " " << to_string(kind);
      EXPECT_EQ(r.path.limit_violations, 0);
      const double keep = limits.footprint_radius_m - world_->grid.resolution_m;
      for (std::size_t i = 0; i + 1 < r.path.points.size(); ++i) {
        const Vec3 a = r.path.points[i], b = r.path.points[i + 1];
        const int n = 1 + static_cast<int>((b - a).norm() / 0.02);
        for (int k = 0; k <= n; ++k) {
          const Vec3 p = a + (b - a) * (double(k) / n);
          for (const worlds::BoxObstacle& box : world_->boxes) {
            if (2 * box.half_extents_m.z() <= limits.max_step_m || !blocked(box)) continue;
            // Horizontal distance from p to the box (yaw 0 in the yard).
            const Vec3 d = ((p - box.center_m).cwiseAbs() - box.half_extents_m).cwiseMax(0.0);
            ASSERT_GE(std::hypot(d.x(), d.y()), keep)
                << name << " " << to_string(kind) << ": path point (" << p.transpose()
                << ") within " << keep << " m of the box at (" << box.center_m.transpose() << ")";
          }
        }
      }
    }
  }
}

// A prepared vehicle (its footprint and walls built once) serves plans with other settings
// and gives the plans plan() gives on its own, preparing it each time; it holds what it was
// built for, so a mask cannot meet other limits.
TEST_F(Yard, AVehiclePreparedOnceServesEveryPlanOfIt) {
  const vehicles::PlannerLimits limits = vehicles::builtin_vehicle("ugv-small").limits;
  const PreparedVehicle prepared(*map_, limits);
  ASSERT_NE(prepared.footprint(), nullptr);
  ASSERT_NE(prepared.walls(), nullptr);
  EXPECT_EQ(prepared.footprint()->radius_cells(),
            limits.footprint_radius_m / map_->grid().resolution_m);
  EXPECT_EQ(prepared.footprint()->max_step_cells(),
            CellLimits::from(limits, map_->grid().resolution_m).max_step_cells);
  for (const double alpha : {0.0, 5.0}) {
    PlannerParams p;
    p.search.alpha = alpha;
    const PlanResult own = plan(*map_, *world_->start_m, *world_->goal_m, limits, p);
    const PlanResult shared = plan(prepared, *world_->start_m, *world_->goal_m, p);
    ASSERT_EQ(own.status, PlanStatus::kOk);
    EXPECT_EQ(shared.status, own.status);
    EXPECT_EQ(shared.cost, own.cost);
    EXPECT_EQ(shared.path.points, own.path.points);
    EXPECT_GT(own.stats.footprint_ms, 0.0);
    EXPECT_EQ(shared.stats.footprint_ms, 0.0);
    // The body check with the prepared walls and with its own agree.
    const auto with_prepared = check_plan_body(prepared, shared);
    const auto with_own = check_plan_body(*map_, shared, limits);
    ASSERT_TRUE(with_prepared && with_own);
    EXPECT_EQ(with_prepared->poses, with_own->poses);
    EXPECT_GT(with_prepared->poses, 0u);
    EXPECT_EQ(with_prepared->straight_hits + with_prepared->turn_hits,
              with_own->straight_hits + with_own->turn_hits);
  }
  vehicles::PlannerLimits point = limits;
  point.footprint_radius_m = 0.0;
  point.body_length_m = point.body_width_m = 0.0;
  const PreparedVehicle point_vehicle(*map_, point);
  EXPECT_EQ(point_vehicle.footprint(), nullptr);
  EXPECT_EQ(point_vehicle.walls(), nullptr);
  EXPECT_EQ(plan(point_vehicle, *world_->start_m, *world_->goal_m, {}).status, PlanStatus::kOk);
}

}  // namespace
}  // namespace groundstar::planner
