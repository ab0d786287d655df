// `groundstar bench cloud`: how long a large point cloud takes to read and voxelise, and the
// memory it needs (issue 23's target: 10 M points over 1 km^2 at 0.1 m in < 10 s, < 2 GiB).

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
#include "groundstar/worlds/point_cloud.hpp"
#include "groundstar/worlds/scene.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::cli {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// Rolling ground (a few metres of relief) seen from above at uniform random positions.
void write_terrain_cloud(const std::filesystem::path& file, const CloudBenchArgs& a) {
  SplitMix64 rng(a.seed);
  const auto unit = [&] { return double(rng.next() >> 11) * 0x1.0p-53; };
  std::vector<Eigen::Vector3f> points(a.points);
  for (auto& p : points) {
    const double x = unit() * a.size_m, y = unit() * a.size_m;
    const double z =
        3.0 * std::sin(x / 37.0) * std::cos(y / 53.0) + 0.5 * std::sin(x / 5.3 + y / 7.1);
    p = Eigen::Vector3f(float(x), float(y), float(z));
  }
  worlds::write_pcd(file, points);
}

}  // namespace

int run_cloud_bench(const CloudBenchArgs& a) {
  if (a.points < 1 || a.points > worlds::kMaxCloudPoints) {
    throw InputError("--points = " + std::to_string(a.points) + ": must be from 1 to " +
                     std::to_string(worlds::kMaxCloudPoints));
  }
  if (!(a.size_m > 0.0 && a.size_m <= 20000.0) ||
      !(a.resolution_m > 0.0 && a.resolution_m <= a.size_m)) {
    throw InputError("bench cloud: --size-m must be in (0, 20000] and --resolution in (0, size]");
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("gs_bench_cloud_" + std::to_string(::getpid()) + ".pcd");
  const TempFileGuard guard(file);  // removed however the run ends
  const Clock::time_point g0 = Clock::now();
  write_terrain_cloud(file, a);
  const double generate_s = seconds_since(g0);
  const std::uintmax_t bytes = std::filesystem::file_size(file);
  std::printf(
      "cloud    %llu points over %g x %g m (%.1f MiB binary PCD, written in %.1f s); "
      "read and voxelised at %g m in a child process\n",
      static_cast<unsigned long long>(a.points), a.size_m, a.size_m, double(bytes) / (1 << 20),
      generate_s, a.resolution_m);
  std::fflush(stdout);
  const json row = in_child([&] {
    const Clock::time_point t0 = Clock::now();
    worlds::PointCloud cloud =
        worlds::read_point_cloud(file, files::Reach::of_file(file), file.string());
    worlds::World w;
    w.source = file.string();
    w.add_points(cloud.points, file.string());
    cloud = {};
    w.grid = worlds::fit_grid(w.geometry_bounds(), a.resolution_m, 1.0, w.source);
    const double load_s = seconds_since(t0);
    const Clock::time_point t1 = Clock::now();
    worlds::VoxelizeOptions vo;
    vo.threads = a.threads;
    const worlds::ColumnOccupancy columns = worlds::voxelize_columns(w, vo);
    const double voxelize_s = seconds_since(t1);
    return json{{"status", "ok"},
                {"points", w.points.size()},
                {"columns", std::uint64_t(columns.nx()) * std::uint64_t(columns.ny())},
                {"runs", columns.run_count()},
                {"load_s", load_s},
                {"voxelize_s", voxelize_s},
                {"total_s", load_s + voxelize_s},
                {"peak_rss_bytes", std::max(peak_rss_bytes(), current_rss_bytes())}};
  });
  if (child_failed(row, "cloud")) return kExitMissionFailed;
  const double total = row["total_s"].get<double>();
  const double peak = double(row["peak_rss_bytes"].get<std::uint64_t>());
  std::printf(
      "cloud    read %.2f s, voxelise %.2f s (%llu columns, %llu runs): %.2f s, peak RSS %s\n",
      row["load_s"].get<double>(), row["voxelize_s"].get<double>(),
      static_cast<unsigned long long>(row["columns"].get<std::uint64_t>()),
      static_cast<unsigned long long>(row["runs"].get<std::uint64_t>()), total,
      format_bytes(peak).c_str());
  const bool target = a.points == 10'000'000 && a.size_m == 1000.0 && a.resolution_m == 0.1;
  if (target) {
    std::printf("target   < 10 s and < 2 GiB: %s\n",
                total < 10.0 && peak < 2.0 * double(1ull << 30) ? "met" : "missed");
  }
  if (!a.json.empty()) {
    json j = row;
    j["size_m"] = a.size_m;
    j["resolution_m"] = a.resolution_m;
    j["generate_s"] = generate_s;
    j["file_bytes"] = bytes;
    write_file_atomic(a.json, j.dump(1) + "\n");
  }
  return kExitOk;
}

}  // namespace groundstar::cli
