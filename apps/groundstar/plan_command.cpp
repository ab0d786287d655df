#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/planner/check.hpp"
#include "mission.hpp"

namespace groundstar::cli {
namespace {

struct PlanArgs {
  MissionArgs mission;
  std::string json;
  bool check = false;
};

using Reports = std::vector<std::pair<const char*, planner::CheckReport>>;

// --check: the octree against the map, the path against the vehicle's limits.
Reports map_checks(const Mission& m, const planner::PlanningMap& map,
                   const planner::PlanResult& r) {
  Reports reports;
  if (map.has_octree()) {
    reports.emplace_back("octree", planner::check_octree(map.octree(), map.surfaces().columns()));
  }
  reports.emplace_back("path", planner::check_plan(map, r, m.vehicle.limits));
  return reports;
}

bool print_checks(const Reports& reports) {
  bool ok = true;
  for (const auto& [what, rep] : reports) {
    std::printf("check    %s: %zu invariants, %s\n", what, rep.checked,
                rep.ok() ? "all hold" : "VIOLATED");
    for (const auto& v : rep.violations) std::fprintf(stderr, "check failed: %s\n", v.c_str());
    ok = ok && rep.ok();
  }
  return ok;
}

// --check in the JSON: per check, the invariants verified and those that failed.
nlohmann::json checks_to_json(const Reports& reports) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [what, rep] : reports) {
    j[what] = {{"invariants", rep.checked}, {"ok", rep.ok()}, {"violations", rep.violations}};
  }
  return j;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void print_summary(const Mission& m, const planner::PlanResult& r) {
  const auto& g = m.world->grid;
  const double res = g.resolution_m;
  std::printf("scene    %s: %d x %d x %d cells at %g m; vehicle %s (step %g m, slope %g deg)\n",
              m.world->source.c_str(), g.size_cells[0], g.size_cells[1], g.size_cells[2], res,
              m.vehicle.name.c_str(), m.vehicle.limits.max_step_m, m.vehicle.limits.max_slope_deg);
  const std::string weight = m.params.search.heuristic_weight != 1.0
                                 ? " x" + format_number(m.params.search.heuristic_weight)
                                 : "";
  std::printf("planner  %s, %s constraints, alpha %g, %s%s heuristic, %s penalty, %s neighbours\n",
              std::string(planner::to_string(m.params.planner)).c_str(),
              std::string(planner::to_string(m.params.constraints)).c_str(), m.params.search.alpha,
              std::string(planner::to_string(m.params.search.heuristic)).c_str(), weight.c_str(),
              std::string(planner::to_string(m.params.search.penalty)).c_str(),
              std::string(planner::to_string(m.params.neighbors)).c_str());
  if (!m.planner_note.empty()) std::printf("note     %s\n", m.planner_note.c_str());
  for (const auto* e : {&r.start, &r.goal}) {
    if (!e->note.empty()) std::printf("note     %s\n", e->note.c_str());
  }
  std::printf("status   %s\n", std::string(planner::to_string(r.status)).c_str());
  if (!r.reason.empty()) std::printf("note     %s\n", r.reason.c_str());
  for (const planner::LevelStats& l : r.stats.levels) {
    std::printf(
        "level    %s %g m: %llu columns, %llu leaves; voxelise %.0f ms, build %.0f ms, search "
        "%.0f ms; structure %s, search %s",
        l.level.c_str(), l.resolution_m, static_cast<unsigned long long>(l.columns),
        static_cast<unsigned long long>(l.leaves), l.voxelize_ms, l.build_ms, l.search_ms,
        format_bytes(double(l.structure_bytes)).c_str(),
        format_bytes(double(l.search_bytes)).c_str());
    if (l.level == "coarse") {
      std::printf("; %zu route search%s", l.windows, l.windows == 1 ? "" : "es");
    } else {
      std::printf("; %zu windows, corridor %g m, %.0f m^2", l.windows, l.corridor_m,
                  l.corridor_area_m2);
    }
    std::printf("\n");
    for (const std::string& why : l.replans) std::printf("replan   %s\n", why.c_str());
  }
  if (r.stats.blocked_edges + r.stats.measured_edges > 0) {
    std::printf(
        "note     the fine grid found %zu octree edge(s) undrivable and %zu longer than "
        "priced; the octree was searched again with those lengths\n",
        r.stats.blocked_edges, r.stats.measured_edges);
  }
  if (r.fell_back_to_grid) {
    std::printf(
        "note     the octree route could not be made drivable; the grid planner answered\n");
  }
  if (r.fell_back_to_hierarchical) {
    std::printf(
        "note     the octree route could not be made drivable and the map is too large for the "
        "grid planner; the hierarchical planner answered\n");
  }
  if (r.fell_back_to_hard) {
    std::printf(
        "note     the floating route could not be made drivable; the hard-limit route (the same "
        "ground) answered\n");
  }
  if (r.status == planner::PlanStatus::kOk) {
    std::printf("path     %.2f m (%.1f cells) draped, %.2f m (%.1f cells) raw; %zu climbs",
                r.path.length_m, r.path.length_m / res, r.raw_length_m, r.raw_length_m / res,
                r.path.climbs.size());
    if (const std::size_t over = r.path.climbs_over_limit(); over > 0) {
      std::printf(" (%zu above the step limit)", over);
    }
    if (!r.path.drops.empty()) std::printf(", %zu drops", r.path.drops.size());
    if (!r.path.climbs.empty() || !r.path.drops.empty()) {
      std::printf(", highest %.2f m", r.path.max_step_m);
    }
    std::printf("\n");
    for (const auto& c : r.path.climbs) {
      std::printf("climb    at %.1f m: %.2f m up at (%.2f, %.2f)%s", c.at_m, c.height_m, c.from.x(),
                  c.from.y(), c.exceeds_limit ? ", exceeds the step limit" : "");
      if (r.heading) {
        std::printf("; come at %.0f deg off square, straight for %.2f m",
                    c.approach_rad * 180 / M_PI, c.lead_in_m);
      }
      std::printf("\n");
    }
    for (const auto& d : r.path.drops) {
      std::printf("drop     at %.1f m: %.2f m down at (%.2f, %.2f), beyond the step limit\n",
                  d.at_m, d.height_m, d.from.x(), d.from.y());
    }
    if (r.body) {
      const planner::BodyShape b = planner::BodyShape::of(m.vehicle.limits);
      std::printf(
          "body     %.2f x %.2f m (margin %.2f m): %zu of %zu poses along segments and "
          "%zu of %zu turns in place meet a wall, %zu deeper than the margin (deepest "
          "%.3f m)",
          2 * b.half_length_m, 2 * b.half_width_m, b.margin_m, r.body->straight_hits, r.body->poses,
          r.body->turn_hits, r.body->turns, r.body->deep_hits, r.body->max_depth_m);
      if (r.body->first_hit_at) {
        std::printf(", first at (%.2f, %.2f)", r.body->first_hit_at->x(),
                    r.body->first_hit_at->y());
      }
      std::printf("\n");
    }
  }
  if (r.heading) {
    const planner::HeadingReport& h = *r.heading;
    std::printf(
        "heading  %zu stretches the turning body meets, %zu planned again (%zu corridors "
        "widened, %llu states); %zu passages refused and searched around; %zu turns in "
        "place; %zu of %zu askew climbs given a lead-in; margin %.2f m; %.2f ms\n",
        h.stretches, h.replanned, h.widened, static_cast<unsigned long long>(h.expanded), h.rounds,
        h.pivots, h.lead_ins, h.lead_ins_tried, h.margin_m, h.ms);
    if (h.unchecked_joins > 0) {
      std::printf(
          "note     %zu window join(s) where no route on fits the heading the last piece arrives "
          "with: the turn there is not checked for the body\n",
          h.unchecked_joins);
    }
  }
  const auto& s = r.stats;
  std::printf(
      "time     voxelize %.2f ms, build %.3f ms, search %.3f ms, total %.3f ms; drape %.2f ms\n",
      s.voxelize_ms, s.build_ms, s.search_ms, s.total_ms, s.drape_ms);
  std::printf("search   %llu expanded, %zu %s; structure %s, search %s; peak memory %s\n",
              static_cast<unsigned long long>(s.expanded), s.leaves,
              r.planner == planner::PlannerKind::kGrid ? "cells" : "leaves",
              format_bytes(double(s.structure_bytes)).c_str(),
              format_bytes(double(s.search_bytes)).c_str(),
              format_bytes(double(s.peak_rss_bytes)).c_str());
}

}  // namespace

