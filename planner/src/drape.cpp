#include "groundstar/planner/drape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace groundstar::planner {

std::string_view to_string(SegmentKind k) {
  switch (k) {
    case SegmentKind::kGround:
      return "ground";
    case SegmentKind::kObstacle:
      return "obstacle";
    case SegmentKind::kClimb:
      return "climb";
    case SegmentKind::kDescent:
      return "descent";
    case SegmentKind::kDrop:
      return "drop";
  }
  return "?";
}

std::size_t DrapedPath::climbs_over_limit() const {
  return std::size_t(
      std::count_if(climbs.begin(), climbs.end(), [](const Climb& c) { return c.exceeds_limit; }));
}

namespace {

// One point of a surface profile: where the walk stands, on which surface.
struct Sample {
  Eigen::Vector2d xy;  // cells
  std::int32_t level;
  bool ground;
  float slope_rad;
  bool sloped;  // the surface is a slope (sloped_top)
  /// The column the walk left to get here: a sample is taken only where the level or the
  /// ground changes, so the last sample's surface may not be the one just before the change
  /// (the lower end of a ramp follows its edge column).
  float left_slope_rad = 0.0f;
  bool left_sloped = false;
};

struct WalkResult {
  bool ok = false;
  std::int32_t end_level = 0;
  std::int32_t up = 0, down = 0;  // total climb and descent, cells
};

// The columns the straight line a -> b (cells, x-y) crosses, in order (2D DDA): the column
// it is in (cx, cy), and the line parameter t at which it leaves it for the next in x, in y
// or, through a corner exactly, diagonally. A start on a cell boundary belongs to the
// column the line leaves into.
struct LineCells {
  LineCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b) : d(b - a) {
    const double len = d.norm();
    const Eigen::Vector2d a0 = len > 0 ? Eigen::Vector2d(a + d * (1e-9 / len)) : a;
    cx = std::int32_t(std::floor(a0.x()));
    cy = std::int32_t(std::floor(a0.y()));
    sx = d.x() > 0 ? 1 : -1;
    sy = d.y() > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    tdx = d.x() != 0 ? std::abs(1.0 / d.x()) : inf;
    tdy = d.y() != 0 ? std::abs(1.0 / d.y()) : inf;
    tx = d.x() != 0 ? ((sx > 0 ? (cx + 1 - a.x()) : (a.x() - cx)) * tdx) : inf;
    ty = d.y() != 0 ? ((sy > 0 ? (cy + 1 - a.y()) : (a.y() - cy)) * tdy) : inf;
    max_steps = int(std::abs(d.x()) + std::abs(d.y())) + 3;
  }
  // The end point lies in the current column.
  bool done() const { return std::min(tx, ty) >= 1.0 - 1e-9; }
  bool at_corner() const { return std::abs(tx - ty) < 1e-9; }
  bool x_first() const { return tx < ty; }
  // Where the current column ends (1 at most).
  double next_t() const { return std::min(std::min(tx, ty), 1.0); }
  // Into the next column; each returns the t it entered it at.
  double step_x() {
    const double t = tx;
    cx += sx;
    tx += tdx;
    return t;
  }
  double step_y() {
    const double t = ty;
    cy += sy;
    ty += tdy;
    return t;
  }
  double step_diagonal() {
    const double t = tx;
    cx += sx;
    cy += sy;
    tx += tdx;
    ty += tdy;
    return t;
  }

  Eigen::Vector2d d;
  std::int32_t cx = 0, cy = 0;
  int sx = 1, sy = 1, max_steps = 0;
  double tdx = 0, tdy = 0, tx = 0, ty = 0;
};

class Walker {
 public:
  Walker(const SurfaceIndex& s, const CellLimits& l) : surfaces_(s), limits_(l) {}

