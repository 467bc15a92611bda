#include "wiresculpt/geometry/heat_geodesics.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/parallel.h"
#include "wiresculpt/core/union_find.h"
#include "wiresculpt/geometry/face_frames.h"
#include "wiresculpt/geometry/intrinsic_delaunay.h"

namespace ws {
namespace {

// A source point where the shift is measured: up to three vertices with interpolation weights,
// and the straight-line distance from each of those vertices to the point.
struct Sample {
  std::array<int, 3> v{};
  std::array<double, 3> w{};
  std::array<double, 3> r{};
};

// The triangles the operators are built on: the mesh's own, or its intrinsic Delaunay
// triangulation (same vertices, flipped edges, each face in its own plane).
struct OperatorTriangles {
  std::vector<detail::FaceFrame> frames;
  Eigen::MatrixX3i faces;
  std::vector<char> boundary_vertex;  // only for the intrinsic triangulation
  double mean_edge_length = 0.0;      // only for the intrinsic triangulation
};

void check_heat_input(const TriMesh& mesh, const HeatOptions& options) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (nf == 0) throw InputError("<mesh>", "geodesics need a mesh with at least one face");
  if (!mesh.V.allFinite()) throw InputError("<mesh>", "vertex coordinates are not finite");
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= nv)
        throw InputError("<mesh>",
                         "face " + std::to_string(f) + " has a vertex index out of range");
  if (!(options.time_factor > 0.0) || !std::isfinite(options.time_factor))
    throw OptionError("heat time factor must be positive, got " +
                      std::to_string(options.time_factor));
  if (options.refine_below < 0)
    throw OptionError("heat refine_below must be >= 0, got " + std::to_string(options.refine_below));
}

// The 1-to-4 split of every face at its edges' midpoints: vertex nv + e is the midpoint of edge e
// (EdgeTopology's numbering), face f becomes faces 4f .. 4f + 3: one at each corner k (corner k,
// then the midpoints of its two edges in the face's order) and the middle one.
TriMesh midpoint_split(const TriMesh& m) {
  const EdgeTopology topo(m);
  const int nv = m.num_vertices(), nf = m.num_faces();
  TriMesh out;
  out.V.resize(nv + topo.num_edges(), 3);
  out.V.topRows(nv) = m.V;
  for (int e = 0; e < topo.num_edges(); ++e)
    out.V.row(nv + e) = 0.5 * (m.V.row(topo.edges[e][0]) + m.V.row(topo.edges[e][1]));
  out.F.resize(4 * nf, 3);
  for (int f = 0; f < nf; ++f) {
    // mid[k]: the midpoint of the edge from corner k to corner k + 1 (opposite corner k + 2).
    int mid[3];
    for (int k = 0; k < 3; ++k) mid[k] = nv + topo.face_edges[f][(k + 2) % 3];
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    out.F.row(4 * f + 0) << a, mid[0], mid[2];
    out.F.row(4 * f + 1) << mid[0], b, mid[1];
    out.F.row(4 * f + 2) << mid[2], mid[1], c;
    out.F.row(4 * f + 3) << mid[0], mid[1], mid[2];
  }
  return out;
}

// A point of face f as a point of its 1-to-4 split (midpoint_split): the corner face whose
// corner has barycentric >= 1/2, else the middle face.
SurfacePoint split_point(const SurfacePoint& p) {
  const double u = p.bary[0], v = p.bary[1], w = p.bary[2];
  if (u >= 0.5) return {4 * p.face + 0, Vec3(2 * u - 1, 2 * v, 2 * w)};
  if (v >= 0.5) return {4 * p.face + 1, Vec3(2 * u, 2 * v - 1, 2 * w)};
  if (w >= 0.5) return {4 * p.face + 2, Vec3(2 * u, 2 * v, 2 * w - 1)};
  return {4 * p.face + 3, Vec3(1 - 2 * w, 1 - 2 * u, 1 - 2 * v)};
}

SparseMatrix diagonal_matrix(const Eigen::VectorXd& d) {
  const Eigen::Index n = d.size();
  SparseMatrix D(n, n);
  D.reserve(Eigen::VectorXi::Ones(n));
  for (Eigen::Index i = 0; i < n; ++i) D.insert(i, i) = d[i];
  return D;
}

