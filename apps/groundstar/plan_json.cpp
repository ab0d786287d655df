#include "plan_json.hpp"

namespace groundstar::cli {
namespace {

nlohmann::json point(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

nlohmann::json points(const std::vector<Vec3>& ps) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec3& p : ps) a.push_back(point(p));
  return a;
}

nlohmann::json endpoint(const planner::Endpoint& e) {
  nlohmann::json j{{"requested_m", point(e.requested_m)},
                   {"used_m", point(e.used_m)},
                   {"snapped_m", e.snapped_m}};
  if (!e.note.empty()) j["note"] = e.note;
  return j;
}

}  // namespace

nlohmann::json stats_to_json(const planner::PlanStats& s) {
  return {{"voxelize_ms", s.voxelize_ms},
          {"build_ms", s.build_ms},
          {"search_ms", s.search_ms},
          {"total_ms", s.total_ms},
          {"drape_ms", s.drape_ms},
          {"expanded", s.expanded},
          {"generated", s.generated},
          {"leaves", s.leaves},
          {"structure_bytes", s.structure_bytes},
          {"search_bytes", s.search_bytes},
          {"repaired_edges", s.repaired_edges}};
}

nlohmann::json plan_to_json(const Mission& m, const planner::PlanResult& r) {
  const double res = m.world.grid.resolution_m;
  nlohmann::json j;
  j["format"] = "groundstar.plan";
  j["version"] = 1;
  j["status"] = std::string(planner::to_string(r.status));
  j["planner"] = std::string(planner::to_string(r.planner));
  j["scene"] = m.world.source;
  j["seed"] = m.seed;
  j["vehicle"] = m.vehicle.name;
  j["params"] = {{"alpha", m.params.alpha},
                 {"heuristic", std::string(planner::to_string(m.params.heuristic))},
                 {"penalty", std::string(planner::to_string(m.params.penalty))},
                 {"neighbors", std::string(planner::to_string(m.params.neighbors))}};
  j["limits"] = {{"max_step_m", m.vehicle.limits.max_step_m},
                 {"max_slope_deg", m.vehicle.limits.max_slope_deg},
                 {"clearance_m", m.vehicle.limits.clearance_m}};
  const auto& g = m.world.grid;
  j["grid"] = {{"origin_m", point(g.origin_m)},
               {"resolution_m", res},
               {"size_cells", {g.size_cells[0], g.size_cells[1], g.size_cells[2]}}};
  j["start"] = endpoint(r.start);
  j["goal"] = endpoint(r.goal);
  j["path_length_m"] = r.path.length_m;
  j["path_length_cells"] = r.path.length_m / res;
  j["raw_path_length_m"] = r.raw_length_m;
  j["raw_path_length_cells"] = r.raw_length_m / res;
  j["cost"] = r.cost;
  j["path"] = points(r.path.points);
  j["raw_path"] = points(r.raw_path);
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : r.path.segments) {
    segs.push_back({{"kind", std::string(planner::to_string(s.kind))},
                    {"from", point(s.from)},
                    {"to", point(s.to)},
                    {"height_change_m", s.height_change_m}});
  }
  j["segments"] = segs;
  nlohmann::json climbs = nlohmann::json::array();
  for (const auto& c : r.path.climbs) {
    climbs.push_back(
        {{"at_m", c.at_m}, {"from", point(c.from)}, {"to", point(c.to)}, {"height_m", c.height_m}});
  }
  j["climbs"] = climbs;
  j["max_step_m"] = r.path.max_step_m;
  j["limit_violations"] = r.path.limit_violations;
  j["fell_back_to_grid"] = r.fell_back_to_grid;
  j["stats"] = stats_to_json(r.stats);
  return j;
}

}  // namespace groundstar::cli
