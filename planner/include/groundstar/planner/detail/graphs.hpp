#pragma once
// The two graphs the A* engine searches: the uniform 26-connected grid and the octree's
// leaves. Both evaluate a node's validity and r(n) the first time a search reaches it and
// cache it for that search, so nothing is precomputed per cell.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "groundstar/common/contracts.hpp"
#include "groundstar/planner/detail/zeroed_array.hpp"
#include "groundstar/planner/limits.hpp"
#include "groundstar/planner/octree.hpp"
#include "groundstar/planner/search_params.hpp"
#include "groundstar/planner/surface_index.hpp"

namespace groundstar::planner {

/// What a vehicle at a node stands on: valid nodes are free, supported within the limits.
struct Support {
  bool valid = false;
  std::int32_t gap = 0;    // free cells between the surface and the node's bottom
  std::int32_t level = 0;  // the surface's z (first free cell above it)
  bool sloped = false;     // the surface is a slope (see rise_limit)
};

/// The 26-connected grid over a box of cells (the whole map by default). Node ids are
/// local to the box, so a small box needs small arrays.
class GridGraph {
 public:
  using NodeId = std::uint32_t;

  /// Throws InputError when the box has more cells than 32-bit ids can name.
  GridGraph(const SurfaceIndex& surfaces, const CellLimits& limits);
  GridGraph(const SurfaceIndex& surfaces, const CellLimits& limits, const CellIndex& lo,
            const CellIndex& hi);

  /// Bytes of search state a graph over `cells` cells needs (graph cache and A* arrays).
  static constexpr std::size_t kBytesPerCell = 1 + sizeof(std::uint16_t) + 2 * sizeof(float) + 1;

  std::size_t capacity() const { return n_; }
  bool contains(const CellIndex& c) const {
    return c.x >= lo_.x && c.y >= lo_.y && c.z >= lo_.z && c.x < hi_.x && c.y < hi_.y &&
           c.z < hi_.z;
  }
  /// Precondition: contains(c).
  NodeId id(const CellIndex& c) const {
    GS_ASSERT(contains(c), "cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ", " +
                               std::to_string(c.z) + ") outside the graph's box");
    return NodeId((std::size_t(c.z - lo_.z) * std::size_t(wy_) + std::size_t(c.y - lo_.y)) *
                      std::size_t(wx_) +
                  std::size_t(c.x - lo_.x));
  }
  CellIndex cell(NodeId id) const {
    const std::uint32_t x = id % std::uint32_t(wx_), yz = id / std::uint32_t(wx_);
    return {lo_.x + std::int32_t(x), lo_.y + std::int32_t(yz % std::uint32_t(wy_)),
            lo_.z + std::int32_t(yz / std::uint32_t(wy_))};
  }
  Eigen::Vector3f point(NodeId id) const {
    const CellIndex c = cell(id);
    return Eigen::Vector3f(float(c.x) + 0.5f, float(c.y) + 0.5f, float(c.z) + 0.5f) * res_;
  }
  float penalty_r(NodeId id) const { return (float(gap_[id]) + 0.5f) * res_; }
  /// Support surface z of a node the search has reached.
  std::int32_t level(NodeId id) const { return cell(id).z - gap_[id]; }
  std::size_t cache_bytes() const { return n_ * (1 + sizeof(std::uint16_t)); }

  /// Evaluates (and caches) whether a vehicle may occupy cell `c`. Precondition: contains(c).
  Support support(const CellIndex& c) {
    const NodeId v = id(c);
    if (state_[v] == 0) evaluate(v, c);
    return {state_[v] >= kValid, gap_[v], c.z - gap_[v], state_[v] == kValidSloped};
  }

