#include "wiresculpt/features/curvature.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/surface_graph.h"

namespace ws {

namespace {

// The smallest rotation taking unit vector `from` to unit vector `to`, applied to x (Rodrigues'
// formula written with k = from x to, |k| = sin, c = cos). Opposite vectors: x is reversed,
// which is what a frame needs (it keeps the frame right-handed about the reversed normal).
Vec3 rotate_between(const Vec3& from, const Vec3& to, const Vec3& x) {
  const double c = from.dot(to);
  if (c <= -1.0 + 1e-12) return -x;
  const Vec3 k = from.cross(to);
  return c * x + k.cross(x) + k * (k.dot(x) / (1.0 + c));
}

// A symmetric trilinear form given by (a, b, c, d) = (C111, C112, C122, C222) evaluated on three
// vectors in the same 2D frame.
double cubic_form(const Eigen::Vector4d& C, const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                  const Eigen::Vector2d& r) {
  return C[0] * p[0] * q[0] * r[0] +
         C[1] * (p[0] * q[0] * r[1] + p[0] * q[1] * r[0] + p[1] * q[0] * r[0]) +
         C[2] * (p[0] * q[1] * r[1] + p[1] * q[0] * r[1] + p[1] * q[1] * r[0]) +
         C[3] * p[1] * q[1] * r[1];
}

// Vertex normals with Max's weights: the cross product of the two edges at a corner divided by
// the product of their squared lengths.
Eigen::MatrixX3d max_vertex_normals(const TriMesh& mesh) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(mesh.num_vertices(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      const Vec3 a = mesh.vertex(mesh.F(f, (k + 1) % 3)) - mesh.vertex(i);
      const Vec3 b = mesh.vertex(mesh.F(f, (k + 2) % 3)) - mesh.vertex(i);
      const double w = a.squaredNorm() * b.squaredNorm();
      if (w > 0.0) N.row(i) += (a.cross(b) / w).transpose();
    }
  }
  for (int i = 0; i < N.rows(); ++i) {
    const double n = N.row(i).norm();
    if (n > 0.0) N.row(i) /= n;
  }
  return N;
}

// Per-face corner weights (mixed Voronoi areas), #F by 3.
Eigen::MatrixX3d corner_areas(const TriMesh& mesh) {
  Eigen::MatrixX3d W = Eigen::MatrixX3d::Zero(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const std::array<Vec3, 3> p = {mesh.vertex(mesh.F(f, 0)), mesh.vertex(mesh.F(f, 1)),
                                   mesh.vertex(mesh.F(f, 2))};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0.0)) continue;
    const double area = 0.5 * twice_area;
    // Edge k is opposite corner k; dot[k] = dot of the two edges leaving corner k.
    std::array<double, 3> dot{}, len2{};
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = p[(k + 1) % 3];
      const Vec3& b = p[(k + 2) % 3];
      dot[k] = (a - p[k]).dot(b - p[k]);
      len2[k] = (b - a).squaredNorm();
    }
    if (dot[0] < 0.0 || dot[1] < 0.0 || dot[2] < 0.0) {
      for (int k = 0; k < 3; ++k) W(f, k) = dot[k] < 0.0 ? 0.5 * area : 0.25 * area;
      continue;
    }
    // Voronoi region of corner k: (|k,k+1|^2 cot(angle k+2) + |k,k+2|^2 cot(angle k+1)) / 8,
    // with cot(angle j) = dot[j] / (2 A).
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      W(f, k) = (len2[k2] * dot[k2] + len2[k1] * dot[k1]) / (8.0 * twice_area);
    }
  }
  return W;
}

// Orthonormal face frame (t, b) with t along the first edge, b = n x t.
struct FaceFrame {
  Vec3 t, b, n;
  bool valid = false;
};

