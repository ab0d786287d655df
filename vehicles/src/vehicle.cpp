#include "groundstar/vehicles/vehicle.hpp"

#include <fstream>
#include <optional>
#include <sstream>

#include "builtin_vehicles.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/yaml_fields.hpp"

namespace groundstar::vehicles {
namespace {

using yaml::Context;

std::string known_names() {
  std::string out;
  for (const auto& n : builtin_vehicle_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Reads an optional number that must be > 0, keeping `fallback` when absent.
double positive(const YAML::Node& node, const Context& ctx, const char* key, double fallback) {
  const double v = yaml::get_double(node, ctx, key, fallback);
  yaml::require_positive(v, ctx, key);
  return v;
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
  const YAML::Node root = [&] {
    try {
      return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw InputError(source + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                       ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
  }();
  const Context ctx{source, ""};
  // A `dynamics:` section (physics: inertia, motor curves, ...) will be added to this list
  // and parsed into its own spec after `limits` below.
  yaml::require_keys(root, ctx,
                     {"name", "description", "drive", "body", "wheels", "motors", "limits"});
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
    b.length_m = positive(n, c, "length_m", b.length_m);
    b.width_m = positive(n, c, "width_m", b.width_m);
    b.height_m = positive(n, c, "height_m", b.height_m);
    b.mass_kg = positive(n, c, "mass_kg", b.mass_kg);
    // Zero is a real design (a sled, a belly-crawler); only negative is nonsense.
    b.ground_clearance_m = yaml::get_double(n, c, "ground_clearance_m", b.ground_clearance_m);
    yaml::require_non_negative(b.ground_clearance_m, c, "ground_clearance_m");
  }
  if (const auto sec =
          section(root, ctx, "wheels", {"count", "radius_m", "width_m", "mass_kg", "friction"})) {
    const YAML::Node& n = *sec;
    const Context c = ctx.child("wheels");
    WheelSpec& w = v.wheels;
    w.count = yaml::get_int(n, c, "count", w.count);
    if (w.count < 2 || w.count % 2 != 0) {
      throw InputError(c.where("count") + " = " + std::to_string(w.count) +
                       ": must be even and >= 2 (split left and right)");
    }
    w.radius_m = positive(n, c, "radius_m", w.radius_m);
    w.width_m = positive(n, c, "width_m", w.width_m);
    w.mass_kg = positive(n, c, "mass_kg", w.mass_kg);
    w.friction = positive(n, c, "friction", w.friction);
  }
  if (const auto sec = section(root, ctx, "motors", {"max_torque_nm", "max_speed_rad_s"})) {
    const YAML::Node& n = *sec;
    const Context c = ctx.child("motors");
    v.motors.max_torque_nm = positive(n, c, "max_torque_nm", v.motors.max_torque_nm);
    v.motors.max_speed_rad_s = positive(n, c, "max_speed_rad_s", v.motors.max_speed_rad_s);
  }

  // Limits drive every plan, so they are never guessed: all three are required.
  const YAML::Node n = yaml::require(root, ctx, "limits");
  const Context c = ctx.child("limits");
  yaml::require_keys(n, c, {"max_step_m", "max_slope_deg", "clearance_m"});
  PlannerLimits& l = v.limits;
  l.max_step_m = yaml::get_double(n, c, "max_step_m");
  yaml::require_positive(l.max_step_m, c, "max_step_m");
  l.max_slope_deg = yaml::get_double(n, c, "max_slope_deg");
  if (!(l.max_slope_deg > 0.0 && l.max_slope_deg < 90.0)) {
    std::ostringstream os;
    os << c.where("max_slope_deg") << " = " << l.max_slope_deg
       << ": must be between 0 and 90 (exclusive)";
    throw InputError(os.str());
  }
  l.clearance_m = yaml::get_double(n, c, "clearance_m");
  yaml::require_positive(l.clearance_m, c, "clearance_m");
  return v;
}

VehicleSpec load_vehicle_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(name + ": cannot open file (no such file)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open file (permission denied or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_vehicle_yaml(text.str(), name);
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
  std::error_code ec;
  if (std::filesystem::exists(name_or_path, ec)) return load_vehicle_file(name_or_path);
  throw InputError("unknown vehicle '" + name_or_path + "': not a built-in (" + known_names() +
                   ") and no such file");
}

}  // namespace groundstar::vehicles