// Columns per chunk of distance_each. Measured on a 50k-vertex mesh, the batched solve costs
// 8.9 ms per column at k = 1, 2.7 at 16, 2.3 at 32 and 4.0 at 64 (the row-major right-hand
// sides then outgrow the cache), so chunks hold up to 32 columns, fewer on big meshes so that
// a chunk's working set (about ten #V x k matrices) stays bounded. The number of chunks is a
// multiple of 4 so that 2 or 4 threads share the work evenly; the split depends on the mesh
// and the source count only, never on the thread count, so results are the same for any
// `threads`.
int chunk_columns(int num_vertices, int num_sources) {
  const int cap = std::clamp(static_cast<int>((1 << 21) / std::max(num_vertices, 1)), 4, 32);
  const int chunks = 4 * ((num_sources + 4 * cap - 1) / (4 * cap));
  return std::max(1, (num_sources + chunks - 1) / chunks);
}

}  // namespace

struct HeatGeodesics::Impl {
  TriMesh mesh;
  HeatOptions options;
  double h = 0.0;
  double t = 0.0;
  bool boundary = false;
  bool dirichlet = false;  // a second, Dirichlet heat system is factored and averaged in
  bool intrinsic = false;  // operators of the intrinsic Delaunay triangulation
  int nv = 0;
  int nf = 0;
  std::vector<int> corner;     // 3 per face: vertex indices
  std::vector<double> basis;   // 9 per face: (n x e_k) / 2 = A' grad(hat_k), k = 0..2
  std::vector<int> component;  // per vertex; isolated vertices are their own component
  int num_components = 0;
  std::vector<int> boundary_vertices;
  SparseSPDSolver heat_neumann;
  SparseSPDSolver heat_dirichlet;
  SparseSPDSolver poisson;
  // Set when the mesh is solved on its 1-to-4 split (HeatOptions::refine_below): that mesh's
  // solver, whose first nv vertices are this mesh's.
  std::unique_ptr<HeatGeodesics> fine;

  Impl(const TriMesh& m, const HeatOptions& o)
      : mesh(m),
        options(o),
        heat_neumann(o.backend),
        heat_dirichlet(o.backend),
        poisson(o.backend) {}

  void build();
  using OperatorTriangles = ws::OperatorTriangles;
  OperatorTriangles triangulate();
  void precompute_faces(const OperatorTriangles& tri);
  std::vector<int> label_components();
  void factor_systems(const SparseMatrix& L, const Eigen::VectorXd& mass,
                      const std::vector<char>& on_boundary, const std::vector<int>& representative);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& heat_rhs,
                        const std::vector<std::vector<Sample>>& samples) const;
  int check_vertex(int v) const {
    if (v < 0 || v >= nv)
      throw OptionError("geodesic source vertex " + std::to_string(v) + " is out of range [0, " +
                        std::to_string(nv) + ")");
    return v;
  }
  void check_point(const SurfacePoint& p) const {
    if (p.face < 0 || p.face >= nf)
      throw OptionError("geodesic source face " + std::to_string(p.face) + " is out of range [0, " +
                        std::to_string(nf) + ")");
    if (!p.bary.allFinite()) throw OptionError("geodesic source has non-finite barycentrics");
  }
  Sample point_sample(const SurfacePoint& p) const {
    Sample s;
    const Vec3 x = position(mesh, p);
    for (int k = 0; k < 3; ++k) {
      s.v[k] = mesh.F(p.face, k);  // the input's face (corner[] may hold flipped faces)
      s.w[k] = p.bary[k];
      s.r[k] = (mesh.vertex(s.v[k]) - x).norm();
    }
    return s;
  }
};

HeatGeodesics::Impl::OperatorTriangles HeatGeodesics::Impl::triangulate() {
  intrinsic = options.triangulation == HeatTriangulation::kIntrinsicDelaunay ||
              (options.triangulation == HeatTriangulation::kAuto &&
               non_delaunay_edge_share(mesh) > kAutoIntrinsicShare);
  OperatorTriangles out;
  if (intrinsic) {
    IntrinsicOptions io;
    io.mollify = options.mollify;
    IntrinsicTriangulation tri = intrinsic_delaunay(mesh, io);
    out.frames = detail::intrinsic_face_frames(tri);
    out.faces = std::move(tri.F);
    out.boundary_vertex = std::move(tri.boundary_vertex);
    out.mean_edge_length = tri.mean_edge_length;
  } else {
    out.frames = detail::face_frames(mesh);
    out.faces = mesh.F;
  }
  return out;
}

