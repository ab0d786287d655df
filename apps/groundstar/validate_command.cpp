// `groundstar validate`: the planner's step decisions against physics, over a sweep of step
// heights around the vehicle's limit.

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/sim/calibration.hpp"
#include "mission.hpp"

namespace groundstar::cli {
namespace {

// Agreement below this, or any unsafe case, fails the validation.

struct ValidateArgs {
  std::string vehicle, json;
  bool mkdir = false;
  std::optional<double> max_step, resolution, speed;
  int cases = 36;
};

const char* planner_word(const sim::ValidationCase& c) {
  return c.planner_climbs ? "climb" : "no_path";
}
const char* physics_word(const sim::ValidationCase& c) {
  return c.physics_climbed ? "climbed" : "failed";
}
const char* verdict_word(const sim::ValidationCase& c) {
  return c.unsafe() ? "UNSAFE" : (c.conservative() ? "conservative" : "");
}

void print_result(const sim::ValidationResult& r, const vehicles::VehicleSpec& v) {
  const auto& c0 = r.cases.front();
  const auto& c1 = r.cases.back();
  std::printf(
      "validate %s (%s): max_step_m %g at %g m cells (%d cells), %zu steps "
      "%.4f..%.4f m at %.2f m/s\n\n",
      v.name.c_str(), v.source.c_str(), r.limits.max_step_m, r.resolution_m,
      int(r.limits.max_step_m / r.resolution_m + 1e-9), r.cases.size(), c0.height_m, c1.height_m,
      r.speed_m_s);
  std::printf("  height m | planner | physics | disagreement\n");
  for (const sim::ValidationCase& c : r.cases) {
    std::printf("  %8.4f | %-7s | %-7s | %s\n", c.height_m, planner_word(c), physics_word(c),
                verdict_word(c));
  }
  const int agree = int(r.cases.size()) - r.unsafe - r.conservative;
  std::printf(
      "\nagreement %.1f %% (%d of %zu); unsafe %d (planner climbs, physics fails), "
      "conservative %d (planner refuses, physics climbs)\n",
      100.0 * r.agreement, agree, r.cases.size(), r.unsafe, r.conservative);
  for (const sim::ValidationCase& c : r.cases) {
    if (c.agrees()) continue;
    std::printf("disagree  %.4f m: planner %s, physics %s (%s: %s)\n", c.height_m, planner_word(c),
                physics_word(c), std::string(sim::to_string(c.outcome)).c_str(), c.reason.c_str());
  }
  std::printf("runs      %zu simulations, %.0f s simulated in %.1f s wall\n", r.cases.size(),
              r.sim_time_s, r.wall_time_s);
  const bool ok = r.passes();
  std::printf("result    %s (needs agreement >= %.0f %% and no unsafe case)\n",
              ok ? "pass" : "FAIL", 100.0 * sim::kMinAgreement);
}

nlohmann::json result_json(const sim::ValidationResult& r) {
  nlohmann::json j;
  j["format"] = "groundstar.validation";
  j["version"] = 1;
  j["vehicle"] = r.vehicle;
  j["limits"] = {{"max_step_m", r.limits.max_step_m},
                 {"max_slope_deg", r.limits.max_slope_deg},
                 {"clearance_m", r.limits.clearance_m},
                 {"footprint_radius_m", r.limits.footprint_radius_m}};
  j["resolution_m"] = r.resolution_m;
  j["speed_m_s"] = r.speed_m_s;
  j["agreement"] = r.agreement;
  j["unsafe"] = r.unsafe;
  j["conservative"] = r.conservative;
  j["pass"] = r.passes();
  nlohmann::json cases = nlohmann::json::array();
  for (const sim::ValidationCase& c : r.cases) {
    cases.push_back({{"height_m", c.height_m},
                     {"planner", planner_word(c)},
                     {"physics", physics_word(c)},
                     {"outcome", std::string(sim::to_string(c.outcome))},
                     {"reason", c.reason}});
  }
  j["cases"] = cases;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

}  // namespace

Runner add_validate_command(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check the planner's step decisions against physics over a sweep of step heights");
  cmd->add_option("--vehicle", args->vehicle, "Built-in vehicle name or vehicle file")->required();
  add_mkdir_flag(*cmd, args->mkdir);
  cmd->add_option("--json", args->json, "Write the validation as JSON to FILE");
  cmd->add_option("--max-step", args->max_step,
                  "Validate a candidate limit (m) instead of the vehicle's max_step_m");
  cmd->add_option("--cases", args->cases, "Step heights swept, 0.25x to 2x the limit (default 36)");
  cmd->add_option(
      "--resolution", args->resolution,
      "Planning grid resolution in m (default: at most min(0.01, limit / 10), dividing the "
      "limit into whole cells)");
  cmd->add_option("--speed", args->speed,
                  "Approach speed in m/s (default 10 % of the top speed, calibrate's slowest)");
  return [args]() {
    OutputPlan outputs(args->mkdir);
    outputs.add_input(args->vehicle);
    if (!args->json.empty()) outputs.add_output(args->json, "--json");
    const vehicles::VehicleSpec vehicle = vehicles::resolve_vehicle(args->vehicle);
    sim::ValidationOptions options;
    if (args->max_step) {
      if (!(*args->max_step > 0.0 && *args->max_step <= 1.0)) {
        throw InputError("--max-step = " + std::to_string(*args->max_step) +
                         ": must be in (0, 1] m");
      }
      vehicles::PlannerLimits limits = vehicle.limits;
      limits.max_step_m = *args->max_step;
      options.limits = limits;
    }
    if (args->cases < 2 || args->cases > 1000) {
      throw InputError("--cases = " + std::to_string(args->cases) + ": must be in [2, 1000]");
    }
    options.cases = args->cases;
    if (args->resolution) {
      const double limit = options.limits.value_or(vehicle.limits).max_step_m;
      if (!(*args->resolution > 0.0 && *args->resolution <= limit)) {
        throw InputError("--resolution = " + std::to_string(*args->resolution) +
                         ": must be in (0, max_step_m] m");
      }
      options.resolution_m = *args->resolution;
    }
    if (args->speed) {
      if (!(*args->speed > 0.0 && *args->speed <= 100.0)) {
        throw InputError("--speed = " + std::to_string(*args->speed) + ": must be in (0, 100] m/s");
      }
      options.speed_m_s = *args->speed;
    }
    const sim::ValidationResult result = sim::validate(vehicle, options);
    print_result(result, vehicle);
    if (!args->json.empty()) write_file_atomic(args->json, result_json(result).dump(1) + "\n");
    const bool ok = result.passes();
    return ok ? kExitOk : kExitMissionFailed;
  };
}

}  // namespace groundstar::cli
