#include "groundstar/sim/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/sim/simulation.hpp"

namespace groundstar::sim {
namespace {

constexpr double kPathSpacingM = 0.1;
constexpr double kDegToRad = std::numbers::pi / 180.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string num(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void require_option(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok) throw InputError("option '" + field + "' = " + num(value) + ": must be " + rule);
}

// How the trial geometry fits the vehicle: its front (bumper or wheel) ahead of the chassis
// centre, the goal tolerance the simulator uses, and the run-up to reach `speed`.
struct Fit {
  double front = 0.0;         // chassis centre to the foremost point (body or wheel)
  double wheel_end = 0.0;     // chassis centre to the leading edge of the front wheels
  double climb_window = 0.0;  // how far past a step the simulator judges the climb
  double goal_tol = 0.0;
  double run_up = 0.0;
  double width = 0.0;
};

Fit fit(const vehicles::VehicleSpec& v, double speed_m_s) {
  const SimParams defaults;
  Fit f;
  f.wheel_end = v.wheelbase_m() / 2 + v.wheels.radius_m;
  f.front = std::max(v.body.length_m / 2, f.wheel_end);
  f.climb_window = climb_window_m(v);
  f.goal_tol = goal_tolerance_m(v, defaults);
  const double speed = std::min(speed_m_s, 0.8 * v.max_speed_m_s());
  f.run_up = std::max(0.5, speed * speed / (2 * defaults.controller.accel_m_s2) + 0.3);
  const double footprint = v.limits.footprint_radius_m > 0 ? v.limits.footprint_radius_m
                                                           : v.default_footprint_radius_m();
  f.width = std::max(1.2, 2 * (footprint + 0.25));
  return f;
}

// Appends points from the path's last point to `to`, every ~kPathSpacingM (`to` included).
void append_line(std::vector<Vec3>& pts, const Vec3& to) {
  const Vec3 from = pts.back();
  const double len = (to - from).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / kPathSpacingM - 1e-9)));
  for (int i = 1; i <= n; ++i) pts.push_back(from + (to - from) * (double(i) / n));
}

// Bisection for the largest value that passes in [lo, hi]: the ends are checked first.
BisectionResult bisect(double lo, double hi, double tolerance,
                       const std::function<bool(double)>& pass) {
  BisectionResult r;
  ++r.runs;
  if (!pass(lo)) {
    r.floor_failed = true;
    r.passed = 0.0;
    r.failed = lo;
    return r;
  }
  ++r.runs;
  if (pass(hi)) {
    r.capped = true;
    r.passed = r.failed = hi;
    return r;
  }
  r.passed = lo;
  r.failed = hi;
  while (r.failed - r.passed > tolerance) {
    const double mid = 0.5 * (r.passed + r.failed);
    ++r.runs;
    (pass(mid) ? r.passed : r.failed) = mid;
  }
  return r;
}

double round_down(double v, double step) {
  return step > 0 ? std::floor(v / step + 1e-9) * step : v;
}

}  // namespace

worlds::StepSceneSpec trial_step_spec(const vehicles::VehicleSpec& vehicle, double height_m,
                                      double speed_m_s, double resolution_m) {
  const Fit f = fit(vehicle, speed_m_s);
  worlds::StepSceneSpec s;
  s.height_m = height_m;
  s.resolution_m = resolution_m;
  s.width_m = f.width;
  s.start_x_m = 0.5 + f.front;
  s.step_x_m = s.start_x_m + f.front + f.run_up;
  // Reached once the chassis centre is within goal_tol of the goal: by then the rear wheels
  // stand 0.3 m onto the platform and the simulator has judged the climb.
  s.goal_x_m = s.step_x_m + f.goal_tol + std::max(f.wheel_end + 0.3, f.climb_window + 0.1);
  s.length_m = s.goal_x_m + f.front + 0.2;
  return s;
}

