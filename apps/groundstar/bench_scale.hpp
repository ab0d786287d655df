#pragma once
// The scaling benchmark behind `groundstar bench scale`: one generated world at growing
// resolutions, and how time and memory grow with the side.

#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"

namespace groundstar::cli {

struct ScaleBenchArgs {
  /// Cells across, comma-separated powers of two in [16, 8192]; run from small to large.
  std::string sizes = "128,256,512,1024,2048,4096";
  int threads = 0;  // voxelising, octree and footprint mask; 0: all cores
  int repeat = 1;   // timings are medians of this many builds and plans
  std::uint64_t seed = 1;
  std::string json;
  /// --levels: instead of the sizes, these scenes at these cell sizes (metres), one level
  /// against coarse-to-fine, for this vehicle.
  bool levels = false;
  std::string scenes = "terrain-1km,town-1km";
  std::string resolutions = "0.2,0.1,0.05";
  std::string vehicle = "ugv-small";
};

/// "a,b,c" -> {"a", "b", "c"} (an empty text: one empty item), for the comma-separated flags.
std::vector<std::string> split_commas(const std::string& text);

/// Sizes accepted by --sizes.
inline constexpr int kScaleMinSize = 16, kScaleMaxSize = 8192;

/// Parses --sizes: comma-separated powers of two in [16, 8192], returned sorted without
/// duplicates. Throws InputError naming `--sizes` and the bad value.
std::vector<int> parse_scale_sizes(const std::string& text);

/// Builds the 1024 m terrain at each size (1024 / N m cells, 200 m high), plans its mission
/// for ugv-large, prints one row per size and the growth exponents between the last two.
/// A plan that fails is a row, not an error. Returns the exit code.
int run_scale_bench(const ScaleBenchArgs& args);

/// Runs `f` in a child process (so its peak RSS is its own) and returns the JSON it printed;
/// a child that throws is {"status": "error", "error": ...}, one that dies {"status":
/// "crashed", ...}.
nlohmann::json in_child(const std::function<nlohmann::json()>& f);

/// Prints "<label> <status>: <error>" and returns true when an in_child() row is not "ok".
bool child_failed(const nlohmann::json& row, const char* label);

/// Seconds of the steady clock since `t0`.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// bench cloud: a synthetic terrain cloud of `points` points over `size_m` x `size_m` written
/// as a binary PCD, then read and voxelised at `resolution_m` in a child process: the time of
/// each and the peak RSS, against the targets (< 10 s, < 2 GiB for 10 M points over 1 km^2 at
/// 0.1 m).
struct CloudBenchArgs {
  std::uint64_t points = 10'000'000;
  double size_m = 1000.0;
  double resolution_m = 0.1;
  int threads = 0;
  std::uint64_t seed = 1;
  std::string json;
};
int run_cloud_bench(const CloudBenchArgs& args);

/// bench octomap: a .bt of about `leaves` occupied leaves (a rough site, written by our
/// exporter), read and voxelised in a child process: time and peak RSS.
struct OctoMapBenchArgs {
  std::uint64_t leaves = 10'000'000;
  double resolution_m = 0.1;
  int threads = 0;
  std::uint64_t seed = 1;
  std::string json;
};
int run_octomap_bench(const OctoMapBenchArgs& args);

/// bench scale --levels: each scene at each resolution, planned corner to corner by the
/// octree planner (where one level fits the default memory limit) and the hierarchical one,
/// each in a child process: status, load + voxelise + plan wall time, peak RSS, path length.
int run_levels_bench(const ScaleBenchArgs& args);

}  // namespace groundstar::cli
