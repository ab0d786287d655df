// Calibration (the tallest step the simulated vehicle climbs) and validation (the planner's
// step decisions against physics), on ugv-small at its slowest calibration speed.

#include "groundstar/sim/calibration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/heading.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "support/test_util.hpp"

namespace groundstar::sim {
namespace {

using ::groundstar::testing::FailsWith;

// One step calibration of ugv-small, shared by the suite: one speed (the slowest default,
// which the suggested limit rests on), steps only, the default 2 mm tolerance.
class Calibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vehicle_ = std::make_unique<vehicles::VehicleSpec>(vehicles::builtin_vehicle("ugv-small"));
    CalibrationOptions o;
    o.speeds_m_s = {default_calibration_speeds(*vehicle_).front()};
    o.ramps = false;
    result_ = std::make_unique<CalibrationResult>(calibrate(*vehicle_, o));
  }
  static void TearDownTestSuite() {
    result_.reset();
    vehicle_.reset();
  }
  static double speed() { return result_->speeds.front().speed_m_s; }

  static inline std::unique_ptr<vehicles::VehicleSpec> vehicle_;
  static inline std::unique_ptr<CalibrationResult> result_;
};

TEST_F(Calibration, FindsABracketBelowTheWheelRadius) {
  const CalibrationResult& r = *result_;
  ASSERT_EQ(r.speeds.size(), 1u);
  const BisectionResult& b = r.speeds.front().step;
  EXPECT_FALSE(b.capped);
  EXPECT_FALSE(b.floor_failed);
  EXPECT_LE(b.failed - b.passed, 0.002 + 1e-12);
  EXPECT_GT(b.passed, 0.2 * vehicle_->wheels.radius_m);
  EXPECT_LT(b.failed, vehicle_->wheels.radius_m);  // rigid wheels, mu = 1: below the radius
  EXPECT_DOUBLE_EQ(r.max_step_m, b.passed);
  EXPECT_GT(r.suggested.max_step_m, 0.0);
  EXPECT_LE(r.suggested.max_step_m, r.safety_margin * r.max_step_m + 1e-12);
  EXPECT_EQ(r.runs, b.runs);
  // Only the step limit changes.
  EXPECT_EQ(r.suggested.clearance_m, vehicle_->limits.clearance_m);
  EXPECT_EQ(r.suggested.max_slope_deg, vehicle_->limits.max_slope_deg);
  // The vehicle file leaves the effective track to the simulator: measured once, reported.
  EXPECT_TRUE(r.effective_track_measured);
  EXPECT_EQ(r.effective_track_m, measure_effective_track_m(*vehicle_));
}

TEST_F(Calibration, HalfTheLimitIsClimbedAndOneAndAHalfIsNot) {
  const TrialResult low = run_step_trial(*vehicle_, 0.5 * result_->max_step_m, speed());
  EXPECT_TRUE(low.passed) << low.report.reason;
  ASSERT_EQ(low.report.climbs.size(), 1u);
  EXPECT_EQ(low.report.climbs[0].outcome, ClimbOutcome::kClimbed);
  const TrialResult high = run_step_trial(*vehicle_, 1.5 * result_->max_step_m, speed());
  EXPECT_FALSE(high.passed);
  EXPECT_NE(high.report.outcome, MissionOutcome::kReached) << high.report.reason;
}

TEST_F(Calibration, BoxAndTriangleMeshStepsGiveTheSameVerdict) {
  for (double h : {0.04, 0.15}) {
    const worlds::StepSceneSpec spec = trial_step_spec(*vehicle_, h, speed());
    const worlds::World world = worlds::make_step_scene(spec);
    SimParams p = trial_params({}, speed());
    p.box_primitives = true;
    const TrialResult box = run_step_trial(world, spec, *vehicle_, p);
    p.box_primitives = false;
    const TrialResult mesh = run_step_trial(world, spec, *vehicle_, p);
    EXPECT_EQ(box.passed, mesh.passed)
        << h << " m: box " << box.report.reason << "; mesh " << mesh.report.reason;
    EXPECT_EQ(box.passed, h < 0.1) << h << " m";
  }
}

