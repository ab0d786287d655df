// `groundstar calibrate`: the tallest step and steepest ramp the simulated vehicle drives
// over, at a few approach speeds, and the planner limits that suggests.

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/sim/calibration.hpp"
#include "mission.hpp"

namespace groundstar::cli {
namespace {

struct CalibrateArgs {
  std::string vehicle, json;
  bool mkdir = false;
  std::vector<double> speeds;
  std::optional<double> margin, step_tolerance, slope_tolerance;
  bool no_ramps = false;
};

void print_result(const sim::CalibrationResult& r, const vehicles::VehicleSpec& v,
                  const sim::CalibrationOptions& o) {
  std::printf("calibrate %s (%s): wheel radius %.3f m, top speed %.2f m/s; steps %.3f..%.3f m",
              v.name.c_str(), v.source.c_str(), v.wheels.radius_m, v.max_speed_m_s(),
              0.1 * v.wheels.radius_m, o.step_bracket_radii * v.wheels.radius_m);
  if (o.ramps) std::printf(", ramps %g..%g deg", o.min_slope_deg, o.max_slope_deg);
  std::printf("\n");
  std::printf(
      "\n  speed m/s | climbs step m | fails at m | drives ramp deg | fails at deg | "
      "runs | wall s\n");
  for (const sim::SpeedCalibration& s : r.speeds) {
    const auto mark = [](const sim::BisectionResult& b) {
      return b.capped ? "+" : (b.floor_failed ? "!" : " ");
    };
    std::printf("  %9.3f | %12.3f%s | %10.3f |", s.speed_m_s, s.step.passed, mark(s.step),
                s.step.failed);
    if (o.ramps) {
      std::printf(" %14.1f%s | %12.1f |", s.slope.passed, mark(s.slope), s.slope.failed);
    } else {
      std::printf(" %15s | %12s |", "-", "-");
    }
    std::printf(" %4d | %6.2f\n", s.step.runs + s.slope.runs, s.wall_time_s);
  }
  std::printf(
      "  (+: the search's upper end passed, a lower bound; !: even the lower end "
      "failed)\n\n");
  std::printf("physical  max step %.3f m", r.max_step_m);
  if (o.ramps) std::printf(", max slope %.1f deg", r.max_slope_deg);
  std::printf(" (the smallest over the speeds)\n");
  std::printf("steering  effective track %.3f m (%s; geometric track %.3f m)\n",
              r.effective_track_m,
              r.effective_track_measured ? "measured on a 1.5 m circle" : "from the vehicle file",
              v.track_m());
  std::printf(
      "tracking  the outline within %.3f m of the plan's poses (rms %.3f, p95 %.3f m) on a %.0f m "
      "course of turns in place and bends (%s)\n",
      r.tracking.max_m, r.tracking.rms_m, r.tracking.p95_m, r.tracking.course_m,
      std::string(sim::to_string(r.tracking.outcome)).c_str());
  std::printf("runs      %d simulations, %.0f s simulated in %.1f s wall\n\n", r.runs, r.sim_time_s,
              r.wall_time_s);
  std::printf("suggested limits (safety margin %.2f), for the vehicle file's `limits:`\n",
              r.safety_margin);
  std::printf("limits:\n  max_step_m: %g\n", r.suggested.max_step_m);
  if (o.ramps) std::printf("  max_slope_deg: %g\n", r.suggested.max_slope_deg);
  std::printf(
      "  body_margin_m: %g   # the outline's margin: 95 %% of the tracking trial's strays\n",
      r.suggested.body_margin_m);
  if (r.effective_track_measured) {
    std::printf("and for `wheels:` (optional: the simulator measures it when absent)\n");
    std::printf("  effective_track_m: %.3f\n", r.effective_track_m);
  }
}

nlohmann::json bisection_json(const sim::BisectionResult& b, const char* passed,
                              const char* failed) {
  return {{passed, b.passed},
          {failed, b.failed},
          {"capped", b.capped},
          {"floor_failed", b.floor_failed},
          {"runs", b.runs}};
}

nlohmann::json result_json(const sim::CalibrationResult& r, const sim::CalibrationOptions& o) {
  nlohmann::json j;
  j["format"] = "groundstar.calibration";
  j["version"] = 1;
  j["vehicle"] = r.vehicle;
  j["max_step_m"] = r.max_step_m;
  j["max_slope_deg"] = o.ramps ? nlohmann::json(r.max_slope_deg) : nlohmann::json(nullptr);
  j["suggested"] = {{"max_step_m", r.suggested.max_step_m},
                    {"max_slope_deg", r.suggested.max_slope_deg},
                    {"body_margin_m", r.suggested.body_margin_m}};
  j["tracking"] = {
      {"max_m", r.tracking.max_m},       {"p95_m", r.tracking.p95_m},
      {"rms_m", r.tracking.rms_m},       {"samples", r.tracking.samples},
      {"course_m", r.tracking.course_m}, {"outcome", sim::to_string(r.tracking.outcome)}};
  j["safety_margin"] = r.safety_margin;
  j["effective_track_m"] = r.effective_track_m;
  j["effective_track_measured"] = r.effective_track_measured;
  j["options"] = {
      {"step_tolerance_m", o.step_tolerance_m},     {"slope_tolerance_deg", o.slope_tolerance_deg},
      {"step_bracket_radii", o.step_bracket_radii}, {"min_slope_deg", o.min_slope_deg},
      {"max_slope_deg", o.max_slope_deg},           {"ramps", o.ramps},
      {"box_primitives", o.sim.box_primitives}};
  nlohmann::json speeds = nlohmann::json::array();
  for (const sim::SpeedCalibration& s : r.speeds) {
    nlohmann::json e;
    e["speed_m_s"] = s.speed_m_s;
    e["max_step_m"] = s.step.passed;
    e["step"] = bisection_json(s.step, "climbed_m", "failed_m");
    if (o.ramps) {
      e["max_slope_deg"] = s.slope.passed;
      e["slope"] = bisection_json(s.slope, "driven_deg", "failed_deg");
    }
    e["runs"] = s.step.runs + s.slope.runs;
    e["wall_time_s"] = s.wall_time_s;
    speeds.push_back(e);
  }
  j["speeds"] = speeds;
  j["runs"] = r.runs;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  return j;
}

}  // namespace

Runner add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Find the tallest step and steepest ramp the simulated vehicle drives over, and suggest "
      "planner limits");
  cmd->add_option("--vehicle", args->vehicle, "Built-in vehicle name or vehicle file")->required();
  add_mkdir_flag(*cmd, args->mkdir);
  cmd->add_option("--json", args->json, "Write the calibration as JSON to FILE");
  cmd->add_option("--speeds", args->speeds,
                  "Approach speeds in m/s (default 10, 20 and 40 % of the top speed)")
      ->delimiter(',');
  cmd->add_option("--margin", args->margin,
                  "Safety margin: suggested = margin x the physical maximum (default 0.95)");
  cmd->add_option("--step-tolerance", args->step_tolerance,
                  "Stop bisecting steps at this bracket width in m (default 0.002)");
  cmd->add_option("--slope-tolerance", args->slope_tolerance,
                  "Stop bisecting ramps at this bracket width in degrees (default 0.5)");
  cmd->add_flag("--no-ramps", args->no_ramps, "Calibrate steps only");
  return [args]() {
    OutputPlan outputs(args->mkdir);
    outputs.add_input(args->vehicle);
    if (!args->json.empty()) outputs.add_output(args->json, "--json");
    const vehicles::VehicleSpec vehicle = vehicles::resolve_vehicle(args->vehicle);
    sim::CalibrationOptions options;
    for (double s : args->speeds) {
      if (!(s > 0.0 && s <= 100.0)) {
        throw InputError("--speeds: " + std::to_string(s) + " must be in (0, 100] m/s");
      }
    }
    options.speeds_m_s = args->speeds;
    if (args->margin) {
      if (!(*args->margin > 0.0 && *args->margin <= 1.0)) {
        throw InputError("--margin = " + std::to_string(*args->margin) + ": must be in (0, 1]");
      }
      options.safety_margin = *args->margin;
    }
    if (args->step_tolerance) {
      if (!(*args->step_tolerance >= 1e-4 && *args->step_tolerance <= 0.5)) {
        throw InputError("--step-tolerance = " + std::to_string(*args->step_tolerance) +
                         ": must be in [0.0001, 0.5] m");
      }
      options.step_tolerance_m = *args->step_tolerance;
    }
    if (args->slope_tolerance) {
      if (!(*args->slope_tolerance >= 0.01 && *args->slope_tolerance <= 30.0)) {
        throw InputError("--slope-tolerance = " + std::to_string(*args->slope_tolerance) +
                         ": must be in [0.01, 30] degrees");
      }
      options.slope_tolerance_deg = *args->slope_tolerance;
    }
    options.ramps = !args->no_ramps;
    const sim::CalibrationResult result = sim::calibrate(vehicle, options);
    print_result(result, vehicle, options);
    if (!args->json.empty())
      write_file_atomic(args->json, result_json(result, options).dump(1) + "\n");
    return kExitOk;
  };
}

}  // namespace groundstar::cli
