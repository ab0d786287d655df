#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/experiment/json.hpp"

namespace groundstar::experiment {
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

nlohmann::json stats_to_json(const planner::PlanStats& s, const JsonOptions& options) {
  nlohmann::json j = {{"expanded", s.expanded},
                      {"generated", s.generated},
                      {"leaves", s.leaves},
                      {"structure_bytes", s.structure_bytes},
                      {"search_bytes", s.search_bytes},
                      {"repaired_edges", s.repaired_edges},
                      {"blocked_edges", s.blocked_edges},
                      {"measured_edges", s.measured_edges},
                      {"hard_check_expanded", s.hard_check_expanded}};
  if (options.timing) {
    j["voxelize_ms"] = s.voxelize_ms;
    j["footprint_ms"] = s.footprint_ms;
    j["build_ms"] = s.build_ms;
    j["search_ms"] = s.search_ms;
    j["total_ms"] = s.total_ms;
    j["drape_ms"] = s.drape_ms;
    j["peak_rss_bytes"] = s.peak_rss_bytes;
  }
  if (!s.levels.empty()) {
    nlohmann::json levels = nlohmann::json::array();
    for (const planner::LevelStats& l : s.levels) {
      levels.push_back({{"level", l.level},
                        {"resolution_m", l.resolution_m},
                        {"columns", l.columns},
                        {"leaves", l.leaves},
                        {"expanded", l.expanded},
                        {"structure_bytes", l.structure_bytes},
                        {"search_bytes", l.search_bytes},
                        {"corridor_m", l.corridor_m},
                        {"corridor_area_m2", l.corridor_area_m2},
                        {"windows", l.windows},
                        {"tiles_voxelized", l.tiles_voxelized},
                        {"tiles_reused", l.tiles_reused},
                        {"replans", l.replans}});
      if (options.timing) {
        levels.back()["voxelize_ms"] = l.voxelize_ms;
        levels.back()["build_ms"] = l.build_ms;
        levels.back()["search_ms"] = l.search_ms;
      }
    }
    j["levels"] = levels;
  }
  return j;
}

nlohmann::json plan_to_json(const Mission& m, const planner::PlanResult& r,
                            const JsonOptions& options) {
  const double res = m.world->grid.resolution_m;
  nlohmann::json j;
  j["format"] = "groundstar.plan";
  j["version"] = 1;
  j["status"] = std::string(planner::to_string(r.status));
  j["planner"] = std::string(planner::to_string(r.planner));
  j["scene"] = m.world->source;
  j["seed"] = m.seed;
  {
    // What else the scene was read with, where not the defaults (fill_depth_m: none when
    // down to the map's bottom).
    nlohmann::json load = nlohmann::json::object();
    if (m.up_axis) load["up"] = *m.up_axis == worlds::UpAxis::kY ? "y" : "z";
    const worlds::CloudOptions defaults;
    if (m.cloud.min_points != defaults.min_points) load["min_points"] = m.cloud.min_points;
    if (std::isfinite(m.cloud.fill_depth_m)) load["fill_depth_m"] = m.cloud.fill_depth_m;
    if (m.cloud.height_tolerance_m != defaults.height_tolerance_m) {
      load["height_tolerance_m"] = m.cloud.height_tolerance_m;
    }
    if (m.cloud.voxel_filter_m != defaults.voxel_filter_m) {
      load["voxel_filter_m"] = m.cloud.voxel_filter_m;
    }
    if (!load.empty()) j["load"] = std::move(load);
  }
  j["vehicle"] = m.vehicle.name;
  j["params"] = {{"constraints", std::string(planner::to_string(m.params.constraints))},
                 {"alpha", m.params.search.alpha},
                 {"heuristic", std::string(planner::to_string(m.params.search.heuristic))},
                 {"heuristic_weight", m.params.search.heuristic_weight},
                 {"penalty", std::string(planner::to_string(m.params.search.penalty))},
                 {"neighbors", std::string(planner::to_string(m.params.neighbors))}};
  j["limits"] = {{"max_step_m", m.vehicle.limits.max_step_m},
                 {"max_slope_deg", m.vehicle.limits.max_slope_deg},
                 {"clearance_m", m.vehicle.limits.clearance_m},
                 {"footprint_radius_m", m.vehicle.limits.footprint_radius_m}};
  const auto& g = m.world->grid;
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
    climbs.push_back({{"at_m", c.at_m},
                      {"from", point(c.from)},
                      {"to", point(c.to)},
                      {"height_m", c.height_m},
                      {"exceeds_limit", c.exceeds_limit}});
    if (r.heading) {
      climbs.back()["approach_deg"] = c.approach_rad * 180.0 / std::numbers::pi;
      climbs.back()["lead_in_m"] = c.lead_in_m;
    }
  }
  j["climbs"] = climbs;
  j["climbs_over_limit"] = r.path.climbs_over_limit();
  nlohmann::json drops = nlohmann::json::array();
  for (const auto& d : r.path.drops) {
    drops.push_back(
        {{"at_m", d.at_m}, {"from", point(d.from)}, {"to", point(d.to)}, {"height_m", d.height_m}});
  }
  j["drops"] = drops;
  j["face_lead_m"] = r.path.face_lead_m;
  j["max_step_m"] = r.path.max_step_m;
  j["limit_violations"] = r.path.limit_violations;
  j["fell_back_to_grid"] = r.fell_back_to_grid;
  j["fell_back_to_hard"] = r.fell_back_to_hard;
  j["fell_back_to_hierarchical"] = r.fell_back_to_hierarchical;
  if (!r.reason.empty()) j["reason"] = r.reason;
  if (r.body) j["body"] = body_to_json(*r.body, planner::BodyShape::of(m.vehicle.limits));
  if (r.heading) {
    j["heading"] = heading_to_json(*r.heading, options);
    if (r.status == planner::PlanStatus::kOk) {
      j["headings_rad"] = r.path.headings_rad;
      nlohmann::json pivots = nlohmann::json::array();
      for (const auto& p : r.path.pivots) {
        pivots.push_back({{"at_m", p.at_m},
                          {"at", point(p.at)},
                          {"from_rad", p.from_rad},
                          {"to_rad", p.to_rad}});
      }
      j["pivots"] = pivots;
    }
  }
  j["stats"] = stats_to_json(r.stats, options);
  return j;
}

