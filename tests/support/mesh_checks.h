// Checks for the mesh tests (repair, working mesh, closest points): enclosed volume, manifoldness,
// boundary edges. The shapes they run on are in support/shapes.h.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws::test {

// Sum over faces of det(a, b, c) / 6: the enclosed volume, positive when normals point out.
inline double signed_volume(const TriMesh& m) {
  double v = 0.0;
  for (int f = 0; f < m.num_faces(); ++f)
    v += m.vertex(m.F(f, 0)).dot(m.vertex(m.F(f, 1)).cross(m.vertex(m.F(f, 2))));
  return v / 6.0;
}

// Edge-manifold (every edge on 1 or 2 faces), vertex-manifold (the faces around each vertex form
// one fan), no isolated vertex, and consistently oriented (no directed edge used twice).
inline bool is_oriented_manifold(const TriMesh& m, std::string* why = nullptr) {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  const EdgeTopology topo(m);
  for (int e = 0; e < topo.num_edges(); ++e)
    if (topo.edge_face_count[e] > 2)
      return fail("edge " + std::to_string(topo.edges[e][0]) + "-" +
                  std::to_string(topo.edges[e][1]) + " has " +
                  std::to_string(topo.edge_face_count[e]) + " faces");
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (++directed[{m.F(f, k), m.F(f, (k + 1) % 3)}] > 1)
        return fail("directed edge used twice (inconsistent orientation) at face " +
                    std::to_string(f));
  std::vector<std::vector<std::array<int, 2>>> link(m.num_vertices());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      link[m.F(f, k)].push_back({m.F(f, (k + 1) % 3), m.F(f, (k + 2) % 3)});
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (link[v].empty()) return fail("isolated vertex " + std::to_string(v));
    // Link segments form one connected chain or cycle.
    std::map<int, int> parent;
    std::function<int(int)> find = [&](int x) {
      return parent[x] == x ? x : parent[x] = find(parent[x]);
    };
    for (const auto& s : link[v])
      for (int n : s) parent.emplace(n, n);
    int sets = static_cast<int>(parent.size());
    for (const auto& s : link[v]) {
      const int a = find(s[0]), b = find(s[1]);
      if (a != b) {
        parent[a] = b;
        --sets;
      }
    }
    if (sets != 1) return fail("vertex " + std::to_string(v) + " has several fans");
  }
  return true;
}

inline int count_boundary_edges(const TriMesh& m) {
  const EdgeTopology topo(m);
  int n = 0;
  for (int e = 0; e < topo.num_edges(); ++e) n += topo.is_boundary_edge(e) ? 1 : 0;
  return n;
}

// `out` is a consistently oriented manifold with the topology of `in` (components, boundary loops,
// genus): what remeshing and thinning must keep.
inline void expect_same_topology(const TriMesh& in, const TriMesh& out) {
  std::string why;
  EXPECT_TRUE(is_oriented_manifold(out, &why)) << why;
  const MeshTopology a = mesh_topology(in), b = mesh_topology(out);
  EXPECT_EQ(b.components, a.components);
  EXPECT_EQ(b.boundary_loops, a.boundary_loops);
  EXPECT_EQ(b.genus, a.genus);
}

}  // namespace ws::test
