/// @file
/// Internal: the rotation system (docs/invariants.md#planar-map) and face tracing, shared by open
/// ropes (P-data) and closed knot diagrams.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/topology/pdata.hpp"

namespace kpo::detail {

// Edges and darts. An open rope with n passages has n+1 edges (segments 1..n+1, edge index
// s-1); edge s-1 runs from passage s-1 to passage s (passage 0 / n+1 are the terminals). A
// closed diagram with N passages has N edges (arcs 1..N, edge index a-1); arc a runs from
// passage a-1 to passage a, cyclically (arc 1 from passage N to passage 1). Edge e has the
// forward dart 2e (along the rope) and the backward dart 2e+1; twin(d) = d^1.
//
// Faces are traced with the face on the left: the successor of dart d is the clockwise
// neighbour of twin(d) at d's head, i.e. the counter-clockwise predecessor in the rotation.
// At a terminal (degree 1) that is twin(d) itself: the face turns round the rope's end.
struct face_structure {
  int edges = 0;
  int faces = 0;
  std::vector<int> face_of;     // dart -> face
  std::vector<int> face_next;   // dart -> next dart on the same face
  std::vector<int> face_begin;  // CSR: darts of face f are face_darts[face_begin[f] .. +1)
  std::vector<int> face_darts;  // each face's darts in boundary order
};

/// Traces the faces of the diagram with rows (σ, attr) read as an open rope (`closed` false)
/// or cyclically (`closed` true). O(n).
template <class = void>
[[nodiscard]] inline face_structure trace_faces(std::span<const int> sigma,
                                                std::span<const std::uint8_t> attr, bool closed) {
  const int n = static_cast<int>(sigma.size());
  face_structure fs;
  fs.edges = closed ? n : n + 1;
  const int darts = 2 * fs.edges;
  const auto D = static_cast<std::size_t>(darts);
  // Edge index of the edge leaving / entering passage p (1-based).
  const auto out_edge = [&](int p) { return closed ? (p % n) : p; };  // segment/arc p+1
  const auto in_edge = [&](int p) { return p - 1; };                  // segment/arc p
  std::vector<int> rot_prev(D, -1);  // counter-clockwise predecessor of an emanating dart
  if (!closed) {
    rot_prev[0] = 0;                                            // start terminal: fwd(segment 1)
    rot_prev[static_cast<std::size_t>(2 * n + 1)] = 2 * n + 1;  // end terminal: bwd(n+1)
  }
  for (int u = 1; u <= n; ++u) {
    if (attr_level(attr[static_cast<std::size_t>(u - 1)]) != level::upper) continue;
    const int l = sigma[static_cast<std::size_t>(u - 1)];
    const int u_out = 2 * out_edge(u), u_in = 2 * in_edge(u) + 1;
    const int l_out = 2 * out_edge(l), l_in = 2 * in_edge(l) + 1;
    // Counter-clockwise order (docs/invariants.md#planar-map): + : u_out, l_out, u_in, l_in; − :
    // u_out, l_in, u_in, l_out.
    int ring[4] = {u_out, l_out, u_in, l_in};
    if (attr_sign(attr[static_cast<std::size_t>(u - 1)]) < 0) {
      ring[1] = l_in;
      ring[3] = l_out;
    }
    for (int k = 0; k < 4; ++k) rot_prev[static_cast<std::size_t>(ring[k])] = ring[(k + 3) % 4];
  }
  fs.face_next.assign(D, -1);
  for (int d = 0; d < darts; ++d) {
    const int t = d ^ 1;
    KPO_ASSERT(rot_prev[static_cast<std::size_t>(t)] >= 0, "dart without rotation");
    fs.face_next[static_cast<std::size_t>(d)] = rot_prev[static_cast<std::size_t>(t)];
  }
  fs.face_of.assign(D, -1);
  fs.face_begin.push_back(0);
  for (int d = 0; d < darts; ++d) {
    if (fs.face_of[static_cast<std::size_t>(d)] >= 0) continue;
    int x = d;
    do {
      fs.face_of[static_cast<std::size_t>(x)] = fs.faces;
      fs.face_darts.push_back(x);
      x = fs.face_next[static_cast<std::size_t>(x)];
    } while (x != d);
    ++fs.faces;
    fs.face_begin.push_back(static_cast<int>(fs.face_darts.size()));
  }
  return fs;
}

/// True if the rows describe a diagram on the sphere: m+1 faces for an open rope with m
/// crossings, m+2 for a closed diagram with m ≥ 1 crossings (Euler; the graph is connected).
template <class = void>
[[nodiscard]] inline bool is_spherical(const face_structure& fs, int crossings, bool closed) {
  if (closed && crossings == 0) return true;
  return fs.faces == crossings + (closed ? 2 : 1);
}

}  // namespace kpo::detail