  /// The 26 neighbours a vehicle can move to: valid, within a step of u's surface, and for
  /// a diagonal in x-y, passing by at least one of the two side cells (no squeezing between
  /// two obstacles that meet at a corner, unless the limits allow it).
  template <class F>
  void for_each_neighbor(NodeId u, F&& f) {
    const CellIndex c = cell(u);
    const std::int32_t level_u = c.z - gap_[u];
    const bool sloped_u = state_[u] == kValidSloped;
    for (int d = 0; d < 26; ++d) {
      const CellIndex nb{c.x + dirs_[d][0], c.y + dirs_[d][1], c.z + dirs_[d][2]};
      if (!contains(nb)) continue;
      const NodeId v = NodeId(std::int64_t(u) + offsets_[d]);
      if (!reachable(v, nb, level_u, sloped_u)) continue;
      if (dirs_[d][0] != 0 && dirs_[d][1] != 0 && !limits_.squeeze_corners &&
          !reachable(NodeId(std::int64_t(v) - dirs_[d][1] * std::int64_t(wx_)), {nb.x, c.y, nb.z},
                     level_u, sloped_u) &&
          !reachable(NodeId(std::int64_t(v) - dirs_[d][0]), {c.x, nb.y, nb.z}, level_u, sloped_u)) {
        continue;
      }
      f(v, lengths_[d]);
    }
  }

 private:
  static constexpr std::uint8_t kInvalid = 1, kValid = 2, kValidSloped = 3;
  void evaluate(NodeId v, const CellIndex& c);
  bool reachable(NodeId v, const CellIndex& c, std::int32_t level_u, bool sloped_u) {
    if (state_[v] == 0) evaluate(v, c);
    return state_[v] >= kValid &&
           limits_.step_ok(level_u, sloped_u, c.z - gap_[v], state_[v] == kValidSloped);
  }

  const SurfaceIndex& surfaces_;
  CellLimits limits_;
  CellIndex lo_, hi_;
  std::int32_t wx_, wy_, wz_;
  std::size_t n_;
  float res_;
  std::array<std::array<std::int32_t, 3>, 26> dirs_;
  std::array<std::int64_t, 26> offsets_;
  std::array<float, 26> lengths_;
  ZeroedArray<std::uint8_t> state_;       // 0 unknown, else kInvalid, kValid, kValidSloped
  std::unique_ptr<std::uint16_t[]> gap_;  // read only where state_ != 0
};

class OctreeGraph {
 public:
  /// Leaves are numbered densely in the order the search first reaches them, so per-node
  /// search state is as large as the search, not as the tree: the slot -> id table spans
  /// the tree only as a directory of pages, each allocated where the search goes.
  using NodeId = std::uint32_t;

  /// Hard constraints: a leaf stands in for every cell of its bottom layer. Its support is
  /// the best of the surfaces under its footprint: the nearest one below its bottom face
  /// among those the limits accept, so a leaf resting partly on a box top counts as on that
  /// box, and r(leaf) = (gap + 1/2) res. Its point is the centre of its bottom layer when the
  /// centre column has that support, else the centre of the first column (in x-y order) that
  /// has. See docs/design.md ("Leaves and the ground").
  /// Soft+hard: the same support, but the point is raised to the leaf's centre height and r
  /// is measured from there, as the paper defines it: r = (gap + size/2) res.
  /// Soft: the paper's leaf. Its point is its centre, its surface the nearest one below the
  /// centre (of the up to four columns that meet there, the highest: a leaf spanning several
  /// surfaces gets the one its centre stands over), r = the centre's height above it.
  /// In every mode start and goal leaves use the start and goal cells (r = res/2: they
  /// rest on their surface). `limits` are what the search enforces (CellLimits::unlimited()
  /// for kSoft).
  OctreeGraph(const Octree& tree, const SurfaceIndex& surfaces, const CellLimits& limits,
              double resolution_m, NeighborMode mode, Constraints constraints = Constraints::kHard);

