#include "groundstar/planner/heading.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <string>

namespace groundstar::planner {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double a) { return std::remainder(a, kTwoPi); }

}  // namespace

std::vector<Pivot> find_pivots(const DrapedPath& path, double pivot_min_rad) {
  std::vector<Pivot> out;
  const auto& p = path.points;
  const auto& h = path.headings_rad;
  if (h.size() != p.size()) return out;
  double s = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    s += (p[i] - p[i - 1]).norm();
    const double turn = wrap(h[i] - h[i - 1]);
    if (std::abs(turn) >= pivot_min_rad) out.push_back({s, p[i], h[i - 1], h[i]});
  }
  return out;
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A point of the route being refined: where (metres) and on which level.
struct RoutePoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  std::int32_t level = 0;
};

// Arc-length interval of the route where the body driven along it meets walls.
struct Stretch {
  double from_m = 0.0, to_m = 0.0;  // of the first and last hit
  std::vector<RoutePoint> hits;     // where, in route order
};

// A straight pass the body fits through a narrow place: from `a` (on `level`) to `b` at
// `heading`; it may change level on the way (up a ramp between walls).
// `a` to `in` are where it may be entered, `out` to `b` where it may be left (the body has
// passed the narrow place once its centre is at `out`).
struct Gate {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), in = a, out = a, b = a;
  double heading = 0.0;
  std::int32_t level = 0;
};

class Refiner {
 public:
  Refiner(const SurfaceIndex& surfaces, const worlds::GridSpec& grid, const CellLimits& limits,
          const FootprintMask& walls, const BodyShape& body, const HeadingParams& params,
          std::optional<double> start_heading)
      : surfaces_(surfaces),
        grid_(grid),
        limits_(limits),
        walls_(walls),
        body_(body),
        params_(params),
        start_heading_(start_heading),
        res_(grid.resolution_m) {}

  std::int32_t level_of(const Vec3& q) const {
    return std::int32_t(std::lround((q.z() - grid_.origin_m.z()) / res_));
  }
  Eigen::Vector2d cells(const Eigen::Vector2d& xy_m) const {
    return (xy_m - grid_.origin_m.head<2>()) / res_;
  }

  // The level the body, driven straight from `a` to `b` (metres; either way along its
  // `heading`) from `level`, arrives on, where the surface walk allows the drive and it meets
  // no wall; empty where not. A drive that stays on its level is one rectangle; one that
  // changes level (a ramp) is swept in pieces, each on the level the walk has reached, so a
  // pass up a ramp between walls is checked where the body is.
  std::optional<std::int32_t> pass(const BodySweep& sw, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b, double heading,
                                   std::int32_t level) const {
    const auto end = walk_end_level(surfaces_, limits_, cells(a), cells(b), level);
    if (!end) return std::nullopt;
    if (*end == level) {
      if (!sw.straight_clear(a, b, heading, level)) return std::nullopt;
      return level;
    }
    constexpr double kPieceM = 0.1;
    const int n = std::max(1, int(std::ceil((b - a).norm() / kPieceM)));
    Eigen::Vector2d from = a;
    std::int32_t lv = level;
    for (int i = 1; i <= n; ++i) {
      const Eigen::Vector2d to = a + (double(i) / n) * (b - a);
      const auto e = walk_end_level(surfaces_, limits_, cells(from), cells(to), lv);
      if (!e || !sw.straight_clear(from, to, heading, lv) || !sw.clear({to, heading}, *e)) {
        return std::nullopt;
      }
      from = to;
      lv = *e;
    }
    return lv;
  }
  // The level a walk from `a` on `level` ends on at `b` (metres), or `level` where it fails.
  std::int32_t level_at(const Eigen::Vector2d& a, std::int32_t level,
                        const Eigen::Vector2d& b) const {
    return walk_end_level(surfaces_, limits_, cells(a), cells(b), level).value_or(level);
  }

