#include "groundstar/planner/surface_index.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "groundstar/common/error.hpp"

namespace groundstar::planner {

SurfaceIndex::SurfaceIndex(const worlds::VoxelizedWorld& voxels, bool floor)
    : nx_(voxels.occupancy.nx()),
      ny_(voxels.occupancy.ny()),
      nz_(voxels.occupancy.nz()),
      floor_(floor) {
  if (nz_ > 65535) {
    throw InputError("map of " + std::to_string(nx_) + " x " + std::to_string(ny_) + " x " +
                     std::to_string(nz_) +
                     " cells is taller than 65535 cells; use a coarser resolution");
  }
  const worlds::VoxelGrid& grid = voxels.occupancy;
  const std::size_t columns = std::size_t(nx_) * std::size_t(ny_);
  const std::int32_t wpr = grid.words_per_row();

  // Scan layers bottom-up; only cells whose state differs from the layer below open or close
  // a run, so the work is proportional to the number of transitions, not cells.
  struct Event {
    std::uint32_t column;
    std::uint16_t z_begin, z_end;
  };
  std::vector<Event> events;
  std::vector<std::uint16_t> open_since(columns, 0);
  std::vector<std::uint64_t> prev(std::size_t(wpr) * std::size_t(ny_), 0);
  for (std::int32_t z = 0; z <= nz_; ++z) {
    for (std::int32_t y = 0; y < ny_; ++y) {
      const std::uint64_t* row = z < nz_ ? grid.row(y, z) : nullptr;
      for (std::int32_t w = 0; w < wpr; ++w) {
        const std::uint64_t cur = row ? row[w] : 0;
        std::uint64_t& before = prev[std::size_t(y) * std::size_t(wpr) + std::size_t(w)];
        std::uint64_t changed = cur ^ before;
        while (changed) {
          const int b = std::countr_zero(changed);
          changed &= changed - 1;
          const std::uint32_t x = std::uint32_t(w * 64 + b);
          const std::size_t c = std::size_t(y) * std::size_t(nx_) + x;
          if ((cur >> b) & 1u) {
            open_since[c] = std::uint16_t(z);
          } else {
            events.push_back({std::uint32_t(c), open_since[c], std::uint16_t(z)});
          }
        }
        before = cur;
      }
    }
  }
  // Events are in z order; a stable counting sort by column keeps each column ascending.
  offsets_.assign(columns + 1, 0);
  for (const Event& e : events) ++offsets_[e.column + 1];
  for (std::size_t c = 0; c < columns; ++c) offsets_[c + 1] += offsets_[c];
  runs_.resize(events.size());
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const Event& e : events) runs_[fill[e.column]++] = {e.z_begin, e.z_end, 0};

  // Slopes of run tops, from the voxeliser's sorted sparse list.
  const auto& slopes = voxels.slopes;
  if (!slopes.empty()) {
    for (std::size_t c = 0; c < columns; ++c) {
      for (std::uint32_t i = offsets_[c]; i < offsets_[c + 1]; ++i) {
        const std::uint64_t cell =
            c + columns * std::uint64_t(runs_[i].z_end - 1);  // x + nx*(y + ny*z)
        auto it = std::lower_bound(
            slopes.begin(), slopes.end(), cell,
            [](const worlds::CellSlope& s, std::uint64_t v) { return s.cell < v; });
        if (it != slopes.end() && it->cell == cell) {
          runs_[i].top_slope_cdeg =
              std::uint16_t(std::lround(double(it->slope_rad) * 18000.0 / 3.14159265358979));
        }
      }
    }
  }
}

}  // namespace groundstar::planner
