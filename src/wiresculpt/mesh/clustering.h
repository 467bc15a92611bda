// Vertex clustering (Rossignac & Borrel, "Multi-resolution 3D approximations for rendering
// complex scenes", 1993), as the cheap first thinning of a dense input before isotropic remeshing
// (docs/method.md §1). Linear in the input's size.
#pragma once

#include <optional>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct ClusterOptions {
  double cell = 0.0;            // side of the grid's cubic cells, > 0
  double feature_angle = 60.0;  // degrees: vertices on creases sharper than this are kept
  double crease_scale = 0.0;    // the scale creases are judged at (CreaseOptions::scale)
};

struct ClusteredMesh {
  TriMesh mesh;
  // Per vertex: it lies on one of the input's boundaries or creases (and was kept where it was).
  std::vector<char> on_feature;
  // The input looked noisy at the crease scale (mesh/creases.h).
  bool noisy = false;
};

// Clusters the vertices of `mesh` on a grid of cubes of side `cell`: within a cell, vertices joined
// by the mesh's edges inside the cell become one vertex, placed at the member nearest to their
// mean (so every vertex of the result is a vertex of the input, on its surface). On a noisy mesh
// (mesh/creases.h, at `crease_scale`) the cells are chosen by the positions after two rounds of
// neighbour averaging. Vertices on boundary edges and on creases (judged at `crease_scale`) stay
// as they are, so boundaries and sharp edges are kept; parts of the surface that only pass
// through the same cell (the two sides of a thin part) are not merged. Faces that collapse are
// dropped. The result is returned only when it is a clean manifold with the input's topology
// (components, boundary loops and genus); otherwise nullopt, and the caller thins another way.
std::optional<ClusteredMesh> cluster_vertices(const TriMesh& mesh, const ClusterOptions& options);

}  // namespace ws