  /// Ids handed out so far are below this; it grows as the search reaches new leaves.
  std::size_t capacity() const { return nodes_.size(); }
  Eigen::Vector3f point(NodeId id) const { return nodes_[id].anchor; }
  float penalty_r(NodeId id) const {
    const Node& n = nodes_[id];
    return (float(n.gap) + centre_offset_[n.anchored ? 0 : n.level_log2]) * res_;
  }
  /// The pages of the slot table the search touched and the nodes reached.
  std::size_t cache_bytes() const { return slot_id_.bytes() + nodes_.capacity() * sizeof(Node); }

  /// Evaluates `leaf` (from Octree::locate) and numbers it when a vehicle may occupy it;
  /// `anchor_cell`, if given, replaces its point (start and goal). Returns its id, or
  /// std::nullopt when it is occupied or unsupported.
  std::optional<NodeId> add(const OctreeLeaf& leaf, const CellIndex* anchor_cell = nullptr);
  OctreeKey key(NodeId id) const { return unpack(nodes_[id]); }
  std::int32_t level(NodeId id) const { return nodes_[id].level; }
  /// Number of leaves numbered so far.
  std::size_t size() const { return nodes_.size(); }

  /// Sets the length of the move between leaves a and b, both ways, for later searches on
  /// this graph (ids stay valid), metres: what the fine grid found the drive takes, a detour
  /// around what lies between their points. +infinity removes the move: two leaves whose
  /// drivable columns a gap narrower than the vehicle separates. The last length set for a
  /// pair holds. Preconditions: a and b are ids of this graph; length_m is at least their
  /// points' distance (so the search's heuristic stays admissible).
  void set_edge_length(NodeId a, NodeId b, float length_m);
  void block_edge(NodeId a, NodeId b) {
    set_edge_length(a, b, std::numeric_limits<float>::infinity());
  }
  /// Moves removed (+infinity), and moves given a finite measured length.
  std::size_t blocked_edges() const;
  std::size_t measured_edges() const { return measured_.size() / 2 - blocked_edges(); }

  /// Removes, for later searches on this graph, every move whose line (between the leaves'
  /// points, x-y) passes within `radius_m` of `centre_m` (metres from the grid origin, as
  /// point()), but the start's and the goal's inside it: a passage the heading-aware stage
  /// found the vehicle's body does not fit.
  void exclude_disc(const Eigen::Vector2f& centre_m, float radius_m) {
    excluded_.push_back({centre_m, radius_m * radius_m});
  }
  std::size_t excluded_discs() const { return excluded_.size(); }

  template <class F>
  void for_each_neighbor(NodeId u, F&& f) {
    const Node nu = nodes_[u];
    const OctreeLeaf leaf{nu.slot, unpack(nu), false};
    auto visit = [&](const OctreeLeaf& nb) {
      if (nb.occupied) return;
      std::uint32_t& entry = slot_id_[nb.slot];
      if (entry == kUnseen) entry = number(nb);
      if (entry == kInvalid) return;
      const NodeId v = entry - kFirstId;
      const Node& n = nodes_[v];
      if (!limits_.step_ok(nu.level, nu.sloped, n.level, n.sloped)) return;
      if (!excluded_.empty() && excluded(nu, n)) return;
      float length = (n.anchor - nu.anchor).norm();
      if (nu.measured) {
        if (const float* m = measured_length(u, v)) {
          if (std::isinf(*m)) return;
          length = *m;
        }
      }
      f(v, length);
    };
    if (mode_ == NeighborMode::kComplete) {
      // Ground-aware: a neighbour a vehicle can move to rests within a step of this leaf's
      // surface and floats at most max_gap above its own, so its bottom face lies within
      // `reach` of this leaf's bottom face. Only that slab of the shell is searched, which
      // spares a big leaf on the floor the whole height of its sides.
      const OctreeKey& k = leaf.key;
      const std::int32_t reach = limits_.max_gap_cells + rise_limit(limits_.max_step_cells, true);
      const std::int32_t s = k.size();
      tree_.for_each_leaf_in_box_near(
          leaf, {k.x - 1, k.y - 1, std::max(k.z - 1, k.z - reach)},
          {k.x + s + 1, k.y + s + 1, std::min(k.z + s + 1, k.z + reach + 1)},
          [&](const OctreeLeaf& nb) {
            if (nb.slot != leaf.slot && std::abs(nb.key.z - k.z) <= reach) visit(nb);
          });
    } else {
      tree_.for_each_neighbor_paper(leaf, visit);
    }
  }