// Per-face precomputation: a query's gradient and divergence become two short loops over these
// numbers. The gradient direction only needs grad(u) up to a positive factor, so the basis is
// A' grad(hat_k), which is also exactly what the divergence needs.
void HeatGeodesics::Impl::precompute_faces(const OperatorTriangles& tri) {
  corner.resize(3 * static_cast<std::size_t>(nf));
  basis.resize(9 * static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      corner[3 * f + k] = tri.faces(f, k);
      const Vec3 b = tri.frames[f].clamped_area * tri.frames[f].grad[k];
      for (int c = 0; c < 3; ++c) basis[9 * f + 3 * k + c] = b[c];
    }
  }
}

// Vertex components (through faces; a vertex in no face is a component of its own), numbered in
// the order of their smallest vertex; returns that vertex of each.
std::vector<int> HeatGeodesics::Impl::label_components() {
  UnionFind sets(nv);
  for (int f = 0; f < nf; ++f)
    for (int k = 1; k < 3; ++k) sets.unite(mesh.F(f, 0), mesh.F(f, k));
  component.assign(nv, -1);
  std::vector<int> root_label(nv, -1);
  std::vector<int> representative;
  for (int i = 0; i < nv; ++i) {
    const int r = sets.find(i);
    if (root_label[r] < 0) {
      root_label[r] = num_components++;
      representative.push_back(i);
    }
    component[i] = root_label[r];
  }
  return representative;
}

// The heat systems (Neumann, and Dirichlet when averaged) and the Poisson system, factored side
// by side (the factorizations are most of the set-up time).
void HeatGeodesics::Impl::factor_systems(const SparseMatrix& L, const Eigen::VectorXd& mass,
                                         const std::vector<char>& on_boundary,
                                         const std::vector<int>& representative) {
  std::vector<char> used(nv, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) used[mesh.F(f, k)] = 1;
  // Diagonal additions: the mass for the heat system; for both, an identity row for a vertex in
  // no face (its row is empty otherwise), so that it decouples: its heat and potential are 0 and
  // it is reachable only from itself.
  Eigen::VectorXd heat_diag = mass, pois_diag = Eigen::VectorXd::Zero(nv);
  for (int i = 0; i < nv; ++i)
    if (!used[i]) heat_diag[i] = pois_diag[i] = 1.0;
  // L is singular (constants per component). Adding alpha > 0 to one diagonal entry per
  // component makes it definite without perturbing the answer: for a right-hand side b that
  // sums to zero over the component (true of every divergence), summing the rows of
  // (L + alpha e_p e_p^T) phi = b gives alpha phi_p = 0, so phi solves L phi = b exactly with
  // phi_p = 0. Unlike L + eps M, this costs no accuracy on long shapes, and the system keeps the
  // conditioning of L with one vertex pinned.
  for (int c = 0; c < num_components; ++c) {
    const int p = representative[c];
    if (used[p]) pois_diag[p] += std::max(L.coeff(p, p), 1e-300);
  }
  SparseMatrix heat = t * L + diagonal_matrix(heat_diag);
  heat.makeCompressed();
  SparseMatrix heat_d;
  if (dirichlet) {
    // Dirichlet heat: boundary vertices are eliminated (u = 0 there), an identity row each.
    heat_d = heat;
    heat_d.prune(
        [&](Eigen::Index i, Eigen::Index j, double) { return !on_boundary[i] && !on_boundary[j]; });
    Eigen::VectorXd ones = Eigen::VectorXd::Zero(nv);
    for (int b : boundary_vertices) ones[b] = 1.0;
    heat_d += diagonal_matrix(ones);
    heat_d.makeCompressed();
  }
  SparseMatrix pois = L + diagonal_matrix(pois_diag);
  pois.makeCompressed();
  std::vector<std::pair<SparseSPDSolver*, const SparseMatrix*>> systems{{&heat_neumann, &heat},
                                                                        {&poisson, &pois}};
  if (dirichlet) systems.emplace_back(&heat_dirichlet, &heat_d);
  parallel_for(static_cast<int>(systems.size()), 0,
               [&](int i) { systems[i].first->factor(*systems[i].second); });
}

