#pragma once
// The sweep's plots (PNG, drawn by render::render_chart): success rate and path length
// against alpha, physical success against the planned step limit, and one elevation profile
// per scene for its best and worst alpha. A function of the collected records only, so a
// local run and a merge of shards give the same bytes.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sweep_internal.hpp"

namespace groundstar::experiment::sweep_detail {

/// How the cases of one alpha (of one scene) did.
struct AlphaScore {
  double alpha = 0.0;
  std::size_t cases = 0;
  std::size_t successes = 0;
  std::optional<double> mean_time_s;  // mean mission time over reached missions; none: none
};

/// The best and the worst alpha of `scores` (indices into it; nothing when it is empty).
/// Best: the highest success rate (successes / cases), ties by the lower mean mission time
/// (no time counts as slowest), then by the lower alpha. Worst: the lowest success rate, ties
/// by the higher mean mission time (no time counts as slowest), then by the higher alpha.
/// With one alpha both are it.
std::optional<std::pair<std::size_t, std::size_t>> best_and_worst_alpha(
    const std::vector<AlphaScore>& scores);

/// "yard" -> "yard", "scenes/my yard.yaml" -> "scenes_my_yard.yaml": every character but
/// [A-Za-z0-9._-] becomes '_'; empty text becomes "_".
std::string sanitize_file_name(const std::string& name);

/// Writes DIR/plots/*.png from the cases (records as run_case writes them) and returns the
/// files written, sorted:
///   success-vs-alpha.png  success rate (%) against alpha, a series per vehicle (per vehicle
///                         and step limit where a vehicle ran several); success: status "ok"
///                         and the goal reached, or for plan-only cases a path found
///   length-vs-alpha.png   mean draped path length over the cases with a path, same series
///                         (series per vehicle, constraint mode where a sweep has several,
///                         and step limit where a vehicle ran several)
///   reached-vs-alpha.png  missions that reached the goal, of those run; only when a
///                         mission ran
///   failed-climbs-vs-alpha.png  missions where a planned climb failed or a planned drop
///                         tipped, fell or ended the mission; only when a mission ran
///   over-physical-vs-alpha.png  routes with a planned climb above the vehicle's calibrated
///                         physical step (sweeps with `calibrate: true`)
///   step-vs-success.png   climbs climbed / attempted (solid) and missions reached (dashed)
///                         against the planned step limit, per vehicle; only when a mission
///                         ran
///   profile-<scene>.png   height against distance along the draped path (plan.path) of the
///                         best and worst alpha of the scene (best_and_worst_alpha), each
///                         from the first case of that alpha with a path
/// Cases without settings (failed to load) are left out; other error cases count as failures.
/// Nothing is written when no case is left. Deterministic: the same cases give the same bytes.
/// Throws InputError naming a file that cannot be written.
std::vector<std::filesystem::path> write_sweep_plots(const std::filesystem::path& dir,
                                                     const std::vector<CollectedCase>& cases);

}  // namespace groundstar::experiment::sweep_detail
