#include <yaml-cpp/yaml.h>

#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/yaml_fields.hpp"
#include "groundstar/sim/mission.hpp"

namespace groundstar::sim {
namespace {

void require_range(double v, double lo, double hi, const yaml::Context& ctx, const char* key) {
  if (!(v > lo && v <= hi)) {
    std::ostringstream os;
    os << ctx.where(key) << " = " << v << ": must be in (" << lo << ", " << hi << "]";
    throw InputError(os.str());
  }
}

}  // namespace

SimParams parse_sim_params(const std::string& yaml_text, const std::string& source, SimParams p) {
  const YAML::Node node = yaml::load_section(yaml_text, source, "sim");
  if (node.IsNull()) return p;
  const yaml::Context ctx{source, "sim"};
  yaml::require_keys(
      node, ctx,
      {"cruise_speed_m_s", "climb_speed_m_s", "solver_iterations", "box_primitives",
       "world_friction", "timeout_s", "goal_tolerance_m", "stuck_time_s", "tip_angle_deg",
       "off_path_m", "tilt_guard_deg", "replay_rate_hz", "lookahead_time_s", "lookahead_min_m"});
  const auto number = [&](const char* key, double& field, double lo, double hi) {
    field = yaml::get_double(node, ctx, key, field);
    require_range(field, lo, hi, ctx, key);
  };
  number("cruise_speed_m_s", p.controller.cruise_speed_m_s, 0.0, 100.0);
  number("climb_speed_m_s", p.controller.climb_speed_m_s, 0.0, 100.0);
  number("world_friction", p.world_friction, 0.0, 10.0);
  number("goal_tolerance_m", p.goal_tolerance_m, 0.0, 1e3);
  number("stuck_time_s", p.stuck_time_s, 0.0, 1e4);
  number("tip_angle_deg", p.tip_angle_deg, 0.0, 180.0);
  number("off_path_m", p.off_path_m, 0.0, 1e4);
  number("tilt_guard_deg", p.tilt_guard_deg, 0.0, 180.0);
  number("replay_rate_hz", p.replay_rate_hz, 0.0, 240.0);
  number("lookahead_time_s", p.controller.lookahead_time_s, 0.0, 10.0);
  number("lookahead_min_m", p.controller.lookahead_min_m, 0.0, 100.0);
  if (node["timeout_s"]) number("timeout_s", p.timeout_s, 0.0, kMaxSimTimeS);
  const int iterations = yaml::get_int(node, ctx, "solver_iterations", p.solver_iterations);
  if (iterations < 1 || iterations > 1000) {
    throw InputError(ctx.where("solver_iterations") + " = " + std::to_string(iterations) +
                     ": must be in [1, 1000]");
  }
  p.solver_iterations = iterations;
  p.box_primitives = yaml::get_bool(node, ctx, "box_primitives", p.box_primitives);
  return p;
}

}  // namespace groundstar::sim
