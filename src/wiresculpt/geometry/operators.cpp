#include "wiresculpt/geometry/operators.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "wiresculpt/geometry/face_frames.h"
#include "wiresculpt/geometry/intrinsic_delaunay.h"

namespace ws {
namespace detail {

std::vector<FaceFrame> face_frames(const TriMesh& mesh) {
  const int nf = mesh.num_faces();
  std::vector<FaceFrame> frames(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const Vec3 p[3] = {mesh.vertex(mesh.F(f, 0)), mesh.vertex(mesh.F(f, 1)),
                       mesh.vertex(mesh.F(f, 2))};
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};
    const double sum_sq = e[0].squaredNorm() + e[1].squaredNorm() + e[2].squaredNorm();
    FaceFrame& fr = frames[static_cast<std::size_t>(f)];
    if (!(sum_sq > 0.0) || !std::isfinite(sum_sq)) continue;  // all corners coincide
    const Vec3 c = e[2].cross(-e[1]);                         // (p1 - p0) x (p2 - p0)
    const double cn = c.norm();
    fr.area = 0.5 * cn;
    fr.clamped_area = std::max(fr.area, kMinAreaRatio * sum_sq);
    Vec3 n;
    if (cn > 0.0) {
      n = c / cn;
    } else {
      // Collinear corners: any unit vector orthogonal to the (parallel) edges gives the same
      // dot products between rotated edges, so the stiffness stays the edge Gram matrix.
      int longest = 0;
      for (int k = 1; k < 3; ++k)
        if (e[k].squaredNorm() > e[longest].squaredNorm()) longest = k;
      const Vec3 d = e[longest];
      Eigen::Index axis = 0;
      d.cwiseAbs().minCoeff(&axis);
      n = d.cross(Vec3::Unit(axis)).normalized();
    }
    for (int k = 0; k < 3; ++k) fr.grad[k] = n.cross(e[k]) / (2.0 * fr.clamped_area);
  }
  return frames;
}

CotanAssembly assemble_cotan_laplacian(int num_vertices, const Eigen::MatrixX3i& F,
                                       const std::vector<FaceFrame>& frames,
                                       const Eigen::MatrixX3d* positions) {
  const int nv = num_vertices, nf = static_cast<int>(F.rows());
  // Bucket every off-diagonal face contribution by column, then merge each column's few
  // entries: linear work, and the multiplicity of an entry is the number of faces on the edge.
  std::vector<int> start(nv + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b && F(f, a) != F(f, b)) ++start[F(f, b) + 1];
  for (int i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<std::pair<int, double>> bucket(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < nf; ++f) {
    const FaceFrame& fr = frames[static_cast<std::size_t>(f)];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int i = F(f, a), j = F(f, b);
        if (a == b || i == j) continue;
        // Face stiffness A' grad_i . grad_j = (e_i . e_j) / (4 A') = -cot(angle opposite ij) / 2.
        const double v =
            fr.clamped_area == 0.0 ? 0.0 : fr.clamped_area * fr.grad[a].dot(fr.grad[b]);
        bucket[fill[j]++] = {i, v};
      }
  }
  CotanAssembly out;
  out.boundary_vertex.assign(nv, 0);
  std::vector<int> outer(nv + 1, 0), inner;
  std::vector<double> value;
  inner.reserve(bucket.size() / 2 + nv);
  value.reserve(bucket.size() / 2 + nv);
  double edge_sum = 0.0;
  long long edges = 0;
  for (int j = 0; j < nv; ++j) {
    auto first = bucket.begin() + start[j], last = bucket.begin() + start[j + 1];
    std::sort(first, last, [](const auto& x, const auto& y) { return x.first < y.first; });
    const std::size_t col_begin = inner.size();
    double diag = 0.0;
    bool diag_placed = false;
    for (auto it = first; it != last;) {
      const int i = it->first;
      double v = 0.0;
      int faces = 0;
      for (; it != last && it->first == i; ++it, ++faces) v += it->second;
      if (!diag_placed && i > j) {
        inner.push_back(j);
        value.push_back(0.0);
        diag_placed = true;
      }
      inner.push_back(i);
      value.push_back(v);
      diag -= v;
      if (faces == 1) out.boundary_vertex[i] = out.boundary_vertex[j] = 1;
      if (i > j && positions != nullptr) {
        edge_sum += (positions->row(i) - positions->row(j)).norm();
        ++edges;
      }
    }
    if (!diag_placed) {
      inner.push_back(j);
      value.push_back(0.0);
    }
    // Rows sum to zero by construction: the diagonal is minus the off-diagonal sum.
    for (std::size_t p = col_begin; p < inner.size(); ++p)
      if (inner[p] == j) value[p] = diag;
    outer[j + 1] = static_cast<int>(inner.size());
  }
  out.mean_edge_length = edges > 0 ? edge_sum / static_cast<double>(edges) : 0.0;
  out.L = Eigen::Map<const SparseMatrix>(nv, nv, static_cast<Eigen::Index>(inner.size()),
                                         outer.data(), inner.data(), value.data());
  return out;
}

}  // namespace detail