  // The surface of column (x, y) a vehicle on `level` (a slope if `sloped`) moves onto:
  // within a step of it and acceptable to the limits; the nearest, ties upward.
  std::optional<Surface> choose(std::int32_t x, std::int32_t y, std::int32_t level,
                                bool sloped) const {
    if (x < 0 || y < 0 || x >= surfaces_.nx() || y >= surfaces_.ny()) return std::nullopt;
    std::optional<Surface> best;
    surfaces_.for_each_surface(x, y, [&](const Surface& s) {
      const std::int32_t d = std::abs(s.z - level);
      if (!limits_.step_ok(level, sloped, s.z, s.sloped) || !limits_.supports(x, y, s, 0)) return;
      const std::int32_t best_d = best ? std::abs(best->z - level) : d + 1;
      if (d < best_d || (d == best_d && s.z > best->z)) best = s;
    });
    return best;
  }

  // Walks the straight line a -> b (cells, xy) from `level`, column by column (2D DDA).
  // Appends samples at every surface change when `out` is given.
  // The surface a point at height z (cells) in column (x, y) drops onto: the nearest one
  // below it, or the top of the obstacle it is in. Empty when the column has none (no
  // floor, nothing below) or the map is outside.
  std::optional<Surface> drop(std::int32_t x, std::int32_t y, double z) const {
    if (x < 0 || y < 0 || x >= surfaces_.nx() || y >= surfaces_.ny()) return std::nullopt;
    const std::int32_t zc =
        std::clamp(std::int32_t(std::floor(z)), std::int32_t{0}, surfaces_.nz() - 1);
    for (const SurfaceRun& run : surfaces_.column(x, y)) {
      if (run.z_begin <= zc && zc < run.z_end) {
        if (run.z_end >= surfaces_.nz()) return std::nullopt;  // solid to the map top
        return surfaces_.below(x, y, run.z_end);
      }
    }
    return surfaces_.below(x, y, zc);
  }

  // Soft constraints: walks the straight line a -> b (cells, xy) of a route floating from
  // height za to zb (cells), column by column, each column's surface the one the route
  // drops onto there (at the height it has in the middle of that column; the last column at
  // zb). The first column keeps `level` when it has that surface. No limit applies.
  WalkResult drop_walk(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double za, double zb,
                       std::int32_t level, std::vector<Sample>* out) const {
    WalkResult r;
    LineCells line(a, b);
    const auto height = [&](double t) { return za + std::clamp(t, 0.0, 1.0) * (zb - za); };
    std::optional<Surface> s;
    if (line.cx >= 0 && line.cy >= 0 && line.cx < surfaces_.nx() && line.cy < surfaces_.ny()) {
      surfaces_.for_each_surface(line.cx, line.cy, [&](const Surface& q) {
        if (q.z == level) s = q;
      });
    }
    if (!s) s = drop(line.cx, line.cy, line.done() ? zb : height(0.5 * line.next_t()));
    if (!s) return r;
    if (out) out->push_back({a, s->z, s->ground, s->slope_rad, s->sloped});
    accumulate(r, level, s->z);
    level = s->z;
    bool ground = s->ground;
    for (int i = 0; i < line.max_steps && !line.done(); ++i) {
      // Through a corner exactly: straight into the diagonal column.
      const double t_in = line.at_corner() ? line.step_diagonal()
                          : line.x_first() ? line.step_x()
                                           : line.step_y();
      const Surface left = *s;
      s = drop(line.cx, line.cy, line.done() ? zb : height(0.5 * (t_in + line.next_t())));
      if (!s) return r;
      arrive(r, out, a + std::min(t_in, 1.0) * line.d, *s, left, level, ground);
    }
    r.ok = true;
    r.end_level = level;
    return r;
  }

