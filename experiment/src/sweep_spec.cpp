// The sweep file: parsing, checking, and expanding it into cases with stable ids.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/common/yaml_fields.hpp"
#include "groundstar/experiment/sweep.hpp"
#include "groundstar/sim/simulation.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "sweep_internal.hpp"

namespace groundstar::experiment {
namespace {

namespace fs = std::filesystem;
using sweep_detail::format_number;
using yaml::Context;

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string item_key(std::string_view key, std::size_t i) {
  return std::string(key) + "[" + std::to_string(i) + "]";
}

// A list field: a sequence (or a single scalar, read as a list of one). Absent: nothing.
std::optional<std::vector<YAML::Node>> get_list(const YAML::Node& node, const Context& ctx,
                                                std::string_view key) {
  const YAML::Node v = node[std::string(key)];
  if (!v) return std::nullopt;
  if (v.IsNull()) {
    throw InputError(ctx.where(key) + " = (empty): expected a list of values (or leave it out)");
  }
  std::vector<YAML::Node> items;
  if (v.IsScalar()) {
    items.push_back(v);
  } else if (v.IsSequence()) {
    if (v.size() == 0) {
      throw InputError(ctx.where(key) +
                       " = []: empty list; give at least one value (or leave the field out)");
    }
    for (const auto& item : v) items.push_back(item);
  } else {
    throw InputError(ctx.where(key) + " = " + yaml::describe(v) + ": expected a list of values");
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].IsScalar()) {
      throw InputError(ctx.where(item_key(key, i)) + " = " + yaml::describe(items[i]) +
                       ": expected a single value");
    }
  }
  return items;
}

double get_number(const YAML::Node& item, const Context& ctx, const std::string& key) {
  double d = 0.0;
  if (!YAML::convert<double>::decode(item, d)) {
    throw InputError(ctx.where(key) + " = " + yaml::describe(item) + ": expected a number");
  }
  if (!std::isfinite(d)) {
    throw InputError(ctx.where(key) + " = " + yaml::describe(item) + ": not finite");
  }
  return d == 0.0 ? 0.0 : d;  // -0 is 0
}

// Throws for the second of two equal values: "field 'planner.alpha[2]' = '1.0': the same
// value as planner.alpha[0]".
template <class T>
void check_unique(const std::vector<T>& values, const std::vector<YAML::Node>& items,
                  const Context& ctx, std::string_view key) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (values[i] == values[j]) {
        const std::string first =
            ctx.path.empty() ? item_key(key, j) : ctx.path + "." + item_key(key, j);
        throw InputError(ctx.where(item_key(key, i)) + " = " + yaml::describe(items[i]) +
                         ": duplicate of " + first + "; each value may appear once");
      }
    }
  }
}

struct SceneEntry;

}  // namespace

namespace sweep_detail {

std::string point_text(const std::optional<std::array<double, 3>>& p) {
  if (!p) return "";
  std::string text;
  for (const double v : *p) text += (text.empty() ? "" : ",") + format_number(v);
  return text;
}

}  // namespace sweep_detail