void HeatGeodesics::Impl::build() {
  check_heat_input(mesh, options);
  nv = mesh.num_vertices();
  nf = mesh.num_faces();
  const OperatorTriangles tri = triangulate();
  precompute_faces(tri);
  const std::vector<int> representative = label_components();
  const detail::CotanAssembly assembly =
      detail::assemble_cotan_laplacian(nv, tri.faces, tri.frames, intrinsic ? nullptr : &mesh.V);
  const std::vector<char>& on_boundary = intrinsic ? tri.boundary_vertex : assembly.boundary_vertex;
  h = intrinsic ? tri.mean_edge_length : assembly.mean_edge_length;
  if (!(h > 0.0)) throw SolverError("geodesics: the mesh has no edge of positive length");
  t = options.time_factor * h * h;
  for (int i = 0; i < nv; ++i)
    if (on_boundary[i]) boundary_vertices.push_back(i);
  boundary = !boundary_vertices.empty();
  dirichlet = boundary && options.average_boundary_conditions;
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) mass[corner[3 * f + k]] += tri.frames[f].area / 3.0;
  factor_systems(assembly.L, mass, on_boundary, representative);
}

Eigen::MatrixXd HeatGeodesics::Impl::solve(const Eigen::MatrixXd& heat_rhs,
                                           const std::vector<std::vector<Sample>>& samples) const {
  const Eigen::Index k = heat_rhs.cols();
  Eigen::MatrixXd U = heat_neumann.solve(heat_rhs);
  if (dirichlet) {
    Eigen::MatrixXd rhs_d = heat_rhs;
    for (int b : boundary_vertices) rhs_d.row(b).setZero();
    U += heat_dirichlet.solve(rhs_d);
    U *= 0.5;
  }

  // X = -grad u / |grad u| per face, then b = -div X = sum over faces of (A' grad hat_i) . X.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(nv, k);
  const int* idx = corner.data();
  const double* w = basis.data();
  for (Eigen::Index c = 0; c < k; ++c) {
    const double* u = U.col(c).data();
    double* b = B.col(c).data();
    for (int f = 0; f < nf; ++f) {
      const int i0 = idx[3 * f], i1 = idx[3 * f + 1], i2 = idx[3 * f + 2];
      const double* wf = w + 9 * f;
      const double u0 = u[i0], u1 = u[i1], u2 = u[i2];
      double gx = u0 * wf[0] + u1 * wf[3] + u2 * wf[6];
      double gy = u0 * wf[1] + u1 * wf[4] + u2 * wf[7];
      double gz = u0 * wf[2] + u1 * wf[5] + u2 * wf[8];
      // Rescale by the largest component before normalising: far from the sources u is tiny
      // (it decays exponentially), its squared gradient underflows, yet its direction is still
      // meaningful. Exactly zero gradients (no heat reached the face) leave X = 0.
      const double m = std::max({std::abs(gx), std::abs(gy), std::abs(gz)});
      if (!(m > 0.0) || !std::isfinite(m)) continue;
      gx /= m;
      gy /= m;
      gz /= m;
      const double inv = -1.0 / std::sqrt(gx * gx + gy * gy + gz * gz);
      gx *= inv;
      gy *= inv;
      gz *= inv;
      b[i0] += wf[0] * gx + wf[1] * gy + wf[2] * gz;
      b[i1] += wf[3] * gx + wf[4] * gy + wf[5] * gz;
      b[i2] += wf[6] * gx + wf[7] * gy + wf[8] * gz;
    }
  }
  Eigen::MatrixXd Phi = poisson.solve(B);

  // Shift each component so that the distance at its sources is 0; components without a
  // source are unreachable (+infinity). For a vertex source the shift is phi there (the minimum
  // over the sources of a component). For a point inside a face, phi interpolated at the point
  // would put the zero too high (phi is cone-shaped there, and linear interpolation across the
  // cone's apex overestimates it by about a third of an edge length, which measured as a 1.8%
  // mean error on the unit sphere); instead each corner predicts the shift as phi_k minus its
  // straight-line distance to the point (exact inside a face), and the predictions are averaged
  // with the barycentric weights, so a point at a corner is exactly that vertex.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> shift(num_components);
  for (Eigen::Index c = 0; c < k; ++c) {
    std::fill(shift.begin(), shift.end(), kInf);
    double* phi = Phi.col(c).data();
    for (const Sample& s : samples[c]) {
      const double v = s.w[0] * (phi[s.v[0]] - s.r[0]) + s.w[1] * (phi[s.v[1]] - s.r[1]) +
                       s.w[2] * (phi[s.v[2]] - s.r[2]);
      double& sh = shift[component[s.v[0]]];
      sh = std::min(sh, v);
    }
    for (int i = 0; i < nv; ++i) {
      const double sh = shift[component[i]];
      if (sh == kInf) {
        phi[i] = kInf;
        continue;
      }
      const double d = phi[i] - sh;
      if (!std::isfinite(d))
        throw SolverError("geodesic distance is not finite at vertex " + std::to_string(i));
      phi[i] = std::max(d, 0.0);
    }
  }
  return Phi;
}

