// Coarse-to-fine planning: the coarse route over the whole world, then fine windows of a
// corridor around it, stitched into one draped path.

#include "groundstar/planner/hierarchical.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/common/resources.hpp"
#include "planner_internal.hpp"

namespace groundstar::planner {

using detail::ms_since;

namespace {

constexpr std::int32_t kMaxCoarseFactor = 64;
// Peak bytes per (x, y) column of a single-level map and an octree plan on it: measured on
// terrain-1km at 0.25 and 0.2 m (16 and 24 bytes; the footprint mask and the octree's build
// are the difference).
constexpr double kSingleLevelBytesPerColumn = 24.0;
// Of each window's route, the part kept; the rest is planned again by the next window, so
// the route bends where the next stretch needs it, not where a window happened to end.
constexpr double kCommitFraction = 0.75;
// A window without a route is planned again twice as wide, at most this many times; then the
// coarse route is closed there and found again, at most kMaxCoarseReplans times in a plan.
constexpr int kMaxWidenings = 2;
constexpr int kMaxCoarseReplans = 8;
// The fine tiles kept for the windows that overlap them (consecutive ones do by a quarter
// and the corridor's width).
constexpr std::size_t kTileCacheBytes = std::size_t{32} << 20;

// The coarse route, as arc length along its points (x-y; the route's height follows them).
class Polyline {
 public:
  explicit Polyline(std::vector<Vec3> points) : p_(std::move(points)), s_(p_.size(), 0.0) {
    for (std::size_t i = 1; i < p_.size(); ++i) s_[i] = s_[i - 1] + xy(p_[i] - p_[i - 1]);
  }
  double length() const { return s_.back(); }

  Vec3 at(double s) const {
    s = std::clamp(s, 0.0, length());
    const std::size_t i = segment(s);
    const double len = s_[i + 1] - s_[i];
    const double t = len > 0.0 ? (s - s_[i]) / len : 0.0;
    return p_[i] + t * (p_[i + 1] - p_[i]);
  }

  /// The route between arc lengths a and b: its points in between, and the two ends.
  std::vector<Vec3> between(double a, double b) const {
    std::vector<Vec3> out{at(a)};
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (s_[i] > a && s_[i] < b) out.push_back(p_[i]);
    }
    out.push_back(at(b));
    return out;
  }

  static double xy(const Vec3& v) { return v.head<2>().norm(); }

 private:
  // The segment [i, i + 1] holding arc length s (a single point: segment 0 of itself).
  std::size_t segment(double s) const {
    if (p_.size() < 2) return 0;
    const auto it = std::upper_bound(s_.begin(), s_.end(), s);
    const std::size_t i = std::size_t(std::max<std::ptrdiff_t>(1, it - s_.begin())) - 1;
    return std::min(i, p_.size() - 2);
  }