nlohmann::json heading_to_json(const planner::HeadingReport& h, const JsonOptions& options) {
  nlohmann::json j = {{"stretches", h.stretches},
                      {"replanned", h.replanned},
                      {"widened", h.widened},
                      {"rounds", h.rounds},
                      {"pivots", h.pivots},
                      {"lead_ins_tried", h.lead_ins_tried},
                      {"lead_ins", h.lead_ins},
                      {"margin_m", h.margin_m},
                      {"expanded", h.expanded},
                      {"too_narrow", h.too_narrow_at.has_value()},
                      {"unchecked_joins", h.unchecked_joins}};
  if (options.timing) j["ms"] = h.ms;
  if (h.too_narrow_at) j["too_narrow_at"] = point(*h.too_narrow_at);
  return j;
}

nlohmann::json body_to_json(const planner::BodyReport& b, const planner::BodyShape& shape) {
  nlohmann::json j = {{"half_length_m", shape.half_length_m},
                      {"half_width_m", shape.half_width_m},
                      {"poses", b.poses},
                      {"straight_hits", b.straight_hits},
                      {"turns", b.turns},
                      {"turn_hits", b.turn_hits},
                      {"deep_hits", b.deep_hits},
                      {"max_depth_m", b.max_depth_m},
                      {"margin_m", shape.margin_m},
                      {"clear", b.clear()}};
  if (b.first_hit_at) j["first_hit_at"] = point(*b.first_hit_at);
  if (b.first_hit_wall) {
    j["first_hit_wall"] = {b.first_hit_wall->x, b.first_hit_wall->y, b.first_hit_wall->z};
  }
  return j;
}

namespace {

using nlohmann::json;

Vec3 read_point(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) {
    throw InputError(where + " = " + j.dump() + ": expected [x, y, z]");
  }
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!j[std::size_t(i)].is_number() || !std::isfinite(j[std::size_t(i)].get<double>())) {
      throw InputError(where + " = " + j.dump() + ": expected three finite numbers");
    }
    p[i] = j[std::size_t(i)].get<double>();
  }
  return p;
}

double read_number(const json& obj, const char* key, const std::string& where) {
  if (!obj.contains(key)) throw InputError(where + "." + key + ": missing");
  const json& v = obj[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InputError(where + "." + key + " = " + v.dump() + ": expected a finite number");
  }
  return v.get<double>();
}

std::string read_string(const json& obj, const char* key, const std::string& where) {
  if (!obj.contains(key)) throw InputError(where + "." + key + ": missing");
  if (!obj[key].is_string()) {
    throw InputError(where + "." + key + " = " + obj[key].dump() + ": expected a string");
  }
  return obj[key].get<std::string>();
}

// An optional string field: "" when missing, an error naming it when not a string.
std::string read_optional_string(const json& obj, const char* key, const std::string& where) {
  return obj.contains(key) ? read_string(obj, key, where) : std::string();
}

}  // namespace

