// `groundstar bench scale`: time and memory against world size. The same generated 1024 m
// terrain at 128 .. 4096 cells across (finer cells, same world), from small to large in one
// process. The map is sparse (column runs and an octree), so what it holds grows with the
// surfaces, about the square of the side; a dense grid would grow with the cube.

#include "bench_scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>

#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/common/progress.hpp"
#include "groundstar/common/resources.hpp"
#include "groundstar/planner/planner.hpp"
#include "groundstar/vehicles/vehicle.hpp"
#include "groundstar/worlds/builtin_scenes.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace groundstar::cli {
namespace {

constexpr double kWorldSizeM = 1024.0;   // fixed: only the cell size changes
constexpr double kWorldHeightM = 200.0;  // N * 200 / 1024 cells high
constexpr const char* kVehicle = "ugv-large";
constexpr double kSnapCells = 2.0;  // start/goal snap tolerance, in cells (at least 1 m)

struct ScaleRow {
  int size = 0;  // cells across
  double resolution_m = 0.0;
  std::int32_t cells_high = 0;
  double voxelize_ms = 0.0, octree_ms = 0.0;  // medians
  std::size_t column_runs = 0, surface_bytes = 0, octree_bytes = 0;
  std::size_t leaves = 0, internal_nodes = 0;
  double dense_bytes = 0.0;  // one bit per cell
  std::string status;        // planner status, or "error" when the plan threw
  std::string error;
  bool fell_back_to_grid = false;
  double footprint_ms = 0.0, search_ms = 0.0;  // medians
  std::uint64_t expanded = 0;
  double path_length_m = 0.0;
  std::size_t rss_bytes = 0;       // process, right after building the map
  std::size_t peak_rss_bytes = 0;  // process, so far (after the plan)