worlds::RampSceneSpec trial_ramp_spec(const vehicles::VehicleSpec& vehicle, double angle_deg,
                                      double speed_m_s, double resolution_m) {
  const Fit f = fit(vehicle, speed_m_s);
  // Long enough for the whole vehicle to stand on the slope.
  const double ramp_length = std::max(1.0, 2 * vehicle.body.length_m);
  worlds::RampSceneSpec s;
  s.angle_deg = angle_deg;
  s.height_m = std::max(0.02, ramp_length * std::tan(angle_deg * kDegToRad));
  s.resolution_m = resolution_m;
  s.width_m = f.width;
  s.start_x_m = 0.5 + f.front;
  s.ramp_x_m = s.start_x_m + f.front + f.run_up;
  s.platform_length_m = 2 * (f.goal_tol + f.wheel_end + 0.3);
  return s;
}

MissionPath step_trial_path(const worlds::World& world, const worlds::StepSceneSpec& spec) {
  const Vec3 start = world.start_m.value_or(Vec3(spec.start_x_m, 0.5 * spec.width_m, 0.0));
  const Vec3 goal = world.goal_m.value_or(Vec3(spec.goal_x_m, 0.5 * spec.width_m, spec.height_m));
  MissionPath p;
  p.points.push_back(start);
  append_line(p.points, Vec3(spec.step_x_m, start.y(), start.z()));
  p.points.push_back(Vec3(spec.step_x_m, start.y(), goal.z()));
  append_line(p.points, goal);
  p.climbs.push_back({spec.step_x_m - start.x(), goal.z() - start.z()});
  return p;
}

MissionPath ramp_trial_path(const worlds::World& world, const worlds::RampSceneSpec& spec) {
  const double ramp_end = spec.ramp_x_m + spec.height_m / std::tan(spec.angle_deg * kDegToRad);
  const Vec3 start = world.start_m.value_or(Vec3(spec.start_x_m, 0.5 * spec.width_m, 0.0));
  const Vec3 goal = world.goal_m.value_or(
      Vec3(ramp_end + 0.5 * spec.platform_length_m, 0.5 * spec.width_m, spec.height_m));
  MissionPath p;
  p.points.push_back(start);
  append_line(p.points, Vec3(spec.ramp_x_m, start.y(), start.z()));
  append_line(p.points, Vec3(ramp_end, start.y(), start.z() + spec.height_m));
  append_line(p.points, goal);
  return p;
}

SimParams trial_params(const SimParams& base, double speed_m_s) {
  SimParams p = base;
  p.controller.cruise_speed_m_s = speed_m_s;
  p.controller.climb_speed_m_s = speed_m_s;
  return p;
}

TrialResult run_step_trial(const worlds::World& world, const worlds::StepSceneSpec& spec,
                           const vehicles::VehicleSpec& vehicle, const SimParams& params) {
  TrialResult t;
  t.report = run_mission(world, vehicle, step_trial_path(world, spec), params);
  t.passed = t.report.outcome == MissionOutcome::kReached && !t.report.climbs.empty() &&
             t.report.climbs.front().outcome == ClimbOutcome::kClimbed;
  return t;
}

TrialResult run_step_trial(const vehicles::VehicleSpec& vehicle, double height_m, double speed_m_s,
                           const SimParams& base) {
  require_simulable(vehicle);
  const worlds::StepSceneSpec spec = trial_step_spec(vehicle, height_m, speed_m_s);
  return run_step_trial(worlds::make_step_scene(spec), spec, vehicle,
                        trial_params(base, speed_m_s));
}

TrialResult run_ramp_trial(const vehicles::VehicleSpec& vehicle, double angle_deg, double speed_m_s,
                           const SimParams& base) {
  require_simulable(vehicle);
  const worlds::RampSceneSpec spec = trial_ramp_spec(vehicle, angle_deg, speed_m_s);
  const worlds::World world = worlds::make_ramp_scene(spec);
  TrialResult t;
  t.report =
      run_mission(world, vehicle, ramp_trial_path(world, spec), trial_params(base, speed_m_s));
  t.passed = t.report.outcome == MissionOutcome::kReached;
  return t;
}

