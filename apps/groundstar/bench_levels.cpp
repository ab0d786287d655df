// `groundstar bench scale --levels`: kilometre worlds at the resolutions a step limit needs,
// one level against coarse-to-fine. Each run is a child process of its own, so its peak RSS
// is its own and a run that one level cannot hold does not take the others with it.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_scale.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/common/resources.hpp"
#include "groundstar/planner/hierarchical.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/scene.hpp"

namespace groundstar::cli {
namespace {

using nlohmann::json;

// Single-level runs only where they fit the CLI's default memory limit, as `plan` decides.
constexpr std::uint64_t kSingleLevelLimit = planner::MapOptions{}.memory_limit_bytes;

std::vector<double> parse_resolutions(const std::string& text) {
  std::vector<double> out;
  for (const std::string& token : split_commas(text)) {
    double v = 0.0;
    try {
      std::size_t used = 0;
      v = std::stod(token, &used);
      if (used != token.size()) v = 0.0;
    } catch (const std::exception&) {
      v = 0.0;
    }
    if (!(v >= 0.01 && v <= 10.0)) {
      throw InputError("--resolutions = '" + text + "': '" + token +
                       "' is not a cell size in metres in [0.01, 10]");
    }
    out.push_back(v);
  }
  return out;
}

// One run, in this (child) process: load, voxelise and plan, the wall time of it all.
json run_one(const std::string& scene, double resolution_m, planner::PlannerKind kind,
             const ScaleBenchArgs& args, const vehicles::VehicleSpec& vehicle) {
  const auto t0 = std::chrono::steady_clock::now();
  worlds::LoadOptions lo;
  lo.resolution_m = resolution_m;
  lo.seed = args.seed;
  const worlds::World world = worlds::load_world(scene, lo);
  planner::PlannerParams params = planner::parse_planner_params(world.planner_yaml, world.source);
  params.planner = kind;
  params.threads = args.threads;
  planner::MapOptions mo;
  mo.voxelize.threads = args.threads;
  planner::PlanResult r;
  planner::CheckReport check;
  if (kind == planner::PlannerKind::kHierarchical) {
    r = planner::plan_hierarchical(world, *world.start_m, *world.goal_m, vehicle.limits, params,
                                   mo);
  } else {
    const planner::PlanningMap map = planner::PlanningMap::build(world, mo);
    r = planner::plan(map, *world.start_m, *world.goal_m, vehicle.limits, params);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json j = {{"scene", scene},
            {"resolution_m", resolution_m},
            {"planner", std::string(planner::to_string(kind))},
            {"vehicle", vehicle.name},
            {"status", std::string(planner::to_string(r.status))},
            {"wall_s", wall_s},
            {"voxelize_ms", r.stats.voxelize_ms},
            {"build_ms", r.stats.build_ms},
            {"search_ms", r.stats.search_ms},
            {"expanded", r.stats.expanded},
            {"path_length_m", r.status == planner::PlanStatus::kOk ? r.path.length_m : 0.0},
            {"peak_rss_bytes", peak_rss_bytes()}};
  if (!r.stats.levels.empty()) {
    j["windows"] = r.stats.levels.back().windows;
    j["coarse_resolution_m"] = r.stats.levels.front().resolution_m;
  }
  return j;
}

}  // namespace

// Runs `f` in a child process and returns the JSON it printed; a child that fails or dies
// is a row saying so.
bool child_failed(const nlohmann::json& row, const char* label) {
  if (row.value("status", std::string()) == "ok") return false;
  std::printf("%-8s %s: %s\n", label, row.value("status", std::string("?")).c_str(),
              row.value("error", std::string()).c_str());
  return true;
}

nlohmann::json in_child(const std::function<nlohmann::json()>& f) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("bench scale --levels: pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("bench scale --levels: fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    std::string out;
    try {
      out = f().dump();
    } catch (const std::exception& e) {
      out = json{{"status", "error"}, {"error", e.what()}}.dump();
    }
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t n = ::write(fds[1], out.data() + done, out.size() - done);
      if (n <= 0) break;
      done += std::size_t(n);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, std::size_t(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const json j = json::parse(text, nullptr, false);
  if (!WIFEXITED(status) || j.is_discarded()) {
    return {{"status", "crashed"},
            {"error", WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                          : std::string("no result")}};
  }
  return j;
}

int run_levels_bench(const ScaleBenchArgs& args) {
  const std::vector<double> resolutions = parse_resolutions(args.resolutions);
  const std::vector<std::string> scenes = split_commas(args.scenes);
  const vehicles::VehicleSpec vehicle = vehicles::resolve_vehicle(args.vehicle);
  std::printf(
      "groundstar bench scale --levels: %s at %s m, vehicle %s, one level (octree, where a map "
      "fits %s) against coarse-to-fine (hierarchical); each run a process of its own: load + "
      "voxelise + plan wall time and its peak RSS\n",
      args.scenes.c_str(), args.resolutions.c_str(), vehicle.name.c_str(),
      format_bytes(double(kSingleLevelLimit)).c_str());
  std::printf("%-14s %8s %-13s %-15s %9s %11s %10s %10s %8s %8s\n", "scene", "cell [m]", "planner",
              "status", "wall [s]", "peak RSS", "path [m]", "search[ms]", "windows", "coarse[m]");
  std::fflush(stdout);
  json rows = json::array();
  for (const std::string& scene : scenes) {
    for (const double res : resolutions) {
      for (const auto kind : {planner::PlannerKind::kOctree, planner::PlannerKind::kHierarchical}) {
        json row;
        if (kind == planner::PlannerKind::kOctree) {
          // Whether one level fits is decided from the grid alone, before building anything.
          worlds::LoadOptions lo;
          lo.resolution_m = res;
          lo.seed = args.seed;
          const worlds::GridSpec grid = worlds::load_world(scene, lo).grid;
          if (!planner::single_level_fits(grid, kSingleLevelLimit)) {
            row = {{"scene", scene},
                   {"resolution_m", res},
                   {"planner", "octree"},
                   {"status", "does_not_fit"}};
          }
        }
        if (row.is_null()) {
          row = in_child([&] { return run_one(scene, res, kind, args, vehicle); });
          row["scene"] = scene;
          row["resolution_m"] = res;
          row["planner"] = std::string(planner::to_string(kind));
        }
        // Blank where nothing was measured (a map one level cannot hold, a failed run).
        const auto cell = [&](const char* key, const char* format, double scale = 1.0) {
          if (!row.contains(key)) return std::string("-");
          char buf[32];
          std::snprintf(buf, sizeof buf, format, row[key].get<double>() * scale);
          return std::string(buf);
        };
        const std::string rss = row.contains("peak_rss_bytes")
                                    ? format_bytes(row["peak_rss_bytes"].get<double>())
                                    : std::string("-");
        std::printf("%-14s %8.3f %-13s %-15s %9s %11s %10s %10s %8s %8s\n", scene.c_str(), res,
                    row["planner"].get<std::string>().c_str(),
                    row["status"].get<std::string>().c_str(), cell("wall_s", "%.2f").c_str(),
                    rss.c_str(), cell("path_length_m", "%.1f").c_str(),
                    cell("search_ms", "%.1f").c_str(), cell("windows", "%.0f").c_str(),
                    cell("coarse_resolution_m", "%.3g").c_str());
        if (row.contains("error")) {
          std::fprintf(stderr, "bench scale --levels: %s at %g m: %s\n", scene.c_str(), res,
                       row["error"].get<std::string>().c_str());
        }
        std::fflush(stdout);
        rows.push_back(row);
      }
    }
  }
  if (!args.json.empty()) write_file_atomic(args.json, rows.dump(1) + "\n");
  return kExitOk;
}

}  // namespace groundstar::cli