TEST_F(Calibration, ValidatesTheSuggestedLimit) {
  ValidationOptions o;
  o.limits = result_->suggested;
  o.speed_m_s = speed();
  // Five cells per limit instead of the default ten, to keep the ASan build quick: with the
  // limit a whole number of cells, the planner climbs a step exactly when h <= the limit
  // (ceil(h / res) <= limit / res) at either resolution, so the decisions are the same.
  o.resolution_m = result_->suggested.max_step_m / 5;
  const ValidationResult v = validate(*vehicle_, o);
  ASSERT_EQ(v.cases.size(), 36u);
  EXPECT_EQ(v.unsafe, 0);
  EXPECT_GE(v.agreement, 0.95);
  EXPECT_DOUBLE_EQ(v.limits.max_step_m, result_->suggested.max_step_m);
  EXPECT_DOUBLE_EQ(v.resolution_m, o.resolution_m);
  EXPECT_NEAR(v.cases.front().height_m, 0.25 * v.limits.max_step_m, 1e-12);
  EXPECT_NEAR(v.cases.back().height_m, 2.0 * v.limits.max_step_m, 1e-12);
  for (const ValidationCase& c : v.cases) {
    // The only legitimate disagreement: above the limit, below the physical maximum.
    if (c.conservative()) {
      EXPECT_GT(c.height_m, v.limits.max_step_m);
      EXPECT_LT(c.height_m, result_->speeds.front().step.failed + 0.005);
    }
  }
}

TEST(CalibrationInput, DefaultValidationGridHoldsTheLimitInWholeCells) {
  for (double limit : {0.05, 0.082, 0.12, 0.158, 0.25}) {
    const double res = default_validation_resolution(limit);
    EXPECT_LE(res, 0.01 + 1e-12) << limit;
    EXPECT_LE(res, limit / 10 + 1e-12) << limit;
    EXPECT_NEAR(limit / res, std::round(limit / res), 1e-9) << limit;
    EXPECT_GT(res, 0.85 * std::min(0.01, limit / 10)) << limit;  // no finer than needed
  }
}

TEST(CalibrationTrial, IsDeterministic) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-small");
  const TrialResult a = run_step_trial(vehicle, 0.05, 0.3);
  const TrialResult b = run_step_trial(vehicle, 0.05, 0.3);
  EXPECT_EQ(a.passed, b.passed);
  EXPECT_EQ(a.report.steps, b.report.steps);
  EXPECT_EQ(a.report.final_position_m, b.report.final_position_m);
  ASSERT_EQ(a.report.climbs.size(), 1u);
  ASSERT_EQ(b.report.climbs.size(), 1u);
  EXPECT_EQ(a.report.climbs[0].achieved_height_m, b.report.climbs[0].achieved_height_m);
}

