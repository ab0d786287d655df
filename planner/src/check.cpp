#include "groundstar/planner/check.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "groundstar/planner/drape.hpp"
#include "groundstar/planner/footprint.hpp"
#include "planner_internal.hpp"

namespace groundstar::planner {
namespace {

void fail(CheckReport& r, const std::string& what) {
  if (r.violations.size() < CheckReport::kMaxViolations) r.violations.push_back(what);
}

}  // namespace

CheckReport check_octree(const Octree& tree, const worlds::ColumnOccupancy& cols) {
  CheckReport r;
  const std::int32_t nx = cols.nx(), ny = cols.ny(), nz = cols.nz();
  const std::uint64_t side = std::uint64_t(tree.side());
  std::uint64_t volume = 0;
  // Each leaf as the range of Morton indices of its cells (an aligned cube of side s covers
  // s^3 consecutive ones): they tile the cube when, sorted, each starts where the last ended.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges;
  tree.for_each_leaf([&](const OctreeLeaf& leaf) {
    const OctreeKey& k = leaf.key;
    const std::uint64_t s = std::uint64_t(k.size());
    volume += s * s * s;
    std::uint64_t m = 0;
    for (int b = 0; b < 16; ++b) {
      m |= ((std::uint64_t(k.x) >> b) & 1u) << (3 * b);
      m |= ((std::uint64_t(k.y) >> b) & 1u) << (3 * b + 1);
      m |= ((std::uint64_t(k.z) >> b) & 1u) << (3 * b + 2);
    }
    ranges.push_back({m, m + s * s * s});
    ++r.checked;
    const bool outside = k.x + k.size() > nx || k.y + k.size() > ny || k.z + k.size() > nz;
    if (!leaf.occupied && outside) {
      fail(r, "free leaf at (" + std::to_string(k.x) + ", " + std::to_string(k.y) + ", " +
                  std::to_string(k.z) + ") size " + std::to_string(k.size()) +
                  " reaches outside the grid");
      return;
    }
    const std::int32_t x1 = std::min(k.x + k.size(), nx), y1 = std::min(k.y + k.size(), ny);
    const std::int32_t z0 = k.z, z1 = std::max(z0, std::min(k.z + k.size(), nz));  // above: outside
    for (std::int32_t y = k.y; y < y1; ++y) {
      for (std::int32_t x = k.x; x < x1; ++x) {
        // Occupied cells of this column within [z0, z1).
        std::int32_t occupied = 0;
        for (const worlds::ColumnRun& run : cols.column(x, y)) {
          occupied += std::max(
              0, std::min<std::int32_t>(run.z_end, z1) - std::max<std::int32_t>(run.z_begin, z0));
        }
        const bool uniform = leaf.occupied ? occupied == z1 - z0 : occupied == 0;
        if (!uniform) {
          fail(r, std::string(leaf.occupied ? "occupied" : "free") + " leaf at (" +
                      std::to_string(k.x) + ", " + std::to_string(k.y) + ", " +
                      std::to_string(k.z) + ") size " + std::to_string(k.size()) +
                      " is not uniform in column (" + std::to_string(x) + ", " + std::to_string(y) +
                      ")");
          return;
        }
      }
    }
  });
  ++r.checked;
  if (volume != side * side * side) {
    fail(r, "leaves cover " + std::to_string(volume) + " cells of a cube of " +
                std::to_string(side * side * side));
  }
  ++r.checked;
  std::sort(ranges.begin(), ranges.end());
  std::uint64_t end = 0;
  for (const auto& [begin, stop] : ranges) {
    if (begin != end) {
      fail(r,
           "leaves overlap or leave a gap at Morton index " + std::to_string(std::min(begin, end)));
      break;
    }
    end = stop;
  }
  return r;
}

CheckReport check_plan(const PlanningMap& world_map, const PlanResult& result,
                       const vehicles::PlannerLimits& limits) {
  CheckReport r;
  if (result.status != PlanStatus::kOk) return r;
  // A soft plan rests on the vehicle's body space (its obstacles grown by the footprint).
  std::optional<PlanningMap> body;
  if (result.constraints == Constraints::kSoft && world_map.body_radius_cells() == 0.0) {
    body = body_space(world_map, limits);
  }
  const PlanningMap& map = body ? *body : world_map;
  const worlds::GridSpec& g = map.grid();
  const double res = g.resolution_m;
  const bool soft = result.constraints == Constraints::kSoft;
  // The same limits the planner used, footprint included. A soft plan keeps none but the
  // ground: its points rest on surfaces, level stretches join them, and every change of
  // level is a labelled vertical segment.
  const CellLimits point_limits = CellLimits::from(limits, res);
  const double radius_cells = limits.footprint_radius_m / res;
  std::optional<FootprintMask> footprint;
  if (radius_cells >= 0.5 && !soft) {
    footprint.emplace(map.surfaces(), point_limits.max_step_cells, radius_cells, 0);
  }
  CellLimits cl = CellLimits::from(limits, res, footprint ? &*footprint : nullptr);
  if (soft) {
    cl.clearance_cells = 1;
    cl.max_slope_rad = CellLimits::unlimited().max_slope_rad;
  }
  const auto& pts = result.path.points;
  if (pts.empty()) {
    fail(r, "an ok plan has no path points");
    return r;
  }
  const auto level_of = [&](const Vec3& p) {
    return std::int32_t(std::lround((p.z() - g.origin_m.z()) / res));
  };
  // A point stands on a valid surface of one of the columns it touches (points on a cell
  // boundary belong to both sides).
  const auto stands = [&](const Vec3& p) {
    const Eigen::Vector2d q = node_xy_cells(p, g);
    const std::int32_t lv = level_of(p);
    for (double dx : {-1e-6, 1e-6}) {
      for (double dy : {-1e-6, 1e-6}) {
        const auto x = std::int32_t(std::floor(q.x() + dx)),
                   y = std::int32_t(std::floor(q.y() + dy));
        if (x < 0 || y < 0 || x >= g.size_cells[0] || y >= g.size_cells[1]) continue;
        if (lv < 0 || lv >= g.size_cells[2]) continue;
        const auto s = map.surfaces().free_below(x, y, lv);
        if (s && s->z == lv && cl.supports(x, y, *s, 0)) return true;
      }
    }
    return false;
  };
  for (const Vec3& p : pts) {
    ++r.checked;
    if (!stands(p))
      fail(r, "path point " + format_point(p) + " m is not on a surface the vehicle can stand on");
  }
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec3 &a = pts[i - 1], &b = pts[i];
    ++r.checked;
    const Eigen::Vector2d qa = node_xy_cells(a, g), qb = node_xy_cells(b, g);
    const std::int32_t la = level_of(a), lb = level_of(b);
    if ((qa - qb).norm() < 1e-9) {  // a climb or a descent in place
      if (!soft && std::abs(lb - la) > std::max(cl.max_step_cells, 1)) {
        fail(r, "step of " + std::to_string(std::abs(lb - la)) + " cells at " + format_point(a) +
                    " m exceeds the step limit");
      }
      continue;
    }
    // The drive from a reaches b's level, or one a drivable step from it: on a slope the
    // draped point at a riser keeps the level before it, so the drive may also start one
    // such step from a's level.
    const std::int32_t rise = rise_limit(cl.max_step_cells, true);
    bool drivable = false;
    for (std::int32_t d = 0; d <= rise && !drivable; ++d) {
      for (std::int32_t start : {la - d, la + d}) {
        const auto end = walk_end_level(map.surfaces(), cl, qa, qb, start);
        if (end && std::abs(*end - lb) <= rise) drivable = true;
      }
    }
    if (!drivable)
      fail(r, "path segment " + format_point(a) + " -> " + format_point(b) + " m is not drivable");
  }
  // Every vertical change is labelled by its height against the step limit, and listed.
  std::size_t climbs = 0, drops = 0;
  for (const PathSegment& seg : result.path.segments) {
    const double dz = seg.to.z() - seg.from.z();
    const bool beyond = std::lround(std::abs(dz) / res) > std::max(point_limits.max_step_cells, 0);
    const auto mislabelled = [&](const char* why) {
      fail(r, std::string(to_string(seg.kind)) + " segment " + format_point(seg.from) + " -> " +
                  format_point(seg.to) + " m " + why);
    };
    ++r.checked;
    switch (seg.kind) {
      case SegmentKind::kClimb:
        if (!(dz > 0)) mislabelled("does not rise");
        if (climbs >= result.path.climbs.size() ||
            result.path.climbs[climbs].exceeds_limit != beyond) {
          mislabelled("is not listed as a climb with its limit flag");
        }
        ++climbs;
        break;
      case SegmentKind::kDescent:
        if (!(dz < 0) || beyond) mislabelled("is not a descent within the step limit");
        break;
      case SegmentKind::kDrop:
        if (!(dz < 0) || !beyond) mislabelled("is not a fall beyond the step limit");
        if (drops >= result.path.drops.size()) mislabelled("is not listed as a drop");
        ++drops;
        break;
      default:
        break;
    }
    if (!soft && (seg.kind == SegmentKind::kDrop || (seg.kind == SegmentKind::kClimb && beyond))) {
      mislabelled("exceeds the step limit of a plan with hard limits");
    }
  }
  ++r.checked;
  if (climbs != result.path.climbs.size() || drops != result.path.drops.size()) {
    fail(r, "the plan lists " + std::to_string(result.path.climbs.size()) + " climbs and " +
                std::to_string(result.path.drops.size()) + " drops, its segments " +
                std::to_string(climbs) + " and " + std::to_string(drops));
  }
  ++r.checked;
  const double tol = 1e-6 + res;
  if ((pts.front() - result.start.used_m).head<2>().norm() > tol ||
      (pts.back() - result.goal.used_m).head<2>().norm() > tol) {
    fail(r, "the path does not run from the start " + format_point(result.start.used_m) +
                " to the goal " + format_point(result.goal.used_m));
  }
  // A heading-aware route: the body (with the margin it was refined for) sweeps no wall,
  // straight along each segment and turning at each vertex, by the SAT checker (not the
  // stage's own sweeps); every point has a heading; the turns in place are its vertices.
  if (result.heading && !soft) {
    const BodyShape full = BodyShape::of(limits);
    if (!full.empty()) {
      const double shrink = full.margin_m - result.heading->margin_m;
      const BodyShape shape{full.half_length_m - shrink, full.half_width_m - shrink,
                            result.heading->margin_m};
      const FootprintMask walls = detail::make_walls(map, limits, 0);
      const BodyChecker checker(walls, g, point_limits, shape);
      const BodyReport b = check_body(result.path, checker);
      ++r.checked;
      if (!b.clear()) {
        fail(r, "the " + std::to_string(2 * shape.half_length_m) + " x " +
                    std::to_string(2 * shape.half_width_m) + " m body meets a wall on " +
                    std::to_string(b.straight_hits) + " poses and " + std::to_string(b.turn_hits) +
                    " turns, first at " + format_point(b.first_hit_at.value_or(Vec3::Zero())) +
                    " m");
      }
      ++r.checked;
      if (result.path.headings_rad.size() != pts.size()) {
        fail(r, "the path has " + std::to_string(pts.size()) + " points and " +
                    std::to_string(result.path.headings_rad.size()) + " headings");
      }
      for (const Pivot& p : result.path.pivots) {
        ++r.checked;
        const bool at_vertex = std::any_of(pts.begin(), pts.end(),
                                           [&](const Vec3& q) { return (q - p.at).norm() < 1e-9; });
        if (!at_vertex) fail(r, "turn in place at " + format_point(p.at) + " m is off the path");
      }
    }
  }
  return r;
}

}  // namespace groundstar::planner