PlanFile read_plan_json(const std::string& file) {
  const std::string text = files::read_input_file(file, files::kMaxJsonFileBytes, file);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file + ": not valid JSON: " + files::json_parse_error(e.what()) +
                     " (expected a plan from groundstar plan --json)");
  }
  if (!j.is_object()) {
    throw InputError(file + ": not a JSON object (expected a plan from groundstar plan --json)");
  }
  const std::string where = file + ": field";
  if (!j.contains("format") || j["format"] != "groundstar.plan") {
    throw InputError(where +
                     " 'format' = " + (j.contains("format") ? j["format"].dump() : "missing") +
                     ": expected \"groundstar.plan\"");
  }
  if (!j.contains("version") || j["version"] != 1) {
    throw InputError(where +
                     " 'version' = " + (j.contains("version") ? j["version"].dump() : "missing") +
                     ": this build reads version 1");
  }
  PlanFile plan;
  plan.status = read_string(j, "status", file);
  plan.planner = read_optional_string(j, "planner", file);
  plan.scene = read_optional_string(j, "scene", file);
  plan.vehicle = read_optional_string(j, "vehicle", file);
  if (j.contains("limits") && j["limits"].is_object() && j["limits"].contains("max_step_m")) {
    plan.max_step_m = read_number(j["limits"], "max_step_m", file + ": limits");
  }
  if (plan.status != "ok") return plan;
  plan.path_length_m = read_number(j, "path_length_m", file);
  if (!j.contains("path") || !j["path"].is_array()) {
    throw InputError(file + ": path: missing or not a list of [x, y, z]");
  }
  for (std::size_t i = 0; i < j["path"].size(); ++i) {
    plan.path.points.push_back(
        read_point(j["path"][i], file + ": path[" + std::to_string(i) + "]"));
  }
  if (plan.path.points.size() < 2) {
    throw InputError(file + ": path has " + std::to_string(plan.path.points.size()) +
                     " point(s): a drivable plan needs at least two");
  }
  double length = 0.0;
  for (std::size_t i = 1; i < plan.path.points.size(); ++i) {
    length += (plan.path.points[i] - plan.path.points[i - 1]).norm();
  }
  // Climbs and drops: {at_m, height_m} on the path; a drop's height is > 0.
  const auto events = [&](const char* key, bool positive, auto add) {
    if (!j.contains(key)) return;
    if (!j[key].is_array()) throw InputError(file + ": " + key + ": expected a list");
    for (std::size_t i = 0; i < j[key].size(); ++i) {
      const std::string w = file + ": " + key + "[" + std::to_string(i) + "]";
      const json& e = j[key][i];
      if (!e.is_object()) throw InputError(w + " = " + e.dump() + ": expected an object");
      const double at = read_number(e, "at_m", w), height = read_number(e, "height_m", w);
      std::ostringstream os;
      if (at < 0 || at > length + 1e-6) {
        os << w << ".at_m = " << at << ": outside the path (0 to " << length << " m)";
        throw InputError(os.str());
      }
      if (positive && !(height > 0)) {
        os << w << ".height_m = " << height << ": must be > 0";
        throw InputError(os.str());
      }
      add(at, height);
    }
  };
  events("climbs", false, [&](double at, double h) { plan.path.climbs.push_back({at, h}); });
  events("drops", true, [&](double at, double h) { plan.path.drops.push_back({at, h}); });
  // Turns in place (heading-aware plans): {at_m, to_rad} on the path, in order.
  if (j.contains("pivots")) {
    if (!j["pivots"].is_array()) throw InputError(file + ": pivots: expected a list");
    double last = 0.0;
    for (std::size_t i = 0; i < j["pivots"].size(); ++i) {
      const std::string w = file + ": pivots[" + std::to_string(i) + "]";
      const json& e = j["pivots"][i];
      if (!e.is_object()) throw InputError(w + " = " + e.dump() + ": expected an object");
      const double at = read_number(e, "at_m", w), to = read_number(e, "to_rad", w);
      if (at < last || at > length + 1e-6) {
        std::ostringstream os;
        os << w << ".at_m = " << at << ": outside the path after the pivot before (" << last
           << " to " << length << " m)";
        throw InputError(os.str());
      }
      last = at;
      plan.path.pivots.push_back({at, to});
    }
  }
  if (j.contains("face_lead_m")) {
    plan.path.face_lead_m = read_number(j, "face_lead_m", file);
    if (!(plan.path.face_lead_m >= 0.0 && plan.path.face_lead_m <= length)) {
      std::ostringstream os;
      os << file << ".face_lead_m = " << plan.path.face_lead_m << ": must be in [0, " << length
         << "] m (the path's length)";
      throw InputError(os.str());
    }
  }
  return plan;
}

}  // namespace groundstar::experiment
