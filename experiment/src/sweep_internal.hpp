#pragma once
// Shared between the sweep's parts (spec, run, results); not used elsewhere.

#include <array>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "groundstar/experiment/sweep.hpp"

namespace YAML {
class Node;
}

namespace groundstar::experiment {
/// load_sweep_text for parsed YAML.
SweepSpec load_sweep_yaml(const YAML::Node& root, const std::string& file,
                          const std::vector<std::string>& allow_dirs = {});
}  // namespace groundstar::experiment

namespace groundstar::experiment::sweep_detail {

using Json = nlohmann::ordered_json;

inline constexpr const char* kCaseFormat = "groundstar.sweep.case";
inline constexpr const char* kSweepFormat = "groundstar.sweep";
/// sweep.json's version.
inline constexpr int kIndexVersion = 1;
/// A case record's version. 2: its `plan` is the plan JSON (experiment::plan_to_json, without
/// timing) and `climbs_over_physical` is the record's own; records of version 1 run again.
inline constexpr int kCaseVersion = 2;

/// printf to `log`; nothing when it is null (a caller that wants no report).
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
inline void
say(std::FILE* log, const char* format, ...) {
  if (!log) return;
  va_list args;
  va_start(args, format);
  std::vfprintf(log, format, args);
  va_end(args);
}

/// A member of a (possibly null or absent) object, else null: records are read leniently,
/// since old or partial records may lack fields.
inline const Json& member(const Json& j, const char* key) {
  static const Json null_json;
  if (!j.is_object()) return null_json;
  const auto it = j.find(key);
  return it == j.end() ? null_json : *it;
}

inline std::optional<double> opt_number(const Json& j) {
  if (!j.is_number()) return std::nullopt;
  return j.get<double>();
}

/// A figure of a case's plan, read from its plan JSON by the name results.csv gives it:
/// path_length_m, raw_length_m, climbs (how many), max_climb_m, climbs_over_limit, drops (how
/// many), max_drop_m; fell_back_to_grid, expanded, leaves, structure_bytes, search_bytes (also
/// without a path). Null where the case has no path (or no plan).
Json plan_figure(const Json& record, std::string_view name);

/// Whether a case succeeded: a path and, when it simulated, the goal reached.
inline bool succeeded(const Json& record) {
  if (member(record, "status") != "ok") return false;
  const Json& sim = member(member(record, "inputs"), "sim");
  if (sim.is_boolean() && !sim.get<bool>()) return true;
  return member(member(record, "mission"), "outcome") == "reached";
}

/// Shortest text that reads back as the same double ("0.06", "1", "1e-05"); -0 is "0".
std::string format_number(double v);

/// "x,y,z" with shortest round-trip numbers; "" for none.
std::string point_text(const std::optional<std::array<double, 3>>& p);

/// A case's inputs as written in the sweep (null where unset): the `inputs` of its record.
Json inputs_to_json(const SweepCaseInputs& in);

/// One case as `sweep.json` lists it.
struct IndexEntry {
  std::size_t index = 0;
  std::string id;
  std::string label;
  Json inputs;
};

/// `DIR/sweep.json`: the whole sweep's case list (every shard writes the same file).
struct SweepIndex {
  std::string name;
  bool sim = true;
  std::vector<IndexEntry> cases;
};

SweepIndex make_index(const SweepSpec& spec);
Json index_to_json(const SweepIndex& index);
/// Reads DIR/sweep.json. Throws InputError naming the file.
SweepIndex read_index(const std::filesystem::path& dir);

/// The case's record at `path` when it exists, parses, and belongs to `entry` (format,
/// version, id and inputs match); otherwise nothing (absent, truncated, corrupt, stale).
std::optional<Json> read_case_record(const std::filesystem::path& path, const IndexEntry& entry);

/// What the results and the summary are made from: each case's record, in case order.
struct CollectedCase {
  const IndexEntry* entry = nullptr;
  Json record;
};

/// The row of results.jsonl: the record without its format, version and timing, after its
/// index.
Json result_row(const CollectedCase& c);

/// Writes `dir/results.jsonl` and `dir/results.csv` (no timing: byte-identical between runs)
/// and `dir/timing.csv` (each case's times, threads and peak RSS, as its record holds them).
void write_results(const std::filesystem::path& dir, const std::vector<CollectedCase>& cases);

/// The `n` worst simulated cases (positions in `cases`), worst first: missions that did not
/// reach the goal before those that did, then more failed climbs, then less of the path
/// driven (progress / path length), then the longer mission, then case order; distinct
/// missions (scene, seed, vehicle, step limit) first, so cases that differ only in alpha do
/// not fill the list with one failure. Cases without a mission (errors, no path,
/// plan-only) have nothing to replay and are left out.
std::vector<std::size_t> worst_cases(const std::vector<CollectedCase>& cases, std::size_t n);

/// Prints the per-(alpha, max_step_m) table and the error cases on stdout.
void print_summary_table(const std::vector<CollectedCase>& cases, std::FILE* log);

}  // namespace groundstar::experiment::sweep_detail
