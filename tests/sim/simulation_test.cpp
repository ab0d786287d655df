#include "groundstar/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/replay.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/world.hpp"
#include "sim_worlds.hpp"
#include "support/test_util.hpp"

namespace groundstar::sim {
namespace {

using test_worlds::flat_world;
using test_worlds::straight;

TEST(Simulation, VehicleAtRestStaysAtRest) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  SimParams params;
  params.settle_time_s = 10.5;  // brakes held for the whole run
  params.timeout_s = 10.5;
  Simulation sim(flat_world(), vehicle, straight({2, 3, 0}, {8, 3, 0}), params);
  for (int i = 0; i < 60; ++i) sim.tick();  // settle 1 s
  const Vec3 p0 = sim.state().chassis.position_m;
  while (sim.tick()) {
  }
  const Vec3 p1 = sim.state().chassis.position_m;
  EXPECT_LT((p1 - p0).norm(), 0.01)
      << "drifted from " << p0.transpose() << " to " << p1.transpose();
  EXPECT_NEAR(sim.state().roll_rad, 0.0, 0.01);
  EXPECT_NEAR(sim.state().pitch_rad, 0.0, 0.01);
}

TEST(Simulation, EffectiveTrackIsMeasuredWiderThanTheTrackAndRepeatably) {
  for (const char* name : {"ugv-small", "ugv-large"}) {
    const auto vehicle = vehicles::builtin_vehicle(name);
    const double a = measure_effective_track_m(vehicle);
    EXPECT_EQ(a, measure_effective_track_m(vehicle)) << name;
    // Skid-steer wheels slip sideways in a turn: the vehicle yaws slower than its wheel
    // speeds say (for these, about 1.6-1.7x the track), never faster.
    EXPECT_GT(a, 1.3 * vehicle.track_m()) << name;
    EXPECT_LT(a, 2.5 * vehicle.track_m()) << name;
    // A value in the vehicle file is used as given.
    auto given = vehicle;
    given.wheels.effective_track_m = 0.9;
    EXPECT_EQ(with_effective_track(given).wheels.effective_track_m, 0.9) << name;
    EXPECT_EQ(with_effective_track(vehicle).wheels.effective_track_m, a) << name;
  }
  vehicles::VehicleSpec legged = vehicles::builtin_vehicle("paper-robot");
  EXPECT_THROW((void)measure_effective_track_m(legged), InputError);
}

TEST(Simulation, ACircleIsFollowedCloserThroughTheEffectiveTrack) {
  // A circle of radius 2 m around (6, 3), counter-clockwise from its bottom.
  MissionPath circle;
  for (int i = 0; i <= 120; ++i) {
    const double a = -std::numbers::pi / 2 + 2 * std::numbers::pi * 0.9 * i / 120;
    circle.points.push_back({6 + 2 * std::cos(a), 3 + 2 * std::sin(a), 0});
  }
  for (const char* name : {"ugv-small", "ugv-large"}) {
    const auto measured = vehicles::builtin_vehicle(name);
    auto geometric = measured;
    geometric.wheels.effective_track_m = geometric.track_m();
    const MissionReport a = run_mission(flat_world(), geometric, circle);
    const MissionReport b = run_mission(flat_world(), measured, circle);
    ASSERT_EQ(a.outcome, MissionOutcome::kReached) << name << ": " << a.reason;
    ASSERT_EQ(b.outcome, MissionOutcome::kReached) << name << ": " << b.reason;
    EXPECT_EQ(a.effective_track_m, geometric.track_m()) << name;
    EXPECT_EQ(b.effective_track_m, measure_effective_track_m(measured)) << name;
    EXPECT_LT(b.cross_track_rms_m, 0.5 * a.cross_track_rms_m) << name;
    EXPECT_LT(b.cross_track_max_m, a.cross_track_max_m) << name;
  }
}

// paper-s2:small, seed 1, ugv-small: the planned route passes the corner of a 1.2 m box at
// 0.37 m (its footprint radius is 0.355 m). Steering through the geometric track (and the
// old 0.8 s look-ahead), the vehicle yawed at ~0.55x the commanded rate, lagged out of the
// turn before the box and climbed its corner with the front-left wheel until stuck.
TEST(Simulation, ABoxCornerTheGeometricSteeringStalledOnIsPassed) {
  worlds::BuiltinOptions options;
  options.seed = 1;
  const worlds::World world = worlds::builtin_scene("paper-s2:small", options);
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  const planner::PlanningMap map = planner::PlanningMap::build(world);
  // The route as the position-only planner drew it (the heading stage turns in place at
  // that corner instead, which any steering passes).
  planner::PlannerParams position_only;
  position_only.heading.enabled = false;
  const planner::PlanResult plan =
      planner::plan(map, *world.start_m, *world.goal_m, vehicle.limits, position_only);
  ASSERT_EQ(plan.status, planner::PlanStatus::kOk);
  const MissionPath path = MissionPath::from_draped(plan.path);

  auto geometric = vehicle;
  geometric.wheels.effective_track_m = geometric.track_m();
  SimParams old_controller;
  old_controller.controller.lookahead_time_s = 0.8;
  const MissionReport before = run_mission(world, geometric, path, old_controller);
  EXPECT_EQ(before.outcome, MissionOutcome::kStuck) << before.reason;
  EXPECT_GT(before.max_pitch_deg, 30.0);  // up the box's corner

  const MissionReport after = run_mission(world, vehicle, path);
  EXPECT_EQ(after.outcome, MissionOutcome::kReached) << after.reason;
  EXPECT_LT(after.max_pitch_deg, 20.0);
  for (const ClimbVerdict& c : after.climbs) EXPECT_EQ(c.outcome, ClimbOutcome::kClimbed);
}

TEST(Simulation, FlatStraightDriveReachesTheGoal) {
  for (const char* name : {"ugv-small", "ugv-large"}) {
    const auto vehicle = vehicles::builtin_vehicle(name);
    const MissionReport r = run_mission(flat_world(), vehicle, straight({2, 3, 0}, {10, 3, 0}));
    EXPECT_EQ(r.outcome, MissionOutcome::kReached) << name << ": " << r.reason;
    EXPECT_LT(r.cross_track_max_m, 0.1) << name;
    EXPECT_LT(r.max_pitch_deg, 5.0) << name;
    EXPECT_GT(r.distance_m, 7.0) << name;
    EXPECT_LT(r.sim_time_s, 20.0) << name;
  }
}

TEST(Simulation, TurnsAlongAnLShapedPath) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  MissionPath p = straight({2, 1, 0}, {8, 1, 0});
  const MissionPath leg = straight({8, 1, 0}, {8, 5, 0});
  p.points.insert(p.points.end(), leg.points.begin() + 1, leg.points.end());
  const MissionReport r = run_mission(flat_world(), vehicle, p);
  EXPECT_EQ(r.outcome, MissionOutcome::kReached) << r.reason;
  EXPECT_LT(r.cross_track_max_m, 0.6);
}

