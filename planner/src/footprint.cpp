#include "groundstar/planner/footprint.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace groundstar::planner {

namespace {

// Wall cells, in the occupancy's row layout: occupied cells with a free 4-neighbour (in x-y,
// same z) that stands on a surface more than max_step_cells below the cell's top. Only cells
// on an obstacle's side are visited, a word of 64 at a time.
std::vector<std::uint64_t> wall_cells(const worlds::VoxelGrid& occ, const SurfaceIndex& surfaces,
                                      std::int32_t max_step_cells) {
  const std::int32_t nx = occ.nx(), ny = occ.ny(), nz = occ.nz(), wpr = occ.words_per_row();
  std::vector<std::uint64_t> walls(std::size_t(wpr) * std::size_t(ny) * std::size_t(nz), 0);
  const std::uint64_t last_mask =
      (nx % 64) == 0 ? ~std::uint64_t{0} : (std::uint64_t{1} << (nx % 64)) - 1;
  // Whether the occupied cell at height z, seen from the free cell (x, y, z) beside it, is
  // more than a step above the surface a vehicle there stands on.
  const auto wall_from = [&](std::int32_t x, std::int32_t y, std::int32_t z) {
    if (x < 0 || y < 0 || x >= nx || y >= ny) return false;  // the map's edge
    if (occ.occupied({x, y, z})) return false;
    const auto s = surfaces.below(x, y, z);
    // Nothing to stand on beside it (no floor): no vehicle comes from there.
    return s && z + 1 - s->z > max_step_cells;
  };
  for (std::int32_t z = 0; z < nz; ++z) {
    for (std::int32_t y = 0; y < ny; ++y) {
      const std::uint64_t* row = occ.row(y, z);
      const std::uint64_t* south = y > 0 ? occ.row(y - 1, z) : nullptr;
      const std::uint64_t* north = y + 1 < ny ? occ.row(y + 1, z) : nullptr;
      std::uint64_t* out =
          walls.data() + (std::size_t(z) * std::size_t(ny) + std::size_t(y)) * std::size_t(wpr);
      for (std::int32_t w = 0; w < wpr; ++w) {
        const std::uint64_t valid = w + 1 == wpr ? last_mask : ~std::uint64_t{0};
        const std::uint64_t c = row[w] & valid;
        if (c == 0) continue;
        const std::uint64_t lo = w > 0 ? row[w - 1] : 0, hi = w + 1 < wpr ? row[w + 1] : 0;
        const std::uint64_t west = (c << 1) | (lo >> 63);  // bit x: cell x-1 occupied
        const std::uint64_t east = (c >> 1) | (hi << 63);  // bit x: cell x+1 occupied
        // Occupied cells with at least one free 4-neighbour (candidates only).
        std::uint64_t exposed =
            c & ~(west & east & (south ? south[w] : 0) & (north ? north[w] : 0));
        while (exposed) {
          const int b = std::countr_zero(exposed);
          exposed &= exposed - 1;
          const std::int32_t x = w * 64 + b;
          if (wall_from(x - 1, y, z) || wall_from(x + 1, y, z) || wall_from(x, y - 1, z) ||
              wall_from(x, y + 1, z)) {
            out[w] |= std::uint64_t{1} << b;
          }
        }
      }
    }
  }
  return walls;
}

}  // namespace

FootprintMask::FootprintMask(const worlds::VoxelGrid& occupancy, const SurfaceIndex& surfaces,
                             std::int32_t max_step_cells, double radius_cells)
    : nx_(occupancy.nx()),
      ny_(occupancy.ny()),
      nz_(occupancy.nz()),
      wpr_(occupancy.words_per_row()),
      words_(std::size_t(wpr_) * std::size_t(ny_) * std::size_t(nz_), 0) {
  const std::vector<std::uint64_t> walls = wall_cells(occupancy, surfaces, max_step_cells);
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
  const std::int32_t widest = half.front();
  const std::size_t wpr = std::size_t(wpr_);
  // Per layer: every row dilated along x by 0 .. widest columns (bit b of word w is
  // x = 64 w + b), then each output row ORs the rows within reach at their half-width.
  std::vector<std::uint64_t> dilated(std::size_t(ny_) * std::size_t(widest + 1) * wpr);
  auto at = [&](std::int32_t y, std::int32_t k) {
    return dilated.data() + (std::size_t(y) * std::size_t(widest + 1) + std::size_t(k)) * wpr;
  };
  std::vector<char> empty_row(static_cast<std::size_t>(ny_));
  for (std::int32_t z = 0; z < nz_; ++z) {
    for (std::int32_t y = 0; y < ny_; ++y) {
      const std::uint64_t* in =
          walls.data() + (std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * wpr;
      empty_row[std::size_t(y)] = std::none_of(in, in + wpr_, [](std::uint64_t w) { return w; });
      if (empty_row[std::size_t(y)]) continue;
      std::copy(in, in + wpr_, at(y, 0));
      for (std::int32_t k = 1; k <= widest; ++k) {
        const std::uint64_t* c = at(y, k - 1);
        std::uint64_t* n = at(y, k);
        for (std::size_t w = 0; w < wpr; ++w) {
          const std::uint64_t lo = w > 0 ? c[w - 1] : 0, hi = w + 1 < wpr ? c[w + 1] : 0;
          n[w] = c[w] | (c[w] << 1) | (lo >> 63) | (c[w] >> 1) | (hi << 63);
        }
      }
    }
    for (std::int32_t y = 0; y < ny_; ++y) {
      std::uint64_t* out =
          words_.data() + (std::size_t(z) * std::size_t(ny_) + std::size_t(y)) * wpr;
      for (std::int32_t dy = -reach; dy <= reach; ++dy) {
        const std::int32_t yy = y + dy;
        if (yy < 0 || yy >= ny_ || empty_row[std::size_t(yy)]) continue;
        const std::uint64_t* src = at(yy, half[std::size_t(std::abs(dy))]);
        for (std::size_t w = 0; w < wpr; ++w) out[w] |= src[w];
      }
    }
  }
}

}  // namespace groundstar::planner