  std::vector<Vec3> p_;
  std::vector<double> s_;
};

// The fine grid's columns [x0, x1) x [y0, y1) holding every point within `reach` of `pts`.
worlds::GridSpec window_grid(const worlds::GridSpec& fine, const std::vector<Vec3>& pts,
                             double reach) {
  Eigen::Vector2d lo = pts.front().head<2>(), hi = lo;
  for (const Vec3& p : pts) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  const double res = fine.resolution_m;
  std::int32_t c0[2], c1[2];
  for (int k = 0; k < 2; ++k) {
    const double a = (lo[k] - reach - fine.origin_m[k]) / res;
    const double b = (hi[k] + reach - fine.origin_m[k]) / res;
    c0[k] = std::clamp(std::int32_t(std::floor(a)) - 1, 0, fine.size_cells[std::size_t(k)] - 1);
    c1[k] = std::clamp(std::int32_t(std::ceil(b)) + 1, c0[k] + 1, fine.size_cells[std::size_t(k)]);
  }
  worlds::GridSpec g = fine;
  g.origin_m.x() += c0[0] * res;
  g.origin_m.y() += c0[1] * res;
  g.size_cells[0] = c1[0] - c0[0];
  g.size_cells[1] = c1[1] - c0[1];
  return g;
}

// The vehicle's limits at the coarse cell. A wall or a ceiling grows by up to a cell into a
// gap there, so the footprint and the clearance shrink (by half a cell, and a cell). The
// step limit is the vehicle's, rounded down to whole coarse cells (a kerb under a cell is a
// cell there: such a route keeps to ramps and slopes), or `relaxed`: one coarse cell more,
// which keeps open every step the vehicle climbs (one can span a cell more than its
// height where it crosses a cell boundary), and much it cannot.
vehicles::PlannerLimits coarse_limits(const vehicles::PlannerLimits& l, double coarse_m,
                                      bool relaxed) {
  vehicles::PlannerLimits c = l;
  if (relaxed) c.max_step_m = (std::floor(l.max_step_m / coarse_m + 1e-9) + 1.0) * coarse_m;
  c.footprint_radius_m = std::max(0.0, l.footprint_radius_m - (relaxed ? 1.0 : 0.5) * coarse_m);
  c.clearance_m = std::max(0.0, l.clearance_m - coarse_m);
  // A coarse cell is taller than a step: every kerb would be a drop, closing the slabs'
  // edges to a wide vehicle. The fine windows check drops.
  c.footprint_drops = false;
  return c;
}

void add_checks(CheckReport* into, const CheckReport& r) {
  if (!into) return;
  into->checked += r.checked;
  for (const std::string& v : r.violations) {
    if (into->violations.size() < CheckReport::kMaxViolations) into->violations.push_back(v);
  }
}

// Appends a window's draped piece to the path: climbs and drops move by the length so far,
// and the join (the committed node both pieces stand on) is kept once.
void append_piece(DrapedPath& path, const DrapedPath& piece) {
  for (Climb c : piece.climbs) {
    c.at_m += path.length_m;
    path.climbs.push_back(c);
  }
  for (Drop d : piece.drops) {
    d.at_m += path.length_m;
    path.drops.push_back(d);
  }
  auto first = piece.points.begin();
  if (!path.points.empty() && first != piece.points.end() &&
      (*first - path.points.back()).norm() < 1e-9) {
    ++first;
  }
  path.points.insert(path.points.end(), first, piece.points.end());
  path.segments.insert(path.segments.end(), piece.segments.begin(), piece.segments.end());
  path.length_m += piece.length_m;
  path.max_step_m = std::max(path.max_step_m, piece.max_step_m);
  path.limit_violations += piece.limit_violations;
  path.face_lead_m = piece.face_lead_m;
}

// The heading the route so far ends with: its last segment's that moves in x-y.
std::optional<double> end_heading(const DrapedPath& path) {
  for (std::size_t i = path.points.size(); i >= 2; --i) {
    const Vec3 d = path.points[i - 1] - path.points[i - 2];
    if (d.head<2>().norm() > 1e-9) return std::atan2(d.y(), d.x());
  }
  return std::nullopt;
}

std::string where_m(const Vec3& p) { return format_point(p, 4) + " m"; }

std::string metres(double v) {
  std::ostringstream os;
  os << v << " m";
  return os.str();
}

// A fine map of the columns within `reach` of `arc` (a polyline) and of `points` (discs),
// with what the vehicle plans on there: its body space (soft constraints) or its footprint.
struct FineWindow {
  PlanningMap map;
  std::optional<PlanningMap> body;
  std::optional<FootprintMask> footprint;
  std::uint64_t columns = 0;  // open ones
  double footprint_ms = 0.0;