TEST(CalibrationTrial, PathsFollowTheSurface) {
  const auto vehicle = vehicles::builtin_vehicle("ugv-large");
  const worlds::StepSceneSpec spec = trial_step_spec(vehicle, 0.2, 0.5);
  const worlds::World w = worlds::make_step_scene(spec);
  const MissionPath p = step_trial_path(w, spec);
  ASSERT_EQ(p.climbs.size(), 1u);
  EXPECT_DOUBLE_EQ(p.climbs[0].at_m, spec.step_x_m - spec.start_x_m);
  EXPECT_DOUBLE_EQ(p.climbs[0].height_m, 0.2);
  std::vector<double> at_step;  // z of the points at the step's x: the floor, then the top
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const Vec3& q = p.points[i];
    if (i > 0) {
      EXPECT_LE((q - p.points[i - 1]).norm(), 0.2 + 1e-9);
    }
    if (q.x() == spec.step_x_m) {
      at_step.push_back(q.z());
    } else {
      EXPECT_EQ(q.z(), q.x() < spec.step_x_m ? 0.0 : 0.2) << q.transpose();
    }
  }
  EXPECT_EQ(at_step, (std::vector<double>{0.0, 0.2}));
  // The whole vehicle starts on the floor, before the step, inside the map.
  EXPECT_GT(spec.start_x_m - vehicle.body.length_m / 2, 0.0);
  EXPECT_LT(spec.start_x_m + vehicle.wheelbase_m() / 2 + vehicle.wheels.radius_m, spec.step_x_m);

  const worlds::RampSceneSpec rs = trial_ramp_spec(vehicle, 20.0, 0.5);
  const worlds::World rw = worlds::make_ramp_scene(rs);
  const MissionPath rp = ramp_trial_path(rw, rs);
  EXPECT_TRUE(rp.climbs.empty());
  EXPECT_NEAR(rp.points.back().z(), rs.height_m, 1e-12);
  EXPECT_NEAR(rp.points.back().x(), rw.goal_m->x(), 1e-12);
}

TEST(CalibrationInput, LeggedVehiclesAndBadOptionsAreRefused) {
  const auto legged = vehicles::builtin_vehicle("paper-robot");
  EXPECT_TRUE(FailsWith([&] { (void)calibrate(legged); }, {"paper-robot", "legged"}));
  EXPECT_TRUE(FailsWith([&] { (void)validate(legged); }, {"paper-robot", "legged"}));
  const auto small = vehicles::builtin_vehicle("ugv-small");
  CalibrationOptions c;
  c.safety_margin = 1.5;
  EXPECT_TRUE(FailsWith([&] { (void)calibrate(small, c); }, {"safety_margin", "1.5"}));
  c = {};
  c.speeds_m_s = {-1.0};
  EXPECT_TRUE(FailsWith([&] { (void)calibrate(small, c); }, {"speeds_m_s", "-1"}));
  ValidationOptions v;
  v.cases = 1;
  EXPECT_TRUE(FailsWith([&] { (void)validate(small, v); }, {"cases"}));
  v = {};
  vehicles::PlannerLimits l = small.limits;
  l.max_step_m = 0.0;
  v.limits = l;
  EXPECT_TRUE(FailsWith([&] { (void)validate(small, v); }, {"max_step_m"}));
}

// The tracking trial: the course is a heading-aware plan's (turns in place where the
// heading changes by 0.15 rad or more, curves under that); both UGVs drive it within a few
// centimetres of the plan's poses; a controller that looks far ahead cuts the bends, and the
// measure says so; the same inputs give the same figures.
TEST(TrackingTrial, MeasuresHowFarTheOutlineStraysFromThePlansPoses) {
  const planner::DrapedPath course = tracking_course();
  EXPECT_EQ(course.pivots.size(), 6u);
  EXPECT_EQ(course.headings_rad.size(), course.points.size());
  for (const char* name : {"ugv-small", "ugv-large"}) {
    const vehicles::VehicleSpec v = with_effective_track(vehicles::builtin_vehicle(name), {});
    const TrackingError e = measure_tracking_error(v);
    EXPECT_EQ(e.outcome, MissionOutcome::kReached) << name;
    EXPECT_GT(e.samples, 1000u) << name;
    EXPECT_LE(e.rms_m, e.p95_m + 1e-12) << name;
    EXPECT_LE(e.p95_m, e.max_m) << name;
    EXPECT_LT(e.max_m, 0.1) << name;
    SimParams loose;
    loose.controller.lookahead_min_m = 2.5;
    const TrackingError cut = measure_tracking_error(v, loose);
    EXPECT_GT(cut.max_m, e.max_m + 0.02) << name;
    const TrackingError again = measure_tracking_error(v);
    EXPECT_EQ(again.max_m, e.max_m) << name;
    EXPECT_EQ(again.samples, e.samples) << name;
  }
}

}  // namespace
}  // namespace groundstar::sim