struct RunText {
  MissionReport report;
  std::string telemetry, replay;
};

RunText run_with_outputs(const worlds::World& world, const vehicles::VehicleSpec& v,
                         const MissionPath& path) {
  std::ostringstream tel, rep;
  SimOutputs out;
  out.telemetry_csv = &tel;
  out.replay = &rep;
  RunText r;
  r.report = run_mission(world, v, path, {}, out);
  r.telemetry = tel.str();
  r.replay = rep.str();
  return r;
}

// A step across the whole map: a platform of `height_m` from x = 5 on.
worlds::World step_world(double height_m) {
  worlds::World w = flat_world();
  w.add_box(Vec3(8.5, 3, height_m / 2), Vec3(7, 6, height_m), 0.0, "step");
  return w;
}

// The draped path over step_world: x 2 -> 8 at y = 3, up the step at x = 5 (arc length 3).
// Like the planner's draped paths, the climb is a vertical segment.
MissionPath step_path(double height_m) {
  MissionPath p = straight({2, 3, 0}, {5, 3, 0});
  for (const Vec3& q : straight({5, 3, height_m}, {8, 3, height_m}).points) p.points.push_back(q);
  p.climbs.push_back({3.0, height_m});
  return p;
}

TEST(Simulation, TwoRunsAreBitIdentical) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  const MissionPath path = step_path(0.06);
  const worlds::World world = step_world(0.06);
  const RunText a = run_with_outputs(world, vehicle, path);
  const RunText b = run_with_outputs(world, vehicle, path);
  EXPECT_EQ(a.report.outcome, MissionOutcome::kReached) << a.report.reason;
  EXPECT_EQ(a.telemetry, b.telemetry);
  EXPECT_EQ(a.replay, b.replay);
  EXPECT_EQ(a.report.sim_time_s, b.report.sim_time_s);
  EXPECT_EQ(a.report.final_position_m, b.report.final_position_m);
  EXPECT_GT(std::count(a.replay.begin(), a.replay.end(), '\n'), 100);
}

TEST(Simulation, ResetReplaysTheSameRun) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  Simulation sim(flat_world(), vehicle, straight({2, 3, 0}, {6, 3, 0}));
  const MissionReport first = sim.run();
  sim.reset();
  EXPECT_EQ(sim.state().time_s, 0.0);
  const MissionReport second = sim.run();
  EXPECT_EQ(first.outcome, MissionOutcome::kReached);
  EXPECT_EQ(first.final_position_m, second.final_position_m);
  EXPECT_EQ(first.steps, second.steps);
}

