#include "groundstar/planner/detail/graphs.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "groundstar/common/error.hpp"

namespace groundstar::planner {

namespace {

std::size_t checked_cells(std::size_t n) {
  if (n > std::size_t(std::numeric_limits<GridGraph::NodeId>::max())) {
    throw InputError("grid search over " + std::to_string(n) +
                     " cells exceeds 2^32 cells; use the octree planner or a coarser resolution");
  }
  return n;
}

}  // namespace

GridGraph::GridGraph(const SurfaceIndex& surfaces, const CellLimits& limits)
    : GridGraph(surfaces, limits, {0, 0, 0}, {surfaces.nx(), surfaces.ny(), surfaces.nz()}) {}

GridGraph::GridGraph(const SurfaceIndex& surfaces, const CellLimits& limits, const CellIndex& lo,
                     const CellIndex& hi)
    : surfaces_(surfaces),
      limits_(limits),
      lo_{std::max(lo.x, 0), std::max(lo.y, 0), std::max(lo.z, 0)},
      hi_{std::max(lo_.x, std::min(hi.x, surfaces.nx())),
          std::max(lo_.y, std::min(hi.y, surfaces.ny())),
          std::max(lo_.z, std::min(hi.z, surfaces.nz()))},
      wx_(hi_.x - lo_.x),
      wy_(hi_.y - lo_.y),
      wz_(hi_.z - lo_.z),
      n_(checked_cells(std::size_t(wx_) * std::size_t(wy_) * std::size_t(wz_))),
      res_(float(surfaces.columns().spec().resolution_m)),
      state_(n_) {
  gap_.reset(new std::uint16_t[n_]);
  int d = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        dirs_[d] = {dx, dy, dz};
        offsets_[d] = (std::int64_t(dz) * wy_ + dy) * wx_ + dx;
        lengths_[d] = std::sqrt(float(dx * dx + dy * dy + dz * dz)) * res_;
        ++d;
      }
    }
  }
}

void GridGraph::evaluate(NodeId v, const CellIndex& c) {
  state_[v] = kInvalid;
  const auto s = surfaces_.free_below(c.x, c.y, c.z);
  if (!s) return;
  const std::int32_t gap = c.z - s->z;
  if (!limits_.supports(c.x, c.y, *s, gap)) return;
  gap_[v] = std::uint16_t(gap);
  state_[v] = s->sloped ? kValidSloped : kValid;
}

OctreeGraph::OctreeGraph(const Octree& tree, const SurfaceIndex& surfaces, const CellLimits& limits,
                         double resolution_m, NeighborMode mode, Constraints constraints)
    : tree_(tree),
      surfaces_(surfaces),
      limits_(limits),
      res_(float(resolution_m)),
      mode_(mode),
      constraints_(constraints),
      slot_id_(tree.slot_count()) {
  for (std::size_t l = 0; l < centre_offset_.size(); ++l) {
    centre_offset_[l] = constraints == Constraints::kHard ? 0.5f : 0.5f * float(1u << l);
  }
  nodes_.reserve(1024);
}

Support OctreeGraph::evaluate_centre(const OctreeKey& k) const {
  if (k.z >= surfaces_.nz() || k.x >= surfaces_.nx() || k.y >= surfaces_.ny()) return {};
  // A single cell's centre is over its own column; a larger leaf's lies on the corner of
  // four, and the nearest surface below that point is the highest of theirs.
  const std::int32_t h = k.size() / 2;
  const std::int32_t x0 = h > 0 ? k.x + h - 1 : k.x, y0 = h > 0 ? k.y + h - 1 : k.y;
  const std::int32_t x1 = std::min(k.x + h, surfaces_.nx() - 1);
  const std::int32_t y1 = std::min(k.y + h, surfaces_.ny() - 1);
  Support best;
  for (std::int32_t y = y0; y <= y1; ++y) {
    for (std::int32_t x = x0; x <= x1; ++x) {
      const auto s = surfaces_.below(x, y, k.z);
      if (s && (!best.valid || s->z > best.level)) best = {true, k.z - s->z, s->z, s->sloped};
    }
  }
  return best;
}

