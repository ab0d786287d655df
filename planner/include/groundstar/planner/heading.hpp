#pragma once
// The heading-aware stage: after the position-only search, the draped route is checked with
// the vehicle's outline turning along it, and every stretch where the outline meets a wall
// (a corner it swings into at a pivot, a passage it only fits at another heading) is planned
// again in (x, y, level, heading) on a lattice in a corridor around the stretch: straight
// moves along the heading and turns in place, each swept by the body. The route that comes
// out carries a heading per point and says where the vehicle turns in place.

#include <cstdint>
#include <optional>
#include <vector>

#include "groundstar/planner/body.hpp"
#include "groundstar/planner/body_sweep.hpp"
#include "groundstar/planner/drape.hpp"
#include "groundstar/planner/footprint.hpp"
#include "groundstar/planner/limits.hpp"
#include "groundstar/planner/surface_index.hpp"
#include "groundstar/worlds/grid_spec.hpp"

namespace groundstar::planner {

/// Settings of the heading stage, with their defaults.
struct HeadingParams {
  bool enabled = true;
  /// Lattice spacing (rounded to whole cells); headings are the 16 directions of the lattice
  /// moves (0, 26.6, 45, 63.4, 90 degrees, ...).
  double lattice_m = 0.05;
  /// The corridor around a stretch: this far beyond the body's circumradius on each side,
  /// doubled `widenings` times before the stretch is refused.
  double corridor_m = 0.5;
  int widenings = 1;
  /// What a turn in place costs, metres of driving per radian.
  double turn_cost_m_per_rad = 0.3;
  /// Heading changes at least this large are turns in place; smaller ones are driven as
  /// curves (a pure-pursuit controller cuts them by far less than the margin).
  double pivot_min_rad = 0.15;
  /// Climbs approached square to their edge over this many vehicle lengths (the outline's)
  /// where the route comes at one askew or turns within that before it.
  bool lead_ins = true;
  double lead_in_lengths = 1.0;
  /// Bodies narrower than this many cells each side of their centre (without the margin)
  /// are not refined: on such a map the disc footprint is as fine as the cells.
  static constexpr double kMinHalfWidthCells = 3.0;
  /// Search states expanded per stretch, at most.
  std::uint64_t max_expansions = 50'000;
  /// Per leg of a lead-in, at most: a lead-in is a better approach, not a route, and the
  /// legs that exist are short (a few hundred states on the paper layouts), so one that
  /// needs more is given up rather than searched out.
  std::uint64_t lead_in_max_expansions = 5'000;
  /// Where a stretch is refused, the octree planner searches again without the passage
  /// (its leaves within the body's circumradius of it), at most this many times.
  int max_searches = 4;
};

/// What the heading stage did.
struct HeadingReport {
  /// The stage ran (a vehicle with an outline at least kMinHalfWidthCells wide each side).
  bool ran = false;
  std::size_t stretches = 0;  // where the outline met a wall along the route
  std::size_t replanned = 0;  // of them, planned again on the lattice and replaced
  std::size_t widened = 0;    // corridors widened
  std::size_t pivots = 0;     // turns in place on the route
  /// Climbs the route came at askew or turning, planned again with a lead-in, and of them
  /// those that got one (the others keep their approach: no run square to the edge fits).
  std::size_t lead_ins_tried = 0;
  std::size_t lead_ins = 0;
  std::uint64_t expanded = 0;
  double ms = 0.0;
  /// The margin the refined route keeps around the outline (metres): the vehicle's, or 0
  /// where the outline fits only without it.
  double margin_m = 0.0;
  /// The route's position search ran again with a passage the body does not fit excluded.
  std::size_t rounds = 0;
  /// Where the body fits no route in the widest corridor (metres; empty when refined).
  std::optional<Vec3> too_narrow_at;
  /// Coarse-to-fine: joins of window pieces whose turn the body is not checked for (no
  /// route from the last piece's end fits the heading it arrives with; the piece was
  /// refined leaving the join at any heading).
  std::size_t unchecked_joins = 0;
  bool ok() const { return !too_narrow_at; }
  /// Adds the report of another piece of the same route (a coarse-to-fine plan's windows):
  /// counts and time summed, the least margin kept; a refusal is the piece's.
  void add_piece(const HeadingReport& piece);
};

struct HeadingResult {
  DrapedPath path;  // the refined route, with headings_rad and pivots; when !report.ok(): the input
  HeadingReport report;
};

/// Whether a map of `resolution_m` cells resolves `body` for the heading stage (at least
/// kMinHalfWidthCells each side of its centre, the margin aside).
[[nodiscard]] inline bool resolves(const BodyShape& body, double resolution_m) {
  return !body.empty() &&
         (body.half_width_m - body.margin_m) / resolution_m >= HeadingParams::kMinHalfWidthCells;
}

/// Refines `path` (a hard plan's draped route on `surfaces`) for `body`. `limits`: the
/// vehicle's on this grid with its disc footprint (what every move's surface walk keeps to);
/// `walls`: make_walls()'s. The result's path has a heading per point (the one leaving it)
/// and its turns in place; every segment driven straight at its heading and every pivot is
/// clear of walls for the body. `start_heading_rad`: the heading the vehicle arrives at the
/// path's start with (a route planned in pieces: the last piece's), so the turn there is
/// checked and kept clear too; empty, it starts at any heading.
[[nodiscard]] HeadingResult refine_headings(const DrapedPath& path, const SurfaceIndex& surfaces,
                                            const worlds::GridSpec& grid, const CellLimits& limits,
                                            const FootprintMask& walls, const BodyShape& body,
                                            const HeadingParams& params = {},
                                            std::optional<double> start_heading_rad = std::nullopt);

/// The turns in place of a path with headings: every point where the heading changes by at
/// least `pivot_min_rad`.
[[nodiscard]] std::vector<Pivot> find_pivots(const DrapedPath& path, double pivot_min_rad);

}  // namespace groundstar::planner
