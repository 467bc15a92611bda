#include "wiresculpt/mesh/tri_mesh.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "wiresculpt/core/union_find.h"

namespace ws {

BoundingBox bounding_box(const Eigen::MatrixX3d& V) {
  BoundingBox box;
  if (V.rows() == 0) return box;
  box.min = V.colwise().minCoeff().transpose();
  box.max = V.colwise().maxCoeff().transpose();
  return box;
}

Vec3 position(const TriMesh& mesh, const SurfacePoint& p) {
  return p.bary[0] * mesh.vertex(mesh.F(p.face, 0)) + p.bary[1] * mesh.vertex(mesh.F(p.face, 1)) +
         p.bary[2] * mesh.vertex(mesh.F(p.face, 2));
}

namespace {
Vec3 face_cross(const TriMesh& mesh, int f) {
  const Vec3 a = mesh.vertex(mesh.F(f, 0));
  return (mesh.vertex(mesh.F(f, 1)) - a).cross(mesh.vertex(mesh.F(f, 2)) - a);
}
}  // namespace

Eigen::VectorXd face_areas(const TriMesh& mesh) {
  Eigen::VectorXd A(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) A[f] = 0.5 * face_cross(mesh, f).norm();
  return A;
}

Eigen::MatrixX3d face_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d N(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 c = face_cross(mesh, f);
    const double n = c.norm();
    N.row(f) = (n > 0.0 ? Vec3(c / n) : Vec3::Zero()).transpose();
  }
  return N;
}

double surface_area(const TriMesh& mesh) { return face_areas(mesh).sum(); }

Eigen::MatrixX3d vertex_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 c = face_cross(mesh, f);  // length = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) N.row(mesh.F(f, k)) += c.transpose();
  }
  for (int i = 0; i < N.rows(); ++i) {
    const double n = N.row(i).norm();
    if (n > 0.0) N.row(i) /= n;
  }
  return N;
}

double mean_edge_length(const TriMesh& mesh) {
  const EdgeTopology topo(mesh);
  if (topo.edges.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& e : topo.edges) sum += (mesh.vertex(e[0]) - mesh.vertex(e[1])).norm();
  return sum / static_cast<double>(topo.edges.size());
}

EdgeTopology::EdgeTopology(const TriMesh& mesh) {
  // Hash-free: corners (face, k) are bucketed by the lower vertex of the edge opposite them, and
  // within a bucket (a vertex's few edges) the upper vertex identifies the edge.
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  face_edges.resize(nf);
  std::vector<int> offset(nv + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      ++offset[std::min(mesh.F(f, (k + 1) % 3), mesh.F(f, (k + 2) % 3)) + 1];
  for (int i = 0; i < nv; ++i) offset[i + 1] += offset[i];
  std::vector<int> corner(offset[nv]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      corner[fill[std::min(mesh.F(f, (k + 1) % 3), mesh.F(f, (k + 2) % 3))]++] = 3 * f + k;
  const std::size_t expected = static_cast<std::size_t>(nf) * 3 / 2 + 1;
  edges.reserve(expected);
  edge_faces.reserve(expected);
  edge_face_count.reserve(expected);
  std::vector<std::pair<int, int>> seen;  // (upper vertex, edge id) within one bucket
  for (int i = 0; i < nv; ++i) {
    seen.clear();
    for (int c = offset[i]; c < offset[i + 1]; ++c) {
      const int f = corner[c] / 3, k = corner[c] % 3;
      const int j = std::max(mesh.F(f, (k + 1) % 3), mesh.F(f, (k + 2) % 3));
      int e = -1;
      for (const auto& [v, id] : seen)
        if (v == j) e = id;
      if (e < 0) {
        e = static_cast<int>(edges.size());
        edges.push_back({i, j});
        edge_faces.push_back({-1, -1});
        edge_face_count.push_back(0);
        seen.emplace_back(j, e);
      }
      face_edges[f][k] = e;
      if (edge_face_count[e] < 2) edge_faces[e][edge_face_count[e]] = f;
      ++edge_face_count[e];
    }
  }
}

std::vector<int> face_components(const TriMesh& mesh, int* num_components) {
  UnionFind uf(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    uf.unite(mesh.F(f, 0), mesh.F(f, 1));
    uf.unite(mesh.F(f, 0), mesh.F(f, 2));
  }
  std::vector<int> root_label(mesh.num_vertices(), -1);
  std::vector<int> labels(mesh.num_faces());
  int count = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int r = uf.find(mesh.F(f, 0));
    if (root_label[r] < 0) root_label[r] = count++;
    labels[f] = root_label[r];
  }
  if (num_components) *num_components = count;
  return labels;
}

MeshTopology mesh_topology(const TriMesh& mesh) {
  return mesh_topology(mesh, EdgeTopology(mesh));
}

MeshTopology mesh_topology(const TriMesh& mesh, const EdgeTopology& topo) {
  MeshTopology t;
  const std::vector<int> comp = face_components(mesh, &t.components);

  std::vector<int> nv(t.components, 0), ne(t.components, 0), nf(t.components, 0),
      nb(t.components, 0);
  std::vector<int> vertex_comp(mesh.num_vertices(), -1);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    ++nf[comp[f]];
    for (int k = 0; k < 3; ++k) vertex_comp[mesh.F(f, k)] = comp[f];
  }
  for (int c : vertex_comp)
    if (c >= 0) ++nv[c];
  for (int e = 0; e < topo.num_edges(); ++e) ++ne[comp[topo.edge_faces[e][0]]];

  // Boundary loops: walk boundary edges through their vertices.
  std::unordered_map<int, std::vector<int>> boundary_at;  // vertex -> boundary edges
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    boundary_at[topo.edges[e][0]].push_back(e);
    boundary_at[topo.edges[e][1]].push_back(e);
  }
  std::vector<char> seen(topo.num_edges(), 0);
  for (int e0 = 0; e0 < topo.num_edges(); ++e0) {
    if (!topo.is_boundary_edge(e0) || seen[e0]) continue;
    ++nb[comp[topo.edge_faces[e0][0]]];
    std::vector<int> stack{e0};
    seen[e0] = 1;
    while (!stack.empty()) {
      const int e = stack.back();
      stack.pop_back();
      for (int v : topo.edges[e])
        for (int e2 : boundary_at[v])
          if (!seen[e2]) {
            seen[e2] = 1;
            stack.push_back(e2);
          }
    }
  }

  for (int c = 0; c < t.components; ++c) {
    const int chi = nv[c] - ne[c] + nf[c];
    t.euler_characteristic += chi;
    t.boundary_loops += nb[c];
    t.genus += std::max(0, (2 - chi - nb[c]) / 2);
  }
  return t;
}

}  // namespace ws
