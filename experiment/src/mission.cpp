#include "groundstar/experiment/mission.hpp"

#include <cmath>
#include <sstream>
#include <string_view>
#include <tuple>

#include "groundstar/common/contracts.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"
#include "groundstar/planner/hierarchical.hpp"
#include "groundstar/worlds/point_cloud.hpp"

namespace groundstar::experiment {
namespace {

// "name = value: must be ..." for a number outside its range.
[[noreturn]] void out_of_range(const std::string& name, double value, const std::string& rule) {
  std::ostringstream os;
  os << name << " = " << value << ": " << rule;
  throw InputError(os.str());
}

void check_point(const std::string& name, const Vec3& p) {
  if (!p.allFinite()) {
    std::ostringstream os;
    os << name << " = (" << p.x() << ", " << p.y() << ", " << p.z()
       << "): expected three finite coordinates in metres";
    throw InputError(os.str());
  }
}

void check_positive(const std::string& name, const std::optional<double>& v) {
  if (v && !(std::isfinite(*v) && *v > 0.0)) out_of_range(name, *v, "must be > 0");
}

}  // namespace

planner::MapOptions map_options(const Mission& mission, Progress* progress) {
  planner::MapOptions o;
  o.memory_limit_bytes = mission.memory_limit_bytes;
  o.voxelize.threads = mission.threads;
  o.voxelize.progress = progress;
  return o;
}

planner::PlanResult rescue_unsound(const Mission& mission, planner::PlanResult result,
                                   const PlanMissionOptions& options) {
  if (result.status != planner::PlanStatus::kUnsoundPath ||
      mission.params.planner != planner::PlannerKind::kOctree) {
    return result;
  }
  Mission h = mission;
  h.params.planner = planner::PlannerKind::kHierarchical;
  PlanMissionOptions o;
  o.progress = options.progress;
  o.check = options.check;
  planner::PlanResult r = plan_mission(h, o);
  r.fell_back_to_hierarchical = true;
  return r;
}

planner::PlanResult plan_mission(const Mission& mission, const PlanMissionOptions& options) {
  planner::PlannerParams params = mission.params;
  params.search.progress = options.progress;
  if (params.planner == planner::PlannerKind::kHierarchical) {
    // It voxelises its own corridor and windows: a given map or vehicle is not used.
    return planner::plan_hierarchical(*mission.world, mission.start_m, mission.goal_m,
                                      mission.vehicle.limits, params,
                                      map_options(mission, options.progress), options.check);
  }
  planner::PlanResult r = [&] {
    std::optional<planner::PlanningMap> own_map;
    const planner::PlanningMap* map = options.vehicle ? &options.vehicle->map() : options.map;
    if (!map) {
      own_map.emplace(
          planner::PlanningMap::build(*mission.world, map_options(mission, options.progress)));
      map = &*own_map;
    }
    std::optional<planner::PreparedVehicle> own_vehicle;
    const planner::PreparedVehicle* vehicle = options.vehicle;
    if (!vehicle) {
      planner::PrepareOptions prepare = planner::PrepareOptions::for_plans(params);
      prepare.threads = mission.threads;
      own_vehicle.emplace(*map, mission.vehicle.limits, prepare);
      vehicle = &*own_vehicle;
    }
    // Prepared once: the plan and the body check share its wall cells.
    planner::PlanResult p = planner::plan(*vehicle, mission.start_m, mission.goal_m, params);
    p.stats.footprint_ms = own_vehicle ? vehicle->build_ms() : 0.0;
    p.body = planner::check_plan_body(*vehicle, p);
    return p;
  }();  // a map of its own is released before a rescue builds another
  return options.rescue ? rescue_unsound(mission, std::move(r), options) : r;
}

Mission make_mission(std::shared_ptr<const worlds::World> world, vehicles::VehicleSpec vehicle,
                     const MissionSpec& spec, const SpecNames& names) {
  GS_CHECK(world != nullptr, "make_mission: no world");
  Mission m;
  m.world = std::move(world);
  const worlds::World& w = *m.world;
  m.seed = spec.seed;
  m.threads = spec.threads;
  if (spec.memory_limit_bytes) {
    if (*spec.memory_limit_bytes < (1ull << 20)) {
      out_of_range(names.memory_limit, double(*spec.memory_limit_bytes), "must be at least 1 MiB");
    }
    m.memory_limit_bytes = *spec.memory_limit_bytes;
  }

  m.vehicle = std::move(vehicle);
  if (spec.max_step_m && spec.max_step_scale) {
    throw InputError(names.max_step_m + " and " + names.max_step_scale +
                     ": give one (a step limit, or a factor of the vehicle's)");
  }
  check_positive(names.max_step_m, spec.max_step_m);
  check_positive(names.max_step_scale, spec.max_step_scale);
  if (spec.max_step_m) m.vehicle.limits.max_step_m = *spec.max_step_m;
  if (spec.max_step_scale) m.vehicle.limits.max_step_m *= *spec.max_step_scale;

  planner::PlannerParams& p = m.params;
  p = planner::parse_planner_params(w.planner_yaml, w.source);
  if (spec.planner) p.planner = *spec.planner;
  if (spec.constraints) p.constraints = *spec.constraints;
  if (spec.heuristic) p.search.heuristic = *spec.heuristic;
  if (spec.heuristic_weight) {
    p.search.heuristic_weight =
        planner::check_heuristic_weight(*spec.heuristic_weight, names.heuristic_weight);
  }
  if (spec.penalty) p.search.penalty = *spec.penalty;
  if (spec.heading) p.heading.enabled = *spec.heading;
  if (spec.neighbors) p.neighbors = *spec.neighbors;
  p.threads = spec.threads;
  // One limit for the map and the search's state (each checked on its own).
  if (spec.memory_limit_bytes) p.search.max_bytes = m.memory_limit_bytes;
  for (const auto& [value, name, field] :
       {std::tuple{&spec.coarse_resolution_m, &names.coarse_resolution_m, &p.coarse_resolution_m},
        std::tuple{&spec.corridor_m, &names.corridor_m, &p.corridor_m},
        std::tuple{&spec.window_m, &names.window_m, &p.window_m}}) {
    if (!*value) continue;
    if (!(**value > 0.0 && **value <= planner::kMaxHierarchyLength)) {
      std::ostringstream rule;
      rule << "must be > 0 and at most " << planner::kMaxHierarchyLength << " m";
      out_of_range(*name, **value, rule.str());
    }
    *field = **value;
  }
  if (!spec.planner && p.planner == planner::PlannerKind::kOctree &&
      !planner::single_level_fits(w.grid, m.memory_limit_bytes)) {
    p.planner = planner::PlannerKind::kHierarchical;
    std::ostringstream os;
    const auto& n = w.grid.size_cells;
    os << "a map of " << n[0] << " x " << n[1] << " columns does not fit one level within "
       << names.memory_limit << ": planning coarse-to-fine (" << names.planner << " hierarchical)";
    m.planner_note = os.str();
  }
  if (p.planner == planner::PlannerKind::kHierarchical) {
    (void)planner::coarse_factor(w.grid, p);  // a bad coarse resolution fails here
  }
  if (const auto why = planner::inadmissible_because(p.planner, p.search.heuristic)) {
    m.planner_note += (m.planner_note.empty() ? "" : "; ") + *why;
  }
  if (spec.alpha) {
    if (!(*spec.alpha >= 0.0 && *spec.alpha <= planner::kMaxAlpha)) {
      std::ostringstream rule;
      rule << "must be in [0, " << planner::kMaxAlpha << "]";
      out_of_range(names.alpha, *spec.alpha, rule.str());
    }
    p.search.alpha = *spec.alpha;
  }

  const auto endpoint = [&](const std::optional<Vec3>& given, const std::optional<Vec3>& own,
                            const std::string& name, const char* what) {
    if (given) {
      check_point(name, *given);
      return *given;
    }
    if (own) return *own;
    throw InputError(w.source + ": no " + what + ": give " + name + " or " + what +
                     "_m in the scene");
  };
  m.start_m = endpoint(spec.start_m, w.start_m, names.start_m, "start");
  m.goal_m = endpoint(spec.goal_m, w.goal_m, names.goal_m, "goal");
  return m;
}

Mission make_mission(std::shared_ptr<const worlds::World> world, const MissionSpec& spec,
                     const SpecNames& names) {
  GS_CHECK(world != nullptr, "make_mission: no world");
  const std::string vehicle =
      !spec.vehicle.empty()
          ? spec.vehicle
          : (!world->vehicle.empty() ? world->vehicle : std::string("paper-robot"));
  vehicles::VehicleSpec v = vehicles::resolve_vehicle(vehicle);
  return make_mission(std::move(world), std::move(v), spec, names);
}

Mission load_mission(const MissionSpec& spec, Progress* progress, const SpecNames& names) {
  worlds::LoadOptions lo;
  if (spec.resolution_m) {
    if (!(*spec.resolution_m > 0.0) || !std::isfinite(*spec.resolution_m)) {
      out_of_range(names.resolution_m, *spec.resolution_m, "must be > 0");
    }
    lo.resolution_m = *spec.resolution_m;
  }
  if (spec.up_axis) lo.up_axis = *spec.up_axis;
  worlds::CloudOptions& c = lo.cloud;
  c.min_points = spec.min_points.value_or(c.min_points);
  c.fill_depth_m = spec.fill_depth_m.value_or(c.fill_depth_m);
  c.height_tolerance_m = spec.height_tolerance_m.value_or(c.height_tolerance_m);
  c.voxel_filter_m = spec.voxel_filter_m.value_or(c.voxel_filter_m);
  const auto cloud_name = [&](std::string_view field) -> const std::string& {
    return field == "min_points"           ? names.min_points
           : field == "fill_depth_m"       ? names.fill_depth_m
           : field == "height_tolerance_m" ? names.height_tolerance_m
                                           : names.voxel_filter_m;
  };
  worlds::check_cloud_options(c, [&](const char* field) { return cloud_name(field); });
  if (!worlds::is_point_cloud_file(spec.scene)) {
    const auto refuse = [&](const char* field, bool given) {
      if (!given) return;
      throw InputError(cloud_name(field) +
                       ": only for a point-cloud file (.pcd, .ply, .xyz, "
                       ".las), not '" +
                       files::echo(spec.scene) + "' (a scene file sets it per cloud item)");
    };
    refuse("min_points", spec.min_points.has_value());
    refuse("fill_depth_m", spec.fill_depth_m.has_value());
    refuse("height_tolerance_m", spec.height_tolerance_m.has_value());
    refuse("voxel_filter_m", spec.voxel_filter_m.has_value());
  }
  lo.seed = spec.seed;
  lo.allowed_dirs.assign(spec.allow_dirs.begin(), spec.allow_dirs.end());
  std::shared_ptr<const worlds::World> world;
  {
    ProgressStage stage(progress, "load", 0);
    world = std::make_shared<const worlds::World>(worlds::load_world(spec.scene, lo));
  }
  Mission m = make_mission(std::move(world), spec, names);
  m.up_axis = spec.up_axis;
  m.cloud = lo.cloud;
  return m;
}

sim::SimParams sim_params(const Mission& mission) {
  return sim::parse_sim_params(mission.world->sim_yaml, mission.world->source);
}

sim::MissionReport drive(const Mission& mission, const sim::MissionPath& path,
                         const DriveOptions& options) {
  sim::require_simulable(mission.vehicle);
  const sim::SimParams params = options.params ? *options.params : sim_params(mission);
  vehicles::VehicleSpec vehicle = mission.vehicle;
  if (options.effective_track_m) vehicle.wheels.effective_track_m = *options.effective_track_m;
  sim::SimOutputs outputs = options.outputs;
  if (outputs.replay && !outputs.scene_seed) outputs.scene_seed = mission.seed;
  return sim::run_mission(*mission.world, vehicle, path, params, outputs);
}

}  // namespace groundstar::experiment
