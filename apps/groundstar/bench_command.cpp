// `groundstar bench paper`: the paper's Table 1 on the built-in scenarios, with our figures
// beside the paper's. Medians over --repeat runs; one process, so ratios are comparable.

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "bench_render.hpp"
#include "bench_scale.hpp"
#include "bench_sim.hpp"
#include "commands.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/experiment/json.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"
#include "mission.hpp"

namespace groundstar::cli {
namespace {

// Medians of more runs than this change nothing; a typo (1e9) would run for ever.
constexpr int kMaxBenchRepeat = 1000;

struct BenchArgs {
  std::string suite;
  int repeat = 5;
  std::string json;
  std::string scene = "yard", vehicle;  // bench sim
  bool mkdir = false;
};

struct Setting {
  const char* name;
  planner::Constraints constraints;
  planner::Heuristic heuristic;
  planner::NeighborMode neighbors;
  double alpha;
};

// The paper's alpha: the sweep `paper-alpha` (docs/penalty-study.md) finds every route of
// both planners on both layouts (seeds 1-12) off the tall boxes for alpha in [0.5, 2], and
// S2's through a low box; below 0.5 the octree's routes float over tall boxes' corners.
constexpr double kPaperAlpha = 1.0;

struct Record {
  std::string scene, setting;
  planner::Constraints constraints = planner::Constraints::kHard;
  double alpha = 0.0;
  planner::PlannerKind planner;
  planner::PlanStats stats;  // medians of the timings
  double length_m = 0, raw_length_m = 0, resolution_m = 0;
  std::size_t climbs = 0;
  planner::PlanStatus status = planner::PlanStatus::kNoPath;
  bool fell_back = false;
};

// Each repetition builds the map afresh, so the octree's build time is a median too (the
// paper counts it in the total).
Record run(const std::string& scene, const worlds::World& world,
           const vehicles::VehicleSpec& vehicle, const Setting& setting, planner::PlannerKind kind,
           int repeat) {
  planner::PlannerParams p;
  p.planner = kind;
  p.constraints = setting.constraints;
  p.search.alpha = setting.alpha;
  p.search.heuristic = setting.heuristic;
  p.neighbors = setting.neighbors;
  std::vector<double> build, search, total;
  planner::PlanResult last;
  double resolution_m = world.grid.resolution_m;
  for (int i = 0; i < repeat; ++i) {
    planner::MapOptions mo;
    mo.octree = kind == planner::PlannerKind::kOctree;
    const auto map = planner::PlanningMap::build(world, mo);
    last = planner::plan(map, *world.start_m, *world.goal_m, vehicle.limits, p);
    build.push_back(last.stats.build_ms);
    search.push_back(last.stats.search_ms);
    total.push_back(last.stats.total_ms);
  }
  Record r;
  r.scene = scene;
  r.setting = setting.name;
  r.constraints = setting.constraints;
  r.alpha = setting.alpha;
  r.planner = kind;
  r.stats = last.stats;
  r.stats.build_ms = median(build);
  r.stats.search_ms = median(search);
  r.stats.total_ms = median(total);
  r.length_m = last.path.length_m;
  r.raw_length_m = last.raw_length_m;
  r.resolution_m = resolution_m;
  r.climbs = last.path.climbs.size();
  r.status = last.status;
  r.fell_back = last.fell_back_to_grid;
  return r;
}

void print_table(const std::vector<Record>& recs, const std::string& setting) {
  // recs for this setting in order: s1 grid, s1 octree, s2 grid, s2 octree
  std::vector<const Record*> r;
  for (const auto& x : recs) {
    if (x.setting == setting) r.push_back(&x);
  }
  if (r.size() != 4) return;
  const Record &g1 = *r[0], &o1 = *r[1], &g2 = *r[2], &o2 = *r[3];
  std::printf("\nTable 1, settings '%s'\n", setting.c_str());
  std::printf("%-22s %10s %10s | %10s %10s | %8s %8s\n", "", "A* S1", "A* S2", "Oct S1", "Oct S2",
              "A*/Oct S1", "A*/Oct S2");
  // Ratio columns: kSearch compares two searches, so only where both found a path (a failed
  // search's time says nothing); kAlways compares what exists either way (the structures).
  enum class Ratio { kNone, kSearch, kAlways };
  const auto ok = [](const Record& x) { return x.status == planner::PlanStatus::kOk; };
  const bool has[4] = {ok(g1), ok(g2), ok(o1), ok(o2)};
  const bool found1 = has[0] && has[2], found2 = has[1] && has[3];
  const auto ratio_cell = [](bool shown, double num, double den) {
    if (shown && den > 0) {
      std::printf(" %8.1fx", num / den);
    } else {
      std::printf(" %9s", "n/a");
    }
  };
  // Figures of a path print as "-" for a planner that found none (not as a length of 0).
  const auto row = [&](const char* name, double a, double b, double c, double d, Ratio ratio,
                       bool of_path = false) {
    std::printf("%-22s", name);
    const double v[4] = {a, b, c, d};
    for (int i = 0; i < 4; ++i) {
      if (i == 2) std::printf(" |");
      if (of_path && !has[i]) {
        std::printf(" %10s", "-");
      } else {
        std::printf(" %10.2f", v[i]);
      }
    }
    if (ratio != Ratio::kNone) {
      const bool always = ratio == Ratio::kAlways;
      std::printf(" |");
      ratio_cell(always || found1, a, c);
      ratio_cell(always || found2, b, d);
    }
    std::printf("\n");
  };
  row("Path length [m]", g1.length_m, g2.length_m, o1.length_m, o2.length_m, Ratio::kNone, true);
  row("Path length [cells]", g1.length_m / g1.resolution_m, g2.length_m / g2.resolution_m,
      o1.length_m / o1.resolution_m, o2.length_m / o2.resolution_m, Ratio::kNone, true);
  row("Raw length [cells]", g1.raw_length_m / g1.resolution_m, g2.raw_length_m / g2.resolution_m,
      o1.raw_length_m / o1.resolution_m, o2.raw_length_m / o2.resolution_m, Ratio::kNone, true);
  row("Comp. time [ms]", g1.stats.total_ms, g2.stats.total_ms, o1.stats.total_ms, o2.stats.total_ms,
      Ratio::kSearch);
  row("  build [ms]", g1.stats.build_ms, g2.stats.build_ms, o1.stats.build_ms, o2.stats.build_ms,
      Ratio::kNone);
  row("  search [ms]", g1.stats.search_ms, g2.stats.search_ms, o1.stats.search_ms,
      o2.stats.search_ms, Ratio::kSearch);
  row("Structure [KiB]", double(g1.stats.structure_bytes) / 1024.0,
      double(g2.stats.structure_bytes) / 1024.0, double(o1.stats.structure_bytes) / 1024.0,
      double(o2.stats.structure_bytes) / 1024.0, Ratio::kAlways);
  row("Search memory [KiB]", double(g1.stats.search_bytes) / 1024.0,
      double(g2.stats.search_bytes) / 1024.0, double(o1.stats.search_bytes) / 1024.0,
      double(o2.stats.search_bytes) / 1024.0, Ratio::kSearch);
  row("Expanded", double(g1.stats.expanded), double(g2.stats.expanded), double(o1.stats.expanded),
      double(o2.stats.expanded), Ratio::kSearch);
  row("Expansions/s [M]", double(g1.stats.expanded) / g1.stats.search_ms / 1e3,
      double(g2.stats.expanded) / g2.stats.search_ms / 1e3,
      double(o1.stats.expanded) / o1.stats.search_ms / 1e3,
      double(o2.stats.expanded) / o2.stats.search_ms / 1e3, Ratio::kNone);
  row("Nodes (cells/leaves)", double(g1.stats.leaves), double(g2.stats.leaves),
      double(o1.stats.leaves), double(o2.stats.leaves), Ratio::kNone);
  row("Climbs", double(g1.climbs), double(g2.climbs), double(o1.climbs), double(o2.climbs),
      Ratio::kNone, true);
  row("Fell back to grid", 0, 0, o1.fell_back, o2.fell_back, Ratio::kNone);
  row("Found a path", has[0], has[1], has[2], has[3], Ratio::kNone);
  std::printf("%-22s %10.1f %10.1f | %10.1f %10.1f\n", "Paper: length [m]", 121.5, 125.0, 122.0,
              124.0);
  std::printf("%-22s %10.1f %10.1f | %10.1f %10.1f | %8.1fx %8.1fx\n", "Paper: time [ms]", 927.7,
              7495.0, 68.4, 661.0, 927.7 / 68.4, 7495.0 / 661.0);
  std::printf("%-22s %10.1f %10.1f | %10.1f %10.1f | %8.1fx %8.1fx\n", "Paper: memory [kB]", 8192.0,
              8192.0, 367.4, 608.7, 8192.0 / 367.4, 8192.0 / 608.7);
}

int run_paper(const BenchArgs& args) {
  if (args.repeat < 1)
    throw InputError("--repeat = " + std::to_string(args.repeat) + ": must be >= 1");
  const Setting settings[] = {
      {"ours", planner::Constraints::kHard, planner::Heuristic::kEuclidean,
       planner::NeighborMode::kComplete, 1.0},
      {"paper", planner::Constraints::kSoft, planner::Heuristic::kManhattan,
       planner::NeighborMode::kPaper, kPaperAlpha},
      {"soft", planner::Constraints::kSoft, planner::Heuristic::kEuclidean,
       planner::NeighborMode::kComplete, kPaperAlpha},
  };
  std::vector<Record> recs;
  for (const Setting& setting : settings) {
    for (const char* scene : {"paper-s1", "paper-s2"}) {
      const worlds::World world = worlds::builtin_scene(scene);
      const auto vehicle = vehicles::resolve_vehicle(world.vehicle);
      for (auto kind : {planner::PlannerKind::kGrid, planner::PlannerKind::kOctree}) {
        recs.push_back(run(scene, world, vehicle, setting, kind, args.repeat));
        const Record& r = recs.back();
        char length[32] = "";
        if (r.status == planner::PlanStatus::kOk) {
          std::snprintf(length, sizeof length, "%.2f m, ", r.length_m);
        }
        std::fprintf(stderr, "bench %s %s %-6s: %s, %stotal %.3f ms\n", setting.name, scene,
                     std::string(planner::to_string(kind)).c_str(),
                     std::string(planner::to_string(r.status)).c_str(), length, r.stats.total_ms);
      }
    }
  }
  std::printf(
      "groundstar bench paper: medians of %d runs; settings 'ours' = hard constraints, euclidean"
      " heuristic, complete neighbours, alpha 1; 'paper' = soft constraints (the height penalty"
      " alone), manhattan, 26-probe neighbours, alpha %g; 'soft' = soft constraints with ours'"
      " heuristic and neighbours; priority penalty, vehicle paper-robot\n",
      args.repeat, kPaperAlpha);
  for (const Setting& s : settings) print_table(recs, s.name);
  if (!args.json.empty()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : recs) {
      nlohmann::json j = {{"scene", r.scene},
                          {"planner", std::string(planner::to_string(r.planner))},
                          {"settings", r.setting},
                          {"constraints", std::string(planner::to_string(r.constraints))},
                          {"alpha", r.alpha},
                          {"status", std::string(planner::to_string(r.status))},
                          {"path_length_m", r.length_m},
                          {"path_length_cells", r.length_m / r.resolution_m},
                          {"raw_path_length_m", r.raw_length_m},
                          {"climbs", r.climbs},
                          {"fell_back_to_grid", r.fell_back},
                          {"repeat", args.repeat}};
      j["stats"] = experiment::stats_to_json(r.stats);
      for (auto& [k, v] : j["stats"].items()) j[k] = v;  // flat copies for table tools
      out.push_back(j);
    }
    write_file_atomic(args.json, out.dump(1) + "\n");
  }
  return kExitOk;
}

}  // namespace

