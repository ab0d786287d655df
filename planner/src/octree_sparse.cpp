// The octree from column runs, without a dense grid (Octree(const ColumnOccupancy&)).
//
// A node of level l over the x-y block B (2^l x 2^l columns) is free, occupied or mixed, and
// which one depends only on B's "profile": along z, in units of 2^l cells, where all of B's
// cells are free, all occupied, or mixed. A profile is a short run-length list (terrain: solid
// below, mixed at the surface, free above), and the profile of a block follows from those
// of its four children, so all of them are merged bottom-up like a quadtree; memory grows
// with the surfaces. The internal (mixed) nodes are then written top-down, level by level in
// Morton order: exactly the breadth-first layout the dense build produces.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/common/parallel.hpp"
#include "groundstar/planner/octree.hpp"

namespace groundstar::planner {
namespace {

// Node states; combine() of two differing states is mixed.
constexpr std::uint32_t kFree = 0, kMixed = 1, kOccupied = 2;
std::uint32_t combine(std::uint32_t a, std::uint32_t b) { return a == b ? a : kMixed; }

// A profile segment, packed: start (in node units of its level) << 2 | state. A segment
// lasts until the next one starts; a profile covers the whole octree side.
using Seg = std::uint32_t;
constexpr Seg seg(std::uint32_t start, std::uint32_t state) { return start << 2 | state; }
constexpr std::uint32_t seg_start(Seg s) { return s >> 2; }
constexpr std::uint32_t seg_state(Seg s) { return s & 3u; }
constexpr Seg kAllOccupied[1] = {seg(0, kOccupied)};

// The profiles of every block of one level that touches the grid (blocks wholly outside are
// occupied and never stored).
struct Profiles {
  std::int32_t bx = 0, by = 0;  // blocks per axis
  std::vector<std::uint32_t> offsets;
  std::vector<Seg> segs;
  std::span<const Seg> block(std::int32_t x, std::int32_t y) const {
    if (x >= bx || y >= by) return kAllOccupied;
    const std::size_t b = std::size_t(y) * std::size_t(bx) + std::size_t(x);
    return {segs.data() + offsets[b], segs.data() + offsets[b + 1]};
  }
  // State of node z (node units) of block (x, y).
  std::uint32_t state(std::int32_t x, std::int32_t y, std::uint32_t z) const {
    const auto p = block(x, y);
    const auto it = std::upper_bound(p.begin(), p.end(), seg(z, 3u));
    return seg_state(*(it - 1));
  }
};

// A column's profile at level 0 (cells): free gaps, occupied runs, and occupied above nz.
void column_profile(const worlds::ColumnOccupancy& cols, std::int32_t x, std::int32_t y,
                    std::vector<Seg>& out) {
  out.clear();
  if (x >= cols.nx() || y >= cols.ny()) {
    out.push_back(seg(0, kOccupied));
    return;
  }
  const auto push = [&](std::uint32_t start, std::uint32_t state) {
    if (!out.empty() && seg_state(out.back()) == state) return;
    if (!out.empty() && seg_start(out.back()) == start) {
      out.back() = seg(start, state);
      // Merging may now repeat the state before it.
      if (out.size() > 1 && seg_state(out[out.size() - 2]) == state) out.pop_back();
      return;
    }
    out.push_back(seg(start, state));
  };
  push(0, kFree);
  for (const worlds::ColumnRun& r : cols.column(x, y)) {
    push(r.z_begin, kOccupied);
    push(r.z_end, kFree);
  }
  push(std::uint32_t(cols.nz()), kOccupied);
}

// A parent profile (`nodes` nodes) from up to four child profiles one level down, in one
// forward pass: node p covers child nodes 2p and 2p + 1. After node p, the next node that
// can differ is p + 1 when a child boundary falls at 2p + 1 (p straddles it), else the node
// holding the next child boundary; the nodes between repeat p's state.
void merge(const std::array<std::span<const Seg>, 4>& children, std::uint32_t nodes,
           std::vector<Seg>& out) {
  constexpr std::uint32_t kEnd = ~std::uint32_t{0};
  std::array<std::size_t, 4> at{};  // segment holding the current position, per child
  const auto next_start = [&](int i) {
    const auto& p = children[std::size_t(i)];
    return at[std::size_t(i)] + 1 < p.size() ? seg_start(p[at[std::size_t(i)] + 1]) : kEnd;
  };
  std::uint32_t p = 0;
  while (p < nodes) {
    const std::uint32_t lo = 2 * p;
    std::uint32_t st = 3u;  // none yet
    bool straddle = false;
    std::uint32_t next = kEnd;
    for (int i = 0; i < 4; ++i) {
      const auto& segs = children[std::size_t(i)];
      std::size_t& j = at[std::size_t(i)];
      while (next_start(i) <= lo) ++j;
      std::uint32_t s = seg_state(segs[j]);
      std::uint32_t n = next_start(i);
      if (n == lo + 1) {  // a boundary inside node p
        straddle = true;
        s = combine(s, seg_state(segs[j + 1]));
        n = j + 2 < segs.size() ? seg_start(segs[j + 2]) : kEnd;
      }
      st = st == 3u ? s : combine(st, s);
      next = std::min(next, n);
    }
    if (out.empty() || seg_state(out.back()) != st) out.push_back(seg(p, st));
    p = straddle ? p + 1 : (next == kEnd ? nodes : next >> 1);
  }
}

struct NodeRef {
  std::uint16_t x, y, z;  // node units of its level
};

}  // namespace

Octree::Octree(const worlds::ColumnOccupancy& cols, int threads) {
  const std::int32_t nx = cols.nx(), ny = cols.ny(), nz = cols.nz();
  set_depth(nx, ny, nz);
  threads = resolve_threads(threads);
  if (nx <= 0 || ny <= 0 || nz <= 0) {
    root_occupied_ = true;
    return;
  }
  if (depth_ == 0) {
    root_occupied_ = cols.occupied({0, 0, 0});
    return;
  }

  // Profiles of levels 1..depth, each merged from the level below (level 0: the columns).
  std::vector<Profiles> lv(std::size_t(depth_) + 1);
  for (std::int32_t l = 1; l <= depth_; ++l) {
    Profiles& out = lv[std::size_t(l)];
    const std::int32_t round = (std::int32_t{1} << l) - 1;
    out.bx = (nx + round) >> l;
    out.by = (ny + round) >> l;
    const std::uint32_t nodes = std::uint32_t(1) << (depth_ - l);
    // One row of blocks per task, joined in order.
    std::vector<std::vector<Seg>> rows(std::size_t(out.by));
    std::vector<std::vector<std::uint32_t>> row_sizes(std::size_t(out.by));
    parallel_for(std::size_t(out.by), threads, [&](std::size_t by) {
      std::vector<Seg> a, b, c, d, merged;
      std::vector<Seg>& segs = rows[by];
      std::vector<std::uint32_t>& sizes = row_sizes[by];
      sizes.reserve(std::size_t(out.bx));
      const std::int32_t cy = 2 * std::int32_t(by);
      for (std::int32_t bx = 0; bx < out.bx; ++bx) {
        const std::int32_t cx = 2 * bx;
        std::array<std::span<const Seg>, 4> children;
        if (l == 1) {
          column_profile(cols, cx, cy, a);
          column_profile(cols, cx + 1, cy, b);
          column_profile(cols, cx, cy + 1, c);
          column_profile(cols, cx + 1, cy + 1, d);
          children = {a, b, c, d};
        } else {
          const Profiles& in = lv[std::size_t(l) - 1];
          children = {in.block(cx, cy), in.block(cx + 1, cy), in.block(cx, cy + 1),
                      in.block(cx + 1, cy + 1)};
        }
        merged.clear();
        merge(children, nodes, merged);
        segs.insert(segs.end(), merged.begin(), merged.end());
        sizes.push_back(std::uint32_t(merged.size()));
      }
    });
    out.offsets.assign(std::size_t(out.bx) * std::size_t(out.by) + 1, 0);
    std::size_t total = 0;
    for (const auto& r : rows) total += r.size();
    out.segs.reserve(total);
    std::size_t b = 0;
    for (std::size_t y = 0; y < rows.size(); ++y) {
      out.segs.insert(out.segs.end(), rows[y].begin(), rows[y].end());
      for (const std::uint32_t n : row_sizes[y]) {
        out.offsets[b + 1] = out.offsets[b] + n;
        ++b;
      }
      rows[y] = {};
    }
  }

  const std::uint32_t root = lv[std::size_t(depth_)].state(0, 0, 0);
  if (root != kMixed) {
    root_occupied_ = root == kOccupied;
    return;
  }
  // A node's children: octant c is block (2x + (c & 1), 2y + (c >> 1 & 1)) of level l - 1,
  // node 2z + (c >> 2). Level 0 reads cells from the columns.
  const auto child_states = [&](std::int32_t l, const NodeRef& n) {
    std::array<std::uint32_t, 8> st{};
    for (unsigned c = 0; c < 8; ++c) {
      const std::int32_t x = 2 * n.x + std::int32_t(c & 1u),
                         y = 2 * n.y + std::int32_t((c >> 1) & 1u);
      const std::uint32_t z = 2u * n.z + (c >> 2);
      if (l == 1) {
        st[c] =
            (x >= nx || y >= ny || z >= std::uint32_t(nz) || cols.occupied({x, y, std::int32_t(z)}))
                ? kOccupied
                : kFree;
      } else {
        st[c] = lv[std::size_t(l) - 1].state(x, y, z);
      }
    }
    return st;
  };

  std::vector<NodeRef> level{NodeRef{0, 0, 0}}, next;
  std::size_t base = 0;  // index of the level's first node
  for (std::int32_t l = depth_; l >= 1; --l) {
    const std::size_t n = level.size();
    internal_mask_.resize(base + n);
    occupied_mask_.resize(base + n);
    first_child_.resize(base + n);
    // Chunks of nodes in parallel; their children are joined in order.
    constexpr std::size_t kChunk = 4096;
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    std::vector<std::vector<NodeRef>> kids(chunks);
    parallel_for(chunks, threads, [&](std::size_t k) {
      const std::size_t i0 = k * kChunk, i1 = std::min(n, i0 + kChunk);
      std::vector<NodeRef>& out = kids[k];
      for (std::size_t i = i0; i < i1; ++i) {
        const NodeRef& node = level[i];
        const auto st = child_states(l, node);
        std::uint8_t internal = 0, occupied = 0;
        first_child_[base + i] = std::uint32_t(out.size());  // made global below
        for (unsigned c = 0; c < 8; ++c) {
          if (st[c] == kMixed) {
            internal |= std::uint8_t(1u << c);
            out.push_back({std::uint16_t(2 * node.x + (c & 1u)),
                           std::uint16_t(2 * node.y + ((c >> 1) & 1u)),
                           std::uint16_t(2 * node.z + (c >> 2))});
          } else if (st[c] == kOccupied) {
            occupied |= std::uint8_t(1u << c);
          }
        }
        internal_mask_[base + i] = internal;
        occupied_mask_[base + i] = occupied;
      }
    });
    const std::size_t next_base = base + n;
    std::size_t before = 0;
    next.clear();
    for (std::size_t k = 0; k < chunks; ++k) {
      const std::size_t i0 = k * kChunk, i1 = std::min(n, i0 + kChunk);
      for (std::size_t i = i0; i < i1; ++i) {
        first_child_[base + i] += std::uint32_t(next_base + before);
      }
      before += kids[k].size();
      next.insert(next.end(), kids[k].begin(), kids[k].end());
      kids[k] = {};
    }
    if (next_base + next.size() > std::size_t(UINT32_MAX)) {
      throw InputError("the octree needs more than 2^32 nodes; use a coarser resolution");
    }
    // This level's profiles are no longer read.
    if (l >= 2) lv[std::size_t(l) - 1] = {};
    base = next_base;
    std::swap(level, next);
  }
  link_parents();
}

}  // namespace groundstar::planner
