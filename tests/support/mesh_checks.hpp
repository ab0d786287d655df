#pragma once
// Geometric checks on triangle meshes for tests.

#include <cstdint>
#include <map>
#include <utility>

#include "groundstar/worlds/mesh.hpp"

namespace groundstar::testing {

/// Every directed edge appears once and its reverse once: closed and consistently wound.
inline bool closed_and_consistent(const worlds::TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    const auto rev = edges.find({e.second, e.first});
    if (n != 1 || rev == edges.end() || rev->second != 1) return false;
  }
  return true;
}

/// Positive for outward-facing (counter-clockwise seen from outside) closed meshes.
inline double signed_volume(const worlds::TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  }
  return v;
}

}  // namespace groundstar::testing