FaceFrame face_frame(const TriMesh& mesh, int f) {
  FaceFrame fr;
  const Vec3 p0 = mesh.vertex(mesh.F(f, 0));
  const Vec3 e = mesh.vertex(mesh.F(f, 1)) - p0;
  const Vec3 c = e.cross(mesh.vertex(mesh.F(f, 2)) - p0);
  const double cn = c.norm(), en = e.norm();
  if (!(cn > 0.0) || !(en > 0.0)) return fr;
  fr.n = c / cn;
  fr.t = e / en;
  fr.b = fr.n.cross(fr.t);
  fr.valid = true;
  return fr;
}

// One-ring neighbours of every vertex (the surface graph's, sorted by index) in compressed rows,
// so that per-neighbour data (ring_transports) can be stored aligned with them.
struct Rings {
  std::vector<int> offset;  // #V + 1
  std::vector<int> nbr;
};

Rings one_rings(const TriMesh& mesh) {
  const SurfaceGraph graph(mesh);
  Rings r;
  r.offset.assign(mesh.num_vertices() + 1, 0);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const auto nb = graph.neighbors(i);
    r.nbr.insert(r.nbr.end(), nb.begin(), nb.end());
    r.offset[i + 1] = static_cast<int>(r.nbr.size());
  }
  return r;
}

// For each ring entry (aligned with Rings::nbr): the 2x2 map from coordinates in the neighbour's
// tangent frame (fu, fv) to coordinates in the vertex's frame, after rotating the neighbour's
// frame into the vertex's tangent plane (a discrete parallel transport). Averaging tensors
// without it would shrink them where the surface turns: a neighbour at angle delta contributes
// k cos^2(delta).
std::vector<Eigen::Matrix2d> ring_transports(const Rings& rings, const Eigen::MatrixX3d& N,
                                             const Eigen::MatrixX3d& fu,
                                             const Eigen::MatrixX3d& fv) {
  std::vector<Eigen::Matrix2d> R(rings.nbr.size());
  const int nv = static_cast<int>(N.rows());
  for (int i = 0; i < nv; ++i) {
    const Vec3 ni = N.row(i).transpose(), ui = fu.row(i).transpose(), vi = fv.row(i).transpose();
    for (int k = rings.offset[i]; k < rings.offset[i + 1]; ++k) {
      const int j = rings.nbr[k];
      const Vec3 nj = N.row(j).transpose();
      const Vec3 u = rotate_between(nj, ni, fu.row(j).transpose());
      const Vec3 v = rotate_between(nj, ni, fv.row(j).transpose());
      R[k] << u.dot(ui), v.dot(ui), u.dot(vi), v.dot(vi);
    }
  }
  return R;
}

// `passes` rounds of averaging tensors over each vertex's closed one-ring with equal weights,
// each neighbour's tensor transported into the vertex's frame first. Second-order tensors are (e,
// f, g) = (II11, II12, II22); third-order ones (a, b, c, d) as in the header. `order` is 2 or 3; X
// is #V by 3 or #V by 4.
template <int Order, class Matrix>
void smooth_tensors(const Rings& rings, const std::vector<Eigen::Matrix2d>& R, Matrix& X,
                    int passes) {
  constexpr int kCols = Order == 2 ? 3 : 4;
  using Row = Eigen::Matrix<double, 1, kCols>;
  Matrix Y(X.rows(), kCols);
  for (int p = 0; p < passes; ++p) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      Row sum = X.row(i);
      for (int k = rings.offset[i]; k < rings.offset[i + 1]; ++k) {
        const Row t = X.row(rings.nbr[k]);
        const Eigen::Vector2d r1 = R[k].row(0).transpose(), r2 = R[k].row(1).transpose();
        if constexpr (Order == 2) {
          // M' = R M R^T.
          const Eigen::Matrix2d M = (Eigen::Matrix2d() << t[0], t[1], t[1], t[2]).finished();
          sum += Row(r1.dot(M * r1), r1.dot(M * r2), r2.dot(M * r2));
        } else {
          const Eigen::Vector4d C = t.transpose();
          sum += Row(cubic_form(C, r1, r1, r1), cubic_form(C, r1, r1, r2),
                     cubic_form(C, r1, r2, r2), cubic_form(C, r2, r2, r2));
        }
      }
      Y.row(i) = sum / (1.0 + rings.offset[i + 1] - rings.offset[i]);
    }
    X.swap(Y);
  }
}

