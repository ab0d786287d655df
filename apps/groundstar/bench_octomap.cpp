// `groundstar bench octomap`: how long a large OctoMap takes to read and voxelise, and the
// memory it needs (issue 23's target: a .bt of 10 M occupied leaves imported in < 5 s).

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_scale.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/common/resources.hpp"
#include "groundstar/common/rng.hpp"
#include "groundstar/common/temp_files.hpp"
#include "groundstar/worlds/octomap.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::cli {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// Solid rolling ground with up to two cells of roughness per column, as a mapped site looks:
// about 1.5 occupied leaves per column survive pruning (measured at 10 M; 1.8 at 0.1 M), so
// `leaves` sets the columns.
worlds::ColumnOccupancy rough_ground(const OctoMapBenchArgs& a) {
  const auto side = std::int32_t(std::ceil(std::sqrt(double(a.leaves) / 1.5)));
  worlds::GridSpec g;
  g.resolution_m = a.resolution_m;
  g.origin_m = Vec3(-0.5 * side * a.resolution_m, -0.5 * side * a.resolution_m, 0.0);
  g.size_cells = {side, side, 64};
  SplitMix64 rng(a.seed);
  std::vector<std::uint32_t> offsets(std::size_t(side) * std::size_t(side) + 1, 0);
  std::vector<worlds::ColumnRun> runs(std::size_t(side) * std::size_t(side));
  for (std::int32_t y = 0; y < side; ++y) {
    for (std::int32_t x = 0; x < side; ++x) {
      const double h = 24.0 + 12.0 * std::sin(x / 370.0) * std::cos(y / 530.0);
      const std::size_t c = std::size_t(y) * std::size_t(side) + std::size_t(x);
      runs[c] = {0, std::uint16_t(h + double(rng.next() % 3)), 0, 0};
      offsets[c + 1] = std::uint32_t(c + 1);
    }
  }
  return worlds::ColumnOccupancy(g, std::move(offsets), std::move(runs));
}

}  // namespace

int run_octomap_bench(const OctoMapBenchArgs& a) {
  if (a.leaves < 1 || a.leaves > 50'000'000) {
    throw InputError("--leaves = " + std::to_string(a.leaves) + ": must be from 1 to 5e7");
  }
  if (!(a.resolution_m >= 0.01 && a.resolution_m <= 10.0)) {
    throw InputError("bench octomap: --resolution must be in [0.01, 10] m");
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("gs_bench_octomap_" + std::to_string(::getpid()) + ".bt");
  const TempFileGuard guard(file);  // removed however the run ends
  const Clock::time_point g0 = Clock::now();
  worlds::write_octomap(file, rough_ground(a));
  const double generate_s = seconds_since(g0);
  const std::uintmax_t bytes = std::filesystem::file_size(file);
  std::printf(
      "octomap  a rough site of about %llu occupied leaves at %g m (%.1f MiB .bt, written in "
      "%.1f s); read and voxelised in a child process\n",
      static_cast<unsigned long long>(a.leaves), a.resolution_m, double(bytes) / (1 << 20),
      generate_s);
  std::fflush(stdout);
  const json row = in_child([&] {
    const Clock::time_point t0 = Clock::now();
    worlds::OctoMap map = worlds::read_octomap(file, files::Reach::of_file(file), file.string());
    worlds::World w;
    w.source = file.string();
    w.blocks = std::move(map.blocks);
    map.blocks = {};
    w.grid = worlds::fit_grid(map.known, map.resolution_m, 0.0, w.source);
    const double read_s = seconds_since(t0);
    const Clock::time_point t1 = Clock::now();
    worlds::VoxelizeOptions vo;
    vo.threads = a.threads;
    const worlds::ColumnOccupancy columns = worlds::voxelize_columns(w, vo);
    const double voxelize_s = seconds_since(t1);
    return json{{"status", "ok"},
                {"nodes", map.nodes},
                {"occupied_leaves", map.occupied_leaves},
                {"free_leaves", map.free_leaves},
                {"blocks", w.blocks.size()},
                {"columns", std::uint64_t(columns.nx()) * std::uint64_t(columns.ny())},
                {"runs", columns.run_count()},
                {"read_s", read_s},
                {"voxelize_s", voxelize_s},
                {"total_s", read_s + voxelize_s},
                {"peak_rss_bytes", std::max(peak_rss_bytes(), current_rss_bytes())}};
  });
  if (child_failed(row, "octomap")) return kExitMissionFailed;
  const double total = row["total_s"].get<double>();
  const double peak = double(row["peak_rss_bytes"].get<std::uint64_t>());
  const auto n = [&](const char* k) {
    return static_cast<unsigned long long>(row[k].get<std::uint64_t>());
  };
  std::printf(
      "octomap  %llu nodes, %llu occupied and %llu free leaves: read %.2f s, voxelise %.2f s "
      "(%llu columns, %llu runs): %.2f s, peak RSS %s\n",
      n("nodes"), n("occupied_leaves"), n("free_leaves"), row["read_s"].get<double>(),
      row["voxelize_s"].get<double>(), n("columns"), n("runs"), total, format_bytes(peak).c_str());
  if (row["occupied_leaves"].get<std::uint64_t>() >= 10'000'000) {
    std::printf("target   10 M occupied leaves imported in < 5 s: %s\n",
                total < 5.0 ? "met" : "missed");
  }
  if (!a.json.empty()) {
    json j = row;
    j["resolution_m"] = a.resolution_m;
    j["generate_s"] = generate_s;
    j["file_bytes"] = bytes;
    write_file_atomic(a.json, j.dump(1) + "\n");
  }
  return kExitOk;
}

}  // namespace groundstar::cli