Support OctreeGraph::evaluate(const OctreeKey& k, Eigen::Vector2f& column) const {
  const std::int32_t s = k.size();
  const std::int32_t x1 = std::min(k.x + s, surfaces_.nx()), y1 = std::min(k.y + s, surfaces_.ny());
  if (k.z >= surfaces_.nz() || k.x >= x1 || k.y >= y1) return {};
  const auto support_at = [&](std::int32_t x, std::int32_t y) -> Support {
    const auto surf = surfaces_.below(x, y, k.z);
    if (!surf || !limits_.supports(x, y, *surf, k.z - surf->z)) return {};
    return {true, k.z - surf->z, surf->z, surf->sloped};
  };
  // Most leaves rest on the floor or a box top all over: their centre column decides at once.
  const float half = 0.5f * float(s);
  column = {float(k.x) + half, float(k.y) + half};
  const std::int32_t cx = std::min(k.x + s / 2, x1 - 1), cy = std::min(k.y + s / 2, y1 - 1);
  const Support centre = support_at(cx, cy);
  if ((centre.valid && centre.gap == 0) || s == 1) return centre;
  Support best = centre;
  if (!best.valid) best.gap = std::numeric_limits<std::int32_t>::max();
  for (std::int32_t y = k.y; y < y1 && best.gap > 0; ++y) {
    for (std::int32_t x = k.x; x < x1; ++x) {
      const Support here = support_at(x, y);
      if (!here.valid || here.gap >= best.gap) continue;
      best = here;
      column = {float(x) + 0.5f, float(y) + 0.5f};
      if (best.gap == 0) break;  // nothing is nearer than resting on it
    }
  }
  return best.valid ? best : Support{};
}

std::uint32_t OctreeGraph::number(const OctreeLeaf& leaf, const CellIndex* anchor_cell) {
  if (leaf.occupied) return kInvalid;
  Eigen::Vector2f column(0.0f, 0.0f);
  const OctreeKey& k = leaf.key;
  const float half = 0.5f * float(k.size());
  Support s;
  if (constraints_ == Constraints::kSoft) {
    s = evaluate_centre(k);
    column = {float(k.x) + half, float(k.y) + half};
    // An endpoint's leaf is its node even where its centre stands over no surface (a hole
    // through a map without a floor): the endpoint's own cell rests on one, and add() moves
    // the point there.
    if (!s.valid && anchor_cell) s = {true, 0, anchor_cell->z, false};
  } else {
    s = evaluate(k, column);
  }
  if (!s.valid) return kInvalid;
  if (nodes_.size() + kFirstId > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("octree search reached more than 2^32 leaves");
  }
  Node n;
  const float z = constraints_ == Constraints::kHard ? float(k.z) + 0.5f : float(k.z) + half;
  n.anchor = Eigen::Vector3f(column.x(), column.y(), z) * res_;
  n.slot = leaf.slot;
  n.level = s.level;
  n.x = std::uint16_t(k.x);
  n.y = std::uint16_t(k.y);
  n.z = std::uint16_t(k.z);
  n.gap = std::uint16_t(s.gap);
  n.level_log2 = std::uint8_t(k.level);
  n.sloped = s.sloped;
  n.measured = false;
  n.anchored = false;
  nodes_.push_back(n);
  return std::uint32_t(nodes_.size() - 1) + kFirstId;
}

void OctreeGraph::set_edge_length(NodeId a, NodeId b, float length_m) {
  if (a == b) return;
  for (const Measured e : {Measured{a, b, length_m}, Measured{b, a, length_m}}) {
    const auto it = std::lower_bound(measured_.begin(), measured_.end(), e);
    if (it != measured_.end() && it->a == e.a && it->b == e.b) {
      it->length_m = length_m;
    } else {
      measured_.insert(it, e);
    }
  }
  nodes_[a].measured = nodes_[b].measured = true;
}

std::size_t OctreeGraph::blocked_edges() const {
  return std::size_t(std::count_if(measured_.begin(), measured_.end(),
                                   [](const Measured& e) { return std::isinf(e.length_m); })) /
         2;
}

std::optional<OctreeGraph::NodeId> OctreeGraph::add(const OctreeLeaf& leaf,
                                                    const CellIndex* anchor_cell) {
  std::uint32_t& entry = slot_id_[leaf.slot];
  if (entry == kUnseen) entry = number(leaf, anchor_cell);
  if (entry == kInvalid) return std::nullopt;
  const NodeId id = entry - kFirstId;
  if (anchor_cell) {
    Node& n = nodes_[id];
    n.anchor = Eigen::Vector3f(float(anchor_cell->x) + 0.5f, float(anchor_cell->y) + 0.5f,
                               float(anchor_cell->z) + 0.5f) *
               res_;
    n.anchored = true;
    // An endpoint rests on a surface in its leaf's bottom layer (hard limits already chose
    // that level); the soft leaf's centre may stand over another one.
    if (constraints_ == Constraints::kSoft) {
      const auto s = surfaces_.below(anchor_cell->x, anchor_cell->y, anchor_cell->z);
      n.level = s ? s->z : anchor_cell->z;
      n.gap = std::uint16_t(anchor_cell->z - n.level);
      n.sloped = s && s->sloped;
    }
  }
  return id;
}

}  // namespace groundstar::planner