  // Walks the straight line a -> b (cells, xy) from `level`, column by column (2D DDA).
  // Appends samples at every surface change when `out` is given.
  WalkResult walk(const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::int32_t level,
                  std::vector<Sample>* out) const {
    WalkResult r;
    LineCells line(a, b);
    auto s = choose(line.cx, line.cy, level, false);
    if (!s) return r;
    if (out) out->push_back({a, s->z, s->ground, s->slope_rad, s->sloped});
    accumulate(r, level, s->z);
    level = s->z;
    bool ground = s->ground, sloped = s->sloped;
    // Column by column until the end point; one that lies on a cell boundary is reached
    // from whichever column the line arrives in. Each step passes at least one boundary.
    for (int i = 0; i < line.max_steps && !line.done(); ++i) {
      double t;
      bool step_x = line.x_first();
      std::optional<Surface> next;
      if (line.at_corner()) {
        // Through a corner exactly: as a diagonal grid move, straight into the diagonal
        // column when one of the two side columns is passable (no squeezing between two
        // obstacles that meet at the corner); else by whichever side keeps the level best.
        const auto via_x = choose(line.cx + line.sx, line.cy, level, sloped),
                   via_y = choose(line.cx, line.cy + line.sy, level, sloped);
        if (via_x || via_y) next = choose(line.cx + line.sx, line.cy + line.sy, level, sloped);
        step_x = via_x && (!via_y || std::abs(via_x->z - level) <= std::abs(via_y->z - level));
      }
      if (next) {
        t = line.step_diagonal();
      } else if (step_x) {
        t = line.step_x();
      } else {
        t = line.step_y();
      }
      const Surface left = *s;
      s = next ? next : choose(line.cx, line.cy, level, sloped);
      if (!s) return r;
      sloped = s->sloped;
      arrive(r, out, a + std::min(t, 1.0) * line.d, *s, left, level, ground);
    }
    r.ok = true;
    r.end_level = level;
    return r;
  }

 private:
  // The walk reaches surface s at `at`: where it changes the level or the kind of ground, a
  // sample (when `out`) and its climb or descent.
  static void arrive(WalkResult& r, std::vector<Sample>* out, const Eigen::Vector2d& at,
                     const Surface& s, const Surface& left, std::int32_t& level, bool& ground) {
    if (s.z == level && s.ground == ground) return;
    if (out)
      out->push_back({at, s.z, s.ground, s.slope_rad, s.sloped, left.slope_rad, left.sloped});
    accumulate(r, level, s.z);
    level = s.z;
    ground = s.ground;
  }
  static void accumulate(WalkResult& r, std::int32_t from, std::int32_t to) {
    if (to > from) r.up += to - from;
    if (to < from) r.down += from - to;
  }
  const SurfaceIndex& surfaces_;
  const CellLimits& limits_;
};

// A route to drape: points (cells, xy), the level the vehicle stands on at each, and the
// climb and descent done up to each (cells). With soft constraints also the route's own
// height at each point (cells; empty otherwise) and, per edge k (from point k - 1 to k),
// whether it is the route's own floating edge, dropped onto the surface (true), or a
// shortcut the surface walk drives within the limits.
struct Route {
  std::vector<Eigen::Vector2d> xy;
  std::vector<std::int32_t> level;
  std::vector<std::int64_t> up, down;
  std::vector<double> height;
  std::vector<bool> dropped;

  void push(const Eigen::Vector2d& p, std::int32_t lv, double h, bool drop) {
    xy.push_back(p);
    level.push_back(lv);
    height.push_back(h);
    dropped.push_back(drop);
  }
};