std::vector<double> default_calibration_speeds(const vehicles::VehicleSpec& vehicle) {
  std::vector<double> speeds;
  for (double f : {0.1, 0.2, 0.4}) speeds.push_back(f * vehicle.max_speed_m_s());
  return speeds;
}

CalibrationResult calibrate(const vehicles::VehicleSpec& vehicle,
                            const CalibrationOptions& options) {
  require_simulable(vehicle);
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationOptions& o = options;
  require_option(o.step_tolerance_m > 0, "step_tolerance_m", o.step_tolerance_m, "> 0");
  require_option(o.slope_tolerance_deg > 0, "slope_tolerance_deg", o.slope_tolerance_deg, "> 0");
  require_option(o.step_bracket_radii > 0.1 && o.step_bracket_radii * vehicle.wheels.radius_m <= 2,
                 "step_bracket_radii", o.step_bracket_radii,
                 "> 0.1 and at most 2 m in wheel radii");
  require_option(o.min_slope_deg > 0 && o.min_slope_deg < o.max_slope_deg, "min_slope_deg",
                 o.min_slope_deg, "> 0 and below max_slope_deg");
  require_option(o.max_slope_deg < 60, "max_slope_deg", o.max_slope_deg, "< 60");
  require_option(o.safety_margin > 0 && o.safety_margin <= 1, "safety_margin", o.safety_margin,
                 "in (0, 1]");
  const std::vector<double> speeds =
      o.speeds_m_s.empty() ? default_calibration_speeds(vehicle) : o.speeds_m_s;
  for (double s : speeds) {
    require_option(std::isfinite(s) && s > 0 && s <= 100, "speeds_m_s", s, "in (0, 100] m/s");
  }

  CalibrationResult res;
  res.vehicle = vehicle.name;
  res.safety_margin = o.safety_margin;
  // Measured once (every trial would otherwise measure it again); as given when the file has it.
  const vehicles::VehicleSpec steered = with_effective_track(vehicle, o.sim);
  res.effective_track_m = steered.wheels.effective_track_m;
  res.effective_track_measured = vehicle.wheels.effective_track_m <= 0;
  const double r = vehicle.wheels.radius_m;
  double min_step = std::numeric_limits<double>::infinity();
  double min_slope = std::numeric_limits<double>::infinity();
  for (double speed : speeds) {
    const auto ts = std::chrono::steady_clock::now();
    SpeedCalibration sc;
    sc.speed_m_s = speed;
    const auto step_pass = [&](double h) {
      const TrialResult t = run_step_trial(steered, h, speed, o.sim);
      res.sim_time_s += t.report.sim_time_s;
      return t.passed;
    };
    sc.step = bisect(0.1 * r, o.step_bracket_radii * r, o.step_tolerance_m, step_pass);
    min_step = std::min(min_step, sc.step.passed);
    res.runs += sc.step.runs;
    if (o.ramps) {
      const auto slope_pass = [&](double deg) {
        const TrialResult t = run_ramp_trial(steered, deg, speed, o.sim);
        res.sim_time_s += t.report.sim_time_s;
        return t.passed;
      };
      sc.slope = bisect(o.min_slope_deg, o.max_slope_deg, o.slope_tolerance_deg, slope_pass);
      min_slope = std::min(min_slope, sc.slope.passed);
      res.runs += sc.slope.runs;
    }
    sc.wall_time_s = seconds_since(ts);
    res.speeds.push_back(sc);
  }
  res.max_step_m = min_step;
  res.max_slope_deg = o.ramps ? min_slope : 0.0;
  res.suggested = vehicle.limits;
  res.tracking = measure_tracking_error(steered, o.sim);
  res.sim_time_s += res.tracking.sim_time_s;
  // The 95th percentile, not the largest: ugv-large planned with its 0.066 m maximum instead
  // of 0.05 lost missions on unseen seeds (a route refused, one led over a climb it failed)
  // and saved none.
  res.suggested.body_margin_m = std::ceil(res.tracking.p95_m * 100.0 - 1e-9) / 100.0;
  res.suggested.max_step_m = round_down(o.safety_margin * res.max_step_m, o.step_round_m);
  if (o.ramps) {
    res.suggested.max_slope_deg =
        round_down(o.safety_margin * res.max_slope_deg, o.slope_round_deg);
  }
  res.wall_time_s = seconds_since(t0);
  return res;
}

