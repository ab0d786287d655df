#pragma once
// What a simulated mission is asked to do and what came of it. SI units throughout.

#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/common/geometry.hpp"
#include "groundstar/planner/drape.hpp"

namespace groundstar::sim {

/// How a mission ended: reached, or the first failure detected.
enum class MissionOutcome { kReached, kStuck, kTipped, kFell, kOffPath, kTimeout, kUnstable };
/// What physics made of one climb the planner chose. kNotReached: the mission ended before
/// the vehicle got there.
enum class ClimbOutcome { kClimbed, kFailed, kBypassed, kNotReached };
/// What physics made of a drop (a fall off an edge taller than the step limit) the planner
/// chose: the vehicle went down and drove on (kSurvived), tipped over or left the map there,
/// the mission ended there for another reason (kFailed: stuck on the edge), it passed
/// without going down (kBypassed), or it never got there (kNotReached).
enum class DropOutcome { kSurvived, kTipped, kFell, kFailed, kBypassed, kNotReached };
[[nodiscard]] std::string_view to_string(MissionOutcome o);
[[nodiscard]] std::string_view to_string(ClimbOutcome o);
[[nodiscard]] std::string_view to_string(DropOutcome o);

/// A climb the planner chose, located by arc length along the path.
struct PlannedClimb {
  double at_m = 0.0;  // arc length where the climb starts
  double height_m = 0.0;
};

/// A drop the planner chose (only soft constraints plan them); height_m > 0.
struct PlannedDrop {
  double at_m = 0.0;  // arc length where the fall starts
  double height_m = 0.0;
};

/// A turn in place the plan asks for (heading-aware plans): at arc length at_m the vehicle
/// stops and turns to heading_rad before it drives on.
struct PlannedPivot {
  double at_m = 0.0;
  double heading_rad = 0.0;
};

/// The route to drive: a draped path (on the surface, metres), its planned climbs and drops.
struct MissionPath {
  std::vector<Vec3> points;
  std::vector<PlannedClimb> climbs;
  std::vector<PlannedDrop> drops;
  std::vector<PlannedPivot> pivots;  // in path order
  /// How far past a climb's or drop's arc length the obstacle's face may lie, metres
  /// (DrapedPath::face_lead_m): the simulator judges it that much longer.
  double face_lead_m = 0.0;

  /// From the planner's draped path (same points, climbs, drops and turns in place).
  static MissionPath from_draped(const planner::DrapedPath& path);
};

/// Every simulation and controller setting, with its default.
/// The most simulated time one mission may take (s), given or derived: a 1.4 km diagonal
/// of terrain-1km at 1 m/s takes 1400 s; an hour bounds a 10-line scene's run and replay.
inline constexpr double kMaxSimTimeS = 3600.0;

/// What the pure-pursuit controller (controller.hpp) drives with: speeds, lookahead and when
/// to turn on the spot. SI units.
struct PursuitConfig {
  double cruise_speed_m_s = 1.0;
  double climb_speed_m_s = 0.35;  ///< near a planned climb
  double climb_slowdown_m = 0.8;  ///< slow down this far before a climb
  double climb_pass_m = 0.6;      ///< after a climb starts (the vehicle's length over it)
  double accel_m_s2 = 1.0;
  double lookahead_time_s = 0.6;
  double lookahead_min_m = 0.5;
  double lookahead_max_m = 2.0;
  double min_turn_radius_m = 1.0;  ///< tighter curves slow down proportionally
  /// Heading error above which it turns on the spot (60 degrees).
  double turn_in_place_rad = 60.0 / (180.0 / std::numbers::pi);
  double turn_rate_rad_s = 1.0;  ///< yaw rate when turning on the spot
  double goal_decel_m_s2 = 0.5;
};

struct SimParams {
  // Physics.
  double time_step_s = 1.0 / 240.0;
  int solver_iterations = 12;   // converged within 2 % of 40 for the shipped vehicles
  int control_every_steps = 4;  // physics steps per control tick (60 Hz)
  double settle_time_s = 0.5;   // wheels braked while the suspension settles
  /// Scene boxes collide as exact boxes (false: as the same triangles the planner voxelised).
  bool box_primitives = true;
  double world_friction = 1.0;
  /// Tilted, it turns a flat floor into an incline (tests of the friction limit). The flat
  /// floor trials (measure_effective_track_m, measure_tracking_error) keep the default.
  Vec3 gravity_m_s2 = Vec3(0, 0, -9.81);

