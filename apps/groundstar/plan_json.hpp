#pragma once
// The plan JSON written by `groundstar plan --json` (format in README, "Outputs").

#include <nlohmann/json.hpp>

#include "mission.hpp"

namespace groundstar::cli {

nlohmann::json stats_to_json(const planner::PlanStats& s);
nlohmann::json plan_to_json(const Mission& mission, const planner::PlanResult& result);

}  // namespace groundstar::cli
