#pragma once
// Sweeps (`groundstar sweep`, `groundstar.sweep` in Python): many missions from one YAML
// file, crossed, run in parallel, resumable, shardable, and collected into one table.
//
// A sweep file lists scenes, vehicles, seeds and planner settings; their cross product is the
// list of cases, in a fixed order. Each case has a stable id (a 64-bit hash of a canonical
// string of its inputs), so a case's result file `DIR/cases/<id>.json` can be found again by a
// rerun (resume), by another shard, or by `sweep merge`.

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "groundstar/planner/planner.hpp"

namespace groundstar::experiment {

/// What one case runs. Unset optionals take the scene's (or the CLI's) default.
struct SweepCaseInputs {
  std::string scene;       // as written in the sweep file: a built-in name or a relative path
  std::string scene_path;  // what load_world gets: the built-in name or the resolved path
  // From a scene entry {scene, start_m, goal_m}: endpoints (metres) for a mesh, or
  // overriding a scene's.
  std::optional<std::array<double, 3>> start_m, goal_m;
  std::optional<std::uint64_t> seed;  // generated scenes only (paper-s1, paper-s2, terrain-1km)
  std::string vehicle;                // as written; empty: the scene's vehicle
  std::string vehicle_path;           // the built-in name or the resolved file path
  std::optional<planner::PlannerKind> planner;
  std::optional<planner::Constraints> constraints;
  std::optional<planner::PenaltyMode> penalty;
  std::optional<double> alpha;
  std::optional<double> max_step_m;      // overrides the vehicle's limit
  std::optional<double> max_step_scale;  // multiplies the vehicle's limit (exclusive with it)
  std::optional<planner::Heuristic> heuristic;
  std::optional<planner::NeighborMode> neighbors;
  bool sim = true;  // plan and simulate; false: plan only
  /// Measure the vehicle's physical step limit (groundstar calibrate, steps only; once per
  /// vehicle) and count the planned climbs above it.
  bool calibrate = false;
};

struct SweepCase {
  std::size_t index = 0;   // position in the sweep's fixed order
  std::uint64_t hash = 0;  // FNV-1a 64 of `canonical`, then the MurmurHash3 finaliser
  std::string id;          // `hash` as 16 hex digits
  std::string label;       // readable: "step:0.05 ugv-small alpha=1"
  std::string canonical;   // the inputs, one "key=value" line each
  SweepCaseInputs inputs;
};

struct SweepSpec {
  std::string file;
  std::string name;
  bool sim = true;
  bool calibrate = false;
  std::vector<SweepCase> cases;
  /// Folders besides the sweep's own that its files (and its scenes' files) may lie in.
  std::vector<std::string> allow_dirs;
};

/// Most cases one sweep may have, counted before any is made: the largest study here has
/// 704; 10^5 cases of a minute each are ten weeks of a 10-core machine. (10^6 cases held
/// 3.7 GB of case records before the first ran.)
inline constexpr std::size_t kMaxSweepCases = 100'000;

/// Parses and checks a sweep file (or, when no such file exists, the built-in sweep of that
/// name) and expands its cases; resolves every scene and vehicle (built-in names, files
/// relative to the sweep file) up front. Throws InputError naming the file, the field and
/// the value for anything wrong, before any case runs.
/// Files the sweep names must lie in its folder or one of `allow_dirs`.
[[nodiscard]] SweepSpec load_sweep_file(const std::string& file,
                                        const std::vector<std::string>& allow_dirs = {});

/// The same for the text of a sweep file (YAML, or JSON); `file` names it in messages and
/// its folder is the base of relative paths and the sweep's own reach.
[[nodiscard]] SweepSpec load_sweep_text(const std::string& text, const std::string& file,
                                        const std::vector<std::string>& allow_dirs = {});

/// Built-in sweeps (experiment/sweeps/*.yaml, compiled in): name and YAML text.
const std::vector<std::pair<std::string_view, std::string_view>>& builtin_sweep_yaml();
std::vector<std::string> builtin_sweep_names();

/// FNV-1a, 64 bits.
std::uint64_t fnv1a64(std::string_view text);

/// --shard K/N: 0 <= K < N.
struct SweepShard {
  std::uint64_t k = 0, n = 1;
  bool contains(std::uint64_t hash) const { return hash % n == k; }
};
/// Parses "K/N". Throws InputError naming --shard and the value.
SweepShard parse_shard(const std::string& text);

/// How run_sweep runs and reports.
struct SweepOptions {
  std::string out;  ///< output directory: new, empty, or holding this sweep (resumed)
  int jobs = 0;     ///< cores to use, one case per core at a time; 0: every core
  SweepShard shard;
  /// Drive the N worst simulated cases again and render their replays (`DIR/replays/<id>.mp4`;
  /// needs ffmpeg); 0: none.
  std::size_t replays = 0;
  int replay_width = 1280, replay_height = 720;
  bool quiet = false;         ///< no progress on stderr
  bool make_parents = false;  ///< create `out`'s missing parent folders
  std::FILE* log = stdout;    ///< the run's report (what ran, the summary table); null: none
};

/// What a sweep run did.
struct SweepRun {
  std::size_t ran = 0, skipped = 0, rerun = 0, errors = 0;
  /// Every case of the sweep with a result in `out` (other shards' too), in case order: the
  /// rows of results.jsonl (records without their timing, after their index).
  std::vector<nlohmann::ordered_json> results;
};

/// Checks the options (replays need a simulating sweep, ffmpeg, a valid size), then runs the
/// sweep's cases (those of the shard) not yet done in options.out, writes results.csv /
/// results.jsonl / timing.csv and the plots for every case with a result there, and prints
/// the summary on options.log. Throws InputError naming the option and the value, or an
/// output folder that is not the sweep's.
[[nodiscard]] SweepRun run_sweep(const SweepSpec& spec, const SweepOptions& options);

/// Merges sweep output directories (shards) into `out`: the cases, results and summary,
/// identical to one local run of the same sweep. Returns the results as run_sweep does.
[[nodiscard]] SweepRun merge_sweeps(const std::vector<std::string>& dirs, const std::string& out,
                                    bool make_parents = false, std::FILE* log = stdout);

}  // namespace groundstar::experiment
