#include "groundstar/planner/planner.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "groundstar/common/error.hpp"
#include "groundstar/common/resources.hpp"
#include "groundstar/planner/octree.hpp"
#include "planner_internal.hpp"

namespace groundstar::planner {

using detail::footprint_radius_cells;
using detail::map_of;
using detail::ms_since;

namespace {

// A vehicle may start or end on cell c when it rests on a surface there.
bool valid_endpoint(const PlanningMap& map, const CellLimits& limits, const CellIndex& c) {
  if (!map.grid().contains(c) || map.surfaces().occupied(c.x, c.y, c.z)) return false;
  const auto s = map.surfaces().below(c.x, c.y, c.z);
  return s && s->z == c.z && limits.supports(c.x, c.y, *s, 0);
}

}  // namespace

Endpoint detail::resolve_endpoint(const PlanningMap& map, const CellLimits& limits, const Vec3& p,
                                  double tolerance_m, const std::string& name) {
  Endpoint e;
  e.requested_m = p;
  const auto b = map.grid().bounds();
  if (!p.allFinite() || !b.contains(p)) {
    throw InputError(map.source() + ": " + name + " " + format_point(p, 4) +
                     " m is outside the map " + format_point(b.min, 4) + " .. " +
                     format_point(b.max, 4));
  }
  // A point given exactly on a surface (z = 0.3 on a 0.05 m grid is 5.999... cells) stands
  // on it, not in the cell below.
  CellIndex c = map.grid().cell_of(p + Vec3(0, 0, 1e-6 * map.grid().resolution_m));
  for (int k = 0; k < 3; ++k) {  // the far faces of the map belong to the last cell
    std::int32_t& v = k == 0 ? c.x : (k == 1 ? c.y : c.z);
    v = std::min(v, map.grid().size_cells[std::size_t(k)] - 1);
  }
  const double res = map.grid().resolution_m;
  // A point in free space stands on the surface under it.
  if (!map.surfaces().occupied(c.x, c.y, c.z)) {
    if (const auto s = map.surfaces().below(c.x, c.y, c.z); s && limits.supports(c.x, c.y, *s, 0)) {
      c.z = s->z;
    }
  }
  // Where a vehicle on cell q stands: the middle of the cell's floor.
  const auto surface_point = [&](const CellIndex& q) {
    return Vec3(map.grid().cell_center(q).x(), map.grid().cell_center(q).y(),
                map.grid().origin_m.z() + q.z * res);
  };
  if (!valid_endpoint(map, limits, c)) {
    // Nearest valid cell within the tolerance, searched in growing cube shells (clipped to
    // the map and to kMaxSnapCells) and stopped once no farther shell can be nearer.
    constexpr std::int32_t kMaxSnapCells = 64;
    const std::int32_t r =
        std::int32_t(std::min(std::ceil(tolerance_m / res), double(kMaxSnapCells)));
    const CellIndex orig = c;
    double best = std::numeric_limits<double>::infinity();
    for (std::int32_t k = 0; k <= r && (k - 1) * res <= best; ++k) {
      for (std::int32_t dz = -k; dz <= k; ++dz) {
        for (std::int32_t dy = -k; dy <= k; ++dy) {
          for (std::int32_t dx = -k; dx <= k; ++dx) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != k) continue;  // shell
            const CellIndex q{orig.x + dx, orig.y + dy, orig.z + dz};
            if (!map.grid().contains(q)) continue;
            const double d = (surface_point(q) - p).norm();
            if (d < best && d <= tolerance_m && valid_endpoint(map, limits, q)) {
              best = d;
              c = q;
            }
          }
        }
      }
    }
    const bool inside = map.surfaces().occupied(orig.x, orig.y, orig.z);
    std::string why =
        inside ? "lies inside an obstacle" : "is not on a surface the vehicle can stand on";
    if (inside && map.body_radius_cells() > 0.0) {
      std::ostringstream os;
      os << "lies inside an obstacle grown by the vehicle's footprint ("
         << map.body_radius_cells() * res << " m: soft constraints plan its body)";
      why = os.str();
    }
    if (!std::isfinite(best)) {
      std::ostringstream os;
      os << map.source() << ": " << name << " " << format_point(p, 4) << " m " << why
         << " and no valid cell lies within " << std::min(tolerance_m, kMaxSnapCells * res)
         << " m (snap_tolerance_m, at most " << kMaxSnapCells << " cells)";
      throw InputError(os.str());
    }
    e.snapped_m = best;
    std::ostringstream os;
    os << name << " " << format_point(p, 4) << " m " << why << "; snapped " << best << " m to "
       << format_point(surface_point(c), 4) << " m";
    e.note = os.str();
  }
  e.cell = c;
  e.level = c.z;
  e.used_m = surface_point(c);
  return e;
}