int smoothing_passes(double sigma) {
  return sigma > 0.0 ? static_cast<int>(std::ceil(7.0 * sigma * sigma / 3.0)) : 0;
}

}  // namespace

double feature_size(const TriMesh& mesh) { return mean_edge_length(mesh); }

Eigen::VectorXd mixed_voronoi_areas(const TriMesh& mesh) {
  const Eigen::MatrixX3d W = corner_areas(mesh);
  Eigen::VectorXd A = Eigen::VectorXd::Zero(mesh.num_vertices());
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) A[mesh.F(f, k)] += W(f, k);
  return A;
}

double second_fundamental_form(const Curvature& c, int i, const Vec3& x, const Vec3& y) {
  const Vec3 d1 = c.dir1.row(i).transpose(), d2 = c.dir2.row(i).transpose();
  return c.k1[i] * x.dot(d1) * y.dot(d1) + c.k2[i] * x.dot(d2) * y.dot(d2);
}

double curvature_derivative(const Curvature& c, int i, const Vec3& x) {
  const Eigen::Vector2d u(x.dot(c.dir1.row(i).transpose()), x.dot(c.dir2.row(i).transpose()));
  return cubic_form(c.dcurv.row(i).transpose(), u, u, u);
}

namespace {

// Initial vertex frames (pu, pv): pu along an incident edge projected into the tangent plane;
// isolated or fully degenerate vertices get any orthonormal frame (normal z if they have none).
struct VertexFrames {
  Eigen::MatrixX3d pu, pv;
};

VertexFrames initial_frames(const TriMesh& mesh, const Eigen::MatrixX3d& normal) {
  const int nv = mesh.num_vertices();
  VertexFrames fr{Eigen::MatrixX3d::Zero(nv, 3), Eigen::MatrixX3d::Zero(nv, 3)};
  std::vector<char> has_frame(nv, 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      if (has_frame[i]) continue;
      const Vec3 n = normal.row(i).transpose();
      Vec3 e = mesh.vertex(mesh.F(f, (k + 1) % 3)) - mesh.vertex(i);
      e -= n * n.dot(e);
      if (!(e.norm() > 0.0) || !(n.norm() > 0.0)) continue;
      e.normalize();
      fr.pu.row(i) = e.transpose();
      fr.pv.row(i) = n.cross(e).transpose();
      has_frame[i] = 1;
    }
  }
  for (int i = 0; i < nv; ++i) {
    if (has_frame[i]) continue;
    Vec3 n = normal.row(i).transpose();
    if (!(n.norm() > 0.0)) n = Vec3::UnitZ();
    const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 u = (a - n * n.dot(a)).normalized();
    fr.pu.row(i) = u.transpose();
    fr.pv.row(i) = n.cross(u).transpose();
  }
  return fr;
}

// Pass 1: the second fundamental form of each face, fitted to the normals' differences along its
// edges, accumulated into the vertex frames with the corner weights W. `acc` holds the weighted
// sums (e, f, g) in (pu, pv), `wsum` the weights.
struct TensorSums {
  Eigen::MatrixX3d acc;
  Eigen::VectorXd wsum;
};