  const PlanningMap& planned() const { return body ? *body : map; }
  const FootprintMask* mask() const { return footprint ? &*footprint : nullptr; }
};

struct WindowSpec {
  const worlds::World* world = nullptr;
  worlds::TiledVoxelizer* voxelizer = nullptr;  // the fine grid's tiles
  const vehicles::PlannerLimits* limits = nullptr;
  MapOptions map_options;
  std::int32_t headroom_cells = 0;  // build_map's crop
  bool soft = false;
  int threads = 0;
};

// Built in place (the footprint's limits point into it): call as `FineWindow w = ...`.
// `crop_z`: keep only the band of z the surfaces need (see build_map).
FineWindow build_window(const WindowSpec& spec, const std::vector<Vec3>& arc,
                        const std::vector<Vec3>& points, double reach, bool crop_z = true) {
  std::vector<Vec3> all = arc;
  all.insert(all.end(), points.begin(), points.end());
  const worlds::GridSpec g = window_grid(spec.world->grid, all, reach);
  worlds::ColumnMask mask(g.size_cells[0], g.size_cells[1]);
  std::uint64_t opened = arc.empty() ? 0 : worlds::open_capsules(mask, g, arc, reach);
  for (const Vec3& p : points) opened += worlds::open_capsules(mask, g, {&p, 1}, reach);
  FineWindow w{
      // Corridor windows from the cached tiles; a small map around an endpoint on its own
      // (it is not a corridor's, and it keeps the whole height: the point may be in the air).
      crop_z ? detail::build_map(*spec.world, *spec.voxelizer, g, &mask, spec.map_options,
                                 spec.headroom_cells)
             : detail::build_map(*spec.world, g, &mask, spec.map_options),
      std::nullopt, std::nullopt, opened, 0.0};
  const auto t0 = std::chrono::steady_clock::now();
  if (spec.soft) {
    w.body = body_space(w.map, *spec.limits, spec.threads);
  } else {
    w.footprint = detail::make_footprint(w.map, *spec.limits, spec.threads);
  }
  w.footprint_ms = ms_since(t0);
  return w;
}

}  // namespace

std::int32_t coarse_factor(const worlds::GridSpec& fine, const PlannerParams& params) {
  const double res = fine.resolution_m;
  if (params.coarse_resolution_m > 0.0) {
    const double ratio = params.coarse_resolution_m / res;
    const double k = std::exp2(std::round(std::log2(std::max(ratio, 1.0))));
    if (!(k >= 2.0 && k <= kMaxCoarseFactor && std::abs(ratio - k) <= 0.01 * k)) {
      std::ostringstream os;
      os << "coarse resolution " << params.coarse_resolution_m << " m must be 2, 4, 8, ... or "
         << kMaxCoarseFactor << " times the map's " << res << " m";
      throw InputError(os.str());
    }
    return std::int32_t(k);
  }
  const double columns = double(fine.size_cells[0]) * double(fine.size_cells[1]);
  std::int32_t k = 2;
  while (k < kMaxCoarseFactor && columns / (double(k) * k) > double(kAutoCoarseColumns)) k *= 2;
  return k;
}

bool single_level_fits(const worlds::GridSpec& grid, std::uint64_t memory_limit_bytes) {
  const double columns = double(grid.size_cells[0]) * double(grid.size_cells[1]);
  return columns * kSingleLevelBytesPerColumn <= double(memory_limit_bytes);
}

