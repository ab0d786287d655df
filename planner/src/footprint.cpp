#include "groundstar/planner/footprint.hpp"

#include <algorithm>
#include <cmath>

#include "groundstar/common/parallel.hpp"

namespace groundstar::planner {

namespace {

struct Wall {
  std::uint32_t column;  // row-major
  std::uint16_t z_begin, z_end;
  bool operator<(const Wall& o) const {
    return column != o.column ? column < o.column : z_begin < o.z_begin;
  }
};

// Sorted walls -> merged runs per column.
template <class Run>
void merge_walls(const std::vector<Wall>& walls, std::size_t columns,
                 std::vector<std::uint32_t>& offsets, std::vector<Run>& runs) {
  offsets.assign(columns + 1, 0);
  runs.clear();
  std::size_t col = 0;
  for (std::size_t i = 0; i < walls.size();) {
    const std::uint32_t c = walls[i].column;
    while (col < c) offsets[++col] = std::uint32_t(runs.size());
    std::uint16_t z0 = walls[i].z_begin, z1 = walls[i].z_end;
    std::size_t j = i + 1;
    for (; j < walls.size() && walls[j].column == c; ++j) {
      if (walls[j].z_begin <= z1) {
        z1 = std::max(z1, walls[j].z_end);
      } else {
        runs.push_back({z0, z1});
        z0 = walls[j].z_begin;
        z1 = walls[j].z_end;
      }
    }
    runs.push_back({z0, z1});
    i = j;
  }
  while (col < columns) offsets[++col] = std::uint32_t(runs.size());
}

// Wall cells of one row of columns: cells of an occupied run of column (x, y) that face a
// free gap of a 4-neighbour and lie above what a vehicle standing in that gap can climb.
void row_walls(const SurfaceIndex& s, std::int32_t y, std::int32_t max_step,
               std::vector<Wall>& out) {
  const std::int32_t nx = s.nx(), ny = s.ny(), nz = s.nz();
  const std::array<std::array<std::int32_t, 2>, 4> dirs{{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}};
  std::vector<Wall> col_walls;
  for (std::int32_t x = 0; x < nx; ++x) {
    const auto runs = s.column(x, y);
    if (runs.empty()) continue;
    col_walls.clear();
    for (const auto& d : dirs) {
      const std::int32_t ax = x + d[0], ay = y + d[1];
      if (ax < 0 || ay < 0 || ax >= nx || ay >= ny) continue;  // the map's edge
      const auto nb = s.column(ax, ay);
      // Gap i of the neighbour: free cells [lo, hi) standing on surface z `surface` (none
      // below the first run without a floor: no vehicle comes from there).
      for (std::size_t i = 0; i <= nb.size(); ++i) {
        const std::int32_t lo = i == 0 ? 0 : nb[i - 1].z_end;
        const std::int32_t hi = i < nb.size() ? nb[i].z_begin : nz;
        if (lo >= hi || (i == 0 && !s.has_floor())) continue;
        const std::int32_t surface = lo;
        const bool surface_sloped = i > 0 && sloped_top(nb[i - 1]);
        for (const auto& r : runs) {
          if (r.z_end <= lo) continue;
          if (r.z_begin >= hi) break;
          const bool sloped = surface_sloped || sloped_top(r);
          if (r.z_end - surface <= rise_limit(max_step, sloped)) continue;  // climbable
          const std::int32_t z0 = std::max({std::int32_t(r.z_begin), lo, surface + max_step});
          const std::int32_t z1 = std::min(std::int32_t(r.z_end), hi);
          if (z0 < z1) {
            col_walls.push_back({std::uint32_t(std::size_t(y) * std::size_t(nx) + std::size_t(x)),
                                 std::uint16_t(z0), std::uint16_t(z1)});
          }
        }
      }
    }
    std::sort(col_walls.begin(), col_walls.end());
    out.insert(out.end(), col_walls.begin(), col_walls.end());
  }
}

}  // namespace

FootprintMask::FootprintMask(const SurfaceIndex& surfaces, std::int32_t max_step_cells,
                             double radius_cells, int threads)
    : nx_(surfaces.nx()), ny_(surfaces.ny()) {
  threads = resolve_threads(threads);
  const std::size_t columns = std::size_t(nx_) * std::size_t(ny_);
  // Half-widths of the disc per row offset: column (dx, dy) counts when its nearest point,
  // (|dx| - 1/2, |dy| - 1/2) clamped at 0, lies strictly within the radius.
  const double r = std::max(0.0, radius_cells);
  std::vector<std::int32_t> half;  // half[|dy|]
  for (std::int32_t dy = 0;; ++dy) {
    const double ey = std::max(0.0, dy - 0.5);
    if (dy > 0 && ey >= r) break;
    const double rest = r * r - ey * ey;
    half.push_back(rest <= 0 ? 0 : std::int32_t(std::ceil(0.5 + std::sqrt(rest))) - 1);
  }
  const std::int32_t reach = std::int32_t(half.size()) - 1;

  // Walls per row in parallel, then each scattered over the disc of columns around it.
  const auto n_rows = static_cast<std::size_t>(ny_);
  std::vector<std::vector<Wall>> rows(n_rows);
  parallel_for(std::size_t(ny_), threads, [&](std::size_t y) {
    row_walls(surfaces, std::int32_t(y), max_step_cells, rows[y]);
  });
  // Output rows in parallel too: row y gathers the walls of rows y - reach .. y + reach.
  std::vector<std::vector<Wall>> dilated(n_rows);
  parallel_for(std::size_t(ny_), threads, [&](std::size_t yo) {
    std::vector<Wall>& out = dilated[yo];
    for (std::int32_t dy = -reach; dy <= reach; ++dy) {
      const std::int32_t ys = std::int32_t(yo) + dy;
      if (ys < 0 || ys >= ny_) continue;
      const std::int32_t hw = half[std::size_t(std::abs(dy))];
      for (const Wall& w : rows[std::size_t(ys)]) {
        const std::int32_t x = std::int32_t(w.column - std::uint32_t(ys) * std::uint32_t(nx_));
        for (std::int32_t xo = std::max(0, x - hw); xo <= std::min(nx_ - 1, x + hw); ++xo) {
          out.push_back(
              {std::uint32_t(yo) * std::uint32_t(nx_) + std::uint32_t(xo), w.z_begin, w.z_end});
        }
      }
    }
    std::sort(out.begin(), out.end());
  });
  rows = {};
  std::vector<Wall> all;
  std::size_t total = 0;
  for (const auto& d : dilated) total += d.size();
  all.reserve(total);
  for (auto& d : dilated) {
    all.insert(all.end(), d.begin(), d.end());
    d = {};
  }
  merge_walls(all, columns, offsets_, walls_);
}

}  // namespace groundstar::planner