double default_validation_resolution(double max_step_m) {
  return max_step_m / std::max(10.0, std::ceil(max_step_m / 0.01 - 1e-9));
}

ValidationResult validate(const vehicles::VehicleSpec& vehicle, const ValidationOptions& options) {
  require_simulable(vehicle);
  const auto t0 = std::chrono::steady_clock::now();
  const ValidationOptions& o = options;
  ValidationResult res;
  res.vehicle = vehicle.name;
  res.limits = o.limits.value_or(vehicle.limits);
  const double limit = res.limits.max_step_m;
  require_option(std::isfinite(limit) && limit > 0 && limit <= 1, "max_step_m", limit,
                 "in (0, 1] m");
  require_option(o.cases >= 2 && o.cases <= 1000, "cases", o.cases, "between 2 and 1000");
  require_option(o.from_fraction > 0 && o.from_fraction < o.to_fraction, "from_fraction",
                 o.from_fraction, "> 0 and below to_fraction");
  require_option(o.to_fraction * limit <= 2, "to_fraction", o.to_fraction,
                 "at most 2 m in units of max_step_m");
  require_option(o.resolution_m >= 0 && o.resolution_m <= limit, "resolution_m", o.resolution_m,
                 ">= 0 and at most max_step_m");
  require_option(o.speed_m_s >= 0 && o.speed_m_s <= 100, "speed_m_s", o.speed_m_s,
                 "in [0, 100] m/s");
  res.resolution_m = o.resolution_m > 0 ? o.resolution_m : default_validation_resolution(limit);
  res.speed_m_s = o.speed_m_s > 0 ? o.speed_m_s : default_calibration_speeds(vehicle).front();
  const SimParams params = trial_params(o.sim, res.speed_m_s);
  const vehicles::VehicleSpec steered = with_effective_track(vehicle, o.sim);  // measured once

  int agree = 0;
  for (int i = 0; i < o.cases; ++i) {
    const double f = o.from_fraction + (o.to_fraction - o.from_fraction) * i / (o.cases - 1);
    ValidationCase c;
    c.height_m = f * limit;
    const worlds::StepSceneSpec spec =
        trial_step_spec(vehicle, c.height_m, res.speed_m_s, res.resolution_m);
    const worlds::World world = worlds::make_step_scene(spec);
    {
      const planner::PlanningMap map = planner::PlanningMap::build(world);
      const planner::PlanResult plan =
          planner::plan(map, *world.start_m, *world.goal_m, res.limits, o.planner);
      if (plan.status != planner::PlanStatus::kOk && plan.status != planner::PlanStatus::kNoPath) {
        throw std::runtime_error("validate: the planner ended with " +
                                 std::string(planner::to_string(plan.status)) + " on " +
                                 world.source);
      }
      c.planner_climbs = plan.status == planner::PlanStatus::kOk;
    }
    const TrialResult t = run_step_trial(world, spec, steered, params);
    c.physics_climbed = t.passed;
    c.outcome = t.report.outcome;
    c.reason = t.report.reason;
    res.sim_time_s += t.report.sim_time_s;
    agree += c.agrees() ? 1 : 0;
    res.unsafe += c.unsafe() ? 1 : 0;
    res.conservative += c.conservative() ? 1 : 0;
    res.cases.push_back(std::move(c));
  }
  res.agreement = double(agree) / double(o.cases);
  res.wall_time_s = seconds_since(t0);
  return res;
}

}  // namespace groundstar::sim
