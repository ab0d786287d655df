#include "groundstar/vehicles/vehicle.hpp"

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "builtin_vehicles.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/yaml_fields.hpp"

namespace groundstar::vehicles {
namespace {

using yaml::Context;

constexpr double kGravity = 9.81;  // m/s^2, for the static-sag rule

// "file: field 'a.b' = v: <what>", formatting the number the way the readers do.
[[noreturn]] void fail(const Context& ctx, const char* key, double value, const std::string& what) {
  std::ostringstream os;
  os << ctx.where(key) << " = " << value << ": " << what;
  throw InputError(os.str());
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string known_names() {
  std::string out;
  for (const auto& n : builtin_vehicle_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Values beyond what any ground vehicle has are refused, not simulated: past them the
// rigid bodies and motors model nothing (a 1e9 m wheel ended as an "unstable" mission).
[[noreturn]] void beyond(const Context& ctx, const char* key, double value, double max) {
  fail(ctx, key, value, "must be <= " + num(max) + " (beyond any ground vehicle)");
}

// Reads an optional number in (0, max], keeping `fallback` when absent.
double positive(const YAML::Node& node, const Context& ctx, const char* key, double fallback,
                double max) {
  const double v = yaml::get_double(node, ctx, key, fallback);
  yaml::require_positive(v, ctx, key);
  if (v > max) beyond(ctx, key, v, max);
  return v;
}

// Reads a required number in (0, max].
double required_positive(const YAML::Node& node, const Context& ctx, const char* key, double max) {
  (void)yaml::require(node, ctx, key);  // "missing required field" when absent
  return positive(node, ctx, key, 0.0, max);
}

// Reads an optional number in [0, max], keeping `fallback` when absent.
double non_negative(const YAML::Node& node, const Context& ctx, const char* key, double fallback,
                    double max) {
  const double v = yaml::get_double(node, ctx, key, fallback);
  yaml::require_non_negative(v, ctx, key);
  if (v > max) beyond(ctx, key, v, max);
  return v;
}

// Reads an optional number in (0, max] when given; absent, it stays 0 ("derived").
double optional_positive(const YAML::Node& node, const Context& ctx, const char* key, double max) {
  const YAML::Node v = node[key];
  if (!v || v.IsNull()) return 0.0;
  return positive(node, ctx, key, 0.0, max);
}

// Physical ranges (SI units). The largest ground vehicles (mining trucks: 15 m long, 4 m
// wheels, 600 t) sit inside every one of them.
constexpr double kMaxLengthM = 30.0;
constexpr double kMaxBodyMassKg = 1e6;
constexpr double kMaxWheelRadiusM = 5.0;
constexpr double kMaxWheelMassKg = 1e4;
constexpr double kMaxFriction = 10.0;
constexpr double kMaxStiffnessNM = 1e9;
constexpr double kMaxTorqueNm = 1e7;
constexpr double kMaxWheelSpeedRadS = 1000.0;
constexpr int kMaxWheels = 16;  // an 8x8 has 8; the simulator mounts each as a body

// Whether the file sets root[sec][key]; a value it leaves out is a default, said so in errors.
bool given(const YAML::Node& root, const char* sec, const char* key) {
  const YAML::Node s = root[sec];
  if (!s || !s.IsMap()) return false;
  const YAML::Node v = s[key];
  return v && !v.IsNull();
}

std::string default_note(const YAML::Node& root, const char* sec, const char* key) {
  return given(root, sec, key) ? "" : " (the default; set it in the file)";
}

// A section that may be absent (null node); present, it must be a mapping of known keys.
// Nodes are never assigned to: yaml-cpp's Node::operator= rewrites the referenced node.
std::optional<YAML::Node> section(const YAML::Node& root, const Context& ctx, const char* key,
                                  std::initializer_list<std::string_view> allowed) {
  const YAML::Node n = root[key];
  if (!n || n.IsNull()) return std::nullopt;
  yaml::require_keys(n, ctx.child(key), allowed);
  return n;
}

DriveType parse_drive(const std::string& s, const Context& ctx) {
  if (s == "skid_steer") return DriveType::kSkidSteer;
  if (s == "tracked") return DriveType::kTracked;
  if (s == "legged") return DriveType::kLegged;
  throw InputError(ctx.where("drive") + " = '" + s + "': expected skid_steer, tracked or legged");
}

}  // namespace

double VehicleSpec::suspension_stiffness_n_m() const {
  if (suspension.stiffness_n_m > 0.0) return suspension.stiffness_n_m;
  // Static sag of a third of the travel: each spring carries an equal share of the
  // chassis' weight (the wheels' own weight goes straight to the ground).
  const double load_n = body.mass_kg * kGravity / wheels.count;
  return load_n / (suspension.travel_m / 3.0);
}

double VehicleSpec::suspension_damping_n_s_m() const {
  // A fraction of critical damping, 2 * sqrt(k * m), for the wheel's share of the mass.
  const double mass_share_kg = total_mass_kg() / wheels.count;
  return suspension.damping_ratio * 2.0 * std::sqrt(suspension_stiffness_n_m() * mass_share_kg);
}

std::string_view to_string(DriveType drive) {
  switch (drive) {
    case DriveType::kSkidSteer:
      return "skid_steer";
    case DriveType::kTracked:
      return "tracked";
    case DriveType::kLegged:
      return "legged";
  }
  return "unknown";
}

VehicleSpec parse_vehicle_yaml(const std::string& text, const std::string& source) {
  const YAML::Node root = yaml::load_text(text, source);
  const Context ctx{source, ""};
  yaml::require_keys(
      root, ctx,
      {"name", "description", "drive", "body", "wheels", "suspension", "motors", "limits"});
  VehicleSpec v;
  v.source = source;
  v.name = yaml::get_string(root, ctx, "name");
  if (v.name.empty()) throw InputError(ctx.where("name") + " = '': must not be empty");
  v.description = yaml::get_string(root, ctx, "description", "");
  v.drive = parse_drive(yaml::get_string(root, ctx, "drive", "skid_steer"), ctx);

  if (const auto sec =
          section(root, ctx, "body",
                  {"length_m", "width_m", "height_m", "mass_kg", "ground_clearance_m"})) {
    const YAML::Node& n = *sec;
    const Context c = ctx.child("body");
    BodySpec& b = v.body;
    b.length_m = positive(n, c, "length_m", b.length_m, kMaxLengthM);
    b.width_m = positive(n, c, "width_m", b.width_m, kMaxLengthM);
    b.height_m = positive(n, c, "height_m", b.height_m, kMaxLengthM);
    b.mass_kg = positive(n, c, "mass_kg", b.mass_kg, kMaxBodyMassKg);
    // Zero is a real design (a sled, a belly-crawler); only negative is nonsense.
    b.ground_clearance_m =
        non_negative(n, c, "ground_clearance_m", b.ground_clearance_m, kMaxLengthM);
  }
  if (const auto sec =
          section(root, ctx, "wheels",
                  {"count", "radius_m", "width_m", "mass_kg", "friction", "rolling_friction",
                   "wheelbase_m", "track_m", "effective_track_m"})) {
    const YAML::Node& n = *sec;
    const Context c = ctx.child("wheels");
    WheelSpec& w = v.wheels;
    w.count = yaml::get_int(n, c, "count", w.count);
    if (w.count < 2 || w.count % 2 != 0 || w.count > kMaxWheels) {
      throw InputError(c.where("count") + " = " + std::to_string(w.count) +
                       ": must be even, from 2 to " + std::to_string(kMaxWheels) +
                       " (split left and right)");
    }
    w.radius_m = positive(n, c, "radius_m", w.radius_m, kMaxWheelRadiusM);
    w.width_m = positive(n, c, "width_m", w.width_m, kMaxWheelRadiusM);
    w.mass_kg = positive(n, c, "mass_kg", w.mass_kg, kMaxWheelMassKg);
    w.friction = positive(n, c, "friction", w.friction, kMaxFriction);
    // Zero rolling friction is a legal (ideal) wheel; negative would push it along.
    w.rolling_friction = non_negative(n, c, "rolling_friction", w.rolling_friction, 1.0);
    // Absent: 0, resolved by VehicleSpec::wheelbase_m() / track_m(). Given: a real length.
    w.wheelbase_m = optional_positive(n, c, "wheelbase_m", kMaxLengthM);
    w.track_m = optional_positive(n, c, "track_m", kMaxLengthM);
    w.effective_track_m = optional_positive(n, c, "effective_track_m", kMaxLengthM);
  }
  if (const auto sec =
          section(root, ctx, "suspension", {"stiffness_n_m", "damping_ratio", "travel_m"})) {
    const YAML::Node& n = *sec;
    const Context c = ctx.child("suspension");
    SuspensionSpec& s = v.suspension;
    s.stiffness_n_m =
        non_negative(n, c, "stiffness_n_m", s.stiffness_n_m, kMaxStiffnessNM);  // 0: derived
    s.damping_ratio = yaml::get_double(n, c, "damping_ratio", s.damping_ratio);
    if (!(s.damping_ratio > 0.0 && s.damping_ratio <= 10.0)) {
      fail(c, "damping_ratio", s.damping_ratio, "must be > 0 and <= 10 (1 = critical damping)");
    }
    s.travel_m = positive(n, c, "travel_m", s.travel_m, kMaxWheelRadiusM);
  }
  if (const auto sec = section(root, ctx, "motors", {"max_torque_nm", "max_speed_rad_s"})) {
    const YAML::Node& n = *sec;
    const Context c = ctx.child("motors");
    v.motors.max_torque_nm = positive(n, c, "max_torque_nm", v.motors.max_torque_nm, kMaxTorqueNm);
    v.motors.max_speed_rad_s =
        positive(n, c, "max_speed_rad_s", v.motors.max_speed_rad_s, kMaxWheelSpeedRadS);
  }

  // Cross-field checks of the running gear. They apply to wheeled and tracked drives only,
  // whether or not the file has a wheels section (absent, the default wheels are what the
  // simulator mounts). A legged vehicle has no wheels: its wheels/suspension values are
  // unused, and its body (e.g. paper-robot's 0.3 m clearance) need not fit the default wheels.
  if (v.drive != DriveType::kLegged) {
    const WheelSpec& w = v.wheels;
    // The chassis underside sits at ground_clearance_m and the wheel centres at radius_m, so
    // the wheel tops (2 * radius_m) must rise above the underside to be mounted on it.
    if (!(v.body.ground_clearance_m < 2.0 * w.radius_m)) {
      fail(ctx.child("body"), "ground_clearance_m", v.body.ground_clearance_m,
           "must be < 2 * wheels.radius_m = " + num(2.0 * w.radius_m) +
               " (the wheels must reach the ground below the chassis)" +
               default_note(root, "body", "ground_clearance_m"));
    }
    if (w.track_m > 0.0 && !(w.track_m > w.width_m)) {
      fail(ctx.child("wheels"), "track_m", w.track_m,
           "must be > wheels.width_m = " + num(w.width_m) + " (left and right wheels overlap)");
    }
    if (!(v.suspension.travel_m < w.radius_m)) {
      fail(ctx.child("suspension"), "travel_m", v.suspension.travel_m,
           "must be < wheels.radius_m = " + num(w.radius_m) +
               default_note(root, "suspension", "travel_m"));
    }
  }

  // Limits drive every plan, so they are never guessed: step, slope and clearance are
  // required (the footprint has a default derived from the vehicle's size).
  const YAML::Node n = yaml::require(root, ctx, "limits");
  const Context c = ctx.child("limits");
  yaml::require_keys(
      n, c, {"max_step_m", "max_slope_deg", "clearance_m", "footprint_radius_m", "body_margin_m"});
  PlannerLimits& l = v.limits;
  l.max_step_m = required_positive(n, c, "max_step_m", kMaxLengthM);
  l.max_slope_deg = yaml::get_double(n, c, "max_slope_deg");
  if (!(l.max_slope_deg > 0.0 && l.max_slope_deg < 90.0)) {
    std::ostringstream os;
    os << c.where("max_slope_deg") << " = " << l.max_slope_deg
       << ": must be between 0 and 90 (exclusive)";
    throw InputError(os.str());
  }
  l.clearance_m = required_positive(n, c, "clearance_m", kMaxLengthM);
  // Optional: 0 plans for a point (the paper's robot); absent, half the widest part of the
  // vehicle plus a margin, so paths keep its wheels and body off walls.
  l.footprint_radius_m =
      non_negative(n, c, "footprint_radius_m", v.default_footprint_radius_m(), kMaxLengthM);
  // The outline the heading-aware checks turn, and its margin (optional, default 5 cm: what
  // the controller's tracking error leaves of the disc's margin).
  l.body_length_m = v.outline_length_m();
  l.body_width_m = v.outline_width_m();
  l.body_margin_m = non_negative(n, c, "body_margin_m", l.body_margin_m, kMaxLengthM);
  return v;
}

VehicleSpec load_vehicle_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  return parse_vehicle_yaml(files::read_input_file(file, files::kMaxYamlFileBytes, name), name);
}

std::vector<std::string> builtin_vehicle_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : detail::builtin_vehicle_yaml()) names.emplace_back(name);
  return names;
}

VehicleSpec builtin_vehicle(std::string_view name) {
  for (const auto& [n, text] : detail::builtin_vehicle_yaml()) {
    if (n == name) return parse_vehicle_yaml(std::string(text), "builtin:" + std::string(n));
  }
  throw InputError("unknown vehicle '" + std::string(name) + "' (built-in: " + known_names() + ")");
}

VehicleSpec resolve_vehicle(const std::string& name_or_path) {
  for (const auto& [n, text] : detail::builtin_vehicle_yaml()) {
    if (n == name_or_path) return builtin_vehicle(n);
  }
  if (files::why_unreadable(name_or_path) != "no such file") {
    return load_vehicle_file(name_or_path);  // says what is wrong with what is there
  }
  throw InputError("unknown vehicle '" + files::echo(name_or_path) + "': not a built-in (" +
                   known_names() + ") and no such file");
}

}  // namespace groundstar::vehicles
