// `groundstar sim`: plan (or read a plan), drive it with the physics vehicle, report.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/sim/simulation.hpp"
#include "mission.hpp"

namespace groundstar::cli {
namespace {

struct SimArgs {
  MissionArgs mission;
  std::string plan, json, telemetry, replay;
  std::optional<double> speed, timeout;
  bool mesh_collision = false;
};

void print_report(const sim::MissionReport& r) {
  std::printf("sim      %s after %.1f s simulated (%.2f s wall, %.0fx real time): %s\n",
              std::string(sim::to_string(r.outcome)).c_str(), r.sim_time_s, r.wall_time_s,
              r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0, r.reason.c_str());
  std::printf(
      "track    %.2f of %.2f m, odometry %.2f m; cross-track rms %.3f m, max %.3f m; "
      "steering track %.3f m\n",
      r.progress_m, r.path_length_m, r.distance_m, r.cross_track_rms_m, r.cross_track_max_m,
      r.effective_track_m);
  std::printf(
      "attitude max roll %.1f deg, max pitch %.1f deg; %.1f s at the torque cap; "
      "%d chassis strike(s)\n",
      r.max_roll_deg, r.max_pitch_deg, r.time_at_torque_cap_s, r.chassis_strikes);
  for (const auto& c : r.climbs) {
    std::printf(
        "climb    at %.1f m, %.3f m planned: %s (rose %.3f m in %.1f s, peak torque "
        "%.1f N m, slip %.2f)\n",
        c.at_m, c.planned_height_m, std::string(sim::to_string(c.outcome)).c_str(),
        c.achieved_height_m, c.time_s, c.peak_torque_nm, c.max_slip);
  }
  for (const auto& d : r.drops) {
    std::printf(
        "drop     at %.1f m, %.3f m planned: %s (went down %.3f m in %.1f s, tilt up to %.1f "
        "deg, falling at up to %.2f m/s)\n",
        d.at_m, d.planned_height_m, std::string(sim::to_string(d.outcome)).c_str(), d.achieved_m,
        d.time_s, d.max_tilt_deg, d.peak_fall_speed_m_s);
  }
}

}  // namespace

Runner add_sim_command(CLI::App& app) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim", "Plan a mission (or read a plan) and drive it with a physics vehicle, headless");
  add_mission_options(*cmd, args->mission);
  cmd->add_option("--plan", args->plan, "Drive this plan (from groundstar plan --json)");
  cmd->add_option("--json", args->json, "Write the mission report as JSON to FILE");
  cmd->add_option("--telemetry", args->telemetry, "Write telemetry CSV (one row per tick)");
  cmd->add_option("--replay", args->replay, "Write a replay log (groundstar.replay v1)");
  cmd->add_option("--speed", args->speed, "Cruise speed in m/s (default 1, capped at 80% of top)");
  cmd->add_option("--timeout", args->timeout, "Simulated-time limit in s (default from length)");
  cmd->add_flag("--mesh-collision", args->mesh_collision,
                "Collide with the voxelised triangles even where exact boxes exist");
  return [args]() {
    OutputPlan files = mission_outputs(args->mission);
    if (!args->plan.empty()) files.add_input(args->plan);
    if (!args->json.empty()) files.add_output(args->json, "--json");
    if (!args->telemetry.empty()) files.add_output(args->telemetry, "--telemetry");
    if (!args->replay.empty()) files.add_output(args->replay, "--replay");
    const Mission mission = load_mission(args->mission);
    add_world_inputs(files, *mission.world);
    sim::require_simulable(mission.vehicle);
    sim::SimParams params = experiment::sim_params(mission);
    if (args->speed) {
      if (!(*args->speed > 0.0 && *args->speed <= 100.0)) {
        throw InputError("--speed = " + std::to_string(*args->speed) + ": must be in (0, 100] m/s");
      }
      params.controller.cruise_speed_m_s = *args->speed;
    }
    if (args->timeout) {
      if (!(*args->timeout > 0.0 && *args->timeout <= sim::kMaxSimTimeS)) {
        std::ostringstream os;
        os << "--timeout = " << *args->timeout << ": must be in (0, " << sim::kMaxSimTimeS << "] s";
        throw InputError(os.str());
      }
      params.timeout_s = *args->timeout;
    }
    if (args->mesh_collision) params.box_primitives = false;
    nlohmann::json plan_info;
    sim::MissionPath path;
    if (!args->plan.empty()) {
      const experiment::PlanFile plan = experiment::read_plan_json(args->plan);
      if (plan.status != "ok") {
        throw InputError(args->plan + ": field 'status' = \"" + plan.status +
                         "\": the plan has no path to drive");
      }
      if (!plan.vehicle.empty() && plan.vehicle != mission.vehicle.name) {
        spdlog::warn("{} was planned for vehicle '{}'; driving it with '{}'", args->plan,
                     plan.vehicle, mission.vehicle.name);
      }
      if (!plan.scene.empty() && plan.scene != mission.world->source) {
        spdlog::warn("{} was planned on '{}'; simulating it on '{}'", args->plan, plan.scene,
                     mission.world->source);
      }
      // A point outside this world's map cannot be driven here (a plan of another scene, or a
      // hand-edited 1e300): refuse it as bad input, rather than simulating until the vehicle
      // "falls" off the map or the physics goes non-finite on an infinite path length.
      const Aabb bounds = mission.world->grid.bounds();
      const Vec3 slack = Vec3::Constant(mission.world->grid.resolution_m);
      for (std::size_t i = 0; i < plan.path.points.size(); ++i) {
        const Vec3& p = plan.path.points[i];
        if (((p - bounds.min).array() < -slack.array()).any() ||
            ((p - bounds.max).array() > slack.array()).any()) {
          std::ostringstream os;
          const auto point = [&os](const Vec3& v) {
            os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
          };
          os << args->plan << ": path[" << i << "] = ";
          point(p);
          os << ": outside the map of " << mission.world->source << ", ";
          point(bounds.min);
          os << " .. ";
          point(bounds.max);
          os << " m; was it planned on another scene?";
          throw InputError(os.str());
        }
      }
      path = plan.path;
      plan_info = {
          {"source", args->plan}, {"planner", plan.planner}, {"path_length_m", plan.path_length_m}};
      std::printf("plan     %s: %s, %.2f m, %zu climbs, %zu drops\n", args->plan.c_str(),
                  plan.planner.c_str(), plan.path_length_m, path.climbs.size(), path.drops.size());
    } else {
      Progress progress = make_progress(args->mission);
      if (!mission.planner_note.empty()) std::printf("note     %s\n", mission.planner_note.c_str());
      const auto result = plan_mission(mission, {.progress = &progress});
      progress.end();
      const std::string planner_name(planner::to_string(result.planner));
      if (result.status != planner::PlanStatus::kOk) {
        std::printf("plan     %s: %s; nothing to drive\n", planner_name.c_str(),
                    std::string(planner::to_string(result.status)).c_str());
        if (!result.reason.empty()) std::printf("note     %s\n", result.reason.c_str());
        return kExitNoPath;
      }
      path = sim::MissionPath::from_draped(result.path);
      plan_info = {{"source", "planned"},
                   {"planner", planner_name},
                   {"path_length_m", result.path.length_m},
                   {"search_ms", result.stats.search_ms}};
      std::printf(
          "plan     %s (%s constraints) on %s for %s: %.2f m, %zu climbs, %zu drops (%.0f ms)\n",
          planner_name.c_str(), std::string(planner::to_string(result.constraints)).c_str(),
          mission.world->source.c_str(), mission.vehicle.name.c_str(), result.path.length_m,
          path.climbs.size(), path.drops.size(), result.stats.voxelize_ms + result.stats.total_ms);
    }

    std::unique_ptr<AtomicOutputFile> telemetry, replay;
    experiment::DriveOptions drive;
    drive.params = params;
    if (!args->telemetry.empty()) {
      telemetry = std::make_unique<AtomicOutputFile>(args->telemetry);
      drive.outputs.telemetry_csv = &telemetry->stream();
    }
    if (!args->replay.empty()) {
      replay = std::make_unique<AtomicOutputFile>(args->replay);
      drive.outputs.replay = &replay->stream();
    }
    const sim::MissionReport report = experiment::drive(mission, path, drive);
    print_report(report);
    if (telemetry) telemetry->commit();
    if (replay) replay->commit();
    if (!args->json.empty()) {
      nlohmann::json j;
      j["format"] = "groundstar.report";
      j["version"] = 1;
      j["scene"] = mission.world->source;
      j["seed"] = mission.seed;
      j["vehicle"] = mission.vehicle.name;
      j["plan"] = plan_info;
      j["params"] = {{"time_step_s", params.time_step_s},
                     {"cruise_speed_m_s", params.controller.cruise_speed_m_s},
                     {"box_primitives", params.box_primitives}};
      j.update(experiment::report_to_json(report));
      write_file_atomic(args->json, j.dump(1) + "\n");
    }
    return report.outcome == sim::MissionOutcome::kReached ? kExitOk : kExitMissionFailed;
  };
}

}  // namespace groundstar::cli
