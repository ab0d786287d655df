#pragma once
// Vehicle definitions and the planner limits they imply. SI units throughout.

#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace groundstar::vehicles {

/// Hard limits the planner enforces for this vehicle.
struct PlannerLimits {
  double max_step_m = 0.1;      // tallest vertical step the vehicle may climb or descend
  double max_slope_deg = 20.0;  // steepest surface it may stand on
  double clearance_m = 0.4;     // free height it needs above the surface (body height)
  /// Nothing taller than max_step_m may stand within this distance of the path (the
  /// vehicle's half-width plus a margin); 0 plans for a point.
  double footprint_radius_m = 0.0;
  /// Nor may the ground within it drop more than max_step_m below the vehicle (a wheel would
  /// hang over the edge). Off: only what stands up counts (a coarse level's corridor search).
  bool footprint_drops = true;
  /// The vehicle's outline in x-y (body and wheels; from the vehicle's geometry): a
  /// rectangle this long along its heading and this wide, about its centre, plus
  /// body_margin_m on every side (tracking error). 0: none, the disc alone.
  double body_length_m = 0.0;
  double body_width_m = 0.0;
  double body_margin_m = 0.05;
};

struct BodySpec {
  double length_m = 0.6;
  double width_m = 0.4;
  double height_m = 0.3;
  double mass_kg = 30.0;
  double ground_clearance_m = 0.08;  // chassis underside above the ground at rest
};

struct WheelSpec {
  int count = 4;  // per vehicle, split evenly left and right, spread evenly front to back
  double radius_m = 0.15;
  double width_m = 0.08;
  double mass_kg = 1.5;
  double friction = 1.0;           // Coulomb coefficient against the world (world's is 1)
  double rolling_friction = 0.01;  // Bullet rolling friction coefficient (>= 0)
  /// Front-to-rear axle distance; 0 means "the body length" (wheels at the body's ends).
  double wheelbase_m = 0.0;
  /// Left-to-right wheel-centre distance; 0 means body width + wheel width (wheels
  /// outside the body).
  double track_m = 0.0;
  /// Skid-steer wheels slip sideways in a turn, so the vehicle yaws slower than
  /// (v_right - v_left) / track: at (v_right - v_left) / effective_track_m. The controller
  /// turns its commands into wheel speeds with it. 0: the simulator measures it on a flat
  /// floor (`groundstar calibrate` prints it for the vehicle file).
  double effective_track_m = 0.0;
};

/// Per-wheel spring-damper between the chassis and the wheel hub, along the chassis' z.
struct SuspensionSpec {
  /// 0: chosen so the chassis' weight compresses the springs by a third of the travel.
  double stiffness_n_m = 0.0;
  double damping_ratio = 0.7;  // of critical damping for the wheel's share of the mass
  double travel_m = 0.03;      // hub moves +-travel_m about its rest position
};

struct MotorSpec {
  double max_torque_nm = 10.0;    // per wheel, at the wheel (gearbox included)
  double max_speed_rad_s = 10.0;  // wheel speed
};

enum class DriveType { kSkidSteer, kTracked, kLegged };
[[nodiscard]] std::string_view to_string(DriveType drive);

struct VehicleSpec {
  std::string name;
  std::string description;
  std::string source;  // file path or "builtin:<name>"
  DriveType drive = DriveType::kSkidSteer;
  BodySpec body;
  WheelSpec wheels;
  SuspensionSpec suspension;
  MotorSpec motors;
  PlannerLimits limits;

  /// Derived geometry (SI): axle spacing, track and top speed, with the defaults above
  /// resolved.
  double wheelbase_m() const { return wheels.wheelbase_m > 0 ? wheels.wheelbase_m : body.length_m; }
  double track_m() const {
    return wheels.track_m > 0 ? wheels.track_m : body.width_m + wheels.width_m;
  }
  /// The track wheel speeds are commanded through: effective_track_m, or the geometric
  /// track while it is unknown.
  double steering_track_m() const {
    return wheels.effective_track_m > 0 ? wheels.effective_track_m : track_m();
  }
  double max_speed_m_s() const { return motors.max_speed_rad_s * wheels.radius_m; }
  double total_mass_kg() const { return body.mass_kg + wheels.count * wheels.mass_kg; }
  /// The outline in x-y: the body, or the wheels where they stick out (front to back: the
  /// wheelbase plus a wheel's diameter; side to side: the track plus a wheel's width).
  double outline_length_m() const {
    const double wheeled =
        drive == DriveType::kLegged ? 0.0 : wheelbase_m() + 2.0 * wheels.radius_m;
    return std::max(body.length_m, wheeled);
  }
  double outline_width_m() const {
    const double wheeled = drive == DriveType::kLegged ? 0.0 : track_m() + wheels.width_m;
    return std::max(body.width_m, wheeled);
  }
  /// Half the widest part (body, or wheels outside it) plus 5 cm.
  double default_footprint_radius_m() const {
    const double wheeled = drive == DriveType::kLegged ? 0.0 : track_m() + wheels.width_m;
    return 0.5 * std::max(body.width_m, wheeled) + 0.05;
  }
  /// Spring rate per wheel (resolving 0 to the static-sag rule), N/m.
  double suspension_stiffness_n_m() const;
  /// Damper rate per wheel, N·s/m.
  double suspension_damping_n_s_m() const;
};

/// Parses vehicle YAML text. `source` names it in errors. Unknown fields, wrong types,
/// out-of-range values (non-positive sizes/masses/torques, negative rolling friction, ...) and,
/// for non-legged drives, running gear that does not fit (ground clearance >= wheel diameter,
/// suspension travel >= wheel radius, track <= wheel width) throw InputError naming source,
/// field and value.
[[nodiscard]] VehicleSpec parse_vehicle_yaml(const std::string& text, const std::string& source);
[[nodiscard]] VehicleSpec load_vehicle_file(const std::filesystem::path& file);

[[nodiscard]] std::vector<std::string> builtin_vehicle_names();
/// Throws InputError for an unknown name (listing the known ones).
[[nodiscard]] VehicleSpec builtin_vehicle(std::string_view name);
/// A built-in name, or else a path to a vehicle file.
[[nodiscard]] VehicleSpec resolve_vehicle(const std::string& name_or_path);

}  // namespace groundstar::vehicles