namespace {

using sweep_detail::point_text;

struct SceneEntry {
  std::string written, path;
  std::optional<std::array<double, 3>> start_m, goal_m;
  bool seeded = false;
  std::vector<std::string> vehicles;  // only these of the sweep's vehicles; empty: all
};

std::optional<std::array<double, 3>> entry_point(const YAML::Node& entry, const Context& ctx,
                                                 std::string_view key) {
  if (!entry[std::string(key)]) return std::nullopt;
  return yaml::get_vec3(entry, ctx, key);
}

// A scene entry: a name or path, or a mapping {scene, start_m, goal_m, vehicles} (a mesh file
// has no endpoints of its own; `vehicles` names which of the sweep's vehicles drive it).
std::vector<SceneEntry> parse_scenes(const YAML::Node& root, const Context& ctx,
                                     const files::Reach& reach) {
  const YAML::Node list = root["scenes"];
  if (!list) throw InputError(ctx.where("scenes") + ": missing required field");
  if (list.IsNull() || (list.IsSequence() && list.size() == 0)) {
    throw InputError(ctx.where("scenes") + " = " + (list.IsNull() ? "(empty)" : "[]") +
                     ": empty list; give at least one scene");
  }
  std::vector<YAML::Node> items;
  if (list.IsScalar()) {
    items.push_back(list);
  } else if (list.IsSequence()) {
    for (const auto& item : list) items.push_back(item);
  } else {
    throw InputError(ctx.where("scenes") + " = " + yaml::describe(list) +
                     ": expected a list of scenes");
  }
  std::vector<SceneEntry> scenes;
  std::vector<std::string> identity;  // the built-in name or file's canonical path, endpoints
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string key = item_key("scenes", i);
    SceneEntry e;
    // yaml-cpp's Node::operator= writes through to the node it refers to: reset() rebinds.
    YAML::Node name_node;
    name_node.reset(items[i]);
    std::string name_key = key;
    if (items[i].IsMap()) {
      const Context ectx = ctx.child(key);
      yaml::require_keys(items[i], ectx, {"scene", "start_m", "goal_m", "vehicles"});
      name_node.reset(items[i]["scene"]);
      name_key = key + ".scene";
      if (!name_node) throw InputError(ectx.where("scene") + ": missing required field");
      e.start_m = entry_point(items[i], ectx, "start_m");
      e.goal_m = entry_point(items[i], ectx, "goal_m");
      if (const auto vs = get_list(items[i], ectx, "vehicles")) {
        for (const YAML::Node& v : *vs) e.vehicles.push_back(v.Scalar());
        check_unique(e.vehicles, *vs, ectx, "vehicles");
      }
    }
    if (!name_node.IsScalar()) {
      throw InputError(ctx.where(name_key) + " = " + yaml::describe(name_node) +
                       ": expected a scene name or file (or {scene, start_m, goal_m})");
    }
    const std::string s = name_node.Scalar();
    const std::string where = ctx.where(name_key) + " = '" + files::echo(s) + "'";
    if (s.empty()) throw InputError(where + ": expected a scene name or file");
    e.written = s;
    std::string id;
    if (worlds::is_builtin_scene(s)) {
      e.path = s;
      e.seeded = worlds::builtin_scene_uses_seed(s);
      // Checks a parameter ("step:abc", "yard:2"); parameterised built-ins are small.
      if (s.find(':') != std::string::npos) {
        try {
          (void)worlds::builtin_scene(s);
        } catch (const InputError& err) {
          throw InputError(where + ": " + err.what());
        }
      }
      id = s;
    } else {
      const bool bare = fs::path(s).extension().empty() && s.find('/') == std::string::npos;
      const fs::path near = fs::path(ctx.file).parent_path() / s;
      if (bare && files::why_unreadable(near) == "no such file") {
        throw InputError(where + ": unknown scene: not a built-in (" +
                         join(worlds::builtin_scene_names()) + ") and no such file (" +
                         files::echo(near.string()) + ")");
      }
      const fs::path path = reach.resolve(ctx.file, s, ctx.where(name_key));
      const std::string why = files::why_unreadable(path);
      if (!why.empty()) {
        throw InputError(where + ": cannot open scene file (" + why + ": " +
                         files::echo(path.string()) + ")");
      }
      std::error_code ec;
      std::string ext = path.extension().string();
      for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (ext != ".yaml" && ext != ".yml" && !(e.start_m && e.goal_m)) {
        // A bare mesh has neither start nor goal, and a sweep has no --start/--goal.
        throw InputError(where + ": a mesh file has no start and goal; give them: {scene: " + s +
                         ", start_m: [x, y, z], goal_m: [x, y, z]}");
      }
      e.path = path.string();
      id = fs::weakly_canonical(path, ec).string();
    }
    // The vehicles are not part of its identity: one scene, one entry.
    identity.push_back(id + "|" + point_text(e.start_m) + "|" + point_text(e.goal_m));
    scenes.push_back(e);
  }
  check_unique(identity, items, ctx, "scenes");
  return scenes;
}

struct VehicleEntry {
  std::string written, path;
};