TEST(Simulation, ClimbsALowStepAndJudgesIt) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  const MissionReport r = run_mission(step_world(0.06), vehicle, step_path(0.06));
  EXPECT_EQ(r.outcome, MissionOutcome::kReached) << r.reason;
  ASSERT_EQ(r.climbs.size(), 1u);
  EXPECT_EQ(r.climbs[0].outcome, ClimbOutcome::kClimbed);
  EXPECT_NEAR(r.climbs[0].achieved_height_m, 0.06, 0.01);
  EXPECT_GT(r.climbs[0].time_s, 0.0);
  EXPECT_GT(r.climbs[0].peak_torque_nm, 0.0);
}

TEST(Simulation, AStepTallerThanTheWheelsIsAFailedClimb) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  const MissionReport r = run_mission(step_world(0.3), vehicle, step_path(0.3));
  EXPECT_EQ(r.outcome, MissionOutcome::kStuck) << r.reason;
  ASSERT_EQ(r.climbs.size(), 1u);
  EXPECT_EQ(r.climbs[0].outcome, ClimbOutcome::kFailed);
  EXPECT_LT(r.climbs[0].achieved_height_m, 0.15);
}

// A ledge `height_m` high from x = 0 to 4 m, the floor beyond; the path runs off its edge
// and plans the fall as a drop, as a soft plan does.
MissionReport drive_off_a_ledge(double height_m) {
  worlds::World w = flat_world();
  w.add_box(Vec3(2, 3, height_m / 2), Vec3(4, 6, height_m), 0.0, "ledge");
  MissionPath path = straight({2, 3, height_m}, {4, 3, height_m});
  const MissionPath below = straight({4, 3, 0}, {9, 3, 0});
  path.points.insert(path.points.end(), below.points.begin(), below.points.end());
  path.drops.push_back({2.0, height_m});
  return run_mission(w, vehicles::builtin_vehicle("ugv-small"), path);
}

TEST(Simulation, DropsAreJudged) {
  // ugv-small (0.084 m step limit, 0.15 m wheels) rolls off 0.14 m and drives on; off 0.3 m
  // it high-centres on the edge nose down and tips over.
  const MissionReport low = drive_off_a_ledge(0.14);
  EXPECT_EQ(low.outcome, MissionOutcome::kReached) << low.reason;
  ASSERT_EQ(low.drops.size(), 1u);
  EXPECT_EQ(low.drops[0].outcome, DropOutcome::kSurvived);
  EXPECT_NEAR(low.drops[0].achieved_m, 0.14, 0.01);
  EXPECT_GT(low.drops[0].max_tilt_deg, 5.0);
  EXPECT_GT(low.drops[0].peak_fall_speed_m_s, 0.1);
  const MissionReport high = drive_off_a_ledge(0.3);
  EXPECT_EQ(high.outcome, MissionOutcome::kTipped) << high.reason;
  ASSERT_EQ(high.drops.size(), 1u);
  EXPECT_EQ(high.drops[0].outcome, DropOutcome::kTipped);
  EXPECT_GT(high.drops[0].max_tilt_deg, 60.0);
}

TEST(Simulation, ADropDrivenAroundIsBypassed) {
  MissionPath path = straight({2, 3, 0}, {8, 3, 0});
  path.drops.push_back({3.0, 0.2});
  const MissionReport r = run_mission(flat_world(), vehicles::builtin_vehicle("ugv-small"), path);
  EXPECT_EQ(r.outcome, MissionOutcome::kReached);
  ASSERT_EQ(r.drops.size(), 1u);
  EXPECT_EQ(r.drops[0].outcome, DropOutcome::kBypassed);
}

TEST(Simulation, APlanThroughAWallEndsStuckOrOffPathNeverACrash) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  worlds::World w = flat_world();
  w.add_box(Vec3(5, 3, 0.75), Vec3(0.2, 6, 1.5), 0.0, "wall");
  for (bool boxes : {true, false}) {
    SimParams p;
    p.box_primitives = boxes;
    const MissionReport r = run_mission(w, vehicle, straight({2, 3, 0}, {8, 3, 0}), p);
    EXPECT_TRUE(r.outcome == MissionOutcome::kStuck || r.outcome == MissionOutcome::kOffPath)
        << to_string(r.outcome) << ": " << r.reason;
    EXPECT_LT(r.progress_m, 3.0);
    EXPECT_GE(r.chassis_strikes + (r.time_at_torque_cap_s > 0 ? 1 : 0), 1);
  }
}