// Inserts points so that consecutive ones are at most one cell apart, giving the shortcut
// search candidates along long edges (octree leaves are far apart). An inserted point
// takes its edge's end level until follow() walks it, and (soft) a height on its edge.
Route densify(const std::vector<Eigen::Vector2d>& xy, const std::vector<std::int32_t>& level,
              const std::vector<double>& height, bool dropped) {
  Route r;
  r.push(xy[0], level[0], height.empty() ? 0.0 : height[0], false);
  for (std::size_t i = 1; i < xy.size(); ++i) {
    // floor: a diagonal grid move is not split, so no point lands on a cell corner.
    const int pieces = std::max(1, int(std::floor((xy[i] - xy[i - 1]).norm() + 1e-9)));
    for (int k = 1; k <= pieces; ++k) {
      double t = double(k) / pieces;
      Eigen::Vector2d p = xy[i - 1] + (xy[i] - xy[i - 1]) * t;
      // A point exactly on a cell corner would let the walks on either side of it skip the
      // corner rule; move it a hair along its edge.
      if (k < pieces && p.x() == std::round(p.x()) && p.y() == std::round(p.y())) {
        t -= 1e-3 / pieces;
        p = xy[i - 1] + (xy[i] - xy[i - 1]) * t;
      }
      const double h = height.empty() ? 0.0 : height[i - 1] + (height[i] - height[i - 1]) * t;
      r.push(p, level[i], h, dropped);
    }
  }
  if (height.empty()) r.height.clear();
  r.up.assign(r.xy.size(), 0);
  r.down.assign(r.xy.size(), 0);
  return r;
}

// Drives edge k of the route from the level at its start: dropped onto the surface under
// the floating route, or walked within the limits.
WalkResult walk_edge(const Route& r, std::size_t k, const Walker& walker,
                     std::vector<Sample>* out) {
  if (r.dropped[k]) {
    return walker.drop_walk(r.xy[k - 1], r.xy[k], r.height[k - 1], r.height[k], r.level[k - 1],
                            out);
  }
  return walker.walk(r.xy[k - 1], r.xy[k], r.level[k - 1], out);
}

// Walks the route edge by edge from its first level; returns the edges it could not follow.
int follow(Route& r, const Walker& walker) {
  int failures = 0;
  for (std::size_t i = 1; i < r.xy.size(); ++i) {
    const WalkResult w = walk_edge(r, i, walker, nullptr);
    if (w.ok) {
      r.level[i] = w.end_level;
      r.up[i] = r.up[i - 1] + w.up;
      r.down[i] = r.down[i - 1] + w.down;
    } else {
      // The surface walk cannot follow this edge (a coarse leaf spanning a drop, or a
      // floating route over a column with nothing below): keep the node's own level and
      // report it instead of hiding it.
      ++failures;
      const std::int32_t dl = r.level[i] - r.level[i - 1];
      r.up[i] = r.up[i - 1] + std::max(0, dl);
      r.down[i] = r.down[i - 1] + std::max(0, -dl);
    }
  }
  return failures;
}

// Greedy line of sight: from each kept point, a far point reached by a straight walk that
// ends on the same level and climbs and descends no more than the route did. Reach is
// searched by doubling then bisection, so a long straight route costs O(n log n) walks
// of total length, not O(n^2). The walk keeps to the limits, so a shortcut never crosses
// a climb or a drop beyond them: those stay as the route has them.
std::vector<std::size_t> shortcut(const Route& r, const Walker& walker) {
  const std::size_t n = r.xy.size();
  const auto sees = [&](std::size_t i, std::size_t j) {
    const WalkResult w = walker.walk(r.xy[i], r.xy[j], r.level[i], nullptr);
    return w.ok && w.end_level == r.level[j] && w.up <= r.up[j] - r.up[i] &&
           w.down <= r.down[j] - r.down[i];
  };
  std::vector<std::size_t> keep{0};
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t good = i + 1, bad = n;  // i sees `good`; `bad` is past the reach
    for (std::size_t step = 2; good + 1 < n; step *= 2) {
      const std::size_t j = std::min(n - 1, i + step);
      if (!sees(i, j)) {
        bad = j;
        break;
      }
      good = j;
    }
    while (bad - good > 1) {
      const std::size_t mid = good + (bad - good) / 2;
      (sees(i, mid) ? good : bad) = mid;
    }
    keep.push_back(good);
    i = good;
  }
  return keep;
}