CellLimits detail::search_limits(Constraints constraints, const CellLimits& vehicle) {
  switch (constraints) {
    case Constraints::kSoft:
      return CellLimits::unlimited();
    case Constraints::kSoftHard:
      return vehicle.with_unlimited_gap();
    case Constraints::kHard:
      break;
  }
  return vehicle;
}

namespace {

PlanStatus to_plan_status(SearchStatus s) {
  switch (s) {
    case SearchStatus::kFound:
      return PlanStatus::kOk;
    case SearchStatus::kNoPath:
      return PlanStatus::kNoPath;
    case SearchStatus::kExpansionLimit:
      return PlanStatus::kExpansionLimit;
    case SearchStatus::kTimeout:
      return PlanStatus::kTimeout;
    case SearchStatus::kMemoryLimit:
      return PlanStatus::kMemoryLimit;
  }
  return PlanStatus::kNoPath;
}

template <class Graph>
void collect(PlanResult& r, const Graph& graph, const SearchResult<typename Graph::NodeId>& s,
             const PlanningMap& map, std::vector<RawNode>& raw) {
  r.status = to_plan_status(s.status);
  r.cost = s.cost;
  r.stats.search_ms = s.search_ms;
  r.stats.expanded = s.expanded;
  r.stats.generated = s.generated;
  r.stats.search_bytes = s.search_bytes;
  for (auto id : s.nodes) {
    const Vec3 p = map.grid().origin_m + graph.point(id).template cast<double>();
    raw.push_back({p, graph.level(id)});
  }
}

// Fine-grid windows for repairs are at most this many cells (their search state is about
// 10 bytes a cell, committed only where the search goes).
constexpr double kMaxRepairCells = double(std::uint64_t{1} << 27);

// A leaf's point can stand where the straight drive to the next leaf's point meets a drop
// or a wall the leaves' boxes do not show (a big leaf over a box edge). Such edges are
// re-planned on the fine grid inside the two leaves' boxes, so the path stays drivable.
// Returns the repaired path; drive_m[i] gets the length (metres) of the drive along edge
// (raw[i - 1], raw[i]): its own length, its detour's, or +infinity when no detour joined it.
std::vector<RawNode> repair_leaf_edges(const PlanningMap& map, const CellLimits& cl,
                                       const SearchParams& sp, const std::vector<RawNode>& raw,
                                       const std::vector<OctreeKey>& keys, std::size_t& repaired,
                                       std::vector<double>& drive_m) {
  drive_m.assign(raw.size(), 0.0);
  // The same cell coordinates the drape walks, so repair and drape agree on every edge.
  const auto xy = [&](const RawNode& n) { return node_xy_cells(n.point_m, map.grid()); };
  // The column a node stands over, from the same snapped coordinates: a leaf's point on a
  // cell corner belongs to the cell above and right of it (the column its support was
  // found in), which rounding in metres can miss by one.
  const auto cell_of = [&](const RawNode& n) {
    const Eigen::Vector2d q = xy(n);
    return CellIndex{std::int32_t(std::floor(q.x())), std::int32_t(std::floor(q.y())), n.level};
  };
  std::vector<RawNode> out{raw.front()};
  for (std::size_t i = 1; i < raw.size(); ++i) {
    const RawNode &a = raw[i - 1], &b = raw[i];
    if (walkable(map.surfaces(), cl, xy(a), xy(b), a.level, b.level)) {
      drive_m[i] = (b.point_m - a.point_m).norm();
      out.push_back(b);
      continue;
    }
    drive_m[i] = std::numeric_limits<double>::infinity();
    const OctreeKey &ka = keys[i - 1], &kb = keys[i];
    const CellIndex ca = cell_of(a), cb = cell_of(b);
    // The two boxes' footprints plus a margin, wider only if the detour needs it. In z only
    // the band a vehicle can use: from the lower surface to a climb above the higher one
    // (a big leaf's height is air no vehicle reaches). Windows beyond kMaxRepairCells are
    // not tried: memory stays bounded, and an edge left unrepaired is reported.
    bool found = false;
    const std::int32_t band = cl.max_gap_cells + cl.clearance_cells + cl.max_step_cells + 1;
    for (std::int32_t margin : {2, 8, 32}) {
      const CellIndex lo{std::min(ka.x, kb.x) - margin, std::min(ka.y, kb.y) - margin,
                         std::min(a.level, b.level) - margin};
      const CellIndex hi{std::max(ka.x + ka.size(), kb.x + kb.size()) + margin,
                         std::max(ka.y + ka.size(), kb.y + kb.size()) + margin,
                         std::max(a.level, b.level) + band + margin};
      const double cells = double(hi.x - lo.x) * double(hi.y - lo.y) * double(hi.z - lo.z);
      if (cells > double(kMaxRepairCells)) break;
      GridGraph g(map.surfaces(), cl, lo, hi);
      if (!g.contains(ca) || !g.contains(cb) || !g.support(ca).valid || !g.support(cb).valid) {
        break;
      }
      const auto local = astar(g, g.id(ca), g.id(cb), sp);
      if (local.status != SearchStatus::kFound) continue;
      // The detour runs through cell centres, from ca's to cb's; a leaf's point can sit on a
      // cell corner, so the joins to a and b must be drivable too, or the detour is not one.
      std::vector<RawNode> detour{a};
      for (const auto id : local.nodes) {
        const RawNode n{map.grid().origin_m + g.point(id).cast<double>(), g.level(id)};
        if (n.point_m != detour.back().point_m) detour.push_back(n);
      }
      if (b.point_m != detour.back().point_m) detour.push_back(b);
      const auto joins = [&](std::size_t k) {
        return walkable(map.surfaces(), cl, xy(detour[k - 1]), xy(detour[k]), detour[k - 1].level,
                        detour[k].level);
      };
      if (!joins(1) || !joins(detour.size() - 1)) continue;
      out.insert(out.end(), detour.begin() + 1, detour.end() - 1);
      drive_m[i] = 0.0;
      for (std::size_t k = 1; k < detour.size(); ++k) {
        drive_m[i] += (detour[k].point_m - detour[k - 1].point_m).norm();
      }
      found = true;
      break;
    }
    repaired += found;
    out.push_back(b);  // unrepaired edges are left for the drape to report
  }
  return out;
}

// The octree graph is optimistic: it prices a move between two leaves as the distance
// between their points, but the drive may need a detour around what lies between them (a
// leaf over a box edge), or be impossible (a gap narrower than the vehicle). The repair
// measures each edge of a found route on the fine grid; the measured lengths replace the
// optimistic ones (infinity: blocked) and the octree is searched again, as lazy edge
// evaluation does, up to this many searches in all. Then the drape reports what is left
// (and the grid planner decides, where it can).
constexpr int kMaxOctreeSearches = 16;

// Searches, repairs the route's leaf edges, and searches again with the lengths measured.
// Fills r (status, cost, search stats summed over the searches), raw and keys.
void search_octree(PlanResult& r, OctreeGraph& graph, OctreeGraph::NodeId start,
                   OctreeGraph::NodeId goal, const PlanningMap& map, const CellLimits& cl,
                   const SearchParams& sp, std::vector<RawNode>& raw,
                   std::vector<OctreeKey>& keys) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchParams round = sp;
  PlanStats sum;
  std::vector<double> drive_m;
  for (int n = 1;; ++n) {
    const auto s = astar(graph, start, goal, round);
    raw.clear();
    keys.clear();
    collect(r, graph, s, map, raw);
    sum.expanded += s.expanded;
    sum.generated += s.generated;
    sum.search_bytes = std::max(sum.search_bytes, s.search_bytes);
    if (r.status != PlanStatus::kOk) break;
    for (auto id : s.nodes) keys.push_back(graph.key(id));
    r.stats.repaired_edges = 0;  // of the route returned
    const std::vector<RawNode> route = raw;
    raw = repair_leaf_edges(map, cl, sp, route, keys, r.stats.repaired_edges, drive_m);
    // A detour's excess is what it drives beyond the fine grid's own length for the move
    // (26-connected steps zigzag along any line that is not axial or diagonal). Search again
    // when a move is impossible, or when the excesses make the route more than 5 % (at least
    // 4 cells) longer than priced: a few cells are a corner's zigzag, not another way.
    bool blocked = false;
    double extra_m = 0.0, length_m = 0.0;
    std::vector<double> priced_m(route.size(), 0.0), excess_m(route.size(), 0.0);
    for (std::size_t i = 1; i < route.size(); ++i) {
      const Eigen::Vector3f a = route[i - 1].point_m.cast<float>(),
                            b = route[i].point_m.cast<float>();
      priced_m[i] = (b - a).norm();
      length_m += priced_m[i];
      if (std::isinf(drive_m[i])) {
        blocked = true;
      } else {
        // The octile distance is the lattice walk's length.
        excess_m[i] = std::max(0.0, drive_m[i] - heuristic_distance(Heuristic::kOctile, a, b));
        extra_m += excess_m[i];
      }
    }
    const double res = map.grid().resolution_m;
    if (!blocked && extra_m <= std::max(4.0 * res, 0.05 * length_m)) break;
    if (n == kMaxOctreeSearches) break;
    // Remaining budgets: the searches together keep the caller's limits.
    const double elapsed_ms = ms_since(t0);
    if (s.expanded >= round.max_expansions || elapsed_ms >= sp.timeout_ms) break;
    round.max_expansions -= s.expanded;
    round.timeout_ms = sp.timeout_ms - elapsed_ms;
    // The route's edge i joins s.nodes[i - 1] and s.nodes[i] (collect keeps one raw node per
    // id); a detoured move costs its priced length plus the detour's excess.
    for (std::size_t i = 1; i < route.size(); ++i) {
      if (std::isinf(drive_m[i])) {
        graph.block_edge(s.nodes[i - 1], s.nodes[i]);
      } else if (excess_m[i] > 0.0) {
        graph.set_edge_length(s.nodes[i - 1], s.nodes[i], float(priced_m[i] + excess_m[i]));
      }
    }
  }
  r.stats.search_ms = ms_since(t0);
  r.stats.expanded = sum.expanded;
  r.stats.generated = sum.generated;
  r.stats.search_bytes = sum.search_bytes;
  r.stats.blocked_edges = graph.blocked_edges();
  r.stats.measured_edges = graph.measured_edges();
}