TEST(Simulation, AClimbDrivenAroundIsBypassed) {
  // The plan says "climb at 3 m" but there is nothing there: no wheel rises.
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  MissionPath path = straight({2, 3, 0}, {8, 3, 0});
  path.climbs.push_back({3.0, 0.1});
  const MissionReport r = run_mission(flat_world(), vehicle, path);
  EXPECT_EQ(r.outcome, MissionOutcome::kReached);
  ASSERT_EQ(r.climbs.size(), 1u);
  EXPECT_EQ(r.climbs[0].outcome, ClimbOutcome::kBypassed);
}

TEST(Simulation, DrivingOffTheMapIsFell) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  worlds::World w = flat_world();
  w.floor = false;  // nothing under the vehicle: it drops out of the map
  SimParams p;
  const MissionReport r = run_mission(w, vehicle, straight({2, 3, 0}, {8, 3, 0}), p);
  EXPECT_EQ(r.outcome, MissionOutcome::kFell) << r.reason;
}

TEST(Simulation, RefusesLeggedVehiclesAndDegeneratePaths) {
  using ::groundstar::testing::FailsWith;
  EXPECT_TRUE(FailsWith(
      [] {
        Simulation(flat_world(), vehicles::builtin_vehicle("paper-robot"),
                   straight({2, 3, 0}, {8, 3, 0}));
      },
      {"paper-robot", "legged"}));
  MissionPath one;
  one.points = {{1, 1, 0}};
  EXPECT_TRUE(
      FailsWith([&] { Simulation(flat_world(), vehicles::builtin_vehicle("ugv-small"), one); },
                {"1 point(s)"}));
}

TEST(Simulation, AnUnstableRunStillLeavesAReadableReplay) {
  // A speed limit far below cruise speed stands in for an exploding solver.
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  SimParams p;
  p.max_body_speed_m_s = 0.7;  // reached while accelerating to 1 m/s
  std::stringstream replay;
  SimOutputs out;
  out.replay = &replay;
  const MissionReport r =
      run_mission(flat_world(), vehicle, straight({2, 3, 0}, {8, 3, 0}), p, out);
  ASSERT_EQ(r.outcome, MissionOutcome::kUnstable) << r.reason;
  ReplayReader reader(replay, "mem");
  ReplayFrame f;
  double last_t = -1.0;
  int frames = 0;
  while (reader.next(f)) {
    EXPECT_GT(f.time_s, last_t);  // one frame per time, in order
    last_t = f.time_s;
    ++frames;
  }
  EXPECT_GT(frames, 1);
  ASSERT_TRUE(reader.end().has_value());
  EXPECT_EQ(reader.end()->outcome, "unstable");
}

TEST(Simulation, ResetDetachesTheOutputs) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  std::stringstream replay, telemetry;
  SimOutputs out;
  out.replay = &replay;
  out.telemetry_csv = &telemetry;
  Simulation sim(flat_world(), vehicle, straight({2, 3, 0}, {4, 3, 0}), {}, out);
  sim.run();
  const std::string first_replay = replay.str(), first_telemetry = telemetry.str();
  sim.reset();
  sim.run();
  EXPECT_EQ(replay.str(), first_replay);
  EXPECT_EQ(telemetry.str(), first_telemetry);
}

TEST(SimParams, ParsedFromASceneSectionStrictly) {
  using ::groundstar::testing::FailsWith;
  const SimParams p = parse_sim_params(
      "{cruise_speed_m_s: 0.6, solver_iterations: 30, box_primitives: false, "
      "lookahead_time_s: 0.9, lookahead_min_m: 0.8}",
      "s.yaml");
  EXPECT_DOUBLE_EQ(p.controller.cruise_speed_m_s, 0.6);
  EXPECT_DOUBLE_EQ(p.controller.lookahead_time_s, 0.9);
  EXPECT_DOUBLE_EQ(p.controller.lookahead_min_m, 0.8);
  EXPECT_EQ(p.solver_iterations, 30);
  EXPECT_FALSE(p.box_primitives);
  EXPECT_DOUBLE_EQ(p.controller.climb_speed_m_s, SimParams{}.controller.climb_speed_m_s);
  EXPECT_TRUE(FailsWith([] { (void)parse_sim_params("{cruise_speed: 1}", "s.yaml"); },
                        {"s.yaml", "cruise_speed"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_sim_params("{cruise_speed_m_s: -1}", "s.yaml"); },
                        {"s.yaml", "sim.cruise_speed_m_s", "-1"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_sim_params("{lookahead_time_s: 0}", "s.yaml"); },
                        {"sim.lookahead_time_s", "0"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_sim_params("{solver_iterations: 0}", "s.yaml"); },
                        {"sim.solver_iterations", "0"}));
  EXPECT_TRUE(FailsWith([] { (void)parse_sim_params("{box_primitives: maybe}", "s.yaml"); },
                        {"sim.box_primitives", "maybe"}));
}

}  // namespace
}  // namespace groundstar::sim
