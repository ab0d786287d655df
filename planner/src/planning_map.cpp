// The planning map: a world voxelised into column runs with its surfaces and octree, the
// size checks that refuse what cannot be held, and a vehicle's body space on it.

#include <algorithm>
#include <chrono>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/planner/planner.hpp"
#include "planner_internal.hpp"

namespace groundstar::planner {

namespace detail {

std::string map_of(const std::string& source, const worlds::GridSpec& g) {
  return source + ": map of " + std::to_string(g.size_cells[0]) + " x " +
         std::to_string(g.size_cells[1]) + " x " + std::to_string(g.size_cells[2]) + " cells";
}

std::optional<double> footprint_radius_cells(const PlanningMap& map,
                                             const vehicles::PlannerLimits& limits) {
  const double radius_cells = limits.footprint_radius_m / map.grid().resolution_m;
  if (!(radius_cells >= 0.5)) return std::nullopt;
  return radius_cells;
}

}  // namespace detail

using detail::footprint_radius_cells;
using detail::map_of;
using detail::ms_since;

namespace {

// Everything the planner's structures cannot hold, refused before anything is allocated.
void check_plannable(const std::string& source, const worlds::GridSpec& grid,
                     std::uint64_t memory_limit_bytes) {
  const auto& n = grid.size_cells;
  // Like mesh vertices, a map beyond 1e7 m is a units mistake (and overflows bounds maths).
  const double extent = grid.resolution_m * double(std::max({n[0], n[1], n[2]}));
  if (!(extent <= 1e7) || !grid.origin_m.allFinite() || grid.origin_m.cwiseAbs().maxCoeff() > 1e7) {
    std::ostringstream os;
    os << map_of(source, grid) << " at " << grid.resolution_m
       << " m reaches beyond 1e7 m; check the units or resolution";
    throw InputError(os.str());
  }
  // The surface index keeps about 12 bytes per (x, y) column while it is built: the whole
  // peak of a floor-only 65536 x 4096 map (measured 11.4 bytes per column with its octree).
  const double column_bytes = double(n[0]) * double(n[1]) * 12.0;
  if (column_bytes > double(memory_limit_bytes)) {
    std::ostringstream os;
    os.precision(3);
    os << map_of(source, grid) << " has " << double(n[0]) * double(n[1])
       << " columns; their surface index alone needs " << column_bytes / double(1ull << 30)
       << " GiB, over the memory limit of " << double(memory_limit_bytes) / double(1ull << 30)
       << " GiB; use --planner hierarchical, a coarser resolution or a higher --memory-limit";
    throw InputError(os.str());
  }
  // The octree's keys and the surface index's runs hold 16-bit coordinates.
  if (n[0] > 65536 || n[1] > 65536 || n[2] > 65535) {
    throw InputError(map_of(source, grid) +
                     " is too large to plan on (at most 65536 cells a side and 65535 high); "
                     "use a coarser resolution");
  }
}

}  // namespace

PlanningMap PlanningMap::build(const worlds::World& world, const MapOptions& options) {
  return detail::build_map(world, world.grid, nullptr, options);
}

namespace {

// The band of z that the open columns' surfaces need (see build_map), as [lo, hi).
std::pair<std::int32_t, std::int32_t> surface_band(const SurfaceIndex& s,
                                                   const worlds::ColumnMask* mask,
                                                   std::int32_t headroom_cells) {
  std::int32_t lo = s.nz(), hi = 0;
  for (std::int32_t y = 0; y < s.ny(); ++y) {
    for (std::int32_t x = 0; x < s.nx(); ++x) {
      if (mask && !mask->is_open(x, y)) continue;
      s.for_each_surface(x, y, [&](const Surface& f) {
        lo = std::min(lo, f.z);
        hi = std::max(hi, f.z);
      });
    }
  }
  if (lo > hi) return {0, s.nz()};  // no surface at all: nothing to crop to
  return {std::max(0, lo - 1), std::min(s.nz(), hi + 1 + std::max(0, headroom_cells))};
}

// Column runs on `spec` (the grid of `cols`, or its crop in z) made column by column:
// f(x, y, runs of `cols` there, out) appends the new column's runs to `out`, sorted and
// disjoint.
template <class F>
worlds::ColumnOccupancy rewrite_columns(const worlds::ColumnOccupancy& cols,
                                        const worlds::GridSpec& spec, F&& f) {
  std::vector<std::uint32_t> offsets{0};
  offsets.reserve(std::size_t(cols.nx()) * std::size_t(cols.ny()) + 1);
  std::vector<worlds::ColumnRun> runs;
  runs.reserve(cols.run_count());
  for (std::int32_t y = 0; y < cols.ny(); ++y) {
    for (std::int32_t x = 0; x < cols.nx(); ++x) {
      f(x, y, cols.column(x, y), runs);
      offsets.push_back(std::uint32_t(runs.size()));
    }
  }
  return worlds::ColumnOccupancy(spec, std::move(offsets), std::move(runs));
}

// The runs within [lo, hi), moved down by lo.
worlds::ColumnOccupancy crop_z(const worlds::ColumnOccupancy& cols, std::int32_t lo,
                               std::int32_t hi) {
  worlds::GridSpec g = cols.spec();
  g.origin_m.z() += lo * g.resolution_m;
  g.size_cells[2] = hi - lo;
  return rewrite_columns(cols, g, [&](std::int32_t, std::int32_t, auto column, auto& out) {
    for (worlds::ColumnRun r : column) {
      const std::int32_t b = std::max<std::int32_t>(r.z_begin, lo);
      const std::int32_t e = std::min<std::int32_t>(r.z_end, hi);
      if (b >= e) continue;
      r.z_begin = std::uint16_t(b - lo);
      r.z_end = std::uint16_t(e - lo);
      out.push_back(r);
    }
  });
}

}  // namespace

PlanningMap detail::build_map(const worlds::World& world, const worlds::GridSpec& grid,
                              const worlds::ColumnMask* mask, const MapOptions& options,
                              std::int32_t crop_headroom_cells) {
  check_plannable(world.source, grid, options.memory_limit_bytes);
  const auto t0 = std::chrono::steady_clock::now();
  return finish_map(world, worlds::voxelize_columns(world, grid, mask, options.voxelize), t0, mask,
                    options, crop_headroom_cells);
}

PlanningMap detail::build_map(const worlds::World& world, worlds::TiledVoxelizer& voxelizer,
                              const worlds::GridSpec& grid, const worlds::ColumnMask* mask,
                              const MapOptions& options, std::int32_t crop_headroom_cells) {
  check_plannable(world.source, grid, options.memory_limit_bytes);
  const auto t0 = std::chrono::steady_clock::now();
  return finish_map(world, voxelizer.voxelize(grid, mask), t0, mask, options, crop_headroom_cells);
}

PlanningMap::PlanningMap(SurfaceIndex surfaces, MapOrigin origin, bool with_octree, int threads,
                         Progress* progress)
    : grid_(surfaces.columns().spec()), surfaces_(std::move(surfaces)), origin_(std::move(origin)) {
  if (with_octree) {
    const auto t1 = std::chrono::steady_clock::now();
    ProgressStage stage(progress, "octree", 0, "");
    octree_.emplace(surfaces_.columns(), threads);
    octree_ms_ = ms_since(t1);
  }
}

PlanningMap detail::finish_map(const worlds::World& world, worlds::ColumnOccupancy columns,
                               std::chrono::steady_clock::time_point t0,
                               const worlds::ColumnMask* mask, const MapOptions& options,
                               std::int32_t crop_headroom_cells) {
  SurfaceIndex surfaces(std::move(columns), world.floor);
  if (crop_headroom_cells >= 0) {
    const auto [lo, hi] = surface_band(surfaces, mask, crop_headroom_cells);
    if (lo > 0 || hi < surfaces.nz()) {
      // Cut from below, the floor would stand on the cut: columns empty down to it stay so.
      surfaces = SurfaceIndex(crop_z(surfaces.columns(), lo, hi), world.floor && lo == 0);
    }
  }
  return PlanningMap(std::move(surfaces), {world.source, ms_since(t0), 0.0}, options.octree,
                     options.voxelize.threads, options.voxelize.progress);
}

namespace {

// A map like `like` (its source and floor, an octree if it has one) of other columns (on its
// grid), built since t0, grown by `body_radius_cells`.
PlanningMap with_columns(const PlanningMap& like, worlds::ColumnOccupancy columns,
                         std::chrono::steady_clock::time_point t0, int threads,
                         double body_radius_cells = 0.0) {
  SurfaceIndex surfaces(std::move(columns), like.surfaces().has_floor());
  return PlanningMap(std::move(surfaces), {like.source(), ms_since(t0), body_radius_cells},
                     like.has_octree(), threads);
}

}  // namespace

PlanningMap detail::close_columns(const PlanningMap& map, const worlds::ColumnMask& closed,
                                  int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const worlds::ColumnOccupancy& cols = map.surfaces().columns();
  const worlds::ColumnRun full{0, std::uint16_t(cols.nz()), 0, 9000};
  auto closed_cols = rewrite_columns(cols, cols.spec(),
                                     [&](std::int32_t x, std::int32_t y, auto column, auto& out) {
                                       if (closed.is_open(x, y)) {  // set: closed
                                         out.push_back(full);
                                       } else {
                                         out.insert(out.end(), column.begin(), column.end());
                                       }
                                     });
  return with_columns(map, std::move(closed_cols), t0, threads);
}

std::optional<FootprintMask> detail::make_footprint(const PlanningMap& map,
                                                    const vehicles::PlannerLimits& limits,
                                                    int threads) {
  // The vehicle's width as a dilated copy of the occupancy: it depends on the vehicle, the
  // map does not.
  const std::optional<double> radius_cells = footprint_radius_cells(map, limits);
  if (!radius_cells) return std::nullopt;
  const CellLimits point = CellLimits::from(limits, map.grid().resolution_m);
  return FootprintMask(map.surfaces(), point.max_step_cells, *radius_cells, threads);
}

FootprintMask detail::make_walls(const PlanningMap& map, const vehicles::PlannerLimits& limits,
                                 int threads) {
  const CellLimits point = CellLimits::from(limits, map.grid().resolution_m);
  return FootprintMask(map.surfaces(), point.max_step_cells, 0.0, threads);
}

PreparedVehicle::PreparedVehicle(const PlanningMap& map, const vehicles::PlannerLimits& limits,
                                 const PrepareOptions& options)
    : map_(&map), limits_(limits), options_(options) {
  if (options.hard) {
    const auto t0 = std::chrono::steady_clock::now();
    footprint_ = detail::make_footprint(map, limits, options.threads);
    if (!BodyShape::of(limits).empty()) {
      walls_.emplace(detail::make_walls(map, limits, options.threads));
    }
    footprint_ms_ = ms_since(t0);
  }
  if (options.soft) {
    const auto t0 = std::chrono::steady_clock::now();
    body_space_ = body_space(map, limits, options.threads);
    body_space_ms_ = ms_since(t0);
  }
}

bool PreparedVehicle::prepared_for(Constraints c) const {
  return c == Constraints::kSoft ? options_.soft : options_.hard;
}

const PlanningMap& PreparedVehicle::soft_map() const {
  GS_CHECK(options_.soft, "the vehicle on " + map_->source() +
                              " was prepared without soft constraints (PrepareOptions::soft)");
  return body_space_ ? *body_space_ : *map_;
}

std::optional<BodyReport> check_plan_body(const PreparedVehicle& vehicle,
                                          const PlanResult& result) {
  const BodyShape body = BodyShape::of(vehicle.limits());
  if (body.empty() || result.status != PlanStatus::kOk ||
      result.constraints == Constraints::kSoft) {
    return std::nullopt;
  }
  GS_CHECK(vehicle.walls() != nullptr,
           "check_plan_body: the vehicle on " + vehicle.map().source() +
               " was prepared without hard constraints (PrepareOptions::hard)");
  const worlds::GridSpec& grid = vehicle.map().grid();
  const BodyChecker checker(*vehicle.walls(), grid,
                            CellLimits::from(vehicle.limits(), grid.resolution_m), body);
  return check_body(result.path, checker);
}

std::optional<BodyReport> check_plan_body(const PlanningMap& map, const PlanResult& result,
                                          const vehicles::PlannerLimits& limits) {
  if (BodyShape::of(limits).empty() || result.status != PlanStatus::kOk ||
      result.constraints == Constraints::kSoft) {
    return std::nullopt;  // nothing to check: no walls to build
  }
  return check_plan_body(PreparedVehicle(map, limits), result);
}

std::optional<PlanningMap> body_space(const PlanningMap& map, const vehicles::PlannerLimits& limits,
                                      int threads) {
  const std::optional<double> radius_cells = footprint_radius_cells(map, limits);
  if (!radius_cells) return std::nullopt;
  const auto t0 = std::chrono::steady_clock::now();
  // Every face dilated by the disc, joined with the occupancy itself: the cells the disc
  // of a vehicle centred there would touch something in.
  const FootprintMask grown(map.surfaces(), FootprintMask::kEveryFace, *radius_cells, threads);
  const worlds::ColumnOccupancy& cols = map.surfaces().columns();
  std::vector<worlds::ColumnRun> column;
  auto grown_cols = rewrite_columns(
      cols, cols.spec(), [&](std::int32_t x, std::int32_t y, auto original, auto& runs) {
        column.assign(original.begin(), original.end());
        // A grown margin is a flat, steep-sided top: no slope to drive onto it by.
        for (const FootprintMask::Run& w : grown.column(x, y)) {
          column.push_back({w.z_begin, w.z_end, 0, 9000});
        }
        std::sort(column.begin(), column.end(),
                  [](const auto& a, const auto& b) { return a.z_begin < b.z_begin; });
        // Merge overlapping or touching runs; the top keeps the slopes of the run it is from.
        const std::size_t first = runs.size();
        for (const worlds::ColumnRun& r : column) {
          if (runs.size() > first && r.z_begin <= runs.back().z_end) {
            worlds::ColumnRun& last = runs.back();
            if (r.z_end > last.z_end || (r.z_end == last.z_end && r.top_steepest_cdeg < 9000)) {
              last.top_slope_cdeg = r.top_slope_cdeg;
              last.top_steepest_cdeg = r.top_steepest_cdeg;
            }
            last.z_end = std::max(last.z_end, r.z_end);
          } else {
            runs.push_back(r);
          }
        }
      });
  return with_columns(map, std::move(grown_cols), t0, threads, *radius_cells);
}

}  // namespace groundstar::planner
