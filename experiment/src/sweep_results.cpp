// Sweep results: the case index (sweep.json), reading case records back, results.jsonl /
// results.csv and the summary table. Everything here is a function of the records on disk, so
// a local run and a merge of shards give the same bytes.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/output_files.hpp"
#include "sweep_internal.hpp"

namespace groundstar::experiment::sweep_detail {
namespace {

namespace fs = std::filesystem;

// A sweep's own files; anything but a readable regular file (a FIFO would block) is absent.
std::optional<std::string> read_text(const fs::path& path) {
  try {
    return files::read_input_file(path, files::kMaxJsonFileBytes, path.string());
  } catch (const InputError&) {
    return std::nullopt;
  }
}

double number_or(const Json& j, double fallback) {
  return j.is_number() ? j.get<double>() : fallback;
}

// An effective setting: what the case ran with (settings), else what the sweep asked (inputs).
const Json& effective(const Json& record, const char* key) {
  const Json& s = member(member(record, "settings"), key);
  return s.is_null() ? member(member(record, "inputs"), key) : s;
}

std::string csv_field(const Json& v) {
  std::string s;
  if (v.is_null()) return s;
  if (v.is_string()) {
    s = v.get<std::string>();
  } else if (v.is_number_float()) {
    s = format_number(v.get<double>());
  } else {
    s = v.dump();
  }
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

// A field of the plan's heading-aware report (null where the stage did not run).
Json heading(const CollectedCase& c, const char* key) {
  return member(member(member(c.record, "plan"), "heading"), key);
}

struct CsvColumn {
  const char* name;
  Json (*get)(const CollectedCase&);
};

#define GS_PLAN(field)                                                           \
  {                                                                              \
#field, [](const CollectedCase& c) { return plan_figure(c.record, #field); } \
  }
#define GS_MISSION(field)                                                                      \
  {                                                                                            \
#field, [](const CollectedCase& c) { return member(member(c.record, "mission"), #field); } \
  }
#define GS_SETTING(field)                                                      \
  {                                                                            \
#field, [](const CollectedCase& c) { return effective(c.record, #field); } \
  }

const CsvColumn kColumns[] = {
    {"index", [](const CollectedCase& c) { return Json(c.entry->index); }},
    {"id", [](const CollectedCase& c) { return Json(c.entry->id); }},
    {"label", [](const CollectedCase& c) { return Json(c.entry->label); }},
    {"scene", [](const CollectedCase& c) { return member(member(c.record, "inputs"), "scene"); }},
    {"seed", [](const CollectedCase& c) { return member(member(c.record, "inputs"), "seed"); }},
    GS_SETTING(vehicle),
    GS_SETTING(planner),
    GS_SETTING(alpha),
    GS_SETTING(max_step_m),
    {"max_step_scale",
     [](const CollectedCase& c) { return member(member(c.record, "inputs"), "max_step_scale"); }},
    GS_SETTING(heuristic),
    GS_SETTING(neighbors),
    {"sim", [](const CollectedCase& c) { return member(member(c.record, "inputs"), "sim"); }},
    {"status", [](const CollectedCase& c) { return member(c.record, "status"); }},
    {"success", [](const CollectedCase& c) { return Json(succeeded(c.record)); }},
    GS_PLAN(path_length_m),
    GS_PLAN(raw_length_m),
    GS_PLAN(climbs),
    GS_PLAN(max_climb_m),
    GS_PLAN(expanded),
    GS_PLAN(leaves),
    GS_PLAN(structure_bytes),
    GS_PLAN(search_bytes),
    GS_PLAN(fell_back_to_grid),
    GS_MISSION(outcome),
    {"mission_time_s",
     [](const CollectedCase& c) { return member(member(c.record, "mission"), "sim_time_s"); }},
    GS_MISSION(progress_m),
    GS_MISSION(climbs_climbed),
    GS_MISSION(climbs_failed),
    GS_MISSION(climbs_bypassed),
    GS_MISSION(climbs_not_reached),
    GS_MISSION(time_at_torque_cap_s),
    GS_MISSION(chassis_strikes),
    GS_MISSION(max_roll_deg),
    GS_MISSION(max_pitch_deg),
    GS_MISSION(cross_track_rms_m),
    GS_MISSION(reason),
    {"error", [](const CollectedCase& c) { return member(c.record, "error"); }},
    // Added with the constraint modes; at the end, so the columns before keep their places.
    GS_SETTING(constraints),
    GS_SETTING(penalty),
    GS_SETTING(physical_max_step_m),
    GS_PLAN(climbs_over_limit),
    {"climbs_over_physical",
     [](const CollectedCase& c) { return member(c.record, "climbs_over_physical"); }},
    GS_PLAN(drops),
    GS_PLAN(max_drop_m),
    GS_MISSION(drops_survived),
    GS_MISSION(drops_tipped),
    GS_MISSION(drops_fell),
    GS_MISSION(drops_failed),
    // The turning outline (issue 19): poses along the path and turns in place that meet a wall.
    {"body_straight_hits",
     [](const CollectedCase& c) {
       return member(member(member(c.record, "plan"), "body"), "straight_hits");
     }},
    {"body_turn_hits",
     [](const CollectedCase& c) {
       return member(member(member(c.record, "plan"), "body"), "turn_hits");
     }},
    {"body_deep_hits",
     [](const CollectedCase& c) {
       return member(member(member(c.record, "plan"), "body"), "deep_hits");
     }},
    {"body_max_depth_m",
     [](const CollectedCase& c) {
       return member(member(member(c.record, "plan"), "body"), "max_depth_m");
     }},
    // The heading-aware stage (issue 19): stretches planned again, passages refused, turns
    // in place, climbs given a lead-in.
    {"heading_stretches", [](const CollectedCase& c) { return heading(c, "stretches"); }},
    {"heading_replanned", [](const CollectedCase& c) { return heading(c, "replanned"); }},
    {"too_narrow", [](const CollectedCase& c) { return heading(c, "too_narrow"); }},
    {"pivots", [](const CollectedCase& c) { return heading(c, "pivots"); }},
    {"lead_ins_tried", [](const CollectedCase& c) { return heading(c, "lead_ins_tried"); }},
    {"lead_ins", [](const CollectedCase& c) { return heading(c, "lead_ins"); }},
    {"heading_margin_m", [](const CollectedCase& c) { return heading(c, "margin_m"); }},
};

#undef GS_PLAN
#undef GS_MISSION
#undef GS_SETTING

std::string cell(const std::optional<double>& v, const char* format) {
  if (!v) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

// Summary groups: per constraint mode and vehicle when a sweep has several, then by number;
// a missing value ("-") last. With max_step_scale the vehicles' limits differ, so cases
// group by the factor instead.
struct GroupKey {
  std::string planner, constraints, vehicle;  // empty when the sweep does not vary them
  std::optional<double> alpha, max_step_m, max_step_scale;
  bool operator<(const GroupKey& o) const {
    const auto rank = [](const std::optional<double>& v) {
      return std::make_pair(v ? 0 : 1, v.value_or(0.0));
    };
    return std::make_tuple(planner, constraints, vehicle, rank(alpha), rank(max_step_scale),
                           rank(max_step_m)) <
           std::make_tuple(o.planner, o.constraints, o.vehicle, rank(o.alpha),
                           rank(o.max_step_scale), rank(o.max_step_m));
  }
  std::string step_text() const {
    if (!max_step_scale) return cell(max_step_m, "%g");
    char buf[64];
    std::snprintf(buf, sizeof buf, "x%g", *max_step_scale);
    return buf;
  }
};

struct Group {
  std::size_t cases = 0, success = 0, errors = 0, paths = 0, reached = 0, missions = 0;
  std::size_t failed_climbs = 0, climbs = 0;
  std::size_t over_limit = 0;                     // routes with a climb above the step limit
  std::size_t over_physical = 0, over_known = 0;  // routes with a climb above it; known for
  std::size_t drops = 0, drops_bad = 0;           // planned drops; tipped, fell or failed
  double path_sum = 0.0, time_sum = 0.0, expanded_sum = 0.0;
};

std::string text_of(const Json& j) { return j.is_string() ? j.get<std::string>() : "-"; }

}  // namespace

Json result_row(const CollectedCase& c) {
  Json row;
  row["index"] = c.entry->index;
  for (const auto& [key, value] : c.record.items()) {
    if (key == "format" || key == "version" || key == "timing") continue;
    row[key] = value;
  }
  return row;
}

Json plan_figure(const Json& record, std::string_view name) {
  const Json& plan = member(record, "plan");
  if (!plan.is_object()) return Json();
  const Json& stats = member(plan, "stats");
  if (name == "expanded" || name == "leaves" || name == "structure_bytes" ||
      name == "search_bytes") {
    return member(stats, std::string(name).c_str());
  }
  if (name == "fell_back_to_grid") return member(plan, "fell_back_to_grid");
  if (member(record, "status") != "ok") return Json();
  if (name == "raw_length_m") return member(plan, "raw_path_length_m");
  if (name == "max_climb_m") return member(plan, "max_step_m");
  if (name == "climbs" || name == "drops") {
    const Json& list = member(plan, std::string(name).c_str());
    return list.is_array() ? Json(list.size()) : Json();
  }
  if (name == "max_drop_m") {
    double max_drop_m = 0.0;
    for (const Json& d : member(plan, "drops")) {
      max_drop_m = std::max(max_drop_m, opt_number(member(d, "height_m")).value_or(0.0));
    }
    return max_drop_m;
  }
  return member(plan, std::string(name).c_str());
}

SweepIndex make_index(const SweepSpec& spec) {
  SweepIndex index;
  index.name = spec.name;
  index.sim = spec.sim;
  for (const SweepCase& c : spec.cases) {
    // Through text and back, so it compares equal to the same inputs read from a file.
    index.cases.push_back({c.index, c.id, c.label, Json::parse(inputs_to_json(c.inputs).dump())});
  }
  return index;
}

Json index_to_json(const SweepIndex& index) {
  Json cases = Json::array();
  for (const IndexEntry& e : index.cases) {
    cases.push_back({{"index", e.index}, {"id", e.id}, {"label", e.label}, {"inputs", e.inputs}});
  }
  return {{"format", kSweepFormat},
          {"version", kIndexVersion},
          {"name", index.name},
          {"sim", index.sim},
          {"cases", cases}};
}

SweepIndex read_index(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  const std::optional<std::string> text = read_text(file);
  if (!text) {
    throw InputError(file.string() +
                     ": cannot open file (not a sweep output directory? run groundstar sweep "
                     "SWEEP.yaml -o " +
                     dir.string() + " first)");
  }
  const auto bad = [&](const std::string& why) { return InputError(file.string() + ": " + why); };
  Json j;
  try {
    j = Json::parse(*text);
  } catch (const Json::exception& e) {
    throw bad("not valid JSON: " + files::json_parse_error(e.what()));
  }
  if (member(j, "format") != kSweepFormat || member(j, "version") != kIndexVersion) {
    throw bad("field 'format' = " + member(j, "format").dump() +
              ", 'version' = " + member(j, "version").dump() + ": expected \"" + kSweepFormat +
              "\" version " + std::to_string(kIndexVersion));
  }
  SweepIndex index;
  try {
    index.name = j.at("name").get<std::string>();
    index.sim = j.at("sim").get<bool>();
    for (const Json& c : j.at("cases")) {
      index.cases.push_back({c.at("index").get<std::size_t>(), c.at("id").get<std::string>(),
                             c.at("label").get<std::string>(), c.at("inputs")});
    }
  } catch (const Json::exception& e) {
    throw bad(std::string("malformed case list (") + e.what() + ")");
  }
  for (std::size_t i = 0; i < index.cases.size(); ++i) {
    if (index.cases[i].index != i) {
      throw bad("field 'cases[" + std::to_string(i) + "].index' = " +
                std::to_string(index.cases[i].index) + ": expected " + std::to_string(i));
    }
  }
  return index;
}

std::optional<Json> read_case_record(const fs::path& path, const IndexEntry& entry) {
  const std::optional<std::string> text = read_text(path);
  if (!text) return std::nullopt;
  Json j;
  try {
    j = Json::parse(*text);
  } catch (const Json::exception&) {
    return std::nullopt;  // truncated or corrupt: rerun it
  }
  if (!j.is_object() || member(j, "format") != kCaseFormat ||
      member(j, "version") != kCaseVersion || member(j, "id") != entry.id ||
      member(j, "inputs") != entry.inputs || !member(j, "status").is_string()) {
    return std::nullopt;
  }
  return j;
}

void write_results(const fs::path& dir, const std::vector<CollectedCase>& cases) {
  std::string jsonl;
  for (const CollectedCase& c : cases) jsonl += result_row(c).dump() + "\n";
  std::string csv;
  for (const CsvColumn& col : kColumns) csv += std::string(csv.empty() ? "" : ",") + col.name;
  csv += "\n";
  for (const CollectedCase& c : cases) {
    bool first = true;
    for (const CsvColumn& col : kColumns) {
      if (!first) csv += ",";
      first = false;
      csv += csv_field(col.get(c));
    }
    csv += "\n";
  }
  write_file_atomic(dir / "results.jsonl", jsonl);
  write_file_atomic(dir / "results.csv", csv);

  // Wall-clock figures change from run to run, so they have a file of their own: the
  // results above stay byte-identical between a local run and a merge of shards.
  // clang-format off
  static constexpr const char* kTiming[] = {
      "threads", "map_reused", "voxelize_ms", "octree_ms", "footprint_reused", "footprint_ms",
      "build_ms", "search_ms", "total_ms", "drape_ms", "heading_ms", "effective_track_reused",
      "sim_wall_s",
      "real_time_factor", "case_wall_s", "peak_rss_bytes", "calibration_reused"};
  // clang-format on
  std::string timing = "index,id";
  for (const char* key : kTiming) timing.append(",").append(key);
  timing += "\n";
  for (const CollectedCase& c : cases) {
    timing.append(std::to_string(c.entry->index)).append(",").append(c.entry->id);
    const Json& t = member(c.record, "timing");
    for (const char* key : kTiming) timing.append(",").append(csv_field(member(t, key)));
    timing += "\n";
  }
  write_file_atomic(dir / "timing.csv", timing);
}

std::vector<std::size_t> worst_cases(const std::vector<CollectedCase>& cases, std::size_t n) {
  struct Rank {
    int reached;
    double failed_climbs, progress, time_s;
    std::size_t index, position;
  };
  std::vector<Rank> ranks;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Json& r = cases[i].record;
    const Json& m = member(r, "mission");
    if (!m.is_object()) continue;
    const double length = number_or(plan_figure(r, "path_length_m"), 0.0);
    const double progress = number_or(member(m, "progress_m"), 0.0);
    ranks.push_back({member(m, "outcome") == "reached" ? 1 : 0,
                     -number_or(member(m, "climbs_failed"), 0.0),
                     length > 0.0 ? progress / length : 0.0,
                     -number_or(member(m, "sim_time_s"), 0.0), cases[i].entry->index, i});
  }
  std::sort(ranks.begin(), ranks.end(), [](const Rank& a, const Rank& b) {
    return std::tie(a.reached, a.failed_climbs, a.progress, a.time_s, a.index) <
           std::tie(b.reached, b.failed_climbs, b.progress, b.time_s, b.index);
  });
  // Cases that differ only in alpha often drive the same route into the same wall: show
  // distinct missions (scene, seed, vehicle, step limit) first, then fill up in rank order.
  const auto mission_key = [&](std::size_t position) {
    const Json& r = cases[position].record;
    const Json& in = member(r, "inputs");
    return member(in, "scene").dump() + member(in, "seed").dump() + effective(r, "vehicle").dump() +
           effective(r, "max_step_m").dump();
  };
  std::vector<std::size_t> out;
  std::vector<bool> taken(ranks.size(), false);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < ranks.size() && out.size() < n; ++i) {
    if (seen.insert(mission_key(ranks[i].position)).second) {
      out.push_back(ranks[i].position);
      taken[i] = true;
    }
  }
  for (std::size_t i = 0; i < ranks.size() && out.size() < n; ++i) {
    if (!taken[i]) out.push_back(ranks[i].position);
  }
  return out;
}

void print_summary_table(const std::vector<CollectedCase>& cases, std::FILE* log) {
  // Planners, constraint modes and vehicles get columns of their own when the sweep has
  // several.
  std::set<std::string> planners, modes, vehicles;
  for (const CollectedCase& c : cases) {
    planners.insert(text_of(effective(c.record, "planner")));
    modes.insert(text_of(effective(c.record, "constraints")));
    vehicles.insert(text_of(effective(c.record, "vehicle")));
  }
  const bool by_planner = planners.size() > 1, by_mode = modes.size() > 1,
             by_vehicle = vehicles.size() > 1;
  const bool any_soft = modes.count("soft") > 0;
  std::map<GroupKey, Group> groups;
  bool any_sim = false, any_physical = false, any_drops = false;
  for (const CollectedCase& c : cases) {
    const Json& r = c.record;
    const std::optional<double> scale = opt_number(member(member(r, "inputs"), "max_step_scale"));
    const GroupKey key{by_planner ? text_of(effective(r, "planner")) : "",
                       by_mode ? text_of(effective(r, "constraints")) : "",
                       by_vehicle ? text_of(effective(r, "vehicle")) : "",
                       opt_number(effective(r, "alpha")),
                       scale ? std::nullopt : opt_number(effective(r, "max_step_m")),
                       scale};
    Group& g = groups[key];
    ++g.cases;
    if (succeeded(r)) ++g.success;
    if (member(r, "status") == "error") ++g.errors;
    if (member(r, "status") == "ok") {
      ++g.paths;
      g.path_sum += number_or(plan_figure(r, "path_length_m"), 0.0);
      g.expanded_sum += number_or(plan_figure(r, "expanded"), 0.0);
      g.over_limit += number_or(plan_figure(r, "climbs_over_limit"), 0.0) > 0;
      if (const auto over = opt_number(member(r, "climbs_over_physical"))) {
        any_physical = true;
        ++g.over_known;
        g.over_physical += *over > 0;
      }
      g.drops += std::size_t(number_or(plan_figure(r, "drops"), 0.0));
    }
    const Json& mission = member(r, "mission");
    if (mission.is_object()) {
      any_sim = true;
      ++g.missions;
      if (member(mission, "outcome") == "reached") {
        ++g.reached;
        g.time_sum += number_or(member(mission, "sim_time_s"), 0.0);
      }
      for (const auto& climb : member(mission, "climbs")) {
        ++g.climbs;
        if (member(climb, "outcome") == "failed") ++g.failed_climbs;
      }
      for (const auto& drop : member(mission, "drops")) {
        const Json& o = member(drop, "outcome");
        g.drops_bad += o == "tipped" || o == "fell" || o == "failed";
      }
    }
    any_drops = any_drops || (g.drops > 0 && mission.is_object());
  }
  const auto of = [](std::size_t part, std::size_t whole) {
    return std::to_string(part) + " of " + std::to_string(whole);
  };
  say(log, "%s%s%s%8s %11s %6s %8s %12s %13s %14s", by_planner ? "planner " : "",
      by_mode ? "constraints " : "", by_vehicle ? "vehicle     " : "", "alpha", "max_step_m",
      "cases", "success", "mean path m", "mean time s", "failed climbs");
  if (any_soft) say(log, " %11s", "over limit");
  if (any_physical) say(log, " %12s", "over phys.");
  if (any_drops) say(log, " %13s", "drops failed");
  say(log, " %13s %7s\n", "mean expanded", "errors");
  for (const auto& [key, g] : groups) {
    const double rate = g.cases ? 100.0 * double(g.success) / double(g.cases) : 0.0;
    // The mean of n values summing to `sum`, or "-" (no optional: GCC 12 warns on it here).
    const auto mean = [](double sum, std::size_t n, const char* format) {
      if (n == 0) return std::string("-");
      char buf[64];
      std::snprintf(buf, sizeof buf, format, sum / double(n));
      return std::string(buf);
    };
    const std::string path = mean(g.path_sum, g.paths, "%.2f");
    const std::string time = mean(g.time_sum, g.reached, "%.1f");
    const std::string expanded = mean(g.expanded_sum, g.paths, "%.0f");
    const std::string failed = any_sim ? of(g.failed_climbs, g.climbs) : "-";
    if (by_planner) say(log, "%-7s ", key.planner.c_str());
    if (by_mode) say(log, "%-11s ", key.constraints.c_str());
    if (by_vehicle) say(log, "%-11s ", key.vehicle.c_str());
    say(log, "%8s %11s %6zu %7.1f%% %12s %13s %14s", cell(key.alpha, "%g").c_str(),
        key.step_text().c_str(), g.cases, rate, path.c_str(), time.c_str(), failed.c_str());
    if (any_soft) say(log, " %11s", of(g.over_limit, g.paths).c_str());
    if (any_physical) say(log, " %12s", of(g.over_physical, g.over_known).c_str());
    if (any_drops) say(log, " %13s", of(g.drops_bad, g.drops).c_str());
    say(log, " %13s %7zu\n", expanded.c_str(), g.errors);
  }
  say(log,
      "         success: a path%s; mean path over cases with a path, mean time over missions "
      "that reached the goal\n",
      any_sim ? " and the goal reached" : "");
  if (any_soft) {
    say(log,
        "         over limit: routes with a planned climb above the vehicle's step limit, of "
        "the routes\n");
  }
  if (any_physical) {
    say(log,
        "         over phys.: routes with a planned climb above the vehicle's calibrated "
        "physical step, of the routes\n");
  }
  if (any_drops) {
    say(log,
        "         drops failed: planned drops (falls beyond the step limit) the mission tipped, "
        "fell or ended on, of those planned\n");
  }
  if (std::any_of(groups.begin(), groups.end(),
                  [](const auto& g) { return g.first.max_step_scale.has_value(); })) {
    say(log, "         max_step_m xF: F times each vehicle's own limit\n");
  }
  std::size_t shown = 0, errors = 0;
  for (const CollectedCase& c : cases) {
    if (member(c.record, "status") != "error") continue;
    ++errors;
    if (++shown > 10) continue;
    say(log, "error    %s %s: %s\n", c.entry->id.c_str(), c.entry->label.c_str(),
        member(c.record, "error").is_string() ? member(c.record, "error").get<std::string>().c_str()
                                              : "?");
  }
  if (errors > 10) say(log, "error    ... and %zu more (see results.csv)\n", errors - 10);
}

}  // namespace groundstar::experiment::sweep_detail