// The kept points; an edge between two points that were not neighbours is a shortcut, so
// it is walked within the limits.
Route select(const Route& r, const std::vector<std::size_t>& keep) {
  Route out;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    const std::size_t k = keep[i];
    out.push(r.xy[k], r.level[k], r.height.empty() ? 0.0 : r.height[k],
             i > 0 && k == keep[i - 1] + 1 && r.dropped[k]);
    out.up.push_back(r.up[k]);
    out.down.push_back(r.down[k]);
  }
  if (r.height.empty()) out.height.clear();
  return out;
}

}  // namespace

Eigen::Vector2d node_xy_cells(const Vec3& point_m, const worlds::GridSpec& grid) {
  const Eigen::Vector2d q = ((point_m - grid.origin_m) / grid.resolution_m).head<2>();
  return q.unaryExpr([](double v) {
    const double h = std::round(v * 2.0) / 2.0;
    return std::abs(v - h) < 1e-4 ? h : v;
  });
}

std::optional<std::int32_t> walk_end_level(const SurfaceIndex& surfaces, const CellLimits& limits,
                                           const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                           std::int32_t level_a) {
  const WalkResult w = Walker(surfaces, limits).walk(a, b, level_a, nullptr);
  if (!w.ok) return std::nullopt;
  return w.end_level;
}

bool walkable(const SurfaceIndex& surfaces, const CellLimits& limits, const Eigen::Vector2d& a,
              const Eigen::Vector2d& b, std::int32_t level_a, std::int32_t level_b) {
  const WalkResult w = Walker(surfaces, limits).walk(a, b, level_a, nullptr);
  return w.ok && w.end_level == level_b;
}