Runner add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  auto scale = std::make_shared<ScaleBenchArgs>();
  auto cloud = std::make_shared<CloudBenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench",
                                     "Benchmarks (paper: the paper's Table 1; sim: simulation "
                                     "real-time factor; render: frames/s; scale: time and "
                                     "memory against world size; cloud: reading and "
                                     "voxelising a point cloud; octomap: the same for an "
                                     "OctoMap)");
  cmd->add_option("suite", args->suite,
                  "Benchmark suite: paper | sim | render | scale | cloud | octomap")
      ->required();
  CLI::Option* repeat = cmd->add_option("--repeat", args->repeat,
                                        "Runs per case; the median is reported (scale: default 1)")
                            ->check(CLI::Range(1, kMaxBenchRepeat));
  cmd->add_option("--json", args->json, "Write one record per case to FILE");
  add_mkdir_flag(*cmd, args->mkdir);
  cmd->add_option("--scene", args->scene, "bench sim/render: the mission's scene (default yard)");
  cmd->add_option("--vehicle", args->vehicle,
                  "bench sim/render: the vehicle (default: the scene's)");
  cmd->add_option("--sizes", scale->sizes,
                  "bench scale: cells across, powers of two in 16..8192 (default "
                  "128,256,512,1024,2048,4096)");
  cmd->add_option("--threads", scale->threads, "bench scale: threads (default 0: all cores)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--seed", scale->seed, "bench scale: seed of the terrain (default 1)")
      ->check(seed_validator());
  cmd->add_flag("--levels", scale->levels,
                "bench scale: kilometre worlds at fine cells, one level against coarse-to-fine "
                "(--scenes, --resolutions, --vehicle)");
  cmd->add_option("--scenes", scale->scenes,
                  "bench scale --levels: comma-separated scenes (default terrain-1km,town-1km)");
  cmd->add_option("--resolutions", scale->resolutions,
                  "bench scale --levels: comma-separated cell sizes in metres (default "
                  "0.2,0.1,0.05)");
  cmd->add_option("--points", cloud->points, "bench cloud: points (default 10000000)");
  cmd->add_option("--size-m", cloud->size_m, "bench cloud: the square's side in m (default 1000)");
  CLI::Option* resolution = cmd->add_option("--resolution", cloud->resolution_m,
                                            "bench cloud, octomap: cell size in m (default 0.1)");
  auto octomap = std::make_shared<OctoMapBenchArgs>();
  cmd->add_option("--leaves", octomap->leaves,
                  "bench octomap: about this many occupied leaves (default 10000000)");
  return [args, scale, cloud, octomap, resolution, repeat]() {
    if (!args->json.empty()) {  // checked here for every suite, before any work
      OutputPlan outputs(args->mkdir);
      outputs.add_input(args->scene);
      if (!args->vehicle.empty()) outputs.add_input(args->vehicle);
      outputs.add_output(args->json, "--json");
    }
    if (args->suite == "paper") return run_paper(*args);
    if (args->suite == "sim") {
      return run_sim_bench({args->scene, args->vehicle, args->repeat, args->json});
    }
    if (args->suite == "render") return run_render_bench({args->scene, args->vehicle, args->json});
    if (args->suite == "scale") {
      ScaleBenchArgs a = *scale;
      a.repeat = repeat->count() > 0 ? args->repeat : 1;
      a.json = args->json;
      if (a.levels) {
        if (!args->vehicle.empty()) a.vehicle = args->vehicle;
        return run_levels_bench(a);
      }
      return run_scale_bench(a);
    }
    if (args->suite == "cloud") {
      CloudBenchArgs a = *cloud;
      a.threads = scale->threads;
      a.seed = scale->seed;
      a.json = args->json;
      return run_cloud_bench(a);
    }
    if (args->suite == "octomap") {
      OctoMapBenchArgs a = *octomap;
      if (resolution->count() > 0) a.resolution_m = cloud->resolution_m;
      a.threads = scale->threads;
      a.seed = scale->seed;
      a.json = args->json;
      return run_octomap_bench(a);
    }
    throw InputError("bench suite '" + args->suite +
                     "': unknown (known: paper, sim, render, scale, cloud, octomap)");
  };
}

}  // namespace groundstar::cli