// The heading-aware stage on an ok hard plan: its path replaced by the refined one, or the
// plan refused where the body fits no route. `walls`: make_walls(map, limits)'s.
void refine_plan_headings(PlanResult& r, const PlanningMap& map, const CellLimits& cl,
                          const BodyShape& body, const FootprintMask& walls,
                          const PlannerParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  HeadingResult h =
      refine_headings(r.path, map.surfaces(), map.grid(), cl, walls, body, params.heading);
  h.report.ms = ms_since(t0);
  if (!h.report.ran) return;  // a body the map's cells cannot resolve: the disc decides
  if (h.report.too_narrow_at) {
    r.status = PlanStatus::kNoPath;
    r.reason = detail::too_narrow_reason(*h.report.too_narrow_at, body);
  } else {
    r.path = std::move(h.path);
  }
  r.heading = h.report;
}

// Dense search state of the grid planner over the whole map.
double grid_search_bytes(const PlanningMap& map) {
  return double(map.grid().cell_count()) * double(GridGraph::kBytesPerCell);
}

// Refused before allocating when it cannot fit.
void check_grid_memory(const PlanningMap& map, std::size_t limit_bytes) {
  const double bytes = grid_search_bytes(map);
  if (bytes > double(limit_bytes)) {
    std::ostringstream os;
    os.precision(3);
    os << map_of(map.source(), map.grid()) << ": the grid planner needs "
       << bytes / double(1ull << 30) << " GiB (limit " << double(limit_bytes) / double(1ull << 30)
       << " GiB); use --planner octree or a coarser resolution";
    throw InputError(os.str());
  }
}

}  // namespace

