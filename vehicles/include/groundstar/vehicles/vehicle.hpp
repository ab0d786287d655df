#pragma once
// Vehicle definitions and the planner limits they imply. SI units throughout.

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
};

struct BodySpec {
  double length_m = 0.6;
  double width_m = 0.4;
  double height_m = 0.3;
  double mass_kg = 30.0;
  double ground_clearance_m = 0.08;  // chassis underside above the ground at rest
};

struct WheelSpec {
  int count = 4;  // per vehicle, split evenly left and right
  double radius_m = 0.15;
  double width_m = 0.08;
  double mass_kg = 1.5;
  double friction = 1.0;
};

struct MotorSpec {
  double max_torque_nm = 10.0;    // per wheel
  double max_speed_rad_s = 10.0;  // wheel speed
};

enum class DriveType { kSkidSteer, kTracked, kLegged };
std::string_view to_string(DriveType drive);

struct VehicleSpec {
  std::string name;
  std::string description;
  std::string source;  // file path or "builtin:<name>"
  DriveType drive = DriveType::kSkidSteer;
  BodySpec body;
  WheelSpec wheels;
  MotorSpec motors;
  PlannerLimits limits;
};

/// Parses vehicle YAML text. `source` names it in errors. Unknown fields, wrong types and
/// non-positive sizes/masses throw InputError naming source, field and value.
VehicleSpec parse_vehicle_yaml(const std::string& text, const std::string& source);
VehicleSpec load_vehicle_file(const std::filesystem::path& file);

std::vector<std::string> builtin_vehicle_names();
/// Throws InputError for an unknown name (listing the known ones).
VehicleSpec builtin_vehicle(std::string_view name);
/// A built-in name, or else a path to a vehicle file.
VehicleSpec resolve_vehicle(const std::string& name_or_path);

}  // namespace groundstar::vehicles