std::vector<VehicleEntry> parse_vehicles(const YAML::Node& root, const Context& ctx, bool sim,
                                         const files::Reach& reach) {
  const auto items = get_list(root, ctx, "vehicles");
  if (!items) return {VehicleEntry{}};  // the scene's vehicle
  const std::vector<std::string> builtins = vehicles::builtin_vehicle_names();
  std::vector<VehicleEntry> out;
  std::vector<std::string> identity;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const std::string key = item_key("vehicles", i);
    const std::string s = (*items)[i].Scalar();
    const std::string where = ctx.where(key) + " = '" + files::echo(s) + "'";
    VehicleEntry e;
    e.written = s;
    vehicles::VehicleSpec spec;
    try {
      if (std::find(builtins.begin(), builtins.end(), s) != builtins.end()) {
        e.path = s;
        spec = vehicles::builtin_vehicle(s);
        identity.push_back(s);
      } else {
        if (s.empty()) throw InputError("unknown vehicle: not a built-in (" + join(builtins) + ")");
        const fs::path path = reach.resolve(ctx.file, s, "");  // `where` names it
        std::error_code ec;
        const std::string why = files::why_unreadable(path);
        if (!why.empty()) {
          throw InputError("unknown vehicle: not a built-in (" + join(builtins) + ") and " + why +
                           " (" + files::echo(path.string()) + ")");
        }
        e.path = path.string();
        spec = vehicles::load_vehicle_file(path);
        identity.push_back(fs::weakly_canonical(path, ec).string());
      }
      if (sim) sim::require_simulable(spec);
    } catch (const InputError& err) {
      throw InputError(where + ": " + err.what());
    }
    out.push_back(e);
  }
  check_unique(identity, *items, ctx, "vehicles");
  return out;
}

std::vector<std::uint64_t> parse_seeds(const YAML::Node& root, const Context& ctx) {
  const auto items = get_list(root, ctx, "seeds");
  if (!items) return {1};
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const std::string s = (*items)[i].Scalar();
    // As --seed: a whole number from 0 to 10^19, no sign, no wrap-around.
    if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError(ctx.where(item_key("seeds", i)) + " = '" + s +
                       "': expected a whole number from 0 to 10^19");
    }
    seeds.push_back(std::stoull(s));
  }
  check_unique(seeds, *items, ctx, "seeds");
  return seeds;
}

// An optional list of planner values; {nullopt} when the field is absent (the default).
template <class T>
std::vector<std::optional<T>> parse_planner_list(
    const YAML::Node& node, const Context& ctx, std::string_view key,
    const std::function<T(const YAML::Node&, const std::string& where_key)>& parse) {
  if (!node) return {std::nullopt};
  const auto items = get_list(node, ctx, key);
  if (!items) return {std::nullopt};
  std::vector<T> values;
  for (std::size_t i = 0; i < items->size(); ++i) {
    values.push_back(parse((*items)[i], item_key(key, i)));
  }
  check_unique(values, *items, ctx, key);
  return std::vector<std::optional<T>>(values.begin(), values.end());
}

std::string canonical_string(const SweepCaseInputs& in) {
  std::ostringstream os;
  os << "groundstar.sweep.case v1\n";
  os << "scene=" << in.scene << "\n";
  os << "seed=" << (in.seed ? std::to_string(*in.seed) : "") << "\n";
  os << "vehicle=" << in.vehicle << "\n";
  os << "sim=" << (in.sim ? "true" : "false") << "\n";
  os << "planner=" << (in.planner ? std::string(planner::to_string(*in.planner)) : "") << "\n";
  // Added after v1's first sweeps: only when set, so their cases keep their ids.
  if (in.constraints) os << "constraints=" << planner::to_string(*in.constraints) << "\n";
  if (in.penalty) os << "penalty=" << planner::to_string(*in.penalty) << "\n";
  if (in.calibrate) os << "calibrate=true\n";
  os << "alpha=" << (in.alpha ? format_number(*in.alpha) : "") << "\n";
  os << "max_step_m=" << (in.max_step_m ? format_number(*in.max_step_m) : "") << "\n";
  // Added after v1's first sweeps: only when set, so their cases keep their ids.
  if (in.max_step_scale) os << "max_step_scale=" << format_number(*in.max_step_scale) << "\n";
  if (in.start_m) os << "start_m=" << point_text(in.start_m) << "\n";
  if (in.goal_m) os << "goal_m=" << point_text(in.goal_m) << "\n";
  os << "heuristic=" << (in.heuristic ? std::string(planner::to_string(*in.heuristic)) : "")
     << "\n";
  os << "neighbors=" << (in.neighbors ? std::string(planner::to_string(*in.neighbors)) : "")
     << "\n";
  return os.str();
}