 private:
  struct Node {
    Eigen::Vector3f anchor;  // metres, map frame
    std::uint32_t slot;
    std::int32_t level;  // support surface z
    std::uint16_t x, y, z;
    std::uint16_t gap;
    std::uint8_t level_log2;
    bool sloped;    // the support surface is a slope
    bool measured;  // some move from it has a measured length
    bool anchored;  // a start or goal: its point is the endpoint's cell
  };
  // slot_id_ entries: 0 not yet seen, 1 occupied or unsupported, else id + kFirstId.
  static constexpr std::uint32_t kUnseen = 0, kInvalid = 1, kFirstId = 2;
  static OctreeKey unpack(const Node& n) { return {n.x, n.y, n.z, n.level_log2}; }
  // Support of a leaf and the column (cells) its point stands over.
  Support evaluate(const OctreeKey& k, Eigen::Vector2f& column) const;
  // Soft constraints: the surface below the leaf's centre.
  Support evaluate_centre(const OctreeKey& k) const;
  // Evaluates a leaf not seen before; returns its slot_id_ entry. `anchor_cell`: the
  // endpoint it holds (add()).
  std::uint32_t number(const OctreeLeaf& leaf, const CellIndex* anchor_cell = nullptr);
  struct Measured {
    NodeId a, b;
    float length_m;
    bool operator<(const Measured& o) const { return a != o.a ? a < o.a : b < o.b; }
  };
  const float* measured_length(NodeId a, NodeId b) const {
    const auto it = std::lower_bound(measured_.begin(), measured_.end(), Measured{a, b, 0.0f});
    return it != measured_.end() && it->a == a && it->b == b ? &it->length_m : nullptr;
  }

  struct Disc {
    Eigen::Vector2f centre;
    float radius2;
  };
  // Whether the move between a and b passes through an excluded disc (in x-y); a start or
  // goal inside one keeps its moves, the passage being where the mission begins or ends.
  bool excluded(const Node& a, const Node& b) const {
    const Eigen::Vector2f p = a.anchor.head<2>(), q = b.anchor.head<2>();
    const Eigen::Vector2f pq = q - p;
    const float l2 = pq.squaredNorm();
    for (const Disc& d : excluded_) {
      if ((a.anchored && (p - d.centre).squaredNorm() <= d.radius2) ||
          (b.anchored && (q - d.centre).squaredNorm() <= d.radius2)) {
        continue;
      }
      const float t = l2 > 0.0f ? std::clamp((d.centre - p).dot(pq) / l2, 0.0f, 1.0f) : 0.0f;
      if ((p + t * pq - d.centre).squaredNorm() <= d.radius2) return true;
    }
    return false;
  }

  const Octree& tree_;
  const SurfaceIndex& surfaces_;
  CellLimits limits_;
  float res_;
  NeighborMode mode_;
  Constraints constraints_;
  // r(n) = (gap + centre_offset_[level]) res: the node's point above its leaf's bottom face,
  // in cells (1/2 for hard constraints, size/2 for the paper's centres; [0] also anchors).
  std::array<float, 32> centre_offset_{};
  PagedArray<std::uint32_t> slot_id_;
  std::vector<Node> nodes_;
  std::vector<Measured> measured_;  // both directions, sorted by (a, b); few
  std::vector<Disc> excluded_;      // few: one per passage refused
};

}  // namespace groundstar::planner
