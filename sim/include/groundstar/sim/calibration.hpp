#pragma once
// Calibration and validation of a vehicle's planner limits against the physics simulator.
//
// calibrate(): on step worlds (flat floor, one step across the whole approach) and ramp
// worlds, bisects for the tallest step and the steepest ramp the simulated vehicle drives
// over, at a few approach speeds, and suggests planner limits with a safety margin.
// validate(): sweeps step heights around a planner limit and compares the planner's decision
// (climb or no path) with what physics makes of the same step.
//
// Everything is deterministic: the same vehicle and options give the same numbers (the
// simulator is bit-for-bit repeatable and nothing here is random). Wall times excepted.

#include <optional>
#include <string>
#include <vector>

#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/mission.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "groundstar/worlds/world.hpp"

namespace groundstar::sim {

// --- Physical trials ---------------------------------------------------------------------

/// The step world a trial drives: the platform starts after a run-up long enough to reach
/// `speed_m_s`, the goal lies far enough behind the step for every wheel to be up, and the
/// map is wide enough for the vehicle's footprint. `resolution_m` only sizes the grid (the
/// physics collides with the exact geometry).
[[nodiscard]] worlds::StepSceneSpec trial_step_spec(const vehicles::VehicleSpec& vehicle,
                                                    double height_m, double speed_m_s,
                                                    double resolution_m = 0.05);
/// The ramp world a trial drives: a ramp of `angle_deg` long enough for the whole vehicle to
/// stand on it, then a platform.
[[nodiscard]] worlds::RampSceneSpec trial_ramp_spec(const vehicles::VehicleSpec& vehicle,
                                                    double angle_deg, double speed_m_s,
                                                    double resolution_m = 0.05);

/// The straight path over a step world (`world` built from `spec`): points every ~0.1 m from
/// its start to its goal on the surface (a vertical pair at the step) and one planned climb
/// at the step's arc length.
[[nodiscard]] MissionPath step_trial_path(const worlds::World& world,
                                          const worlds::StepSceneSpec& spec);
/// The straight path up a ramp world, on its surface; no planned climbs.
[[nodiscard]] MissionPath ramp_trial_path(const worlds::World& world,
                                          const worlds::RampSceneSpec& spec);

/// The simulator's settings for a trial at one approach speed: `base` with cruise and climb
/// speed both set to `speed_m_s`.
[[nodiscard]] SimParams trial_params(const SimParams& base, double speed_m_s);

struct TrialResult {
  bool passed = false;  // steps: reached and the climb verdict is climbed; ramps: reached
  MissionReport report;
};

/// Drives `step_trial_path(spec)` through `world` (built from `spec`).
[[nodiscard]] TrialResult run_step_trial(const worlds::World& world,
                                         const worlds::StepSceneSpec& spec,
                                         const vehicles::VehicleSpec& vehicle,
                                         const SimParams& params);
/// Builds the step world for `height_m` and drives it at `speed_m_s` (trial_params(base, v)).
[[nodiscard]] TrialResult run_step_trial(const vehicles::VehicleSpec& vehicle, double height_m,
                                         double speed_m_s, const SimParams& base = {});
/// Builds the ramp world for `angle_deg` and drives it at `speed_m_s`.
[[nodiscard]] TrialResult run_ramp_trial(const vehicles::VehicleSpec& vehicle, double angle_deg,
                                         double speed_m_s, const SimParams& base = {});

// --- Tracking ----------------------------------------------------------------------------

/// The course the tracking trial drives on a flat floor: straight runs joined by turns in
/// place of 45 to 135 degrees either way, and bends under the pivot threshold driven as a
/// curve, as heading-aware plans are (with headings and pivots).
[[nodiscard]] planner::DrapedPath tracking_course();

/// How far the controller lets the vehicle's outline stray from the plan's poses.
struct TrackingError {
  /// Per control tick (settling and turns in place excepted): the largest distance of an
  /// outline corner from where it stands at the planned pose at the progress measured.
  double rms_m = 0.0, p95_m = 0.0, max_m = 0.0;
  std::size_t samples = 0;
  double course_m = 0.0, sim_time_s = 0.0;
  MissionOutcome outcome = MissionOutcome::kTimeout;  // kReached when it drove the course
};

/// Drives tracking_course() with `vehicle` (as calibrate steers it) under `params`.
/// Precondition: a simulable vehicle.
[[nodiscard]] TrackingError measure_tracking_error(const vehicles::VehicleSpec& vehicle,
                                                   const SimParams& params = {});

// --- Calibration -------------------------------------------------------------------------

/// The default approach speeds, slowest first: 10 %, 20 % and 40 % of the vehicle's top
/// speed (VehicleSpec::max_speed_m_s()), around the controller's climb speed (0.35 m/s).
/// Slower approaches climb less (less momentum), so the slowest decides the limit.
[[nodiscard]] std::vector<double> default_calibration_speeds(const vehicles::VehicleSpec& vehicle);

struct CalibrationOptions {
  /// Approach speeds (m/s). Empty: default_calibration_speeds(vehicle).
  std::vector<double> speeds_m_s;
  /// Bisection stops once the bracket (largest passed, smallest failed) is this narrow.
  double step_tolerance_m = 0.002;
  double slope_tolerance_deg = 0.5;
  /// Steps are searched in [0, step_bracket_radii x wheel radius]; the lower end is checked
  /// at 10 % of the wheel radius.
  double step_bracket_radii = 1.5;
  /// Ramps are searched in [min_slope_deg, max_slope_deg] (make_ramp_scene allows < 60).
  double min_slope_deg = 5.0;
  double max_slope_deg = 55.0;
  bool ramps = true;  // false: steps only (max_slope_deg figures stay 0)
  /// Suggested limit = margin x the smallest physical maximum over all speeds, rounded down
  /// to step_round_m / slope_round_deg.
  double safety_margin = 0.95;
  double step_round_m = 0.001;
  double slope_round_deg = 0.5;
  /// Simulator settings; cruise and climb speed are replaced by each approach speed.
  SimParams sim;
};

/// The bisection at one approach speed for one kind of obstacle.
struct BisectionResult {
  double passed = 0.0;        // largest value that passed (0 when even the lower end failed)
  double failed = 0.0;        // smallest value that failed (the upper end when capped)
  bool capped = false;        // the upper end passed: `passed` is a lower bound of the maximum
  bool floor_failed = false;  // the lower end failed: the vehicle manages nothing
  int runs = 0;
};

struct SpeedCalibration {
  double speed_m_s = 0.0;
  BisectionResult step;   // metres
  BisectionResult slope;  // degrees
  double wall_time_s = 0.0;
};

struct CalibrationResult {
  std::string vehicle;
  std::vector<SpeedCalibration> speeds;
  double max_step_m = 0.0;  // the smallest of the speeds' largest climbed steps
  /// The smallest of the speeds' steepest driven ramps. With the default SimParams the
  /// tilt guard (40 deg) sets it: the pitch overshoots the slope at the ramp's foot.
  double max_slope_deg = 0.0;
  /// The vehicle's limits with max_step_m and max_slope_deg replaced, and body_margin_m:
  /// the tracking trial's 95th percentile stray, rounded up to the centimetre.
  vehicles::PlannerLimits suggested;
  TrackingError tracking;
  /// The track the controller steers through (measure_effective_track_m), and whether it was
  /// measured here (the vehicle file leaves wheels.effective_track_m at 0) or given.
  double effective_track_m = 0.0;
  bool effective_track_measured = false;
  double safety_margin = 0.0;
  int runs = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
};

/// Throws InputError for a vehicle the simulator cannot drive (legged) or bad options.
[[nodiscard]] CalibrationResult calibrate(const vehicles::VehicleSpec& vehicle,
                                          const CalibrationOptions& options = {});

// --- Validation --------------------------------------------------------------------------

/// The coarsest resolution of at most min(0.01 m, max_step_m / 10) that divides max_step_m
/// into whole cells, so the planner's quantised limit (floor(max_step_m / resolution)
/// cells) is max_step_m exactly and a step of h (ceil(h / resolution) cells) is climbed
/// exactly when h <= max_step_m.
[[nodiscard]] double default_validation_resolution(double max_step_m);

struct ValidationOptions {
  /// The limits to validate; empty: the vehicle's own (a candidate limit otherwise).
  std::optional<vehicles::PlannerLimits> limits;
  /// Step heights swept: `cases` evenly from from_fraction to to_fraction x max_step_m.
  double from_fraction = 0.25;
  double to_fraction = 2.0;
  int cases = 36;
  /// Planning grid resolution; 0: default_validation_resolution(max_step_m).
  double resolution_m = 0.0;
  /// Approach speed of the physical runs; 0: the slowest default calibration speed
  /// (default_calibration_speeds(vehicle).front()), the hardest approach calibrate measures
  /// and so the one its suggested limit rests on.
  double speed_m_s = 0.0;
  SimParams sim;
  planner::PlannerParams planner;
};

struct ValidationCase {
  double height_m = 0.0;
  bool planner_climbs = false;  // the planner found a path (over the step)
  bool physics_climbed = false;
  MissionOutcome outcome = MissionOutcome::kTimeout;
  std::string reason;  // the simulator's one line
  bool agrees() const { return planner_climbs == physics_climbed; }
  /// The planner climbs what physics cannot.
  bool unsafe() const { return planner_climbs && !physics_climbed; }
  /// The planner refuses what physics climbs.
  bool conservative() const { return !planner_climbs && physics_climbed; }
};

/// Fraction of cases planner and physics must agree on for a limit to pass.
inline constexpr double kMinAgreement = 0.95;

struct ValidationResult {
  std::string vehicle;
  vehicles::PlannerLimits limits;
  double resolution_m = 0.0;
  double speed_m_s = 0.0;
  std::vector<ValidationCase> cases;
  double agreement = 0.0;  // fraction of cases that agree
  int unsafe = 0;
  int conservative = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  /// The acceptance rule: at least kMinAgreement of the cases agree and none is unsafe.
  bool passes() const { return agreement >= kMinAgreement && unsafe == 0; }
};

/// Throws InputError for a legged vehicle or bad options (a limit <= 0, a sweep that does
/// not fit the step scene).
[[nodiscard]] ValidationResult validate(const vehicles::VehicleSpec& vehicle,
                                        const ValidationOptions& options = {});

}  // namespace groundstar::sim