HeatGeodesics::HeatGeodesics(const TriMesh& mesh, const HeatOptions& options)
    : impl_(std::make_unique<Impl>(mesh, options)) {
  if (options.refine_below > 0 && mesh.num_vertices() < options.refine_below) {
    check_heat_input(mesh, options);
    impl_->nv = mesh.num_vertices();
    impl_->nf = mesh.num_faces();
    // The split is split again while it is still under refine_below vertices.
    impl_->fine = std::make_unique<HeatGeodesics>(midpoint_split(mesh), options);
    return;
  }
  impl_->build();
}

HeatGeodesics::~HeatGeodesics() = default;
HeatGeodesics::HeatGeodesics(HeatGeodesics&&) noexcept = default;
HeatGeodesics& HeatGeodesics::operator=(HeatGeodesics&&) noexcept = default;

const TriMesh& HeatGeodesics::mesh() const { return impl_->mesh; }
double HeatGeodesics::time_step() const { return impl_->fine ? impl_->fine->time_step() : impl_->t; }
double HeatGeodesics::mean_edge_length() const {
  return impl_->fine ? impl_->fine->mean_edge_length() : impl_->h;
}
bool HeatGeodesics::has_boundary() const {
  return impl_->fine ? impl_->fine->has_boundary() : impl_->boundary;
}
bool HeatGeodesics::intrinsic() const {
  return impl_->fine ? impl_->fine->intrinsic() : impl_->intrinsic;
}
bool HeatGeodesics::refined() const { return impl_->fine != nullptr; }

namespace {

std::vector<SurfacePoint> split_points(std::span<const SurfacePoint> points) {
  std::vector<SurfacePoint> out;
  out.reserve(points.size());
  for (const SurfacePoint& p : points) out.push_back(split_point(p));
  return out;
}

}  // namespace