std::string make_label(const SweepCaseInputs& in) {
  std::string s = in.scene;
  if (in.seed) s += " seed=" + std::to_string(*in.seed);
  if (in.start_m) s += " start=" + point_text(in.start_m);
  if (in.goal_m) s += " goal=" + point_text(in.goal_m);
  if (!in.vehicle.empty()) s += " " + in.vehicle;
  if (in.planner) s += " " + std::string(planner::to_string(*in.planner));
  if (in.constraints) s += " " + std::string(planner::to_string(*in.constraints));
  if (in.penalty) s += " " + std::string(planner::to_string(*in.penalty)) + "-penalty";
  if (in.alpha) s += " alpha=" + format_number(*in.alpha);
  if (in.max_step_m) s += " max_step=" + format_number(*in.max_step_m);
  if (in.max_step_scale) s += " max_step=x" + format_number(*in.max_step_scale);
  if (in.heuristic) s += " " + std::string(planner::to_string(*in.heuristic));
  if (in.neighbors) s += " " + std::string(planner::to_string(*in.neighbors));
  return s;
}

// FNV-1a alone leaves the low bits poorly mixed for strings that differ in a few characters
// near the end (the cases of one sweep), so shards by `hash % N` were uneven (14/26/32/18 of 90
// for N = 4); MurmurHash3's 64-bit finaliser spreads every input bit over the whole word.
std::uint64_t case_hash(std::string_view canonical) {
  std::uint64_t h = fnv1a64(canonical);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

std::string hex16(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

SweepShard parse_shard(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return InputError("--shard = '" + text + "': " + why);
  };
  const std::size_t slash = text.find('/');
  const auto whole = [&](const std::string& s) {
    if (s.empty() || s.size() > 7 || s.find_first_not_of("0123456789") != std::string::npos) {
      throw bad("expected K/N with whole numbers 0 <= K < N <= 1000000");
    }
    return std::stoull(s);
  };
  if (slash == std::string::npos) throw bad("expected K/N, e.g. 0/4");
  SweepShard s;
  s.k = whole(text.substr(0, slash));
  s.n = whole(text.substr(slash + 1));
  if (s.n < 1 || s.n > 1'000'000) throw bad("N must be in 1..1000000");
  if (s.k >= s.n) throw bad("K must be in 0..N-1 (shards are numbered from 0)");
  return s;
}

std::vector<std::string> builtin_sweep_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : builtin_sweep_yaml()) names.emplace_back(name);
  return names;
}

SweepSpec load_sweep_file(const std::string& file, const std::vector<std::string>& allow_dirs) {
  if (files::why_unreadable(file) == "no such file") {
    for (const auto& [name, text] : builtin_sweep_yaml()) {
      if (name == file) return load_sweep_yaml(YAML::Load(std::string(text)), "builtin:" + file);
    }
    const bool bare = fs::path(file).extension().empty() && file.find('/') == std::string::npos;
    if (bare) {
      throw InputError(file + ": no such sweep file, and not a built-in sweep (" +
                       join(builtin_sweep_names()) + ")");
    }
  }
  return load_sweep_yaml(yaml::load_file(file), file, allow_dirs);
}

SweepSpec load_sweep_text(const std::string& text, const std::string& file,
                          const std::vector<std::string>& allow_dirs) {
  return load_sweep_yaml(yaml::load_text(text, file), file, allow_dirs);
}