  /// Regulated pure pursuit, as the user sets it. The simulation drives with it adjusted to
  /// the vehicle and the plan: cruise speed capped at 80 % of the vehicle's top speed, climb
  /// speed at most the cruise speed, the slowdown and pass distances around a climb widened by
  /// the vehicle's reach (climb_pass_m is set from the plan), lookahead_max_m at least
  /// lookahead_min_m.
  PursuitConfig controller;
  double goal_tolerance_m = 0.3;  // raised to half the body length
  /// Tilt guard: the motors brake while roll or pitch exceeds this, as real UGVs do, so a
  /// vehicle that starts to wheelie up a wall falls back instead of flipping over.
  double tilt_guard_deg = 40.0;

  // Failure detection.
  double stuck_time_s = 6.0;       // no progress for this long
  double stuck_progress_m = 0.05;  // ... of at least this much
  double tip_angle_deg = 60.0;     // roll or pitch beyond
  double off_path_m = 1.0;         // cross-track error beyond (raised to the track width)
  /// 0: 30 s + 3 x the path's driving time at cruise speed + 3 x (2 s + a half turn) per
  /// planned turn in place; <= kMaxSimTimeS.
  double timeout_s = 0.0;
  double max_body_speed_m_s = 50.0;  // faster means the solver exploded

  double replay_rate_hz = 30.0;
};

/// Parses a `sim:` mapping (YAML text, e.g. World::sim_yaml) over `defaults`. Keys:
/// cruise_speed_m_s, climb_speed_m_s, solver_iterations, box_primitives, world_friction,
/// timeout_s, goal_tolerance_m, stuck_time_s, tip_angle_deg, off_path_m, tilt_guard_deg,
/// replay_rate_hz, lookahead_time_s, lookahead_min_m. Throws InputError naming `source`,
/// the field and the value.
[[nodiscard]] SimParams parse_sim_params(const std::string& yaml_text, const std::string& source,
                                         SimParams defaults = {});

struct ClimbVerdict {
  double at_m = 0.0;
  double planned_height_m = 0.0;
  ClimbOutcome outcome = ClimbOutcome::kNotReached;
  double time_s = 0.0;             // from the front wheels reaching it to the rear passing
  double achieved_height_m = 0.0;  // the lowest wheel hub's rise over the climb
  double peak_torque_nm = 0.0;     // largest motor torque during the climb
  double max_slip = 0.0;           // largest wheel slip ratio during the climb
};

struct DropVerdict {
  double at_m = 0.0;
  double planned_height_m = 0.0;
  DropOutcome outcome = DropOutcome::kNotReached;
  double time_s = 0.0;               // from the front wheels reaching the edge to the rear passing
  double achieved_m = 0.0;           // how far every wheel went down below the edge's top
  double max_tilt_deg = 0.0;         // the largest roll or pitch while on it
  double peak_fall_speed_m_s = 0.0;  // the chassis's fastest downward speed while on it
};

struct MissionReport {
  MissionOutcome outcome = MissionOutcome::kTimeout;
  std::string reason;  // one line: why it ended
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t steps = 0;
  double path_length_m = 0.0;
  /// The track the controller turned wheel speeds through (WheelSpec::effective_track_m,
  /// measured when the vehicle file leaves it 0).
  double effective_track_m = 0.0;
  double progress_m = 0.0;  // furthest arc length reached along the path
  double distance_m = 0.0;  // odometry of the chassis
  double cross_track_rms_m = 0.0;
  double cross_track_max_m = 0.0;
  double max_roll_deg = 0.0;
  double max_pitch_deg = 0.0;
  double time_at_torque_cap_s = 0.0;  // any motor at >= 98 % of its torque
  int chassis_strikes = 0;            // times the chassis body touched the world
  Vec3 final_position_m = Vec3::Zero();
  std::vector<ClimbVerdict> climbs;
  std::vector<DropVerdict> drops;
};

}  // namespace groundstar::sim