  std::size_t map_bytes() const { return surface_bytes + octree_bytes; }
};

// Hands freed memory back to the system, so the next size's RSS is its own.
void release_free_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

ScaleRow run_size(int n, const ScaleBenchArgs& args, const vehicles::VehicleSpec& vehicle,
                  Progress* progress) {
  worlds::TerrainSceneSpec spec;
  spec.size_m = kWorldSizeM;
  spec.resolution_m = kWorldSizeM / n;
  spec.height_m = kWorldHeightM;
  spec.seed = args.seed;
  const worlds::World world = worlds::make_terrain_scene(spec);

  ScaleRow row;
  row.size = n;
  row.resolution_m = spec.resolution_m;
  row.cells_high = world.grid.size_cells[2];
  row.dense_bytes = double(world.grid.size_cells[0]) * double(world.grid.size_cells[1]) *
                    double(world.grid.size_cells[2]) / 8.0;

  planner::PlannerParams params;
  params.threads = args.threads;
  params.search.progress = progress;
  // The scene's start and goal lie on the mesh; on coarse cells the voxelised surface is up
  // to a cell above them, so they may snap up to two cells (never less than the default).
  params.snap_tolerance_m = std::max(params.snap_tolerance_m, kSnapCells * spec.resolution_m);
  std::vector<double> voxelize, octree, footprint, search;
  for (int i = 0; i < args.repeat; ++i) {
    planner::MapOptions mo;
    mo.voxelize.threads = args.threads;
    mo.voxelize.progress = progress;
    {
      const planner::PlanningMap map = planner::PlanningMap::build(world, mo);
      row.rss_bytes = current_rss_bytes();
      voxelize.push_back(map.voxelize_ms());
      octree.push_back(map.octree_ms());
      row.column_runs = map.surfaces().run_count();
      row.surface_bytes = map.surfaces().memory_bytes();
      row.octree_bytes = map.octree().memory_bytes();
      row.leaves = map.octree().leaf_count();
      row.internal_nodes = map.octree().internal_count();
      try {
        const planner::PlanResult r =
            planner::plan(map, *world.start_m, *world.goal_m, vehicle.limits, params);
        row.status = std::string(planner::to_string(r.status));
        row.error.clear();
        row.fell_back_to_grid = r.fell_back_to_grid;
        row.expanded = r.stats.expanded;
        row.path_length_m = r.status == planner::PlanStatus::kOk ? r.path.length_m : 0.0;
        footprint.push_back(r.stats.footprint_ms);
        search.push_back(r.stats.search_ms);
      } catch (const InputError& e) {  // e.g. no cell to stand on near the start this coarse
        row.status = "error";
        row.error = e.what();
      }
      // getrusage's high-water mark can lag /proc's current RSS by a few pages' worth of
      // counters; the peak is never below what was seen.
      row.peak_rss_bytes = std::max({peak_rss_bytes(), current_rss_bytes(), row.rss_bytes});
    }  // the map is released here, before the next repeat or size
    release_free_memory();
  }
  row.voxelize_ms = median(voxelize);
  row.octree_ms = median(octree);
  row.footprint_ms = median(footprint);
  row.search_ms = median(search);
  return row;
}

// Growth exponent of q from side n1 to n2: q ~ n^e. NaN when not measurable.
double exponent(double q1, double q2, int n1, int n2) {
  if (!(q1 > 0.0) || !(q2 > 0.0) || n1 == n2) return std::nan("");
  return std::log(q2 / q1) / std::log(double(n2) / double(n1));
}

std::string bytes(double b) { return format_bytes(b); }

constexpr const char* kHeaderFormat =
    "%6s %8s %6s %9s %9s %11s %11s %10s %11s %11s %11s %11s  %-14s %10s %10s %9s\n";

void print_table(const std::vector<ScaleRow>& rows) {
  std::printf(kHeaderFormat, "side", "cell [m]", "high", "vox [ms]", "oct [ms]", "col runs",
              "leaves", "internal", "map", "dense", "RSS", "peak RSS", "status", "search[ms]",
              "expanded", "path [m]");
  for (const ScaleRow& r : rows) {
    std::printf(
        "%6d %8.4f %6d %9.1f %9.2f %11zu %11zu %10zu %11s %11s %11s %11s  %-14s %10.2f "
        "%10llu %9.1f\n",
        r.size, r.resolution_m, int(r.cells_high), r.voxelize_ms, r.octree_ms, r.column_runs,
        r.leaves, r.internal_nodes, bytes(double(r.map_bytes())).c_str(),
        bytes(r.dense_bytes).c_str(), bytes(double(r.rss_bytes)).c_str(),
        bytes(double(r.peak_rss_bytes)).c_str(), r.status.c_str(), r.search_ms,
        static_cast<unsigned long long>(r.expanded), r.path_length_m);
  }
  if (rows.size() < 2) return;
  const ScaleRow &a = rows[rows.size() - 2], &b = rows.back();
  const auto e = [&](double q1, double q2) {
    const double x = exponent(q1, q2, a.size, b.size);
    char buf[32];
    if (std::isnan(x)) {
      std::snprintf(buf, sizeof buf, "-");
    } else {
      std::snprintf(buf, sizeof buf, "%.2f", x);
    }
    return std::string(buf);
  };
  std::printf("growth exponent e (q ~ side^e) from %d to %d: log(q2/q1) / log(%d/%d)\n", a.size,
              b.size, b.size, a.size);
  std::printf(
      kHeaderFormat, "e", "", e(a.cells_high, b.cells_high).c_str(),
      e(a.voxelize_ms, b.voxelize_ms).c_str(), e(a.octree_ms, b.octree_ms).c_str(),
      e(double(a.column_runs), double(b.column_runs)).c_str(),
      e(double(a.leaves), double(b.leaves)).c_str(),
      e(double(a.internal_nodes), double(b.internal_nodes)).c_str(),
      e(double(a.map_bytes()), double(b.map_bytes())).c_str(),
      e(a.dense_bytes, b.dense_bytes).c_str(), e(double(a.rss_bytes), double(b.rss_bytes)).c_str(),
      e(double(a.peak_rss_bytes), double(b.peak_rss_bytes)).c_str(), "",
      e(a.search_ms, b.search_ms).c_str(), e(double(a.expanded), double(b.expanded)).c_str(),
      e(a.path_length_m, b.path_length_m).c_str());
  std::printf(
      "surface-bound quantities (col runs, leaves, map) should grow ~2; a dense grid grows 3\n");
  std::printf(
      "sparse vs dense at %d: map %s, a dense grid of one bit per cell %s (%.3gx the map)\n",
      b.size, bytes(double(b.map_bytes())).c_str(), bytes(b.dense_bytes).c_str(),
      b.map_bytes() > 0 ? b.dense_bytes / double(b.map_bytes()) : 0.0);
}

nlohmann::json row_to_json(const ScaleRow& r, const ScaleBenchArgs& args) {
  nlohmann::json j = {{"size_cells", r.size},
                      {"resolution_m", r.resolution_m},
                      {"cells_high", r.cells_high},
                      {"world_size_m", kWorldSizeM},
                      {"world_height_m", kWorldHeightM},
                      {"vehicle", kVehicle},
                      {"seed", args.seed},
                      {"threads", args.threads},
                      {"repeat", args.repeat},
                      {"voxelize_ms", r.voxelize_ms},
                      {"octree_ms", r.octree_ms},
                      {"column_runs", r.column_runs},
                      {"surface_bytes", r.surface_bytes},
                      {"octree_bytes", r.octree_bytes},
                      {"map_bytes", r.map_bytes()},
                      {"dense_bytes", r.dense_bytes},
                      {"leaves", r.leaves},
                      {"internal_nodes", r.internal_nodes},
                      {"status", r.status},
                      {"fell_back_to_grid", r.fell_back_to_grid},
                      {"footprint_ms", r.footprint_ms},
                      {"search_ms", r.search_ms},
                      {"expanded", r.expanded},
                      {"path_length_m", r.path_length_m},
                      {"rss_after_build_bytes", r.rss_bytes},
                      {"peak_rss_bytes", r.peak_rss_bytes}};
  if (!r.error.empty()) j["error"] = r.error;
  return j;
}

}  // namespace

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    out.push_back(text.substr(pos, end - pos));
    if (end == text.size()) return out;
    pos = end + 1;
  }
}

