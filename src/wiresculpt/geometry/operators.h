// Discrete differential operators on a triangle mesh (Pinkall-Polthier cotan Laplacian, lumped
// mass, per-face gradient and vertex divergence), as used by the heat method (Crane, Weischedel,
// Wardetzky 2013/2017) and the harmonic fields of the landmark stage.
//
// Sign convention: L is the positive SEMI-definite cotan stiffness matrix,
//   L_ij = -(cot a_ij + cot b_ij) / 2 for an edge ij (a, b the angles opposite it),
//   L_ii = -sum_j L_ij,
// so rows sum to zero, L is symmetric, and u^T L u = integral of |grad u|^2 >= 0. The smooth
// Laplace-Beltrami operator is approximately -M^{-1} L.
//
// Degenerate triangles: a face whose area is below 1e-6 times the sum of its squared edge
// lengths (smallest angle under about 4e-6 rad) is given that area instead, in L, the gradient
// and the divergence alike. Its stiffness stays the edge Gram matrix over the area, so L remains
// symmetric positive semi-definite with zero row sums, every cotangent is bounded (|cot| <~
// 2.5e5), nothing is NaN or Inf, and div(grad u) == -L u holds on any mesh. A face whose three
// corners coincide contributes nothing. The mass uses the true areas.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct IntrinsicTriangulation;  // geometry/intrinsic_delaunay.h

using SparseMatrix = Eigen::SparseMatrix<double>;

// #V by #V cotan stiffness matrix, convention above.
SparseMatrix cotan_laplacian(const TriMesh& mesh);

// #V by #V diagonal lumped mass: each vertex gets one third of the area of its faces.
SparseMatrix lumped_mass(const TriMesh& mesh);
Eigen::VectorXd lumped_mass_diagonal(const TriMesh& mesh);

// The same two for an intrinsic triangulation (its faces and edge lengths, the input's
// vertices): the operators the heat method uses on badly shaped meshes (docs/method.md §2).
SparseMatrix cotan_laplacian(const IntrinsicTriangulation& tri);
Eigen::VectorXd lumped_mass_diagonal(const IntrinsicTriangulation& tri);

// Per-face gradient of a piecewise-linear function u (#V): #F by 3.
Eigen::MatrixX3d face_gradient(const TriMesh& mesh, const Eigen::VectorXd& u);

// Integrated divergence at vertices of a per-face vector field X (#F by 3), with the sign that
// makes it consistent with L: for X = grad u, divergence(X) == -L u.
Eigen::VectorXd vertex_divergence(const TriMesh& mesh, const Eigen::MatrixX3d& X);

}  // namespace ws