Runner add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan a path on a scene and print a summary");
  add_mission_options(*cmd, args->mission);
  cmd->add_option("--json", args->json, "Write the plan as JSON to FILE");
  cmd->add_flag("--check", args->check,
                "Verify invariants: octree leaves tile the map, every path point is on a valid "
                "surface, every segment is drivable (exit 4 if one fails)");
  return [args]() {
    OutputPlan outputs = mission_outputs(args->mission);
    if (!args->json.empty()) outputs.add_output(args->json, "--json");
    Progress progress = make_progress(args->mission);
    Mission mission = load_mission(args->mission, &progress);
    add_world_inputs(outputs, *mission.world);
    planner::PlanResult result;
    Reports reports;
    if (mission.params.planner == planner::PlannerKind::kHierarchical) {
      // Its fine maps exist a window at a time: each is checked while it does.
      planner::CheckReport windows;
      result =
          plan_mission(mission, {.progress = &progress, .check = args->check ? &windows : nullptr});
      reports.emplace_back("windows", std::move(windows));
    } else {
      // Its own map, kept for the checks (and released before a rescue builds another).
      const auto map =
          planner::PlanningMap::build(*mission.world, experiment::map_options(mission, &progress));
      result = plan_mission(mission, {.progress = &progress, .map = &map, .rescue = false});
      if (args->check) reports = map_checks(mission, map, result);
    }
    if (result.status == planner::PlanStatus::kUnsoundPath) {
      planner::CheckReport windows;
      result = experiment::rescue_unsound(
          mission, std::move(result),
          {.progress = &progress, .check = args->check ? &windows : nullptr});
      if (result.fell_back_to_hierarchical) reports = {{"windows", std::move(windows)}};
    }
    progress.end();
    print_summary(mission, result);
    const bool checks_hold = !args->check || print_checks(reports);
    // Written also when a check fails: the file then says which invariant broke.
    if (!args->json.empty()) {
      nlohmann::json j = experiment::plan_to_json(mission, result);
      if (args->check) j["checks"] = checks_to_json(reports);
      write_file_atomic(args->json, j.dump(1) + "\n");
    }
    if (!checks_hold) return kExitCheckFailed;
    return result.status == planner::PlanStatus::kOk ? kExitOk : kExitNoPath;
  };
}

}  // namespace groundstar::cli
