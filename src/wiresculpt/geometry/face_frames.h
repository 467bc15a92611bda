// Internal (not installed): the per-face quantities behind the cotan Laplacian, the gradient and
// the divergence, computed once so that all three agree exactly (div(grad u) == -L u) and so
// that the heat method's per-query loops touch only precomputed numbers.
#pragma once

#include <Eigen/SparseCore>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {
struct IntrinsicTriangulation;
}

namespace ws::detail {

// Faces whose area is below kMinAreaRatio * (sum of squared edge lengths) are treated as having
// that area instead. An equilateral triangle has ratio sqrt(3)/12 ~ 0.144; the floor corresponds
// to a smallest angle of about 4e-6 rad, so it changes only faces that are numerically slivers,
// and it bounds every cotangent by about 2.5e5 in magnitude (no Inf, no NaN). Because the
// per-face stiffness is the Gram matrix of the edge vectors divided by the (clamped) area, it
// stays positive semi-definite with rows summing to zero whatever the clamp does.
inline constexpr double kMinAreaRatio = 1e-6;

struct FaceFrame {
  // Gradient of the hat function of corner k on this face: n x e_k / (2 A'), with e_k the edge
  // opposite corner k oriented counter-clockwise and A' the clamped area.
  Vec3 grad[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  double area = 0.0;          // true area
  double clamped_area = 0.0;  // A' (0 only when all three corners coincide)
};

std::vector<FaceFrame> face_frames(const TriMesh& mesh);
// The same for the faces of an intrinsic triangulation, each laid out in a plane of its own
// (z = 0) from its edge lengths.
std::vector<FaceFrame> intrinsic_face_frames(const IntrinsicTriangulation& tri);

// The cotan Laplacian assembled column by column (no triplet sort), with what the same pass
// learns about the edges: boundary vertices (on an edge used by one face) and the mean length
// of the unique undirected edges (both only when `positions` is given: on an intrinsic
// triangulation, whose faces F need not be those of the mesh, they come from the triangulation).
struct CotanAssembly {
  Eigen::SparseMatrix<double> L;
  std::vector<char> boundary_vertex;
  double mean_edge_length = 0.0;
};
CotanAssembly assemble_cotan_laplacian(int num_vertices, const Eigen::MatrixX3i& F,
                                       const std::vector<FaceFrame>& frames,
                                       const Eigen::MatrixX3d* positions);

}  // namespace ws::detail
