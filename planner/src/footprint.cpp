#include "groundstar/planner/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace groundstar::planner {

FootprintMask::FootprintMask(const worlds::VoxelGrid& occupancy, double radius_cells)
    : nx_(occupancy.nx()),
      ny_(occupancy.ny()),
      nz_(occupancy.nz()),
      wpr_(occupancy.words_per_row()),
      words_(std::size_t(wpr_) * std::size_t(ny_) * std::size_t(nz_), 0) {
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
      const std::uint64_t* in = occupancy.row(y, z);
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