PlanResult plan_hierarchical(const worlds::World& world, const Vec3& start_m, const Vec3& goal_m,
                             const vehicles::PlannerLimits& limits, const PlannerParams& params,
                             const MapOptions& map_options, CheckReport* check) {
  const auto t_all = std::chrono::steady_clock::now();
  const worlds::GridSpec& fine = world.grid;
  const double res = fine.resolution_m;
  const bool soft = params.constraints == Constraints::kSoft;
  for (const auto& [p, name] : {std::pair{&start_m, "start"}, std::pair{&goal_m, "goal"}}) {
    const Aabb b = fine.bounds();
    if (!p->allFinite() || !b.contains(*p)) {
      throw InputError(world.source + ": " + name + " " + where_m(*p) + " is outside the map " +
                       format_point(b.min, 4) + " .. " + format_point(b.max, 4));
    }
  }
  MapOptions mo = map_options;
  mo.octree = true;
  const CellLimits point = CellLimits::from(limits, res);
  worlds::TiledVoxelizer voxelizer(world, mo.voxelize, kTileCacheBytes);
  WindowSpec ws;
  ws.world = &world;
  ws.voxelizer = &voxelizer;
  ws.limits = &limits;
  ws.map_options = mo;
  ws.headroom_cells = soft ? fine.size_cells[2] : point.clearance_cells + point.max_step_cells + 2;
  ws.soft = soft;
  ws.threads = params.threads;
  // The start and the goal checked at the fine level first, as one level checks them (the
  // coarse one snaps farther): a small map around each.
  const auto fine_endpoint = [&](const Vec3& p, const char* name) {
    // The closed columns around it are walls to the footprint: they must lie beyond it.
    const double reach =
        std::min(params.snap_tolerance_m, 64.0 * res) + limits.footprint_radius_m + 2.0 * res;
    const FineWindow w = build_window(ws, {}, {p}, reach, false);  // p may be in the air
    const CellLimits cl = CellLimits::from(limits, res, w.mask());
    return detail::resolve_endpoint(w.planned(), detail::search_limits(params.constraints, cl), p,
                                    params.snap_tolerance_m, name);
  };
  const Endpoint start = fine_endpoint(start_m, "start");
  const Endpoint goal = fine_endpoint(goal_m, "goal");

  PlanResult r;
  r.planner = PlannerKind::kHierarchical;
  r.constraints = params.constraints;
  r.start = start;
  r.goal = goal;

  // 1. The coarse map of the whole world, and routes on it.
  const std::int32_t k = coarse_factor(fine, params);
  const double coarse_m = res * k;
  worlds::GridSpec coarse = fine;
  coarse.resolution_m = coarse_m;
  for (std::size_t a = 0; a < 3; ++a) coarse.size_cells[a] = (fine.size_cells[a] + k - 1) / k;
  LevelStats cs;
  cs.level = "coarse";
  cs.resolution_m = coarse_m;
  PlanningMap cmap = detail::build_map(world, coarse, nullptr, mo);
  cs.columns = std::uint64_t(coarse.size_cells[0]) * std::uint64_t(coarse.size_cells[1]);
  cs.voxelize_ms = cmap.voxelize_ms();
  cs.build_ms = cmap.octree_ms();
  PlannerParams cp = params;
  cp.planner = PlannerKind::kOctree;
  cp.snap_tolerance_m = std::max(params.snap_tolerance_m, 3.0 * coarse_m);
  cp.heading.enabled = false;  // the fine windows refine; a coarse cell cannot resolve a body
  PlanStatus coarse_status = PlanStatus::kOk;
  std::string coarse_error;  // why the coarse map has no cell for an endpoint
  // The vehicle's own limits first; relaxed ones when they leave no route.
  const auto coarse_route = [&](const Vec3& from) -> std::optional<Polyline> {
    for (const bool relaxed : {false, true}) {
      PlanResult c;
      try {
        c = plan(cmap, from, goal.used_m, coarse_limits(limits, coarse_m, relaxed), cp);
      } catch (const InputError& e) {
        // The fine level accepted both endpoints: a coarse cell hides where they stand.
        coarse_error = e.what();
        coarse_status = PlanStatus::kNoPath;
        continue;
      }
      ++cs.windows;
      cs.build_ms += c.stats.footprint_ms;
      cs.search_ms += c.stats.search_ms;
      cs.expanded += c.stats.expanded;
      cs.structure_bytes = c.stats.structure_bytes;
      cs.search_bytes = std::max(cs.search_bytes, c.stats.search_bytes);
      r.stats.generated += c.stats.generated;
      coarse_status = c.status;
      if (c.status == PlanStatus::kOk) return Polyline(c.path.points);
      if (c.status != PlanStatus::kNoPath) break;  // out of budget: no second try
    }
    return std::nullopt;
  };

  // 2. Fine windows along the corridor.
  const double corridor_m =
      params.corridor_m > 0.0 ? params.corridor_m : std::max(16.0 * coarse_m, 4.0);
  const double window_m =
      params.window_m > 0.0 ? params.window_m : std::max(128.0 * coarse_m, 2.0 * corridor_m);
  LevelStats fs;
  fs.level = "fine";
  fs.resolution_m = res;
  fs.corridor_m = corridor_m;
  std::size_t fine_structure = 0;
  std::vector<RawNode> raw_all;
  Vec3 from = start.used_m;
  PlannerParams fp = params;
  fp.planner = PlannerKind::kOctree;
  // The heading stage runs on each kept piece in its window's map, not on the window's whole
  // route (a quarter of which the next window plans again); a piece the body fits nowhere
  // fails its window, which is planned wider and then closed on the coarse map.
  fp.heading.enabled = false;
  const BodyShape body = BodyShape::of(limits);
  const bool refine = !soft && params.heading.enabled && resolves(body, res);
  std::optional<HeadingReport> heading;
  int coarse_replans = 0;
  const auto level_of = [&](const PlanningMap& m) {
    return std::int32_t(std::lround((m.grid().origin_m.z() - fine.origin_m.z()) / res));
  };
  std::optional<Polyline> route = coarse_route(from);
  if (!route) {
    r.status = coarse_status == PlanStatus::kNoPath ? PlanStatus::kCoarseNoPath : coarse_status;
    r.reason = "the coarse map (" + metres(coarse_m) +
               " cells, with the vehicle's limits and relaxed by a cell) has no route: " +
               (coarse_error.empty() ? std::string(to_string(coarse_status)) : coarse_error);
  }
  double at_s = 0.0;
  while (route) {
    PlanResult w;
    bool done = false, last = false, out_of_budget = false;
    std::string failure;
    double end_s = 0.0;
    for (int attempt = 0; attempt <= kMaxWidenings && !done; ++attempt) {
      const double width = corridor_m * std::exp2(attempt);
      const double half = 0.5 * width;
      // A failing window reaches farther too: its end may stand where the fine vehicle
      // cannot go (on top of what the coarse route climbed).
      end_s = std::min(route->length(), at_s + window_m * (1.0 + 0.5 * attempt));
      last = end_s >= route->length();
      const Vec3 target = last ? goal.used_m : route->at(end_s);
      const FineWindow fw =
          build_window(ws, route->between(std::max(0.0, at_s - half), end_s), {from, target}, half);
      const PlanningMap& map = fw.map;
      const PlanningMap& pm = fw.planned();
      const FootprintMask* fm = fw.mask();
      ++fs.windows;
      fs.columns += fw.columns;
      fs.corridor_area_m2 += double(fw.columns) * res * res;
      fs.corridor_m = std::max(fs.corridor_m, width);
      fs.voxelize_ms += map.voxelize_ms();
      fs.build_ms += map.octree_ms() + fw.footprint_ms;
      fs.leaves += map.octree().leaf_count();
      const CellLimits cl = CellLimits::from(limits, res, fm);
      const CellLimits search_cl = detail::search_limits(params.constraints, cl);
      // The start is the last window's committed node (a valid cell: no snap); an
      // intermediate end may move anywhere in the corridor.
      const Endpoint s = detail::resolve_endpoint(pm, search_cl, from, res, "start");
      std::optional<Endpoint> g;
      if (last) {
        g = detail::resolve_endpoint(pm, search_cl, goal.used_m, res, "goal");
      } else {
        try {
          g = detail::resolve_endpoint(pm, search_cl, target, half, "goal");
        } catch (const InputError&) {
          failure = "no cell the vehicle can stand on within " + metres(half) +
                    " of the coarse route at " + where_m(target);
        }
      }
      if (g) {
        // Budgets: the windows together keep the caller's.
        const double elapsed = ms_since(t_all);
        fp.search.timeout_ms = std::max(1.0, params.search.timeout_ms - elapsed);
        fp.search.max_expansions = params.search.max_expansions -
                                   std::min(params.search.max_expansions - 1, r.stats.expanded);
        fp.snap_tolerance_m = res;
        w = detail::plan_on(pm, s.used_m, g->used_m, limits, fp, fm, nullptr);
        fs.search_ms += w.stats.search_ms;
        fs.expanded += w.stats.expanded;
        fs.search_bytes = std::max(fs.search_bytes, w.stats.search_bytes);
        fine_structure = std::max(fine_structure, w.stats.structure_bytes);
        r.stats.expanded += w.stats.expanded;
        r.stats.generated += w.stats.generated;
        r.stats.drape_ms += w.stats.drape_ms;
        r.stats.repaired_edges += w.stats.repaired_edges;
        r.stats.blocked_edges += w.stats.blocked_edges;
        r.stats.measured_edges += w.stats.measured_edges;
        r.fell_back_to_grid = r.fell_back_to_grid || w.fell_back_to_grid;
        if (w.status == PlanStatus::kOk) {
          done = true;
        } else {
          failure = "the fine map has no route (" + std::string(to_string(w.status)) + ") from " +
                    where_m(s.used_m) + " to " + where_m(g->used_m) + " in a corridor " +
                    metres(width) + " wide";
        }
        if (w.status == PlanStatus::kTimeout || w.status == PlanStatus::kExpansionLimit ||
            w.status == PlanStatus::kMemoryLimit) {
          out_of_budget = true;
          break;  // no budget left for a wider try
        }
      }
      if (!done) {
        fs.replans.push_back("window " + std::to_string(fs.windows) + ": " + failure);
        continue;
      }
      // Keep the route up to its node nearest the point three quarters along the window.
      std::size_t keep = w.raw_path.size();
      if (!last) {
        const Vec3 ref = route->at(at_s + kCommitFraction * (end_s - at_s));
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 1; i < w.raw_path.size(); ++i) {
          const double d = Polyline::xy(w.raw_path[i] - ref);
          if (d < best) {
            best = d;
            keep = i + 1;
          }
        }
      }
      const std::int32_t dz = level_of(pm);
      std::vector<RawNode> piece_raw;
      for (std::size_t i = 0; i < keep; ++i) piece_raw.push_back({w.raw_path[i], w.raw_levels[i]});
      // The piece starts exactly where the last one ended: that node lies in the start cell,
      // but may be a leaf's point on its corner rather than the cell's centre.
      if (!raw_all.empty()) piece_raw.front() = {raw_all.back().point_m, raw_all.back().level - dz};
      const auto td = std::chrono::steady_clock::now();
      DrapeOptions dopt;
      dopt.shortcut = params.shortcut;
      dopt.follow_route_height = soft;
      PlanResult piece;
      piece.status = PlanStatus::kOk;
      piece.constraints = params.constraints;
      piece.path = drape(piece_raw, pm.surfaces(), pm.grid(), cl, dopt);
      piece.path.face_lead_m = pm.body_radius_cells() * res;
      r.stats.drape_ms += ms_since(td);
      if (refine) {
        const auto th = std::chrono::steady_clock::now();
        const FootprintMask walls = detail::make_walls(pm, limits, params.threads);
        const std::optional<double> arrive = end_heading(r.path);
        HeadingResult h = refine_headings(piece.path, pm.surfaces(), pm.grid(), cl, walls, body,
                                          params.heading, arrive);
        // Refused at the join: the last piece ends where the body cannot turn onto any way
        // on (its commit is final). Leaving the join at any heading is the best left; that
        // turn is then not checked, and the report says so.
        if (h.report.too_narrow_at && arrive &&
            (h.report.too_narrow_at->head<2>() - piece.path.points.front().head<2>()).norm() <=
                body.circumradius_m()) {
          HeadingResult free = refine_headings(piece.path, pm.surfaces(), pm.grid(), cl, walls,
                                               body, params.heading);
          if (!free.report.too_narrow_at) {
            free.report.expanded += h.report.expanded;
            free.report.unchecked_joins = 1;
            h = std::move(free);
          }
        }
        h.report.ms = detail::ms_since(th);
        if (h.report.too_narrow_at) {
          failure = detail::too_narrow_reason(*h.report.too_narrow_at, body);
          fs.replans.push_back("window " + std::to_string(fs.windows) + ": " + failure);
          done = false;
          continue;
        }
        if (!heading) heading.emplace();
        heading->add_piece(h.report);
        piece.path = std::move(h.path);
      }
      if (check) {
        add_checks(check, check_octree(map.octree(), map.surfaces().columns()));
        piece.start = s;
        piece.goal.used_m = piece_raw.back().point_m;
        add_checks(check, check_plan(pm, piece, limits));
      }
      append_piece(r.path, piece.path);
      for (std::size_t i = raw_all.empty() ? 0 : 1; i < piece_raw.size(); ++i) {
        raw_all.push_back({piece_raw[i].point_m, piece_raw[i].level + dz});
      }
      from = piece_raw.back().point_m;
      at_s = last ? route->length() : at_s + kCommitFraction * (end_s - at_s);
    }
    if (done && last) {
      r.status = PlanStatus::kOk;
      break;
    }
    if (done) continue;
    // No fine route along this stretch, however wide: the coarse map hid what stops the
    // vehicle there. Close the stretch on the coarse map (all but where the vehicle stands)
    // and route again from here.
    const std::vector<Vec3> stretch = route->between(std::min(at_s + 2.0 * coarse_m, end_s), end_s);
    if (!out_of_budget && coarse_replans < kMaxCoarseReplans) {
      ++coarse_replans;
      worlds::ColumnMask closed(coarse.size_cells[0], coarse.size_cells[1]);
      worlds::open_capsules(closed, coarse, stretch, 1.5 * coarse_m);
      worlds::open_capsules(closed, coarse, {&from, 1}, 2.5 * coarse_m, false);
      cmap = detail::close_columns(cmap, closed, params.threads);
      cs.build_ms += cmap.voxelize_ms() + cmap.octree_ms();
      cs.leaves = cmap.octree().leaf_count();
      fs.replans.push_back("coarse route closed from " + where_m(stretch.front()) + " to " +
                           where_m(stretch.back()) + "; routed again from " + where_m(from));
      route = coarse_route(from);
      at_s = 0.0;
      if (route) continue;
      failure += "; and no coarse route avoids the stretches closed";
    }
    r.status = w.status == PlanStatus::kOk || w.status == PlanStatus::kUnsoundPath
                   ? PlanStatus::kNoPath
                   : w.status;
    r.reason = "fine level: " + failure;
    break;
  }
  if (cs.leaves == 0) cs.leaves = cmap.octree().leaf_count();
  r.stats.levels.push_back(cs);
  fs.tiles_voxelized = voxelizer.tiles_voxelized();
  fs.tiles_reused = voxelizer.tiles_reused();
  if (fs.windows > 0) {
    fs.structure_bytes = fine_structure;
    r.stats.levels.push_back(fs);
  }
  r.stats.voxelize_ms = cs.voxelize_ms + fs.voxelize_ms;
  r.stats.build_ms = cs.build_ms + fs.build_ms;
  r.stats.search_ms = cs.search_ms + fs.search_ms;
  r.stats.expanded += cs.expanded;
  r.stats.leaves = cs.leaves + fs.leaves;
  r.stats.structure_bytes = cs.structure_bytes + fine_structure;
  r.stats.search_bytes = std::max(cs.search_bytes, fs.search_bytes);
  if (r.status == PlanStatus::kOk) {
    if (refine) {
      r.path.headings_rad = path_headings(r.path);
      r.path.pivots = find_pivots(r.path, params.heading.pivot_min_rad);
      if (heading) heading->pivots = r.path.pivots.size();  // joins included
    }
    r.heading = heading;
    for (const RawNode& n : raw_all) {
      r.raw_path.push_back(n.point_m);
      r.raw_levels.push_back(n.level);
    }
    for (std::size_t i = 1; i < r.raw_path.size(); ++i) {
      r.raw_length_m += (r.raw_path[i] - r.raw_path[i - 1]).norm();
    }
    r.cost = r.raw_length_m;
  } else {
    r.path = {};
  }
  r.stats.total_ms = r.stats.build_ms + r.stats.search_ms;
  r.stats.peak_rss_bytes = peak_rss_bytes();
  return r;
}

}  // namespace groundstar::planner