TensorSums face_tensors(const TriMesh& mesh, const Eigen::MatrixX3d& normal, const VertexFrames& vf,
                        const Eigen::MatrixX3d& W, std::vector<FaceFrame>& frames) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  TensorSums t{Eigen::MatrixX3d::Zero(nv, 3), Eigen::VectorXd::Zero(nv)};
  frames.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const FaceFrame fr = face_frame(mesh, f);
    frames[f] = fr;
    if (!fr.valid) continue;
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int ia = mesh.F(f, (k + 1) % 3), ib = mesh.F(f, (k + 2) % 3);
      const Vec3 e = mesh.vertex(ib) - mesh.vertex(ia);
      const Vec3 dn = (normal.row(ib) - normal.row(ia)).transpose();
      const double eu = e.dot(fr.t), ev = e.dot(fr.b);
      const Eigen::Vector3d r1(eu, ev, 0.0), r2(0.0, eu, ev);
      A += r1 * r1.transpose() + r2 * r2.transpose();
      rhs += r1 * dn.dot(fr.t) + r2 * dn.dot(fr.b);
    }
    const Eigen::Vector3d efg = A.ldlt().solve(rhs);
    if (!efg.allFinite()) continue;
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      const Vec3 n = normal.row(i).transpose();
      const Vec3 u = rotate_between(n, fr.n, vf.pu.row(i).transpose());
      const Vec3 v = rotate_between(n, fr.n, vf.pv.row(i).transpose());
      const double u1 = u.dot(fr.t), u2 = u.dot(fr.b), v1 = v.dot(fr.t), v2 = v.dot(fr.b);
      const double w = W(f, k);
      t.acc(i, 0) += w * (efg[0] * u1 * u1 + 2.0 * efg[1] * u1 * u2 + efg[2] * u2 * u2);
      t.acc(i, 1) += w * (efg[0] * u1 * v1 + efg[1] * (u1 * v2 + u2 * v1) + efg[2] * u2 * v2);
      t.acc(i, 2) += w * (efg[0] * v1 * v1 + 2.0 * efg[1] * v1 * v2 + efg[2] * v2 * v2);
      t.wsum[i] += w;
    }
  }
  return t;
}

// Smooths the averaged tensors (acc / wsum) over the one-rings and stores the weighted sums back.
void smooth_second_order(const Rings& rings, const Eigen::MatrixX3d& normal, const VertexFrames& vf,
                         int passes, TensorSums& t) {
  const int nv = static_cast<int>(t.wsum.size());
  const std::vector<Eigen::Matrix2d> R = ring_transports(rings, normal, vf.pu, vf.pv);
  Eigen::MatrixX3d T(nv, 3);
  for (int i = 0; i < nv; ++i)
    T.row(i) =
        t.wsum[i] > 0.0 ? Eigen::RowVector3d(t.acc.row(i) / t.wsum[i]) : Eigen::RowVector3d::Zero();
  smooth_tensors<2>(rings, R, T, passes);
  for (int i = 0; i < nv; ++i) t.acc.row(i) = T.row(i) * t.wsum[i];  // weighted sums again
}

// Principal curvatures and directions from the averaged tensor of every vertex.
void principal_curvatures(const TensorSums& t, const VertexFrames& vf, Curvature& out) {
  const int nv = static_cast<int>(t.wsum.size());
  out.k1.resize(nv);
  out.k2.resize(nv);
  out.dir1.resize(nv, 3);
  out.dir2.resize(nv, 3);
  for (int i = 0; i < nv; ++i) {
    double e = 0.0, f = 0.0, g = 0.0;
    if (t.wsum[i] > 0.0) {
      e = t.acc(i, 0) / t.wsum[i];
      f = t.acc(i, 1) / t.wsum[i];
      g = t.acc(i, 2) / t.wsum[i];
    }
    const double mean = 0.5 * (e + g), half_diff = 0.5 * (e - g);
    const double r = std::hypot(half_diff, f);
    out.k1[i] = mean + r;
    out.k2[i] = mean - r;
    const double theta = 0.5 * std::atan2(2.0 * f, e - g);
    const Vec3 u = vf.pu.row(i).transpose(), v = vf.pv.row(i).transpose();
    const Vec3 d1 = std::cos(theta) * u + std::sin(theta) * v;
    out.dir1.row(i) = d1.transpose();
    out.dir2.row(i) = (u.cross(v)).cross(d1).transpose();
  }
}

