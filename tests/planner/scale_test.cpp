// Planning at scale: sparse maps, several levels in one column, thread counts.

#include <gtest/gtest.h>

#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/primitives.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::planner {
namespace {

// A 240 m terrain at 0.5 m: the road, the bridge and the tunnel at full size.
worlds::TerrainSceneSpec small_terrain() {
  worlds::TerrainSceneSpec s;
  s.size_m = 240.0;
  s.resolution_m = 0.5;
  s.height_m = 80.0;
  s.vertices_per_side = 64;
  return s;
}

TEST(Scale, SparseAndDenseGiveTheSameOctreeOnTerrain) {
  const worlds::World w = worlds::make_terrain_scene(small_terrain());
  const Octree dense(worlds::voxelize(w).occupancy);
  for (int threads : {1, 2, 4}) {
    EXPECT_TRUE(Octree(worlds::voxelize_columns(w), threads) == dense) << threads;
  }
}

TEST(Scale, TheThreadCountDoesNotChangeThePlan) {
  const worlds::World w = worlds::make_terrain_scene(small_terrain());
  const auto vehicle = vehicles::builtin_vehicle("ugv-large");
  std::vector<Vec3> first;
  for (int threads : {1, 2, 3}) {
    MapOptions mo;
    mo.voxelize.threads = threads;
    PlannerParams p;
    p.threads = threads;
    const auto map = PlanningMap::build(w, mo);
    const auto r = plan(map, *w.start_m, *w.goal_m, vehicle.limits, p);
    ASSERT_EQ(r.status, PlanStatus::kOk) << threads;
    if (first.empty()) first = r.path.points;
    EXPECT_EQ(r.path.points, first) << threads;
  }
}

TEST(Scale, TheTerrainBridgeIsDrivenOverOrUnderByWhereTheMissionGoes) {
  const auto spec = small_terrain();
  const worlds::World w = worlds::make_terrain_scene(spec);
  const auto lm = worlds::terrain_landmarks(spec);
  const auto map = PlanningMap::build(w);
  const auto vehicle = vehicles::builtin_vehicle("ugv-large");
  const double deck_y = lm.bridge_deck_center_m.y();
  const double deck_bottom = lm.bridge_deck_center_m.z() - 0.5 * lm.bridge_deck_size_m.z();
  const double deck_top = lm.bridge_deck_center_m.z() + 0.5 * lm.bridge_deck_size_m.z();
  PlannerParams p;
  p.snap_tolerance_m = 2.0;

  // Along the road, 15 m south to 15 m north of the deck: under it.
  const auto under = plan(map, {lm.road_center_x_m, deck_y - 15, lm.road_z_m},
                          {lm.road_center_x_m, deck_y + 15, lm.road_z_m}, vehicle.limits, p);
  ASSERT_EQ(under.status, PlanStatus::kOk);
  // From south of the deck to north of it, every point (and so every segment) below it.
  EXPECT_LT(under.path.points.front().y(), deck_y);
  EXPECT_GT(under.path.points.back().y(), deck_y);
  for (const Vec3& q : under.path.points) EXPECT_LT(q.z(), deck_bottom) << q.transpose();

  // Bank to bank across the valley at the deck: over it, at its top.
  const double half_span = 0.5 * lm.valley_width_m + 5.0;
  const auto over =
      plan(map, {lm.road_center_x_m - half_span, deck_y, lm.bank_top_z_m},
           {lm.road_center_x_m + half_span, deck_y, lm.bank_top_z_m}, vehicle.limits, p);
  ASSERT_EQ(over.status, PlanStatus::kOk);
  // Never down to the road (it lies bank_top - road_z below): across on the deck.
  ASSERT_GT(lm.bank_top_z_m - lm.road_z_m, 4.0);
  for (const Vec3& q : over.path.points) {
    EXPECT_GT(q.z(), deck_top - 1.0) << q.transpose();
    if (std::abs(q.x() - lm.road_center_x_m) < 0.5 * lm.road_width_m) {
      EXPECT_NEAR(q.z(), deck_top, 0.51) << q.transpose();
    }
  }
}

TEST(Scale, AMapWhoseDenseGridWouldNeed100GBPlansWithoutIt) {
  // 4096 x 4096 x 50000 cells at 0.1 m: 105 GB as dense bits. A floor, two boxes.
  worlds::World w;
  w.name = w.source = "huge";
  w.grid.resolution_m = 0.1;
  w.grid.size_cells = {4096, 4096, 50000};
  w.floor = true;
  for (double x : {100.0, 250.0}) {
    worlds::BoxSpec b;
    b.center_m = Vec3(x, 200.0, 1.0);
    b.size_m = Vec3(4.0, 300.0, 2.0);
    w.add_part(worlds::make_box(b), "wall");
  }
  const auto map = PlanningMap::build(w);
  auto limits = vehicles::builtin_vehicle("paper-robot").limits;
  limits.max_step_m = 0.3;  // walls of 2 m: around, not over
  limits.clearance_m = 0.5;
  const auto r = plan(map, {20, 200, 0}, {380, 200, 0}, limits, PlannerParams{});
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(r.path.climbs.empty());
  EXPECT_GT(r.path.length_m, 360.0);
  // Far below the 105 GB a dense grid would take (the columns alone are 67 MB).
  EXPECT_LT(r.stats.peak_rss_bytes, std::size_t{1} << 30);
}

}  // namespace
}  // namespace groundstar::planner
