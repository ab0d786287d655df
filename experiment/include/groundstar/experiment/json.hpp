#pragma once
// One JSON serializer per result type (formats in docs/formats.md, "Outputs"): the plan
// (`groundstar plan --json`, and each sweep case's `plan`), the mission report (`groundstar
// sim --json`, and each sweep case's `mission`), and the reader of plan files.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "groundstar/experiment/mission.hpp"
#include "groundstar/planner/body.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/sim/mission.hpp"
#include "groundstar/sim/simulation.hpp"

namespace groundstar::experiment {

/// What a serializer writes besides the result itself.
struct JsonOptions {
  /// Wall times, peak memory and real-time factors: the only fields that differ between two
  /// runs of the same inputs. False: left out (a sweep record keeps them in its `timing`).
  bool timing = true;
};

/// The plan JSON (format "groundstar.plan", version 1) of `result`, planned for `mission`.
[[nodiscard]] nlohmann::json plan_to_json(const Mission& mission, const planner::PlanResult& result,
                                          const JsonOptions& options = {});
[[nodiscard]] nlohmann::json stats_to_json(const planner::PlanStats& stats,
                                           const JsonOptions& options = {});
/// The outline check of a plan (`body` in the plan JSON).
[[nodiscard]] nlohmann::json body_to_json(const planner::BodyReport& body,
                                          const planner::BodyShape& shape);
[[nodiscard]] nlohmann::json heading_to_json(const planner::HeadingReport& heading,
                                             const JsonOptions& options = {});

[[nodiscard]] nlohmann::json climb_to_json(const sim::ClimbVerdict& climb);
[[nodiscard]] nlohmann::json drop_to_json(const sim::DropVerdict& drop);
/// Every MissionReport field; with options.timing false, without `wall_time_s` and
/// `real_time_factor`.
[[nodiscard]] nlohmann::json report_to_json(const sim::MissionReport& report,
                                            const JsonOptions& options = {});

/// What a simulation needs from a plan file written by plan_to_json.
struct PlanFile {
  std::string status;  ///< "ok", "no_path", ...
  std::string planner, scene, vehicle;
  double path_length_m = 0.0;
  std::optional<double> max_step_m;  ///< limits.max_step_m: the step limit it was planned with
  sim::MissionPath path;
};

/// Reads and checks a plan file. Throws InputError naming the file, the field and the value
/// for anything malformed (not JSON, wrong format or version, a path point that is not three
/// finite numbers, a climb outside the path).
[[nodiscard]] PlanFile read_plan_json(const std::string& file);

}  // namespace groundstar::experiment