DrapedPath drape(const std::vector<RawNode>& raw, const SurfaceIndex& surfaces,
                 const worlds::GridSpec& grid, const CellLimits& limits,
                 const DrapeOptions& options) {
  DrapedPath out;
  if (raw.empty()) return out;
  const double res = grid.resolution_m;
  const Walker walker(surfaces, limits);
  const bool soft = options.follow_route_height;
  std::vector<Eigen::Vector2d> raw_xy(raw.size());
  std::vector<std::int32_t> raw_level(raw.size());
  std::vector<double> raw_height;  // soft: the route's own height, cells
  for (std::size_t i = 0; i < raw.size(); ++i) {
    raw_xy[i] = node_xy_cells(raw[i].point_m, grid);
    raw_level[i] = raw[i].level;
    if (soft) raw_height.push_back((raw[i].point_m.z() - grid.origin_m.z()) / res);
  }
  Route route;
  if (options.shortcut) {
    route = densify(raw_xy, raw_level, raw_height, soft);
    out.limit_violations = follow(route, walker);
    // Two rounds: the second pulls the first's corners tighter. A soft route takes one: its
    // kept floating edges have no walk within the limits to densify along.
    for (int round = 0; round < (soft ? 1 : 2); ++round) {
      route = select(route, shortcut(route, walker));
      if (round == 0 && !soft) {
        // The second round's allowances are the first round's climbs, which are no more
        // than the search chose.
        route = densify(route.xy, route.level, {}, false);
        follow(route, walker);
      }
    }
  } else {
    for (std::size_t i = 0; i < raw.size(); ++i) {
      route.push(raw_xy[i], raw_level[i], soft ? raw_height[i] : 0.0, soft && i > 0);
    }
    if (!soft) route.height.clear();
    route.up.assign(raw.size(), 0);
    route.down.assign(raw.size(), 0);
    out.limit_violations = follow(route, walker);
  }
  const auto& xy = route.xy;
  const auto& level = route.level;

  // Surface profile along the route.
  std::vector<Sample> samples;
  for (std::size_t i = 0, j = 1; j < xy.size(); ++i, ++j) {
    const std::size_t before = samples.size();
    const WalkResult w = walk_edge(route, j, walker, &samples);
    if (!w.ok) {
      // Only unsound raw edges get here: step straight to the node's level.
      samples.resize(before);
      samples.push_back({xy[i], level[i], false, 0.0f, false});
      samples.push_back({xy[j], level[j], false, 0.0f, false});
    }
  }
  if (samples.empty()) samples.push_back({xy[0], level[0], false, 0.0f, false});
  {
    const Sample& last = samples.back();
    samples.push_back({xy.back(), level.back(), last.ground, last.slope_rad, last.sloped});
  }

  // Polyline: a vertical segment where the surface height jumps, unless it is one cell
  // onto or off a slope (a ramp's voxel staircase).
  const float ramp = float(options.ramp_min_slope_deg * 3.14159265358979 / 180.0);
  const auto to_world = [&](const Eigen::Vector2d& p, std::int32_t lv) {
    return Vec3(grid.origin_m.x() + p.x() * res, grid.origin_m.y() + p.y() * res,
                grid.origin_m.z() + lv * res);
  };
  const auto flat_kind = [](bool ground) {
    return ground ? SegmentKind::kGround : SegmentKind::kObstacle;
  };
  // A vertical change of more cells than the step limit: a climb that exceeds it, or a
  // drop (only soft routes, and unsound edges, have them).
  const auto beyond_limit = [&](double dz) {
    return std::lround(std::abs(dz) / res) > std::max(limits.max_step_cells, 0);
  };
  const auto add_segment = [&](SegmentKind kind, const Vec3& a, const Vec3& b) {
    if ((b - a).norm() < 1e-12) return;
    const double dz = b.z() - a.z();
    if (kind == SegmentKind::kDescent && beyond_limit(dz)) kind = SegmentKind::kDrop;
    out.segments.push_back({kind, a, b, dz});
    if (kind == SegmentKind::kClimb) {
      out.climbs.push_back({out.length_m, a, b, dz, beyond_limit(dz)});
    } else if (kind == SegmentKind::kDrop) {
      out.drops.push_back({out.length_m, a, b, -dz});
    }
    if (kind == SegmentKind::kClimb || kind == SegmentKind::kDescent ||
        kind == SegmentKind::kDrop) {
      out.max_step_m = std::max(out.max_step_m, std::abs(dz));
    }
    out.length_m += (b - a).norm();
    out.points.push_back(b);
  };
  Vec3 cur = to_world(samples[0].xy, samples[0].level);
  out.points.push_back(cur);
  std::int32_t cur_level = samples[0].level;  // may be one cell above cur on a ramp
  bool cur_ground = samples[0].ground;
  float cur_slope = samples[0].slope_rad;
  bool cur_sloped = samples[0].sloped;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    const Vec3 at_old = to_world(s.xy, cur_level);
    const Vec3 at_new = to_world(s.xy, s.level);
    const double dz = at_new.z() - at_old.z();
    // One cell onto or off a slope steep enough, or any slope the planner may step by a cell.
    const bool is_ramp = std::abs(dz) <= 1.5 * res &&
                         (std::max({cur_slope, s.slope_rad, s.left_slope_rad}) >= ramp ||
                          cur_sloped || s.sloped || s.left_sloped);
    if (std::abs(dz) < 1e-9 || (is_ramp && i + 1 == samples.size())) {
      add_segment(flat_kind(cur_ground), cur, at_new);
      cur = at_new;
    } else if (is_ramp) {
      // A voxelised ramp rises a cell at each crossing: the path meets each crossing at the
      // level before it, so the slope runs from crossing to crossing.
      add_segment(flat_kind(cur_ground), cur, at_old);
      cur = at_old;
    } else {
      add_segment(flat_kind(cur_ground), cur, at_old);
      add_segment(dz > 0 ? SegmentKind::kClimb : SegmentKind::kDescent, at_old, at_new);
      cur = at_new;
    }
    cur_level = s.level;
    cur_ground = s.ground;
    cur_slope = s.slope_rad;
    cur_sloped = s.sloped;
  }
  if (cur.z() != to_world(samples.back().xy, cur_level).z()) {
    add_segment(flat_kind(cur_ground), cur, to_world(samples.back().xy, cur_level));
  }
  return out;
}

}  // namespace groundstar::planner