Eigen::VectorXd HeatGeodesics::distance(std::span<const int> source_vertices) const {
  if (source_vertices.empty()) throw OptionError("geodesic distance needs at least one source");
  if (impl_->fine) {
    for (int v : source_vertices) impl_->check_vertex(v);
    return impl_->fine->distance(source_vertices).head(impl_->nv);
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(impl_->nv, 1);
  std::vector<std::vector<Sample>> samples(1);
  for (int v : source_vertices) {
    rhs(impl_->check_vertex(v), 0) = 1.0;
    samples[0].push_back(Sample{{v, v, v}, {1.0, 0.0, 0.0}, {}});
  }
  Eigen::VectorXd d = impl_->solve(rhs, samples).col(0);
  // The shift puts 0 at the nearest source of each component; every source is at distance 0.
  for (int v : source_vertices) d[v] = 0.0;
  return d;
}

Eigen::VectorXd HeatGeodesics::distance(std::span<const SurfacePoint> source_points) const {
  if (source_points.empty()) throw OptionError("geodesic distance needs at least one source");
  if (impl_->fine) {
    for (const SurfacePoint& p : source_points) impl_->check_point(p);
    const std::vector<SurfacePoint> fine = split_points(source_points);
    return impl_->fine->distance(std::span<const SurfacePoint>(fine)).head(impl_->nv);
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(impl_->nv, 1);
  std::vector<std::vector<Sample>> samples(1);
  for (const SurfacePoint& p : source_points) {
    impl_->check_point(p);
    const Sample s = impl_->point_sample(p);
    for (int k = 0; k < 3; ++k) rhs(s.v[k], 0) += s.w[k];
    samples[0].push_back(s);
  }
  return impl_->solve(rhs, samples).col(0);
}

Eigen::VectorXd HeatGeodesics::distance_to_polylines(
    std::span<const SurfacePolyline> polylines) const {
  if (impl_->fine) {
    std::vector<SurfacePolyline> fine;
    for (const SurfacePolyline& line : polylines) {
      for (const SurfacePoint& p : line) impl_->check_point(p);
      fine.push_back(split_points(line));
    }
    return impl_->fine->distance_to_polylines(fine).head(impl_->nv);
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(impl_->nv, 1);
  std::vector<std::vector<Sample>> samples(1);
  double total = 0.0;
  for (const SurfacePolyline& line : polylines) {
    for (const SurfacePoint& p : line) {
      impl_->check_point(p);
      samples[0].push_back(impl_->point_sample(p));
    }
    // A line delta: the hat-function integral of each straight segment, which for weights
    // interpolated linearly along the segment is exactly half its length onto each end's
    // barycentric weights (exact inside a face, where the hat functions are linear).
    for (std::size_t j = 0; j + 1 < line.size(); ++j) {
      const double len =
          (position(impl_->mesh, line[j]) - position(impl_->mesh, line[j + 1])).norm();
      for (const SurfacePoint* p : {&line[j], &line[j + 1]}) {
        const Sample s = impl_->point_sample(*p);
        for (int k = 0; k < 3; ++k) rhs(s.v[k], 0) += 0.5 * len * s.w[k];
      }
      total += len;
    }
  }
  if (samples[0].empty()) throw OptionError("geodesic distance needs at least one source");
  if (!(total > 0.0)) {
    // Only isolated points (or zero-length segments): treat them as point sources.
    for (const Sample& s : samples[0])
      for (int k = 0; k < 3; ++k) rhs(s.v[k], 0) += s.w[k];
  }
  return impl_->solve(rhs, samples).col(0);
}

namespace {

// Solves n single-source fields in chunks of columns, in parallel over chunks. `fill(k, col, rhs,
// samples)` puts source k's heat into column `col` of rhs and its source samples into samples.
template <class SolverImpl, class Fill>
Eigen::MatrixXd solve_batched(const SolverImpl& impl, int n, int threads, const Progress& progress,
                              const Fill& fill) {
  const int nv = impl.nv;
  Eigen::MatrixXd result(nv, n);
  if (n == 0) return result;
  const int chunk = chunk_columns(nv, n);
  const int num_chunks = (n + chunk - 1) / chunk;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, num_chunks);

  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::atomic<bool> stop{false};
  std::mutex report_mutex;
  std::exception_ptr error;
  progress.report("geodesic fields", 0.0);
  auto worker = [&]() {
    try {
      for (;;) {
        if (stop.load()) return;
        progress.check_cancel();
        const int ci = next.fetch_add(1);
        if (ci >= num_chunks) return;
        const int first = ci * chunk;
        const int cols = std::min(chunk, n - first);
        Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nv, cols);
        std::vector<std::vector<Sample>> samples(cols);
        for (int c = 0; c < cols; ++c) fill(first + c, c, rhs, samples[c]);
        result.middleCols(first, cols) = impl.solve(rhs, samples);
        const int d = done.fetch_add(1) + 1;
        std::lock_guard<std::mutex> lock(report_mutex);
        progress.report("geodesic fields", static_cast<double>(d) / num_chunks);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(report_mutex);
      if (!error) error = std::current_exception();
      stop.store(true);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return result;
}

}  // namespace

Eigen::MatrixXd HeatGeodesics::distance_each(std::span<const int> source_vertices, int threads,
                                             const Progress& progress) const {
  for (int v : source_vertices) impl_->check_vertex(v);
  if (impl_->fine)
    return impl_->fine->distance_each(source_vertices, threads, progress).topRows(impl_->nv);
  return solve_batched(*impl_, static_cast<int>(source_vertices.size()), threads, progress,
                       [&](int k, int col, Eigen::MatrixXd& rhs, std::vector<Sample>& samples) {
                         const int v = source_vertices[k];
                         rhs(v, col) = 1.0;
                         samples.push_back(Sample{{v, v, v}, {1.0, 0.0, 0.0}, {}});
                       });
}

Eigen::MatrixXd HeatGeodesics::distance_each(std::span<const SurfacePoint> source_points,
                                             int threads, const Progress& progress) const {
  for (const SurfacePoint& p : source_points) impl_->check_point(p);
  if (impl_->fine) {
    const std::vector<SurfacePoint> fine = split_points(source_points);
    return impl_->fine->distance_each(std::span<const SurfacePoint>(fine), threads, progress)
        .topRows(impl_->nv);
  }
  return solve_batched(*impl_, static_cast<int>(source_points.size()), threads, progress,
                       [&](int k, int col, Eigen::MatrixXd& rhs, std::vector<Sample>& samples) {
                         const Sample s = impl_->point_sample(source_points[k]);
                         for (int j = 0; j < 3; ++j) rhs(s.v[j], col) += s.w[j];
                         samples.push_back(s);
                       });
}

}  // namespace ws