SweepSpec load_sweep_yaml(const YAML::Node& root, const std::string& file,
                          const std::vector<std::string>& allow_dirs) {
  const Context ctx{file, ""};
  // A built-in sweep names built-in scenes and vehicles only: it reaches no folder.
  const std::vector<fs::path> allowed(allow_dirs.begin(), allow_dirs.end());
  const files::Reach reach =
      file.rfind("builtin:", 0) == 0 ? files::Reach() : files::Reach::of_file(file, allowed);
  yaml::require_keys(root, ctx,
                     {"sweep", "scenes", "vehicles", "seeds", "planner", "sim", "calibrate"});
  SweepSpec spec;
  spec.file = file;
  spec.allow_dirs = allow_dirs;
  spec.name = yaml::get_string(root, ctx, "sweep", fs::path(file).stem().string());
  if (spec.name.empty()) throw InputError(ctx.where("sweep") + " = '': expected a name");
  spec.sim = yaml::get_bool(root, ctx, "sim", true);
  spec.calibrate = yaml::get_bool(root, ctx, "calibrate", false);

  const std::vector<SceneEntry> scenes = parse_scenes(root, ctx, reach);
  const std::vector<std::uint64_t> seeds = parse_seeds(root, ctx);
  const std::vector<VehicleEntry> vehicle_list =
      parse_vehicles(root, ctx, spec.sim || spec.calibrate, reach);
  // A scene's own vehicle list names vehicles of the sweep's.
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    for (std::size_t k = 0; k < scenes[i].vehicles.size(); ++k) {
      const std::string& v = scenes[i].vehicles[k];
      const bool known = std::any_of(vehicle_list.begin(), vehicle_list.end(),
                                     [&](const VehicleEntry& e) { return e.written == v; });
      if (!known) {
        std::vector<std::string> names;
        for (const VehicleEntry& e : vehicle_list) names.push_back(e.written);
        throw InputError(
            ctx.where(item_key("scenes", i) + "." + item_key("vehicles", k)) + " = '" + v +
            "': not one of the sweep's vehicles" +
            (names.front().empty() ? std::string(" (it lists none)") : " (" + join(names) + ")"));
      }
    }
  }

  const YAML::Node pnode = root["planner"];
  const Context pctx = ctx.child("planner");
  if (pnode) {
    if (pnode.IsNull()) {
      throw InputError(ctx.where("planner") + " = (empty): expected a mapping (or leave it out)");
    }
    yaml::require_keys(pnode, pctx,
                       {"planner", "constraints", "penalty", "alpha", "max_step_m",
                        "max_step_scale", "heuristic", "neighbors"});
  }
  const auto text = [](const YAML::Node& n) { return n.Scalar(); };
  const auto planners = parse_planner_list<planner::PlannerKind>(
      pnode, pctx, "planner", [&](const YAML::Node& n, const std::string& k) {
        return planner::parse_planner_kind(text(n), pctx.where(k));
      });
  const auto constraint_list = parse_planner_list<planner::Constraints>(
      pnode, pctx, "constraints", [&](const YAML::Node& n, const std::string& k) {
        return planner::parse_constraints(text(n), pctx.where(k));
      });
  const auto penalties = parse_planner_list<planner::PenaltyMode>(
      pnode, pctx, "penalty", [&](const YAML::Node& n, const std::string& k) {
        return planner::parse_penalty(text(n), pctx.where(k));
      });
  const auto alphas = parse_planner_list<double>(
      pnode, pctx, "alpha", [&](const YAML::Node& n, const std::string& k) {
        const double a = get_number(n, pctx, k);
        if (!(a >= 0.0)) {
          throw InputError(pctx.where(k) + " = " + yaml::describe(n) + ": must be >= 0");
        }
        if (a > planner::kMaxAlpha) {
          throw InputError(pctx.where(k) + " = " + yaml::describe(n) + ": must be at most " +
                           format_number(planner::kMaxAlpha));
        }
        return a;
      });
  const auto steps = parse_planner_list<double>(
      pnode, pctx, "max_step_m", [&](const YAML::Node& n, const std::string& k) {
        const double m = get_number(n, pctx, k);
        if (!(m > 0.0)) {
          throw InputError(pctx.where(k) + " = " + yaml::describe(n) + ": must be > 0");
        }
        return m;
      });
  // Relative to each vehicle's own (calibrated) limit: "the calibrated step +- 30 %" means
  // a different height for each vehicle, which one list of max_step_m cannot say.
  const auto step_scales = parse_planner_list<double>(
      pnode, pctx, "max_step_scale", [&](const YAML::Node& n, const std::string& k) {
        const double m = get_number(n, pctx, k);
        if (!(m > 0.0 && m <= 100.0)) {
          throw InputError(pctx.where(k) + " = " + yaml::describe(n) +
                           ": must be > 0 and <= 100 (a factor on the vehicle's max_step_m)");
        }
        return m;
      });
  if (steps[0] && step_scales[0]) {
    throw InputError(pctx.where("max_step_scale") +
                     ": give either max_step_m (heights) or max_step_scale (factors on each "
                     "vehicle's limit), not both");
  }
  const auto heuristics = parse_planner_list<planner::Heuristic>(
      pnode, pctx, "heuristic", [&](const YAML::Node& n, const std::string& k) {
        return planner::parse_heuristic(text(n), pctx.where(k));
      });
  const auto neighbors = parse_planner_list<planner::NeighborMode>(
      pnode, pctx, "neighbors", [&](const YAML::Node& n, const std::string& k) {
        return planner::parse_neighbors(text(n), pctx.where(k));
      });

  // The cross product, in a fixed order: scene, seed, vehicle, planner, constraints,
  // heuristic, neighbors, penalty, max_step_m or max_step_scale, alpha (the last varies
  // fastest).
  double count = 0.0;
  for (const auto& s : scenes) {
    const double vehicles_here =
        double(s.vehicles.empty() ? vehicle_list.size() : s.vehicles.size());
    count += double(s.seeded ? seeds.size() : 1) * vehicles_here *
             double(planners.size() * constraint_list.size() * heuristics.size()) *
             double(neighbors.size() * penalties.size()) *
             double(steps.size() * step_scales.size() * alphas.size());
  }
  if (count > double(kMaxSweepCases)) {
    throw InputError(file + ": the sweep crosses to " + format_number(count) + " cases; at most " +
                     std::to_string(kMaxSweepCases) + " are allowed");
  }
  std::set<std::uint64_t> hashes;
  for (const auto& s : scenes) {
    const std::vector<std::optional<std::uint64_t>> scene_seeds =
        s.seeded ? std::vector<std::optional<std::uint64_t>>(seeds.begin(), seeds.end())
                 : std::vector<std::optional<std::uint64_t>>{std::nullopt};
    // Every combination of the planner axes, in order, the last fastest.
    struct Combo {
      std::optional<planner::PlannerKind> planner;
      std::optional<planner::Constraints> constraints;
      std::optional<planner::Heuristic> heuristic;
      std::optional<planner::NeighborMode> neighbors;
      std::optional<planner::PenaltyMode> penalty;
      std::optional<double> step, scale, alpha;
    };
    std::vector<Combo> combos;
    for (const auto& pk : planners) {
      for (const auto& ck : constraint_list) {
        for (const auto& h : heuristics) {
          for (const auto& nb : neighbors) {
            for (const auto& pe : penalties) {
              for (std::size_t si = 0; si < steps.size() * step_scales.size(); ++si) {
                for (const auto& a : alphas) {
                  combos.push_back({pk, ck, h, nb, pe, steps[si % steps.size()],
                                    step_scales[si / steps.size()], a});
                }
              }
            }
          }
        }
      }
    }
    for (const auto& seed : scene_seeds) {
      for (const auto& v : vehicle_list) {
        if (!s.vehicles.empty() &&
            std::find(s.vehicles.begin(), s.vehicles.end(), v.written) == s.vehicles.end()) {
          continue;
        }
        for (const Combo& k : combos) {
          SweepCase c;
          c.index = spec.cases.size();
          SweepCaseInputs& in = c.inputs;
          in.scene = s.written;
          in.scene_path = s.path;
          in.start_m = s.start_m;
          in.goal_m = s.goal_m;
          in.seed = seed;
          in.vehicle = v.written;
          in.vehicle_path = v.path;
          in.planner = k.planner;
          in.constraints = k.constraints;
          in.penalty = k.penalty;
          in.alpha = k.alpha;
          in.max_step_m = k.step;
          in.max_step_scale = k.scale;
          in.heuristic = k.heuristic;
          in.neighbors = k.neighbors;
          in.sim = spec.sim;
          in.calibrate = spec.calibrate;
          c.canonical = canonical_string(in);
          c.hash = case_hash(c.canonical);
          c.id = hex16(c.hash);
          c.label = make_label(in);
          if (!hashes.insert(c.hash).second) {
            throw InputError(file + ": two cases hash to the same id " + c.id +
                             " (the second: " + c.label + ")");
          }
          spec.cases.push_back(std::move(c));
        }
      }
    }
  }
  return spec;
}