  // A sweep over the cells within `pad_m` of the box of `pts` (metres).
  BodySweep sweep_around(const std::vector<Eigen::Vector2d>& pts, double pad_m) const {
    Eigen::Vector2d lo = pts.front(), hi = pts.front();
    for (const auto& p : pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector2d a = cells(lo) - Eigen::Vector2d::Constant(pad_m / res_ + 2.0);
    const Eigen::Vector2d b = cells(hi) + Eigen::Vector2d::Constant(pad_m / res_ + 2.0);
    const Eigen::Array4i region(std::int32_t(std::floor(a.x())), std::int32_t(std::floor(a.y())),
                                std::int32_t(std::ceil(b.x())), std::int32_t(std::ceil(b.y())));
    return BodySweep(walls_, grid_, limits_, body_, region);
  }

  // The stretches of `path` (with headings) where the body driven as a polyline meets a
  // wall: straight along each segment, turning in place at each vertex; hits closer than
  // twice the circumradius join one stretch. Scanned in pieces of bounded length, so the
  // sweeps' memory grows with the route, not the map.
  std::vector<Stretch> scan(const DrapedPath& path) const {
    std::vector<Stretch> out;
    const auto& p = path.points;
    const auto& h = path.headings_rad;
    constexpr double kPieceM = 12.0;
    constexpr double kLocateM = 0.05;  // a straight hit is located to this along its segment
    const double pad = body_.circumradius_m();
    double s = 0.0;
    std::size_t i = 0;
    const auto hit = [&](double at, const Vec3& where) {
      const RoutePoint q{where.head<2>(), level_of(where)};
      if (!out.empty() && at - out.back().to_m <= 2.0 * pad) {
        out.back().to_m = at;
        out.back().hits.push_back(q);
      } else {
        out.push_back({at, at, {q}});
      }
    };
    while (i + 1 < p.size()) {
      // A piece: points i .. j.
      std::size_t j = i;
      double len = 0.0;
      std::vector<Eigen::Vector2d> pts{p[i].head<2>()};
      while (j + 1 < p.size() && (len < kPieceM || j == i)) {
        len += (p[j + 1] - p[j]).norm();
        ++j;
        pts.push_back(p[j].head<2>());
      }
      const BodySweep sw = sweep_around(pts, pad);
      for (std::size_t k = i; k < j; ++k) {
        const Eigen::Vector2d a = p[k].head<2>(), b = p[k + 1].head<2>();
        const std::int32_t lv = level_of(p[k]);
        const std::optional<double> before = k > 0 ? std::optional(h[k - 1]) : start_heading_;
        if (before && std::abs(wrap(h[k] - *before)) >= 1e-6 &&
            !sw.turn_clear(a, *before, h[k], lv)) {
          hit(s, p[k]);
        }
        const double seg = (p[k + 1] - p[k]).norm();
        if (!sw.straight_clear(a, b, h[k], lv)) {
          // Where along the segment: halves swept until they are short.
          const auto locate = [&](auto&& self, double t0, double t1) -> void {
            if (sw.straight_clear(a + t0 * (b - a), a + t1 * (b - a), h[k], lv)) return;
            if ((t1 - t0) * seg <= kLocateM) {
              const double tm = 0.5 * (t0 + t1);
              hit(s + tm * seg, p[k] + tm * (p[k + 1] - p[k]));
              return;
            }
            const double tm = 0.5 * (t0 + t1);
            self(self, t0, tm);
            self(self, tm, t1);
          };
          locate(locate, 0.0, 1.0);
        }
        if (!sw.clear({b, h[k]}, level_of(p[k + 1]))) hit(s + seg, p[k + 1]);
        s += seg;
      }
      i = j;
    }
    return out;
  }

  // Straight passes through the narrow places of a stretch: at each cluster of hits, the
  // headings near the route's own at which a pass of the body's length across it fits, each
  // through the middle of the offsets that fit, drawn out on both sides while it stays clear.
  std::vector<Gate> gates(const Stretch& st, const DrapedPath& path) const {
    std::vector<Gate> out;
    const double hl = body_.half_length_m;
    constexpr double kHeadingSpan = 1.2, kHeadingStep = 0.02;  // radians
    constexpr double kOffsetSpan = 0.6, kOffsetStep = 0.01;    // metres
    constexpr double kDrawM = 1.5, kDrawStep = 0.05;
    constexpr int kPerPlace = 6;
    const std::vector<double>& headings = path.headings_rad;
    // Clusters: hits within 0.3 m of the first of their cluster; its middle hit stands for it.
    std::vector<RoutePoint> places;
    for (std::size_t i = 0; i < st.hits.size();) {
      std::size_t j = i;
      while (j + 1 < st.hits.size() && (st.hits[j + 1].xy - st.hits[i].xy).norm() <= 0.3) ++j;
      places.push_back(st.hits[(i + j) / 2]);
      i = j + 1;
    }
    for (const RoutePoint& c : places) {
      // The route's heading nearest the place.
      double best = std::numeric_limits<double>::infinity(), th0 = 0.0;
      for (std::size_t k = 0; k + 1 < path.points.size(); ++k) {
        const Eigen::Vector2d a = path.points[k].head<2>(), b = path.points[k + 1].head<2>();
        const Eigen::Vector2d ab = b - a;
        const double l2 = ab.squaredNorm();
        const double t = l2 > 1e-18 ? std::clamp((c.xy - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
        const double d2 = (c.xy - a - t * ab).squaredNorm();
        if (d2 < best) {
          best = d2;
          th0 = headings[k];
        }
      }
      const double reach = hl + kDrawM + kOffsetSpan + body_.circumradius_m();
      const BodySweep sw = sweep_around({c.xy}, reach);
      struct Candidate {
        double heading, offset;
      };
      std::vector<Candidate> found;
      const int nh = int(std::lround(kHeadingSpan / kHeadingStep));
      const int no = int(std::lround(kOffsetSpan / kOffsetStep));
      // Nearest the route's heading first.
      for (int m = 0; m <= 2 * nh; ++m) {
        const int dm = (m + 1) / 2 * (m % 2 ? 1 : -1);
        const double th = th0 + dm * kHeadingStep;
        const Eigen::Vector2d u(std::cos(th), std::sin(th)), v(-u.y(), u.x());
        // The longest run of offsets that fit; its middle.
        int run = 0, best_run = 0, best_end = 0;
        for (int o = -no; o <= no + 1; ++o) {
          const Eigen::Vector2d q = c.xy + o * kOffsetStep * v;
          if (o <= no && pass(sw, q, q - hl * u, th, c.level) &&
              pass(sw, q, q + hl * u, th, c.level)) {
            if (++run > best_run) {
              best_run = run;
              best_end = o;
            }
          } else {
            run = 0;
          }
        }
        if (best_run == 0) continue;
        const double off = (best_end - 0.5 * (best_run - 1)) * kOffsetStep;
        bool near = false;
        for (const Candidate& f : found) near |= std::abs(wrap(f.heading - th)) < 0.06;
        if (near) continue;
        found.push_back({th, off});
        if (int(found.size()) == kPerPlace) break;
      }
      for (const Candidate& f : found) {
        const Eigen::Vector2d u(std::cos(f.heading), std::sin(f.heading)), v(-u.y(), u.x());
        const Eigen::Vector2d q = c.xy + f.offset * v;
        Gate g{q - hl * u, q - hl * u, q + hl * u, q + hl * u, f.heading, 0};
        // The run's middle (half a step between two offsets that fit, where its length is
        // even) is checked again: it is where the gate passes.
        const auto a0 = pass(sw, q, g.a, f.heading, c.level);
        const auto b0 = pass(sw, q, g.b, f.heading, c.level);
        if (!a0 || !b0) continue;
        // Drawn out a piece at a time, each from the level its end has reached (a pass may
        // climb: up a ramp between walls).
        std::int32_t la = *a0, lb = *b0;
        for (double t = kDrawStep; t <= kDrawM + 1e-9; t += kDrawStep) {
          const auto e = pass(sw, g.a, g.a - kDrawStep * u, f.heading, la);
          if (!e) break;
          g.a -= kDrawStep * u;
          la = *e;
        }
        for (double t = kDrawStep; t <= kDrawM + 1e-9; t += kDrawStep) {
          const auto e = pass(sw, g.b, g.b + kDrawStep * u, f.heading, lb);
          if (!e) break;
          g.b += kDrawStep * u;
          lb = *e;
        }
        g.level = la;
        out.push_back(g);
      }
    }
    return out;
  }

  // The point at arc length `at` of the path (arc lengths `s` per point), its heading and
  // level, and whether it lies on a vertical segment.
  struct Along {
    Eigen::Vector2d xy;
    double heading = 0.0;
    std::int32_t level = 0;
    bool vertical = false;
  };
  Along along(const DrapedPath& path, const std::vector<double>& s, double at) const {
    const auto& p = path.points;
    std::size_t k = std::size_t(std::upper_bound(s.begin(), s.end(), at) - s.begin());
    k = std::min(k == 0 ? 0 : k - 1, p.size() - 2);
    const double len = s[k + 1] - s[k];
    const double t = len > 1e-12 ? std::clamp((at - s[k]) / len, 0.0, 1.0) : 0.0;
    const Vec3 q = p[k] + t * (p[k + 1] - p[k]);
    Along a;
    a.xy = q.head<2>();
    a.heading = path.headings_rad[k];
    // Walked from the segment's start: a sloped segment changes level along it.
    a.level = t < 1.0 ? level_at(p[k].head<2>(), level_of(p[k]), a.xy) : level_of(p[k + 1]);
    a.vertical = (p[k + 1] - p[k]).head<2>().norm() < 1e-9;
    return a;
  }

  // Where a replanned stretch [a, b] (arc length, `a` no earlier than `floor_m`) begins and
  // ends: off vertical segments (the level there is ambiguous), the route's own ends at its
  // start and goal, and the headings they are left and met with (none at start and goal).
  struct Ends {
    double a = 0.0, b = 0.0;
    RoutePoint entry, exit;
    std::optional<double> entry_heading, exit_heading;
  };
  Ends ends(const DrapedPath& path, const std::vector<double>& s, double a, double b,
            double floor_m) const {
    const auto& p = path.points;
    const double total = s.back();
    auto ea = along(path, s, a);
    while (ea.vertical && a > floor_m) ea = along(path, s, a = std::max(floor_m, a - 0.05));
    auto eb = along(path, s, b);
    while (eb.vertical && b < total) eb = along(path, s, b = std::min(total, b + 0.05));
    Ends e;
    e.a = a;
    e.b = b;
    e.entry = {ea.xy, ea.level};
    e.exit = {eb.xy, eb.level};
    if (a <= 1e-9) {
      e.entry = {p.front().head<2>(), level_of(p.front())};
      e.entry_heading = start_heading_;
    } else {
      e.entry_heading = ea.heading;
    }
    if (b >= total - 1e-9) {
      e.exit = {p.back().head<2>(), level_of(p.back())};
    } else {
      e.exit_heading = eb.heading;
    }
    return e;
  }

  struct Route {
    bool found = false;
    std::vector<RoutePoint> points;  // from entry to exit, both included
    std::uint64_t expanded = 0;
  };

  // Plans from `entry` (at heading `entry_heading`, free when empty) to `exit` (left at
  // `exit_heading`, free when empty) within `corridor_m` of `guide`: hybrid A* over poses
  // with a continuous heading, closed per (cell of lattice_m, heading bin). Moves: straight
  // ahead, turns in place by a bin either way or onto the guide's own heading there, and
  // shots (turn to face a target, drive to it, turn to its heading) through a gate or, near
  // the exit, onto it. Gives up after `max_expansions` states.
  Route search(const RoutePoint& entry, std::optional<double> entry_heading, const RoutePoint& exit,
               std::optional<double> exit_heading, const std::vector<Eigen::Vector2d>& guide,
               const std::vector<Gate>& gates, double corridor_m,
               std::uint64_t max_expansions) const {
    Route out;
    const double d = res_ * std::max(1.0, std::round(params_.lattice_m / res_));
    const double step = 1.5 * d;  // leaves its cell whatever the heading
    constexpr int kBins = 72;
    const double bin_rad = kTwoPi / kBins;
    std::vector<Eigen::Vector2d> extent = guide;
    for (const Gate& g : gates) {
      extent.push_back(g.a);
      extent.push_back(g.b);
    }
    const BodySweep sw = sweep_around(extent, corridor_m + body_.circumradius_m());
    Eigen::Vector2d lo = extent.front(), hi = extent.front();
    for (const auto& g : extent) {
      lo = lo.cwiseMin(g);
      hi = hi.cwiseMax(g);
    }
    lo -= Eigen::Vector2d::Constant(corridor_m + d);
    hi += Eigen::Vector2d::Constant(corridor_m + d);
    const auto nx = std::int32_t(std::ceil((hi.x() - lo.x()) / d)) + 1;
    const auto ny = std::int32_t(std::ceil((hi.y() - lo.y()) / d)) + 1;
    // The corridor: within corridor_m of the guide or of a gate's pass.
    std::vector<std::array<Eigen::Vector2d, 2>> lines;
    for (std::size_t g = 0; g + 1 < guide.size(); ++g) lines.push_back({guide[g], guide[g + 1]});
    if (guide.size() == 1) lines.push_back({guide[0], guide[0]});
    const std::size_t guide_lines = lines.size();
    for (const Gate& g : gates) lines.push_back({g.a, g.b});
    std::vector<std::int32_t> cell_id(std::size_t(nx) * std::size_t(ny), -1);
    std::vector<float> guide_heading;  // per corridor cell: the nearest guide segment's
    for (std::int32_t j = 0; j < ny; ++j) {
      for (std::int32_t i = 0; i < nx; ++i) {
        const Eigen::Vector2d q = lo + d * Eigen::Vector2d(i + 0.5, j + 0.5);
        double best = std::numeric_limits<double>::infinity(), best_guide = best;
        float heading = 0.0f;
        for (std::size_t l = 0; l < lines.size(); ++l) {
          const Eigen::Vector2d ab = lines[l][1] - lines[l][0];
          const double l2 = ab.squaredNorm();
          const double t = l2 > 1e-18 ? std::clamp((q - lines[l][0]).dot(ab) / l2, 0.0, 1.0) : 0.0;
          const double d2 = (q - lines[l][0] - t * ab).squaredNorm();
          best = std::min(best, d2);
          if (l < guide_lines && d2 < best_guide && l2 > 1e-18) {
            best_guide = d2;
            heading = float(std::atan2(ab.y(), ab.x()));
          }
        }
        if (best > corridor_m * corridor_m) continue;
        cell_id[std::size_t(j) * std::size_t(nx) + std::size_t(i)] =
            std::int32_t(guide_heading.size());
        guide_heading.push_back(heading);
      }
    }
    const auto cell_of = [&](const Eigen::Vector2d& q) -> std::int32_t {
      const auto i = std::int32_t(std::floor((q.x() - lo.x()) / d));
      const auto j = std::int32_t(std::floor((q.y() - lo.y()) / d));
      if (i < 0 || j < 0 || i >= nx || j >= ny) return -1;
      return cell_id[std::size_t(j) * std::size_t(nx) + std::size_t(i)];
    };
    const auto bin_of = [&](double th) {
      const double t = th - kTwoPi * std::floor(th / kTwoPi);
      return int(std::lround(t / bin_rad)) % kBins;
    };
    struct Node {
      double x = 0, y = 0, heading = 0;  // exactly as checked: a tight pass stays clear
      float g = std::numeric_limits<float>::infinity();
      std::int32_t parent = -1, level = 0;
      std::int32_t via = -1;  // the gate whose pass arrived here, entered at its `a`
      bool closed = false;
    };
    // Per (cell, bin) key the node reached there, numbered as reached (-1: none yet).
    std::vector<std::int32_t> slot(guide_heading.size() * kBins, -1);
    std::vector<Node> nodes;
    using Item = std::pair<float, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    // Weighted A*: a route that fits, found fast, is what the stage needs (its shortcut
    // straightens it afterwards).
    constexpr float kWeight = 3.0f;
    const auto h = [&](const Eigen::Vector2d& q) { return float((q - exit.xy).norm()); };
    const auto turn_cost = [&](double a, double b) {
      return float(params_.turn_cost_m_per_rad * std::abs(wrap(b - a)));
    };
    const auto push = [&](const Eigen::Vector2d& q, double th, std::int32_t lv, float g,
                          std::int32_t from, std::int32_t via) {
      const std::int32_t c = cell_of(q);
      if (c < 0) return;
      const std::size_t k = std::size_t(c) * kBins + std::size_t(bin_of(th));
      if (slot[k] < 0) {
        slot[k] = std::int32_t(nodes.size());
        nodes.emplace_back();
      }
      const auto id = std::size_t(slot[k]);
      Node& n = nodes[id];
      if (n.closed || g >= n.g) return;
      n = {q.x(), q.y(), th, g, from, lv, via, false};
      open.push({g + kWeight * h(q), std::uint32_t(id)});
    };
    if (cell_of(entry.xy) < 0) return out;
    if (!entry_heading) {
      for (int b = 0; b < kBins; ++b) {
        if (sw.clear({entry.xy, b * bin_rad}, entry.level)) {
          push(entry.xy, b * bin_rad, entry.level, 0.0f, -1, -1);
        }
      }
    } else {
      push(entry.xy, *entry_heading, entry.level, 0.0f, -1, -1);
    }
    // The shot from (q, th) on `lv` onto `target` on `target_level`, turning there to
    // `target_heading` (if any): its cost, or empty where the body does not fit.
    const auto shot = [&](const Eigen::Vector2d& q, double th, std::int32_t lv,
                          const Eigen::Vector2d& target, std::int32_t target_level,
                          std::optional<double> target_heading) -> std::optional<float> {
      const Eigen::Vector2d dq = target - q;
      double leave = th;
      float cost = 0.0f;
      if (dq.norm() > 1e-9) {
        leave = std::atan2(dq.y(), dq.x());
        const auto end = pass(sw, q, target, leave, lv);
        if (!end || *end != target_level || !sw.turn_clear(q, th, leave, lv)) return std::nullopt;
        cost += turn_cost(th, leave) + float(dq.norm());
      }
      if (target_heading) {
        if (!sw.turn_clear(target, leave, *target_heading, target_level)) return std::nullopt;
        cost += turn_cost(leave, *target_heading);
      }
      return cost;
    };
    const double shot_range = 2.0 * body_.circumradius_m() + 1.0;
    // Per gate: the point it was entered at once taken, and the shots tried at it (a gate
    // out of reach stops costing after kGateTries).
    constexpr int kGateTries = 16;
    constexpr double kGateStepM = 0.2;
    std::vector<std::optional<Eigen::Vector2d>> gate_entry(gates.size());
    std::vector<std::int32_t> gate_level(gates.size(), 0);  // at the entry
    std::vector<int> gate_tries(gates.size(), 0);
    std::int64_t found = -1;
    while (!open.empty()) {
      const std::uint32_t k = open.top().second;
      open.pop();
      if (nodes[k].closed) continue;
      nodes[k].closed = true;
      const Node n = nodes[k];
      if (++out.expanded > max_expansions) break;
      const Eigen::Vector2d q(n.x, n.y);
      const double th = n.heading;
      const std::int32_t lv = n.level;
      const auto from = std::int32_t(k);
      if ((q - exit.xy).norm() <= shot_range &&
          shot(q, th, lv, exit.xy, exit.level, exit_heading)) {
        found = from;
        break;
      }
      // Through a gate: onto it between `a` and `in` at its heading, along it past the
      // narrow place, and on from any point between `out` and `b`.
      for (std::size_t gi = 0; gi < gates.size(); ++gi) {
        const Gate& gt = gates[gi];
        if (gate_entry[gi] || gate_tries[gi] >= kGateTries) continue;
        if ((q - gt.in).norm() > shot_range && (q - gt.a).norm() > shot_range) continue;
        ++gate_tries[gi];
        const Eigen::Vector2d u(std::cos(gt.heading), std::sin(gt.heading));
        const double span_in = (gt.in - gt.a).norm(), span_out = (gt.b - gt.out).norm();
        for (double t = 0.0; t <= span_in + 1e-9 && !gate_entry[gi]; t += kGateStepM) {
          const Eigen::Vector2d e = gt.in - t * u;
          const std::int32_t le = level_at(gt.a, gt.level, e);
          const auto c = shot(q, th, lv, e, le, gt.heading);
          if (!c) continue;
          gate_entry[gi] = e;
          gate_level[gi] = le;
          for (double t2 = 0.0; t2 <= span_out + 1e-9; t2 += kGateStepM) {
            const Eigen::Vector2d x = gt.out + t2 * u;
            push(x, gt.heading, level_at(e, le, x), n.g + *c + float((x - e).norm()), from,
                 std::int32_t(gi));
          }
        }
      }
      // Straight ahead.
      const Eigen::Vector2d q2 = q + step * Eigen::Vector2d(std::cos(th), std::sin(th));
      if (cell_of(q2) >= 0) {
        if (const auto end = pass(sw, q, q2, th, lv))
          push(q2, th, *end, n.g + float(step), from, -1);
      }
      // Turns in place: a bin either way, and onto the guide's heading here.
      const double guide_th = guide_heading[std::size_t(cell_of(q))];
      for (const double to : {th - bin_rad, th + bin_rad, guide_th}) {
        if (std::abs(wrap(to - th)) < 1e-6) continue;
        if (sw.turn_clear(q, th, to, lv)) push(q, to, lv, n.g + turn_cost(th, to), from, -1);
      }
    }
    if (found < 0) return out;
    std::vector<std::uint32_t> chain;
    for (std::int64_t k = found; k >= 0; k = nodes[std::size_t(k)].parent) {
      chain.push_back(std::uint32_t(k));
    }
    std::reverse(chain.begin(), chain.end());
    const auto add = [&](const RoutePoint& q) {
      if (!out.points.empty() && (out.points.back().xy - q.xy).norm() < 1e-9) return;
      out.points.push_back(q);
    };
    for (const std::uint32_t k : chain) {
      const Node& n = nodes[k];
      if (n.via >= 0) add({*gate_entry[std::size_t(n.via)], gate_level[std::size_t(n.via)]});
      add({Eigen::Vector2d(n.x, n.y), n.level});
    }
    add(exit);
    out.points = shortcut(out.points, entry_heading, exit_heading, sw);
    out.found = true;
    return out;
  }

  // Greedy line of sight over the searched route: from each kept point the farthest later
  // one the body drives to straight (turning in place first, on one level) and turns at
  // onto the route's next move, else the next point (as searched).
  std::vector<RoutePoint> shortcut(const std::vector<RoutePoint>& pts,
                                   std::optional<double> entry_heading,
                                   std::optional<double> exit_heading, const BodySweep& sw) const {
    std::vector<RoutePoint> out{pts.front()};
    std::optional<double> heading = entry_heading;
    std::size_t i = 0;
    const std::size_t last = pts.size() - 1;
    const auto direction = [&](std::size_t a, std::size_t b) {
      const Eigen::Vector2d dq = pts[b].xy - pts[a].xy;
      return std::atan2(dq.y(), dq.x());
    };
    while (i < last) {
      std::size_t next = i + 1;
      for (std::size_t j = last; j > i + 1; --j) {
        // Across a level change only as searched: a shortcut would move a climb.
        if (pts[j].level != pts[i].level) continue;
        const double th = direction(i, j);
        if (heading && !sw.turn_clear(pts[i].xy, *heading, th, pts[i].level)) continue;
        // The turn at j onto what follows: the exit's heading, or the searched route's next
        // move (so the route can always go on from j as it was searched).
        if (j == last && exit_heading &&
            !sw.turn_clear(pts[j].xy, th, *exit_heading, pts[j].level)) {
          continue;
        }
        if (j < last && !sw.turn_clear(pts[j].xy, th, direction(j, j + 1), pts[j].level)) continue;
        if (pass(sw, pts[i].xy, pts[j].xy, th, pts[i].level) != pts[j].level) continue;
        next = j;
        break;
      }
      out.push_back(pts[next]);
      heading = direction(i, next);
      i = next;
    }
    return out;
  }

 private:
  const SurfaceIndex& surfaces_;
  const worlds::GridSpec& grid_;
  const CellLimits& limits_;
  const FootprintMask& walls_;
  const BodyShape& body_;
  const HeadingParams& params_;
  std::optional<double> start_heading_;  // arrived at the route's start with (else free)
  double res_;
};

// Points [from, to) of `path` as route points (redrape drops a climb's repeated point).
void append_points(const DrapedPath& path, std::size_t from, std::size_t to, const Refiner& r,
                   std::vector<RoutePoint>& out) {
  for (std::size_t i = from; i < to; ++i) {
    out.push_back({path.points[i].head<2>(), r.level_of(path.points[i])});
  }
}

// A route's points re-draped (no shortcuts: every leg was checked as it is), with headings.
DrapedPath redrape(const std::vector<RoutePoint>& nodes, const DrapedPath& like,
                   const SurfaceIndex& surfaces, const worlds::GridSpec& grid,
                   const CellLimits& limits) {
  std::vector<RawNode> raw;
  for (const RoutePoint& q : nodes) {
    if (!raw.empty() && (raw.back().point_m.head<2>() - q.xy).norm() < 1e-9) continue;
    raw.push_back(
        {Vec3(q.xy.x(), q.xy.y(), grid.origin_m.z() + grid.resolution_m * q.level), q.level});
  }
  DrapeOptions dopt;
  dopt.shortcut = false;
  DrapedPath next = drape(raw, surfaces, grid, limits, dopt);
  next.face_lead_m = like.face_lead_m;
  next.headings_rad = path_headings(next);
  return next;
}

// How a route comes at its climb `ci` whose edge faces `normal_rad`: the approach heading's
// angle off the normal, and how far before the climb it has driven straight (no turn in
// place, heading within kSquareRad of the normal).
struct ClimbApproach {
  double angle_rad = 0.0;
  double lead_in_m = 0.0;
};
constexpr double kSquareRad = 0.2;
ClimbApproach approach(const DrapedPath& path, std::size_t ci, double normal_rad,
                       double pivot_min_rad) {
  ClimbApproach a;
  const auto& p = path.points;
  const auto& h = path.headings_rad;
  // The point where the climb starts.
  double s = 0.0;
  std::size_t k = 0;
  while (k + 1 < p.size() && s + 1e-9 < path.climbs[ci].at_m) {
    s += (p[k + 1] - p[k]).norm();
    ++k;
  }
  if (k == 0 || h.size() != p.size()) return a;
  a.angle_rad = std::abs(wrap(h[k - 1] - normal_rad));
  // Back along the route while it heads square and turns no more than a curve.
  for (std::size_t i = k; i > 0; --i) {
    if (std::abs(wrap(h[i - 1] - normal_rad)) > kSquareRad) break;
    if (i < k && std::abs(wrap(h[i] - h[i - 1])) >= pivot_min_rad) break;
    a.lead_in_m += (p[i] - p[i - 1]).head<2>().norm();
  }
  return a;
}

// One refinement of `out.path` for `body` (its path, report and, when refused,
// too_narrow_at and the interval).
void refine_for(const SurfaceIndex& surfaces, const worlds::GridSpec& grid,
                const CellLimits& limits, const FootprintMask& walls, const BodyShape& body,
                const HeadingParams& params, std::optional<double> start_heading,
                HeadingResult& out) {
  const Refiner r(surfaces, grid, limits, walls, body, params, start_heading);
  // A stretch is planned again from this far before its first hit to this far after its
  // last: room to turn in place before and after.
  const double pad = 2.0 * body.half_length_m + 0.5;
  // Where a refused stretch is reported: its middle hit.
  const auto refuse = [&](const Stretch& st) {
    const RoutePoint& at = st.hits[st.hits.size() / 2];
    out.report.too_narrow_at =
        Vec3(at.xy.x(), at.xy.y(), grid.origin_m.z() + grid.resolution_m * at.level);
  };
  // Rounds: a replaced stretch may leave a joint that meets a wall; the next round sees it.
  constexpr int kRounds = 3;
  for (int round = 0;; ++round) {
    const std::vector<Stretch> stretches = r.scan(out.path);
    if (round == 0) out.report.stretches = stretches.size();
    if (stretches.empty()) break;
    if (round == kRounds) {
      refuse(stretches.front());
      break;
    }
    const DrapedPath& cur = out.path;
    const auto& p = cur.points;
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double total = s.back();
    std::vector<RoutePoint> nodes;
    std::size_t next_point = 0;  // of `cur`, the first not yet copied
    double done_m = 0.0;
    for (std::size_t si = 0; si < stretches.size() && !out.report.too_narrow_at; ++si) {
      Stretch st = stretches[si];
      double a = std::max(done_m, st.from_m - pad), b = std::min(total, st.to_m + pad);
      // The stretches this one's padding reaches join it.
      while (si + 1 < stretches.size() && stretches[si + 1].from_m - pad <= b) {
        const Stretch& more = stretches[++si];
        st.hits.insert(st.hits.end(), more.hits.begin(), more.hits.end());
        st.to_m = more.to_m;
        b = std::min(total, more.to_m + pad);
      }
      const Refiner::Ends e = r.ends(cur, s, a, b, done_m);
      a = e.a;
      b = e.b;
      const RoutePoint &entry = e.entry, &exit = e.exit;
      std::size_t first_inside = next_point;
      while (first_inside < p.size() && s[first_inside] < a - 1e-9) ++first_inside;
      append_points(cur, next_point, first_inside, r, nodes);
      std::vector<Eigen::Vector2d> guide{entry.xy};
      for (std::size_t k = first_inside; k < p.size() && s[k] < b; ++k) {
        guide.push_back(p[k].head<2>());
      }
      guide.push_back(exit.xy);
      const std::optional<double> eh = e.entry_heading, xh = e.exit_heading;
      const std::vector<Gate> gates = r.gates(st, cur);
      Refiner::Route route;
      double corridor = params.corridor_m;
      for (int w = 0; w <= params.widenings; ++w, corridor *= 2.0) {
        if (w > 0) ++out.report.widened;
        route = r.search(entry, eh, exit, xh, guide, gates, corridor, params.max_expansions);
        out.report.expanded += route.expanded;
        if (route.found) break;
      }
      if (!route.found) {
        refuse(st);
        break;
      }
      ++out.report.replanned;
      nodes.insert(nodes.end(), route.points.begin(), route.points.end());
      next_point = first_inside;
      while (next_point < p.size() && s[next_point] <= b + 1e-9) ++next_point;
      done_m = b;
    }
    if (out.report.too_narrow_at) break;
    append_points(cur, next_point, p.size(), r, nodes);
    out.path = redrape(nodes, cur, surfaces, grid, limits);
  }
}

// The edge a climb goes up, as the direction across it (x-y, unit): from the columns near
// its foot that stand lower to those that stand at its top. Empty where they do not say.
std::optional<Eigen::Vector2d> climb_normal(const Climb& c, const SurfaceIndex& surfaces,
                                            const worlds::GridSpec& grid) {
  const double res = grid.resolution_m;
  const Eigen::Vector2d at = (c.from.head<2>() - grid.origin_m.head<2>()) / res;
  const auto top = std::int32_t(std::lround((c.to.z() - grid.origin_m.z()) / res));
  const auto foot = std::int32_t(std::lround((c.from.z() - grid.origin_m.z()) / res));
  constexpr int kReach = 4;  // cells
  Eigen::Vector2d up = Eigen::Vector2d::Zero(), down = Eigen::Vector2d::Zero();
  int n_up = 0, n_down = 0;
  for (int dy = -kReach; dy < kReach; ++dy) {
    for (int dx = -kReach; dx < kReach; ++dx) {
      const auto x = std::int32_t(std::floor(at.x())) + dx,
                 y = std::int32_t(std::floor(at.y())) + dy;
      if (x < 0 || y < 0 || x >= grid.size_cells[0] || y >= grid.size_cells[1]) continue;
      if (top >= grid.size_cells[2]) continue;
      const auto below = surfaces.free_below(x, y, top);
      if (!below) continue;
      const Eigen::Vector2d q(x + 0.5, y + 0.5);
      if (below->z == top) {
        up += q;
        ++n_up;
      } else if (below->z <= foot) {
        down += q;
        ++n_down;
      }
    }
  }
  if (n_up == 0 || n_down == 0) return std::nullopt;
  const Eigen::Vector2d d = up / n_up - down / n_down;
  if (d.norm() < 1e-6) return std::nullopt;
  return d.normalized();
}

// Climbs approached square to their edge for about a vehicle length: where the route comes
// at one askew or turns in place within that length before it, the stretch around it is
// planned again in two legs, onto a straight run square to the edge (shifted along the edge
// where the body does not fit on the first line) and from its end on the upper side.
void lead_ins(const SurfaceIndex& surfaces, const worlds::GridSpec& grid, const CellLimits& limits,
              const FootprintMask& walls, const BodyShape& body, const HeadingParams& params,
              std::optional<double> start_heading, HeadingResult& out) {
  const Refiner r(surfaces, grid, limits, walls, body, params, start_heading);
  const double length = 2.0 * body.half_length_m;
  const double lead = params.lead_in_lengths * length;
  const double pad = length + 0.5;  // room to turn before the run and after it
  for (std::size_t ci = 0; ci < out.path.climbs.size(); ++ci) {
    const DrapedPath& cur = out.path;
    const Climb climb = cur.climbs[ci];
    const auto normal = climb_normal(climb, surfaces, grid);
    if (!normal) continue;
    const double th = std::atan2(normal->y(), normal->x());
    const ClimbApproach now = approach(cur, ci, th, params.pivot_min_rad);
    if (now.lead_in_m >= lead - 1e-6) continue;  // square already
    ++out.report.lead_ins_tried;
    const auto& p = cur.points;
    std::vector<double> s(p.size(), 0.0);
    for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
    const double total = s.back();
    const Refiner::Ends e = r.ends(cur, s, std::max(0.0, climb.at_m - lead - pad),
                                   std::min(total, climb.at_m + pad + length), 0.0);
    const double a = e.a, b = e.b;
    const RoutePoint &entry = e.entry, &exit = e.exit;
    const std::optional<double> eh = e.entry_heading, xh = e.exit_heading;
    const auto foot = r.level_of(climb.from), top = r.level_of(climb.to);
    const Eigen::Vector2d t(-normal->y(), normal->x());
    std::vector<Eigen::Vector2d> guide_in{entry.xy}, guide_out;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (s[k] > a && s[k] < climb.at_m) guide_in.push_back(p[k].head<2>());
      if (s[k] > climb.at_m && s[k] < b) guide_out.push_back(p[k].head<2>());
    }
    guide_out.push_back(exit.xy);
    // The run: from `run_m` before the edge to half a length past it, on the first line
    // that fits, nearest the route's own crossing first; shorter runs where the full one
    // leaves no room to turn onto it.
    const BodySweep sw = r.sweep_around({climb.from.head<2>()}, lead + length + 0.5);
    const std::vector<Gate> none;
    std::optional<Refiner::Route> leg_in, leg_out;
    std::optional<std::pair<RoutePoint, RoutePoint>> run;
    for (const double run_m : {lead, 0.75 * lead, 0.5 * lead}) {
      run.reset();
      for (int k = 0; k <= 24 && !run; ++k) {
        const double off = 0.05 * double((k + 1) / 2) * (k % 2 ? 1.0 : -1.0);
        const Eigen::Vector2d edge = climb.from.head<2>() + off * t;
        const Eigen::Vector2d start = edge - run_m * *normal, end = edge + 0.5 * length * *normal;
        if (r.pass(sw, start, end, th, foot) != top) continue;
        run = std::pair{RoutePoint{start, foot}, RoutePoint{end, top}};
      }
      if (!run) continue;
      std::vector<Eigen::Vector2d> gin = guide_in, gout = guide_out;
      gin.push_back(run->first.xy);
      gout.insert(gout.begin(), run->second.xy);
      auto in = r.search(entry, eh, run->first, th, gin, none, params.corridor_m,
                         params.lead_in_max_expansions);
      out.report.expanded += in.expanded;
      if (!in.found) continue;
      auto outl = r.search(run->second, th, exit, xh, gout, none, params.corridor_m,
                           params.lead_in_max_expansions);
      out.report.expanded += outl.expanded;
      if (!outl.found) continue;
      leg_in = std::move(in);
      leg_out = std::move(outl);
      break;
    }
    if (!leg_in) continue;
    std::vector<RoutePoint> nodes;
    std::size_t k = 0;
    while (k < p.size() && s[k] < a - 1e-9) ++k;
    append_points(cur, 0, k, r, nodes);
    nodes.insert(nodes.end(), leg_in->points.begin(), leg_in->points.end());
    nodes.insert(nodes.end(), leg_out->points.begin(), leg_out->points.end());
    while (k < p.size() && s[k] <= b + 1e-9) ++k;
    append_points(cur, k, p.size(), r, nodes);
    DrapedPath next = redrape(nodes, cur, surfaces, grid, limits);
    // Kept only if it keeps the climb (one more or fewer would be another route) and the
    // body clear, and the run is there.
    if (next.climbs.size() != cur.climbs.size() || !r.scan(next).empty()) continue;
    const ClimbApproach then = approach(next, ci, th, params.pivot_min_rad);
    if (then.lead_in_m <= now.lead_in_m + 1e-6) continue;
    out.path = std::move(next);
    ++out.report.lead_ins;
  }
}

}  // namespace

void HeadingReport::add_piece(const HeadingReport& piece) {
  margin_m = ran ? std::min(margin_m, piece.margin_m) : piece.margin_m;
  ran = ran || piece.ran;
  stretches += piece.stretches;
  replanned += piece.replanned;
  widened += piece.widened;
  pivots += piece.pivots;
  lead_ins_tried += piece.lead_ins_tried;
  lead_ins += piece.lead_ins;
  expanded += piece.expanded;
  ms += piece.ms;
  rounds += piece.rounds;
  unchecked_joins += piece.unchecked_joins;
  if (piece.too_narrow_at) too_narrow_at = piece.too_narrow_at;
}

HeadingResult refine_headings(const DrapedPath& path, const SurfaceIndex& surfaces,
                              const worlds::GridSpec& grid, const CellLimits& limits,
                              const FootprintMask& walls, const BodyShape& body,
                              const HeadingParams& params,
                              std::optional<double> start_heading_rad) {
  const auto t0 = std::chrono::steady_clock::now();
  HeadingResult out;
  out.path = path;
  out.path.headings_rad = path_headings(path);
  out.report.margin_m = body.margin_m;
  // A body under kMinHalfWidthCells cells wide is as coarse as the map: the disc footprint
  // is all the precision there is (and the lattice cannot move by less than a cell).
  out.report.ran = resolves(body, grid.resolution_m) && params.enabled && path.points.size() >= 2;
  if (out.report.ran) {
    refine_for(surfaces, grid, limits, walls, body, params, start_heading_rad, out);
    // The margin is for the controller's tracking error; where the outline fits only
    // without it, that route beats none (the report says so).
    if (out.report.too_narrow_at && body.margin_m > 0.0) {
      const BodyShape bare{body.half_length_m - body.margin_m, body.half_width_m - body.margin_m,
                           0.0};
      HeadingResult again;
      again.path = path;
      again.path.headings_rad = out.path.headings_rad;
      refine_for(surfaces, grid, limits, walls, bare, params, start_heading_rad, again);
      again.report.stretches = out.report.stretches;
      again.report.expanded += out.report.expanded;
      again.report.widened += out.report.widened;
      again.report.margin_m = 0.0;
      again.report.ran = true;
      if (!again.report.too_narrow_at) out = std::move(again);
    }
  }
  if (out.report.too_narrow_at) {
    out.path = path;
    out.path.headings_rad = path_headings(path);
  } else if (out.report.ran && params.lead_ins) {
    const BodyShape used =
        out.report.margin_m > 0.0
            ? body
            : BodyShape{body.half_length_m - body.margin_m, body.half_width_m - body.margin_m, 0.0};
    lead_ins(surfaces, grid, limits, walls, used, params, start_heading_rad, out);
  }
  // Every climb: how square it is come at, and over how long a straight run.
  for (std::size_t ci = 0; ci < out.path.climbs.size(); ++ci) {
    Climb& c = out.path.climbs[ci];
    if (const auto n = climb_normal(c, surfaces, grid)) {
      const ClimbApproach a =
          approach(out.path, ci, std::atan2(n->y(), n->x()), params.pivot_min_rad);
      c.approach_rad = a.angle_rad;
      c.lead_in_m = a.lead_in_m;
    }
  }
  out.path.pivots = find_pivots(out.path, params.pivot_min_rad);
  out.report.pivots = out.path.pivots.size();
  out.report.ms = ms_since(t0);
  return out;
}

}  // namespace groundstar::planner
