// The triangle mesh every stage works on: plain vertex and face arrays, no hidden state.
// Adjacency is built explicitly (EdgeTopology) by the code that needs it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "wiresculpt/core/types.h"

namespace ws {

struct TriMesh {
  Eigen::MatrixX3d V;  // #V by 3 vertex positions, in the input's units
  Eigen::MatrixX3i F;  // #F by 3 vertex indices, counter-clockwise seen from outside

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  Vec3 vertex(int i) const { return V.row(i).transpose(); }
};

// A point on the surface: a face and barycentric coordinates (b0 + b1 + b2 = 1) with respect to
// that face's vertices F(face, 0..2).
struct SurfacePoint {
  int face = -1;
  Vec3 bary = Vec3(1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0);
};

// A polyline on the surface, given as consecutive surface points. Consecutive points are joined
// by straight segments in 3D (they should lie on a common face or on adjacent faces).
using SurfacePolyline = std::vector<SurfacePoint>;

struct BoundingBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  Vec3 extent() const { return max - min; }
  Vec3 center() const { return 0.5 * (min + max); }
  double diagonal() const { return extent().norm(); }
};

// Bounding box of the vertices (of all vertices, referenced or not). Zero box for an empty mesh.
BoundingBox bounding_box(const Eigen::MatrixX3d& V);

// 3D position of a surface point.
Vec3 position(const TriMesh& mesh, const SurfacePoint& p);

// #F areas, #F unit normals (zero for degenerate faces), total area.
Eigen::VectorXd face_areas(const TriMesh& mesh);
Eigen::MatrixX3d face_normals(const TriMesh& mesh);
double surface_area(const TriMesh& mesh);

// Area-weighted vertex normals, normalised (zero for isolated vertices).
Eigen::MatrixX3d vertex_normals(const TriMesh& mesh);

// Mean length over the unique undirected edges.
double mean_edge_length(const TriMesh& mesh);

// Undirected edges and face-edge incidence of a mesh.
struct EdgeTopology {
  // #E by 2, each edge (i, j) with i < j, ordered by i.
  std::vector<std::array<int, 2>> edges;
  // #F by 3: face_edges[f][k] is the edge opposite corner k, i.e. between F(f,(k+1)%3) and
  // F(f,(k+2)%3).
  std::vector<std::array<int, 3>> face_edges;
  // #E: the (up to two) faces on each edge, -1 where missing. Non-manifold edges keep the first
  // two.
  std::vector<std::array<int, 2>> edge_faces;
  // #E: number of faces incident to each edge (1 on a boundary, 2 inside, more if non-manifold).
  std::vector<int> edge_face_count;

  explicit EdgeTopology(const TriMesh& mesh);
  int num_edges() const { return static_cast<int>(edges.size()); }
  bool is_boundary_edge(int e) const { return edge_face_count[e] == 1; }
};

// Topological summary of a (repaired) mesh.
struct MeshTopology {
  int components = 0;      // connected components of faces (sharing vertices)
  int boundary_loops = 0;  // closed loops of boundary edges
  int euler_characteristic = 0;
  int genus = 0;  // of a closed orientable surface: sum over components of (2 - chi_c - b_c) / 2
};
MeshTopology mesh_topology(const TriMesh& mesh);
// The same with the mesh's adjacency already built.
MeshTopology mesh_topology(const TriMesh& mesh, const EdgeTopology& topo);

// Face component labels (0-based, by connectivity through shared vertices) and their count.
std::vector<int> face_components(const TriMesh& mesh, int* num_components = nullptr);

}  // namespace ws