PlanResult plan(const PreparedVehicle& vehicle, const Vec3& start_m, const Vec3& goal_m,
                const PlannerParams& params) {
  GS_CHECK(vehicle.prepared_for(params.constraints),
           "plan: the vehicle on " + vehicle.map().source() + " was not prepared for " +
               std::string(to_string(params.constraints)) + " constraints (PrepareOptions)");
  if (params.constraints == Constraints::kSoft) {
    PlanResult r = detail::plan_on(vehicle.soft_map(), start_m, goal_m, vehicle.limits(), params,
                                   nullptr, nullptr);
    r.stats.voxelize_ms = vehicle.map().voxelize_ms();
    return r;
  }
  return detail::plan_on(vehicle.map(), start_m, goal_m, vehicle.limits(), params,
                         vehicle.footprint(), vehicle.walls());
}

PlanResult plan(const PlanningMap& map, const Vec3& start_m, const Vec3& goal_m,
                const vehicles::PlannerLimits& limits, const PlannerParams& params) {
  const PreparedVehicle vehicle(map, limits, PrepareOptions::for_plans(params));
  PlanResult r = plan(vehicle, start_m, goal_m, params);
  r.stats.footprint_ms = vehicle.build_ms();
  return r;
}

PlanResult detail::plan_on(const PlanningMap& map, const Vec3& start_m, const Vec3& goal_m,
                           const vehicles::PlannerLimits& limits, const PlannerParams& params,
                           const FootprintMask* footprint, const FootprintMask* walls) {
  GS_CHECK(params.planner != PlannerKind::kHierarchical,
           "plan: the hierarchical planner plans a World (plan_hierarchical)");
  PlanResult r;
  r.planner = params.planner;
  r.constraints = params.constraints;
  const bool soft = params.constraints == Constraints::kSoft;
  // Soft+hard keeps the ground the hard limits keep  // Soft+hard keeps the ground the hard limits
  // keep, so a route exists exactly where one with hard limits does. Those ask first: to prove
  // there is none, soft+hard would search all the air above the map (10-14 M leaves and a timeout
  // on a 20 m map at 1/64 m cells).
  PlanStats check;
  std::optional<PlanResult> hard_answer;
  if (params.constraints == Constraints::kSoftHard) {
    PlannerParams hard = params;
    hard.constraints = Constraints::kHard;
    hard_answer = plan_on(map, start_m, goal_m, limits, hard, footprint, walls);
    hard_answer->constraints = Constraints::kSoftHard;
    hard_answer->stats.hard_check_expanded = hard_answer->stats.expanded;
    if (hard_answer->status != PlanStatus::kOk) return *hard_answer;
    check = hard_answer->stats;
  }
  // The vehicle's limits: what the repairs and the drape keep to (with soft constraints, the
  // step and slope its shortcuts keep to and the step it labels climbs and drops by).
  const CellLimits cl = CellLimits::from(limits, map.grid().resolution_m, footprint);
  // What the search enforces.
  const CellLimits search_cl = detail::search_limits(params.constraints, cl);
  r.start = detail::resolve_endpoint(map, search_cl, start_m, params.snap_tolerance_m, "start");
  r.goal = detail::resolve_endpoint(map, search_cl, goal_m, params.snap_tolerance_m, "goal");
  r.stats.voxelize_ms = map.voxelize_ms();

  const SearchParams& sp = params.search;

  std::vector<RawNode> raw;
  // The octree's graph and endpoints, kept for searching again without a passage the
  // heading-aware stage refused.
  std::optional<OctreeGraph> octree_graph;
  std::optional<OctreeGraph::NodeId> octree_start, octree_goal;
  std::vector<OctreeKey> keys;
  if (params.planner == PlannerKind::kGrid) {
    check_grid_memory(map, params.search.max_bytes);
    GridGraph graph(map.surfaces(), search_cl);
    graph.support(r.start.cell);
    graph.support(r.goal.cell);
    const auto s = astar(graph, graph.id(r.start.cell), graph.id(r.goal.cell), sp);
    collect(r, graph, s, map, raw);
    r.stats.leaves = map.grid().cell_count();
    r.stats.structure_bytes = map.surfaces().memory_bytes();
  } else {
    const Octree& tree = map.octree();  // checked: a map built with its octree
    r.stats.build_ms = map.octree_ms();
    OctreeGraph& graph =
        octree_graph.emplace(tree, map.surfaces(), search_cl, map.grid().resolution_m,
                             params.neighbors, params.constraints);
    const OctreeLeaf start_leaf = tree.locate(r.start.cell);
    const OctreeLeaf goal_leaf = tree.locate(r.goal.cell);
    // An endpoint rests on a surface inside a free leaf, so its leaf's bottom layer is the
    // endpoint's and the leaf is supported; a failure here would be a bug, reported as no path.
    const auto start_id = graph.add(start_leaf, &r.start.cell);
    const auto goal_id = graph.add(goal_leaf, &r.goal.cell);
    if (!start_id || !goal_id) {
      r.status = PlanStatus::kNoPath;
    } else if (start_leaf.slot == goal_leaf.slot) {
      // One leaf holds both: the straight move is the route, checked below like any edge.
      r.status = PlanStatus::kOk;
      raw.push_back({map.grid().cell_center(r.start.cell), r.start.level});
      raw.push_back({map.grid().cell_center(r.goal.cell), r.goal.level});
      keys = {start_leaf.key, start_leaf.key};
      if (!soft) {
        std::vector<double> drive_m;
        const auto t1 = std::chrono::steady_clock::now();
        raw = repair_leaf_edges(map, cl, sp, raw, keys, r.stats.repaired_edges, drive_m);
        r.stats.search_ms += ms_since(t1);
      }
    } else if (soft) {
      // Nothing to repair: no limit holds the route, and the drape drops it as it is.
      const auto s = astar(graph, *start_id, *goal_id, sp);
      collect(r, graph, s, map, raw);
    } else {
      search_octree(r, graph, *start_id, *goal_id, map, cl, sp, raw, keys);
      octree_start = start_id;
      octree_goal = goal_id;
    }

    r.stats.leaves = tree.leaf_count();
    r.stats.structure_bytes = tree.memory_bytes() + map.surfaces().memory_bytes();
  }
  // The hard limits' search counts in soft+hard's.
  r.stats.search_ms += check.search_ms;
  r.stats.expanded += check.expanded;
  r.stats.generated += check.generated;
  r.stats.hard_check_expanded = check.expanded;
  r.stats.total_ms = r.stats.build_ms + r.stats.search_ms;

  const auto drape_route = [&] {
    r.raw_path.clear();
    r.raw_levels.clear();
    r.raw_length_m = 0.0;
    for (const RawNode& n : raw) {
      r.raw_path.push_back(n.point_m);
      r.raw_levels.push_back(n.level);
    }
    for (std::size_t i = 1; i < r.raw_path.size(); ++i) {
      r.raw_length_m += (r.raw_path[i] - r.raw_path[i - 1]).norm();
    }
    const auto t0 = std::chrono::steady_clock::now();
    DrapeOptions dopt;
    dopt.shortcut = params.shortcut;
    dopt.follow_route_height = soft;
    r.path = drape(raw, map.surfaces(), map.grid(), cl, dopt);
    r.path.face_lead_m = map.body_radius_cells() * map.grid().resolution_m;
    r.stats.drape_ms += ms_since(t0);
    // Never hand out a path the vehicle cannot drive: the octree's coarse route crossed
    // something no nearby detour fixes (a narrow trench under a big leaf), or a soft route
    // floats over a column with nothing under it.
    if (r.path.limit_violations > 0) r.status = PlanStatus::kUnsoundPath;
  };
  if (r.status == PlanStatus::kOk) drape_route();
  const BodyShape body = BodyShape::of(limits);
  if (r.status == PlanStatus::kOk && params.constraints == Constraints::kHard &&
      params.heading.enabled && resolves(body, map.grid().resolution_m)) {
    std::optional<FootprintMask> own_walls;
    if (walls == nullptr) walls = &own_walls.emplace(make_walls(map, limits, params.threads));
    HeadingReport total;
    for (int round = 0;; ++round) {
      refine_plan_headings(r, map, cl, body, *walls, params);
      if (!r.heading) break;
      total = detail::merged(total, *r.heading);
      total.rounds = std::size_t(round);
      r.heading = total;
      // Refused: the octree searches again without the passage, a few times.
      if (r.status == PlanStatus::kOk || !octree_graph || !octree_start ||
          round == params.heading.max_searches) {
        break;
      }
      const Vec3 at = *r.heading->too_narrow_at - map.grid().origin_m;
      octree_graph->exclude_disc(at.head<2>().cast<float>(), float(body.circumradius_m()));
      const PlanStats before = r.stats;
      r.status = PlanStatus::kOk;
      r.reason.clear();
      search_octree(r, *octree_graph, *octree_start, *octree_goal, map, cl, sp, raw, keys);
      r.stats.search_ms += before.search_ms;
      r.stats.expanded += before.expanded;
      r.stats.generated += before.generated;
      r.stats.search_bytes = std::max(r.stats.search_bytes, before.search_bytes);
      if (r.status != PlanStatus::kOk) {
        // No route around it either: the passage's refusal is the answer.
        r.reason = total.too_narrow_at ? detail::too_narrow_reason(*total.too_narrow_at, body) : "";
        break;
      }
      drape_route();
      if (r.status != PlanStatus::kOk) break;
    }
  }
  // The fine grid decides, when its search state fits, where the octree's answer cannot be
  // trusted: an unsound route, or no route once edges were blocked (a repair window is
  // local, so a blocked move may have been drivable by a wider detour).
  const bool doubtful = r.status == PlanStatus::kUnsoundPath ||
                        (r.status == PlanStatus::kNoPath && r.stats.blocked_edges > 0);
  // Soft+hard: the hard limits' route is a route on the same ground. (A floating octree
  // route jumps between big leaves of air whose straight lines the ground cannot follow;
  // the grid would have to search all the air instead.)
  if (hard_answer && r.status != PlanStatus::kOk) {
    PlanResult h = std::move(*hard_answer);
    h.fell_back_to_hard = true;
    h.stats.search_ms = r.stats.search_ms;  // both searches
    h.stats.total_ms = h.stats.build_ms + h.stats.search_ms;
    h.stats.expanded = r.stats.expanded;
    h.stats.generated = r.stats.generated;
    h.stats.peak_rss_bytes = peak_rss_bytes();
    return h;
  }
  if (doubtful && !soft && params.planner == PlannerKind::kOctree &&
      grid_search_bytes(map) <= double(params.search.max_bytes)) {
    PlannerParams grid_params = params;
    grid_params.planner = PlannerKind::kGrid;
    PlanResult g = plan_on(map, start_m, goal_m, limits, grid_params, footprint, walls);
    g.planner = PlannerKind::kOctree;
    g.fell_back_to_grid = true;
    g.stats.build_ms += r.stats.build_ms;
    g.stats.search_ms += r.stats.search_ms;
    g.stats.total_ms = g.stats.build_ms + g.stats.search_ms;
    g.stats.expanded += r.stats.expanded;
    g.stats.generated += r.stats.generated;
    g.stats.repaired_edges = r.stats.repaired_edges;
    g.stats.blocked_edges = r.stats.blocked_edges;
    g.stats.measured_edges = r.stats.measured_edges;
    g.stats.leaves = r.stats.leaves;  // the octree's; the grid's structure was used too
    return g;
  }
  r.stats.peak_rss_bytes = peak_rss_bytes();
  return r;
}

namespace detail {

std::string too_narrow_reason(const Vec3& at, const BodyShape& body) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << "too_narrow_at (" << at.x() << ", " << at.y() << ", " << at.z()
     << "): the vehicle's " << 2 * body.half_length_m << " x " << 2 * body.half_width_m
     << " m outline fits no route there";
  return os.str();
}

HeadingReport merged(const HeadingReport& a, const HeadingReport& b) {
  HeadingReport m = b;
  m.stretches += a.stretches;
  m.replanned += a.replanned;
  m.widened += a.widened;
  m.expanded += a.expanded;
  m.ms += a.ms;
  return m;
}

}  // namespace detail

}  // namespace groundstar::planner