std::vector<int> parse_scale_sizes(const std::string& text) {
  std::vector<int> sizes;
  const auto bad = [&](const std::string& token, const std::string& why) {
    return InputError("--sizes = '" + text + "': " + token + why);
  };
  const std::string range = " is not a power of two in " + std::to_string(kScaleMinSize) + ".." +
                            std::to_string(kScaleMaxSize);
  for (const std::string& token : split_commas(text)) {
    if (token.empty() || token.size() > 5 ||
        token.find_first_not_of("0123456789") != std::string::npos) {
      throw bad("'" + token + "'", range);
    }
    const int n = std::stoi(token);
    if (n < kScaleMinSize || n > kScaleMaxSize || (n & (n - 1)) != 0) throw bad(token, range);
    sizes.push_back(n);
  }
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  return sizes;
}

int run_scale_bench(const ScaleBenchArgs& args) {
  const std::vector<int> sizes = parse_scale_sizes(args.sizes);
  if (args.repeat < 1 || args.repeat > 1000) {
    throw InputError("--repeat = " + std::to_string(args.repeat) + ": must be in 1..1000");
  }
  if (args.threads < 0) {
    throw InputError("--threads = " + std::to_string(args.threads) + ": must be >= 0");
  }
  const vehicles::VehicleSpec vehicle = vehicles::builtin_vehicle(kVehicle);
  Progress progress;  // silent unless a stage runs longer than a second

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf(
      "groundstar bench scale: terrain %.0f m x %.0f m x %.0f m (seed %llu) at N cells across "
      "(cells %.0f/N m), vehicle %s, its start and goal (snapped within %.0f cells), "
      "threads %d%s; timings are medians of %d run%s\n",
      kWorldSizeM, kWorldSizeM, kWorldHeightM, static_cast<unsigned long long>(args.seed),
      kWorldSizeM, kVehicle, kSnapCells, args.threads == 0 ? int(cores) : args.threads,
      args.threads == 0 ? " (all cores)" : "", args.repeat, args.repeat == 1 ? "" : "s");
  std::fflush(stdout);

  std::vector<ScaleRow> rows;
  for (const int n : sizes) {
    rows.push_back(run_size(n, args, vehicle, &progress));
    const ScaleRow& r = rows.back();
    std::fprintf(stderr,
                 "bench scale %d: voxelise %.1f ms, octree %.1f ms, %zu leaves, map %s, %s, "
                 "search %.1f ms\n",
                 r.size, r.voxelize_ms, r.octree_ms, r.leaves, bytes(double(r.map_bytes())).c_str(),
                 r.status.c_str(), r.search_ms);
    if (!r.error.empty()) std::fprintf(stderr, "bench scale %d: %s\n", r.size, r.error.c_str());
  }
  print_table(rows);

  if (!args.json.empty()) {
    nlohmann::json out = nlohmann::json::array();
    for (const ScaleRow& r : rows) out.push_back(row_to_json(r, args));
    write_file_atomic(args.json, out.dump(1) + "\n");
  }
  return kExitOk;
}

}  // namespace groundstar::cli