// Pass 2: the derivative tensor of each face from the differences of the vertex tensors along its
// edges, averaged into the vertices (in their principal frames) with the corner weights.
void derivative_tensors(const TriMesh& mesh, const std::vector<FaceFrame>& frames,
                        const Eigen::MatrixX3d& W, const Eigen::VectorXd& wsum, Curvature& out) {
  const int nv = mesh.num_vertices();
  Eigen::MatrixX4d dacc = Eigen::MatrixX4d::Zero(nv, 4);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceFrame& fr = frames[f];
    if (!fr.valid) continue;
    // Each corner's principal frame rotated into the face plane, in face coordinates.
    std::array<Eigen::Vector2d, 3> x, y;
    std::array<Eigen::Vector3d, 3> II;  // (E, F, G) in (t, b)
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      const Vec3 n = out.normal.row(i).transpose();
      const Vec3 d1 = rotate_between(n, fr.n, out.dir1.row(i).transpose());
      const Vec3 d2 = rotate_between(n, fr.n, out.dir2.row(i).transpose());
      x[k] = Eigen::Vector2d(d1.dot(fr.t), d1.dot(fr.b));
      y[k] = Eigen::Vector2d(d2.dot(fr.t), d2.dot(fr.b));
      const double a = out.k1[i], b = out.k2[i];
      II[k] = Eigen::Vector3d(a * x[k][0] * x[k][0] + b * y[k][0] * y[k][0],
                              a * x[k][0] * x[k][1] + b * y[k][0] * y[k][1],
                              a * x[k][1] * x[k][1] + b * y[k][1] * y[k][1]);
    }
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int ka = (k + 1) % 3, kb = (k + 2) % 3;
      const Vec3 e = mesh.vertex(mesh.F(f, kb)) - mesh.vertex(mesh.F(f, ka));
      const double eu = e.dot(fr.t), ev = e.dot(fr.b);
      const Eigen::Vector3d d = II[kb] - II[ka];
      const Eigen::Vector4d r1(eu, ev, 0.0, 0.0), r2(0.0, eu, ev, 0.0), r3(0.0, 0.0, eu, ev);
      A += r1 * r1.transpose() + r2 * r2.transpose() + r3 * r3.transpose();
      rhs += r1 * d[0] + r2 * d[1] + r3 * d[2];
    }
    const Eigen::Vector4d C = A.ldlt().solve(rhs);
    if (!C.allFinite()) continue;
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.F(f, k);
      const double w = W(f, k);
      dacc(i, 0) += w * cubic_form(C, x[k], x[k], x[k]);
      dacc(i, 1) += w * cubic_form(C, x[k], x[k], y[k]);
      dacc(i, 2) += w * cubic_form(C, x[k], y[k], y[k]);
      dacc(i, 3) += w * cubic_form(C, y[k], y[k], y[k]);
    }
  }
  out.dcurv.resize(nv, 4);
  for (int i = 0; i < nv; ++i)
    out.dcurv.row(i) =
        wsum[i] > 0.0 ? Eigen::RowVector4d(dacc.row(i) / wsum[i]) : Eigen::RowVector4d::Zero();
}

}  // namespace

Curvature compute_curvature(const TriMesh& mesh, const CurvatureOptions& options) {
  if (!std::isfinite(options.smoothing) || options.smoothing < 0.0)
    throw OptionError(
        "curvature option smoothing must be a finite number >= 0 (in mean edge "
        "lengths), got " +
        std::to_string(options.smoothing));
  const int passes = smoothing_passes(options.smoothing);
  Rings rings;
  if (passes > 0) rings = one_rings(mesh);
  Curvature out;
  out.normal = max_vertex_normals(mesh);
  out.feature_size = feature_size(mesh);
  const Eigen::MatrixX3d W = corner_areas(mesh);
  const VertexFrames frames = initial_frames(mesh, out.normal);
  std::vector<FaceFrame> face_frames;
  TensorSums tensors = face_tensors(mesh, out.normal, frames, W, face_frames);
  out.vertex_area = mixed_voronoi_areas(mesh);
  if (passes > 0) smooth_second_order(rings, out.normal, frames, passes, tensors);
  principal_curvatures(tensors, frames, out);
  derivative_tensors(mesh, face_frames, W, tensors.wsum, out);
  if (passes > 0) {
    const std::vector<Eigen::Matrix2d> R = ring_transports(rings, out.normal, out.dir1, out.dir2);
    smooth_tensors<3>(rings, R, out.dcurv, passes);
  }
  return out;
}

}  // namespace ws
