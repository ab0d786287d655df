#pragma once
// The plan JSON written by `groundstar plan --json` (format in docs/formats.md, "Outputs").

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "groundstar/sim/mission.hpp"
#include "mission.hpp"

namespace groundstar::cli {

nlohmann::json stats_to_json(const planner::PlanStats& s);
nlohmann::json plan_to_json(const Mission& mission, const planner::PlanResult& result);
/// The outline check of a plan (`body` in the plan JSON and the sweep record).
nlohmann::json body_to_json(const planner::BodyReport& body, const planner::BodyShape& shape);
nlohmann::json heading_to_json(const planner::HeadingReport& heading);

/// What a simulation needs from a plan file written by plan_to_json.
struct PlanFile {
  std::string status;  // "ok", "no_path", ...
  std::string planner, scene, vehicle;
  double path_length_m = 0.0;
  std::optional<double> max_step_m;  // limits.max_step_m: the step limit it was planned with
  sim::MissionPath path;
};

/// Reads and checks a plan file. Throws InputError naming the file, the field and the value
/// for anything malformed (not JSON, wrong format or version, a path point that is not three
/// finite numbers, a climb outside the path).
PlanFile read_plan_json(const std::string& file);

}  // namespace groundstar::cli
