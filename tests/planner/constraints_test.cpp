// The three constraint modes (planner.hpp, Constraints): the paper's soft constraint plans over
// what the vehicle cannot climb and labels it; soft+hard floats but keeps every limit.

#include <gtest/gtest.h>

#include <cmath>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/planner.hpp"
#include "test_worlds.hpp"

namespace groundstar::planner {
namespace {

vehicles::PlannerLimits limits(double step_m, double footprint_m = 0.0, double clearance_m = 1.0) {
  vehicles::PlannerLimits l;
  l.max_step_m = step_m;
  l.clearance_m = clearance_m;
  l.max_slope_deg = 30.0;
  l.footprint_radius_m = footprint_m;
  return l;
}

PlannerParams params(PlannerKind kind, Constraints constraints, double alpha) {
  PlannerParams p;
  p.planner = kind;
  p.constraints = constraints;
  p.search.alpha = alpha;
  return p;
}

class EachPlanner : public ::testing::TestWithParam<PlannerKind> {};
INSTANTIATE_TEST_SUITE_P(Constraints, EachPlanner,
                         ::testing::Values(PlannerKind::kGrid, PlannerKind::kOctree),
                         [](const auto& param_info) {
                           return std::string(to_string(param_info.param));
                         });

// Every vertical segment is labelled by its height against the step limit, and the climb and
// drop lists hold exactly the climbs and drops among the segments.
void expect_labels_consistent(const DrapedPath& path, double step_m) {
  std::size_t climbs = 0, drops = 0;
  for (const PathSegment& s : path.segments) {
    const bool vertical = (s.from.head<2>() - s.to.head<2>()).norm() < 1e-9;
    const double dz = s.to.z() - s.from.z();
    switch (s.kind) {
      case SegmentKind::kClimb:
        EXPECT_TRUE(vertical);
        EXPECT_GT(dz, 0.0);
        ASSERT_LT(climbs, path.climbs.size());
        EXPECT_DOUBLE_EQ(path.climbs[climbs].height_m, dz);
        EXPECT_EQ(path.climbs[climbs].exceeds_limit, dz > step_m + 1e-9);
        ++climbs;
        break;
      case SegmentKind::kDescent:
        EXPECT_TRUE(vertical);
        EXPECT_LT(dz, 0.0);
        EXPECT_LE(-dz, step_m + 1e-9) << "a descent beyond the step limit is a drop";
        break;
      case SegmentKind::kDrop:
        EXPECT_TRUE(vertical);
        EXPECT_GT(-dz, step_m + 1e-9);
        ASSERT_LT(drops, path.drops.size());
        EXPECT_DOUBLE_EQ(path.drops[drops].height_m, -dz);
        ++drops;
        break;
      case SegmentKind::kGround:
      case SegmentKind::kObstacle:
        EXPECT_NEAR(dz, 0.0, 1.5 + 1e-9);  // level, or one cell along a slope
        break;
    }
  }
  EXPECT_EQ(climbs, path.climbs.size());
  EXPECT_EQ(drops, path.drops.size());
}

// Every draped point rests on a surface: the cell under it is occupied (or the floor) and
// its own cell is free.
void expect_points_on_surfaces(const PlanningMap& map, const DrapedPath& path) {
  const double res = map.grid().resolution_m;
  for (const Vec3& p : path.points) {
    const std::int32_t z = std::int32_t(std::lround(p.z() / res));
    bool on = false;
    for (double ex : {-1e-6, 1e-6}) {
      for (double ey : {-1e-6, 1e-6}) {
        const CellIndex c = map.grid().cell_of(p + Vec3(ex, ey, 0));
        if (c.x < 0 || c.y < 0 || c.x >= map.surfaces().nx() || c.y >= map.surfaces().ny())
          continue;
        map.surfaces().for_each_surface(c.x, c.y, [&](const Surface& s) { on |= s.z == z; });
      }
    }
    EXPECT_TRUE(on) << "point (" << p.transpose() << ") is not on a surface";
  }
}

// A wall 3 m high across the map but for a gap at its far end; the vehicle steps 1 m.
worlds::World wall_with_a_far_gap() {
  return testing::box_world({40, 24, 8}, {{18, 0, 20, 20, 3}});
}

TEST_P(EachPlanner, AlphaZeroClimbsAWallTheVehicleCannotAndALargeAlphaGoesAround) {
  const auto map = PlanningMap::build(wall_with_a_far_gap());
  const Vec3 start(2.5, 2.5, 0), goal(37.5, 2.5, 0);
  // The paper's soft constraint at alpha = 0 is a shortest path through free space: over
  // the wall, whatever the vehicle can climb.
  const auto over = plan(map, start, goal, limits(1.0), params(GetParam(), Constraints::kSoft, 0));
  ASSERT_EQ(over.status, PlanStatus::kOk);
  ASSERT_EQ(over.path.climbs.size(), 1u);
  EXPECT_DOUBLE_EQ(over.path.climbs[0].height_m, 3.0);
  EXPECT_TRUE(over.path.climbs[0].exceeds_limit);
  EXPECT_EQ(over.path.climbs_over_limit(), 1u);
  ASSERT_EQ(over.path.drops.size(), 1u);
  EXPECT_DOUBLE_EQ(over.path.drops[0].height_m, 3.0);
  EXPECT_LT(over.path.length_m, 45.0);
  // A large alpha makes the side of the wall too costly: around through the gap. (The
  // octree needs more: leaves over the wall's top are small and near it, those on the
  // floor big, so r from their centres favours the wall; the grid goes around from 10.)
  const auto around =
      plan(map, start, goal, limits(1.0), params(GetParam(), Constraints::kSoft, 100));
  ASSERT_EQ(around.status, PlanStatus::kOk);
  EXPECT_TRUE(around.path.climbs.empty());
  EXPECT_TRUE(around.path.drops.empty());
  EXPECT_GT(around.path.length_m, over.path.length_m + 5.0);
  for (const auto* r : {&over, &around}) {
    expect_labels_consistent(r->path, 1.0);
    expect_points_on_surfaces(map, r->path);
    EXPECT_EQ(r->constraints, Constraints::kSoft);
  }
  // Hard limits and soft+hard never take the wall, whatever alpha.
  for (const Constraints c : {Constraints::kHard, Constraints::kSoftHard}) {
    const auto r = plan(map, start, goal, limits(1.0), params(GetParam(), c, 0));
    ASSERT_EQ(r.status, PlanStatus::kOk) << to_string(c);
    EXPECT_TRUE(r.path.climbs.empty()) << to_string(c);
    EXPECT_GT(r.path.length_m, over.path.length_m + 5.0);
  }
}

TEST_P(EachPlanner, EveryVerticalChangeOfAFloatingPathIsLabelled) {
  // Across the whole width: a 1 m box (within the 1 m step) and a 3 m one (beyond it).
  const auto map =
      PlanningMap::build(testing::box_world({30, 5, 8}, {{6, 0, 9, 5, 1}, {14, 0, 17, 5, 3}}));
  const auto r = plan(map, {1.5, 2.5, 0}, {28.5, 2.5, 0}, limits(1.0),
                      params(GetParam(), Constraints::kSoft, 0));
  ASSERT_EQ(r.status, PlanStatus::kOk);
  std::vector<SegmentKind> kinds;
  for (const PathSegment& s : r.path.segments) {
    if (kinds.empty() || kinds.back() != s.kind) kinds.push_back(s.kind);
  }
  const std::vector<SegmentKind> expected = {
      SegmentKind::kGround,   SegmentKind::kClimb,  SegmentKind::kObstacle,
      SegmentKind::kDescent,  SegmentKind::kGround, SegmentKind::kClimb,
      SegmentKind::kObstacle, SegmentKind::kDrop,   SegmentKind::kGround};
  EXPECT_EQ(kinds, expected);
  ASSERT_EQ(r.path.climbs.size(), 2u);
  EXPECT_FALSE(r.path.climbs[0].exceeds_limit);
  EXPECT_TRUE(r.path.climbs[1].exceeds_limit);
  ASSERT_EQ(r.path.drops.size(), 1u);
  EXPECT_DOUBLE_EQ(r.path.drops[0].height_m, 3.0);
  EXPECT_DOUBLE_EQ(r.path.max_step_m, 3.0);
  EXPECT_EQ(r.path.limit_violations, 0);
  expect_labels_consistent(r.path, 1.0);
  expect_points_on_surfaces(map, r.path);
  // The same floating route with a 3 m step: nothing exceeds it, the fall is a descent.
  const auto tall = plan(map, {1.5, 2.5, 0}, {28.5, 2.5, 0}, limits(3.0),
                         params(GetParam(), Constraints::kSoft, 0));
  ASSERT_EQ(tall.status, PlanStatus::kOk);
  EXPECT_EQ(tall.path.climbs_over_limit(), 0u);
  EXPECT_TRUE(tall.path.drops.empty());
  expect_labels_consistent(tall.path, 3.0);
}

// Soft constraints plan for the vehicle's body on its configuration space: every obstacle
// grown by the footprint radius. A gap narrower than the body is no way through.
TEST_P(EachPlanner, SoftConstraintsPlanTheBodyOnItsConfigurationSpace) {
  // A 4 m wall across the map with a 2 m gap; the vehicle's footprint is 1.6 m in radius
  // and it needs 3 m of clearance (the wall stands within its footprint below that).
  const auto map =
      PlanningMap::build(testing::box_world({30, 20, 8}, {{14, 0, 16, 9, 4}, {14, 11, 16, 20, 4}}));
  const Vec3 start(2.5, 10.5, 0), goal(27.5, 10.5, 0);
  const auto hard =
      plan(map, start, goal, limits(1.0, 1.6, 3.0), params(GetParam(), Constraints::kHard, 1));
  EXPECT_EQ(hard.status, PlanStatus::kNoPath);
  // A point passes the gap on the floor; the body cannot, and climbs the wall.
  const auto point =
      plan(map, start, goal, limits(1.0, 0.0, 3.0), params(GetParam(), Constraints::kSoft, 1));
  ASSERT_EQ(point.status, PlanStatus::kOk);
  EXPECT_TRUE(point.path.climbs.empty());
  const auto body =
      plan(map, start, goal, limits(1.0, 1.6, 3.0), params(GetParam(), Constraints::kSoft, 1));
  ASSERT_EQ(body.status, PlanStatus::kOk);
  ASSERT_EQ(body.path.climbs_over_limit(), 1u);
  EXPECT_DOUBLE_EQ(body.path.climbs[0].height_m, 4.0);
  // The body space: each obstacle grown by every column whose nearest point lies within
  // 1.6 cells, at every height the obstacle has, and nothing else.
  const auto space = body_space(map, limits(1.0, 1.6, 3.0));
  ASSERT_TRUE(space);
  EXPECT_DOUBLE_EQ(space->body_radius_cells(), 1.6);
  EXPECT_FALSE(body_space(map, limits(1.0, 0.4, 3.0))) << "a radius under half a cell";
  for (std::int32_t y = 0; y < 20; ++y) {
    for (std::int32_t x = 0; x < 30; ++x) {
      for (std::int32_t z = 0; z < 8; ++z) {
        bool near = false;
        for (std::int32_t oy = 0; oy < 20; ++oy) {
          for (std::int32_t ox = 0; ox < 30; ++ox) {
            if (!map.surfaces().occupied(ox, oy, z)) continue;
            const double dx = std::max(0.0, std::abs(ox - x) - 0.5),
                         dy = std::max(0.0, std::abs(oy - y) - 0.5);
            near |= ox == x && oy == y ? true : std::hypot(dx, dy) < 1.6;
          }
        }
        ASSERT_EQ(space->surfaces().occupied(x, y, z), near) << x << " " << y << " " << z;
      }
    }
  }
  // The route keeps the body's distance from every face it passes: its nodes are free in
  // the body space.
  for (const Vec3& p : body.raw_path) {
    const CellIndex c = space->grid().cell_of(p);
    EXPECT_FALSE(space->surfaces().occupied(c.x, c.y, c.z)) << p.transpose();
  }
  // A vehicle prepared for soft plans plans on this body space; one prepared for hard plans
  // only is refused soft ones, and the other way round.
  PrepareOptions soft_only;
  soft_only.hard = false;
  soft_only.soft = true;
  soft_only.threads = 1;
  const PreparedVehicle soft_vehicle(map, limits(1.0, 1.6, 3.0), soft_only);
  EXPECT_EQ(soft_vehicle.soft_map().body_radius_cells(), 1.6);
  EXPECT_EQ(soft_vehicle.footprint(), nullptr);
  const auto given = plan(soft_vehicle, start, goal, params(GetParam(), Constraints::kSoft, 1));
  EXPECT_EQ(given.path.points, body.path.points);
  EXPECT_THROW((void)plan(soft_vehicle, start, goal, params(GetParam(), Constraints::kHard, 1)),
               ContractViolation);
  const PreparedVehicle hard_vehicle(map, limits(1.0, 1.6, 3.0));
  EXPECT_THROW((void)hard_vehicle.soft_map(), ContractViolation);
  EXPECT_THROW((void)plan(hard_vehicle, start, goal, params(GetParam(), Constraints::kSoft, 1)),
               ContractViolation);
  EXPECT_EQ(plan(hard_vehicle, start, goal, params(GetParam(), Constraints::kHard, 1)).status,
            hard.status);
}

// Soft octree and soft grid search the same free space (every free node on a floor is one),
// so both always find a route, drape it onto surfaces and label it the same way.
TEST(SoftConstraints, OctreeAndGridAgreeOnRandomWorlds) {
  int planned = 0, climbing = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    testing::Rng rng(seed);
    const auto world = testing::random_world(seed, {24, 24, 10}, 10, 7);
    const auto map = PlanningMap::build(world);
    const Vec3 start(0.5 + rng.uniform(0, 3), 0.5 + rng.uniform(0, 23), 0);
    const Vec3 goal(20.5 + rng.uniform(0, 3), 0.5 + rng.uniform(0, 23), 0);
    const double alpha = double(seed % 4) * 0.5;
    PlanResult g, o;
    try {
      g = plan(map, start, goal, limits(1.0),
               params(PlannerKind::kGrid, Constraints::kSoft, alpha));
    } catch (const InputError&) {
      continue;  // an endpoint inside a box with no surface near enough
    }
    o = plan(map, start, goal, limits(1.0),
             params(PlannerKind::kOctree, Constraints::kSoft, alpha));
    ASSERT_EQ(g.status, PlanStatus::kOk) << "seed " << seed;
    ASSERT_EQ(o.status, PlanStatus::kOk) << "seed " << seed;
    for (const auto* r : {&g, &o}) {
      EXPECT_EQ(r->path.limit_violations, 0) << "seed " << seed;
      expect_labels_consistent(r->path, 1.0);
      expect_points_on_surfaces(map, r->path);
      climbing += !r->path.climbs.empty();
    }
    // Both go through free space from the start to the goal; the octree's leaf centres
    // float higher than the cells a grid route hugs the ground with, never absurdly so.
    const double straight = (goal - start).norm();
    EXPECT_GE(g.raw_length_m, straight - 1e-6);
    EXPECT_GE(o.raw_length_m, straight - 1e-6);
    EXPECT_LT(o.path.length_m, 1.6 * g.path.length_m) << "seed " << seed;
    ++planned;
  }
  EXPECT_GT(planned, 30);
  EXPECT_GT(climbing, 10);
}

// Soft+hard floats, but the ground under it keeps every limit: it exists where hard limits
// find a route, and never climbs or drops beyond the step.
TEST_P(EachPlanner, SoftHardKeepsTheLimitsAndFindsWhatHardFinds) {
  int both = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto world = testing::random_world(seed, {24, 24, 10}, 14, 6);
    const auto map = PlanningMap::build(world);
    const double step = double(1 + seed % 2);
    PlanResult hard, soft_hard;
    try {
      hard = plan(map, {0.5, 0.5, 0}, {23.5, 23.5, 0}, limits(step),
                  params(GetParam(), Constraints::kHard, 1));
    } catch (const InputError&) {
      continue;
    }
    soft_hard = plan(map, {0.5, 0.5, 0}, {23.5, 23.5, 0}, limits(step),
                     params(GetParam(), Constraints::kSoftHard, double(seed % 3)));
    ASSERT_EQ(hard.status == PlanStatus::kOk, soft_hard.status == PlanStatus::kOk)
        << "seed " << seed;
    if (hard.status != PlanStatus::kOk) continue;
    ++both;
    EXPECT_LE(soft_hard.path.max_step_m, step + 1e-9) << "seed " << seed;
    EXPECT_TRUE(soft_hard.path.drops.empty());
    EXPECT_EQ(soft_hard.path.climbs_over_limit(), 0u);
    EXPECT_EQ(soft_hard.path.limit_violations, 0);
    expect_labels_consistent(soft_hard.path, step);
    expect_points_on_surfaces(map, soft_hard.path);
  }
  EXPECT_GT(both, 15);
}

TEST(Constraints, ParsedFromTheSceneAndNamedInErrors) {
  // The text is the scene's `planner:` mapping (World::planner_yaml).
  const PlannerParams p = parse_planner_params("constraints: soft+hard\n", "s.yaml");
  EXPECT_EQ(p.constraints, Constraints::kSoftHard);
  EXPECT_EQ(parse_planner_params("alpha: 2\n", "s.yaml").constraints, Constraints::kHard);
  try {
    (void)parse_planner_params("constraints: loose\n", "s.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "s.yaml: field 'planner.constraints' = 'loose': expected hard|soft|soft+hard");
  }
  for (const Constraints c : {Constraints::kHard, Constraints::kSoft, Constraints::kSoftHard}) {
    EXPECT_EQ(parse_constraints(to_string(c), "--constraints"), c);
  }
}

}  // namespace
}  // namespace groundstar::planner