namespace sweep_detail {

std::string format_number(double v) {
  if (v == 0.0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Json inputs_to_json(const SweepCaseInputs& in) {
  const auto opt = [](const auto& o, auto f) -> Json { return o ? Json(f(*o)) : Json(); };
  const auto name = [](auto e) { return std::string(planner::to_string(e)); };
  const auto same = [](auto x) { return x; };
  Json j;
  j["scene"] = in.scene;
  j["start_m"] = opt(in.start_m, same);
  j["goal_m"] = opt(in.goal_m, same);
  j["seed"] = opt(in.seed, same);
  j["vehicle"] = in.vehicle.empty() ? Json() : Json(in.vehicle);
  j["sim"] = in.sim;
  j["planner"] = opt(in.planner, name);
  // Only when set: the inputs of sweeps written before these existed stay the same.
  if (in.constraints) j["constraints"] = name(*in.constraints);
  if (in.penalty) j["penalty"] = name(*in.penalty);
  if (in.calibrate) j["calibrate"] = true;
  j["alpha"] = opt(in.alpha, same);
  j["max_step_m"] = opt(in.max_step_m, same);
  j["max_step_scale"] = opt(in.max_step_scale, same);
  j["heuristic"] = opt(in.heuristic, name);
  j["neighbors"] = opt(in.neighbors, name);
  return j;
}

}  // namespace sweep_detail
}  // namespace groundstar::experiment