SparseMatrix cotan_laplacian(const TriMesh& mesh) {
  return detail::assemble_cotan_laplacian(mesh.num_vertices(), mesh.F, detail::face_frames(mesh),
                                         &mesh.V)
      .L;
}

Eigen::VectorXd lumped_mass_diagonal(const TriMesh& mesh) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(mesh.num_vertices());
  const Eigen::VectorXd A = face_areas(mesh);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) m[mesh.F(f, k)] += A[f] / 3.0;
  return m;
}

SparseMatrix cotan_laplacian(const IntrinsicTriangulation& tri) {
  return detail::assemble_cotan_laplacian(tri.num_vertices, tri.F,
                                          detail::intrinsic_face_frames(tri), nullptr)
      .L;
}

Eigen::VectorXd lumped_mass_diagonal(const IntrinsicTriangulation& tri) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(tri.num_vertices);
  const std::vector<detail::FaceFrame> frames = detail::intrinsic_face_frames(tri);
  for (Eigen::Index f = 0; f < tri.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) m[tri.F(f, k)] += frames[static_cast<std::size_t>(f)].area / 3.0;
  return m;
}

SparseMatrix lumped_mass(const TriMesh& mesh) {
  const Eigen::VectorXd m = lumped_mass_diagonal(mesh);
  SparseMatrix M(m.size(), m.size());
  M.reserve(Eigen::VectorXi::Ones(m.size()));
  for (Eigen::Index i = 0; i < m.size(); ++i) M.insert(i, i) = m[i];
  M.makeCompressed();
  return M;
}

Eigen::MatrixX3d face_gradient(const TriMesh& mesh, const Eigen::VectorXd& u) {
  const std::vector<detail::FaceFrame> frames = detail::face_frames(mesh);
  Eigen::MatrixX3d G(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const detail::FaceFrame& fr = frames[static_cast<std::size_t>(f)];
    Vec3 g = Vec3::Zero();
    for (int k = 0; k < 3; ++k) g += u[mesh.F(f, k)] * fr.grad[k];
    G.row(f) = g.transpose();
  }
  return G;
}

Eigen::VectorXd vertex_divergence(const TriMesh& mesh, const Eigen::MatrixX3d& X) {
  const std::vector<detail::FaceFrame> frames = detail::face_frames(mesh);
  Eigen::VectorXd div = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const detail::FaceFrame& fr = frames[static_cast<std::size_t>(f)];
    const Vec3 x = X.row(f).transpose();
    // -integral over the face of grad(hat_i) . X, the adjoint of the gradient (weak form).
    for (int k = 0; k < 3; ++k) div[mesh.F(f, k)] -= fr.clamped_area * fr.grad[k].dot(x);
  }
  return div;
}

}  // namespace ws
