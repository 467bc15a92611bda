#include "wiresculpt/geometry/intrinsic_delaunay.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/geometry/face_frames.h"

namespace ws {
namespace {

// Area from three side lengths (Heron, in the form that is stable for needles: sides sorted
// a >= b >= c, brackets kept as written). 0 when the lengths violate the triangle inequality.
double heron_area(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return q > 0.0 ? 0.25 * std::sqrt(q) : 0.0;
}

// Cotangent of the angle opposite side c in the triangle with sides a, b, c (area floored as in
// the cotan Laplacian, face_frames.h, so that it is always finite).
double cot_opposite(double a, double b, double c) {
  const double area =
      std::max(heron_area(a, b, c), detail::kMinAreaRatio * (a * a + b * b + c * c));
  if (!(area > 0.0)) return 0.0;
  return (a * a + b * b - c * c) / (4.0 * area);
}

int next(int k) { return k == 2 ? 0 : k + 1; }
int prev(int k) { return k == 0 ? 2 : k - 1; }

void check_mesh(const TriMesh& mesh) {
  if (!mesh.V.allFinite()) throw InputError("<mesh>", "vertex coordinates are not finite");
  const int nv = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= nv)
        throw InputError("<mesh>",
                         "face " + std::to_string(f) + " has a vertex index out of range");
}

// Twins of the half-edges (3 f + k: corner k to corner k + 1): the pairs of opposite half-edges
// of an undirected edge used by exactly two faces; -1 otherwise. `uses` counts the faces on each
// half-edge's undirected edge. From the mesh's edge adjacency (mesh/tri_mesh.h).
void match_twins(const TriMesh& mesh, Eigen::MatrixX3i& twin, std::vector<int>& uses) {
  const EdgeTopology topo(mesh);
  const int nf = mesh.num_faces();
  twin.setConstant(nf, 3, -1);
  uses.assign(3 * static_cast<std::size_t>(nf), 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = topo.face_edges[f][prev(k)];  // the edge opposite corner k + 2
      uses[3 * f + k] = topo.edge_face_count[e];
      if (topo.edge_face_count[e] != 2 || topo.edges[e][0] == topo.edges[e][1]) continue;
      const int g = topo.edge_faces[e][0] == f ? topo.edge_faces[e][1] : topo.edge_faces[e][0];
      if (g == f) continue;
      // The twin runs the other way (a consistently oriented pair).
      for (int m = 0; m < 3; ++m)
        if (topo.face_edges[g][prev(m)] == e && mesh.F(g, m) != mesh.F(f, k))
          twin(f, k) = 3 * g + m;
    }
}

struct Flipper {
  IntrinsicTriangulation& t;
  int& F(int h) { return t.F(h / 3, h % 3); }  // tail vertex of half-edge h
  double& L(int h) { return t.length(h / 3, h % 3); }
  int& T(int h) { return t.twin(h / 3, h % 3); }
  static int he(int f, int k) { return 3 * f + k; }

  // cot a + cot b of the edge of half-edge h (which has a twin).
  double weight(int h) {
    const int g = T(h);
    const int f = h / 3, k = h % 3, gf = g / 3, m = g % 3;
    const double cf = cot_opposite(L(he(f, next(k))), L(he(f, prev(k))), L(h));
    const double cg = cot_opposite(L(he(gf, next(m))), L(he(gf, prev(m))), L(g));
    return cf + cg;
  }

  // Replaces edge a-b (half-edge h in face f = (a, b, c), twin in g = (b, a, d)) by c-d:
  // f becomes (c, a, d), g becomes (d, b, c). Returns false when the layout is degenerate.
  bool flip(int h, std::vector<int>& queue) {
    const int g = T(h);
    const int f = h / 3, k = h % 3, gf = g / 3, m = g % 3;
    const int a = F(h), b = F(he(f, next(k))), c = F(he(f, prev(k))), d = F(he(gf, prev(m)));
    const int F1 = he(f, next(k)), F2 = he(f, prev(k));    // b->c, c->a
    const int G1 = he(gf, next(m)), G2 = he(gf, prev(m));  // a->d, d->b
    const double lab = L(h), lbc = L(F1), lca = L(F2), lad = L(G1), ldb = L(G2);
    if (!(lab > 0.0)) return false;
    // Lay the quad out in the plane: a at the origin, b on the x axis, c above, d below.
    const double cx = (lab * lab + lca * lca - lbc * lbc) / (2.0 * lab);
    const double cy = std::sqrt(std::max(0.0, lca * lca - cx * cx));
    const double dx = (lab * lab + lad * lad - ldb * ldb) / (2.0 * lab);
    const double dy = -std::sqrt(std::max(0.0, lad * lad - dx * dx));
    const double lcd = std::hypot(cx - dx, cy - dy);
    if (!(lcd > 0.0) || !std::isfinite(lcd)) return false;

    const int old_id[4] = {F2, G1, G2, F1};
    const int new_id[4] = {he(f, 0), he(f, 1), he(gf, 0), he(gf, 1)};
    const double len[4] = {lca, lad, ldb, lbc};
    int outer_twin[4];
    for (int i = 0; i < 4; ++i) outer_twin[i] = T(old_id[i]);
    const auto remap = [&](int x) {
      for (int i = 0; i < 4; ++i)
        if (x == old_id[i]) return new_id[i];
      return x;
    };
    t.F.row(f) << c, a, d;
    t.F.row(gf) << d, b, c;
    for (int i = 0; i < 4; ++i) {
      L(new_id[i]) = len[i];
      const int tw = outer_twin[i] < 0 ? -1 : remap(outer_twin[i]);
      T(new_id[i]) = tw;
      if (tw >= 0) T(tw) = new_id[i];
    }
    L(he(f, 2)) = L(he(gf, 2)) = lcd;
    T(he(f, 2)) = he(gf, 2);
    T(he(gf, 2)) = he(f, 2);
    for (int i = 0; i < 4; ++i)
      if (T(new_id[i]) >= 0) queue.push_back(new_id[i]);
    return true;
  }
};

// Below this, cot a + cot b counts as negative (not Delaunay); the small margin keeps round-off
// from flipping an edge back and forth between two nearly cocircular configurations.
constexpr double kDelaunayTolerance = -1e-9;

}  // namespace

IntrinsicTriangulation intrinsic_delaunay(const TriMesh& mesh, const IntrinsicOptions& options) {
  check_mesh(mesh);
  const int nf = mesh.num_faces(), nv = mesh.num_vertices();
  IntrinsicTriangulation t;
  t.num_vertices = nv;
  t.F = mesh.F;
  t.length.resize(nf, 3);
  std::vector<int> uses;
  match_twins(mesh, t.twin, uses);
  t.boundary_vertex.assign(nv, 0);
  double sum = 0.0, count = 0.0;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, next(k));
      const double l = (mesh.vertex(a) - mesh.vertex(b)).norm();
      t.length(f, k) = l;
      if (uses[3 * f + k] == 1) t.boundary_vertex[a] = t.boundary_vertex[b] = 1;
      const double share = t.twin(f, k) >= 0 ? 0.5 : 1.0;
      sum += share * l;
      count += share;
    }
  const double mean_input = count > 0.0 ? sum / count : 0.0;

  // Mollification: delta = max(0, max over corners of eps * mean - (l_j + l_k - l_i)).
  if (options.mollify > 0.0 && mean_input > 0.0) {
    const double margin = options.mollify * mean_input;
    double delta = 0.0;
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k)
        delta = std::max(delta,
                         margin - (t.length(f, next(k)) + t.length(f, prev(k)) - t.length(f, k)));
    t.mollify_delta = delta;
    if (delta > 0.0) t.length.array() += delta;
  }

  Flipper flipper{t};
  std::vector<int> queue;
  queue.reserve(3 * static_cast<std::size_t>(nf));
  for (int h = 3 * nf - 1; h >= 0; --h)
    if (flipper.T(h) > h) queue.push_back(h);
  const long max_flips = static_cast<long>(options.max_flips_per_edge) * 3L * nf / 2L + 16L;
  while (!queue.empty()) {
    const int h = queue.back();
    queue.pop_back();
    if (flipper.T(h) < 0) continue;
    if (!(flipper.weight(h) < kDelaunayTolerance)) continue;
    if (t.flips >= max_flips) {
      t.converged = false;
      break;
    }
    if (flipper.flip(h, queue)) ++t.flips;
  }

  sum = count = 0.0;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const double share = t.twin(f, k) >= 0 ? 0.5 : 1.0;
      sum += share * t.length(f, k);
      count += share;
    }
  t.mean_edge_length = count > 0.0 ? sum / count : 0.0;
  return t;
}

double non_delaunay_edge_share(const TriMesh& mesh) {
  check_mesh(mesh);
  IntrinsicTriangulation t;
  t.F = mesh.F;
  t.length.resize(mesh.num_faces(), 3);
  std::vector<int> uses;
  match_twins(mesh, t.twin, uses);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      t.length(f, k) = (mesh.vertex(mesh.F(f, k)) - mesh.vertex(mesh.F(f, next(k)))).norm();
  Flipper flipper{t};
  long interior = 0, bad = 0;
  for (int h = 0; h < 3 * mesh.num_faces(); ++h)
    if (flipper.T(h) > h) {
      ++interior;
      if (flipper.weight(h) < kDelaunayTolerance) ++bad;
    }
  return interior > 0 ? static_cast<double>(bad) / static_cast<double>(interior) : 0.0;
}

double min_cotan_weight(const IntrinsicTriangulation& tri) {
  IntrinsicTriangulation t = tri;
  Flipper flipper{t};
  double lo = std::numeric_limits<double>::infinity();
  for (int h = 0; h < 3 * static_cast<int>(t.F.rows()); ++h)
    if (flipper.T(h) > h) lo = std::min(lo, flipper.weight(h));
  return lo;
}

namespace detail {

std::vector<FaceFrame> intrinsic_face_frames(const IntrinsicTriangulation& t) {
  const int nf = static_cast<int>(t.F.rows());
  std::vector<FaceFrame> frames(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    // Corner 0 at the origin, corner 1 on the x axis, corner 2 above it (z = 0 throughout: each
    // face has a plane of its own, which is all the per-face gradient needs).
    const double l01 = t.length(f, 0), l12 = t.length(f, 1), l20 = t.length(f, 2);
    const double sum_sq = l01 * l01 + l12 * l12 + l20 * l20;
    FaceFrame& fr = frames[static_cast<std::size_t>(f)];
    if (!(sum_sq > 0.0) || !std::isfinite(sum_sq)) continue;
    Vec3 p[3] = {Vec3::Zero(), Vec3(l01, 0.0, 0.0), Vec3::Zero()};
    if (l01 > 0.0) {
      const double x = (l01 * l01 + l20 * l20 - l12 * l12) / (2.0 * l01);
      p[2] = Vec3(x, std::sqrt(std::max(0.0, l20 * l20 - x * x)), 0.0);
    } else {
      p[2] = Vec3(0.0, l20, 0.0);
    }
    fr.area = heron_area(l01, l12, l20);
    fr.clamped_area = std::max(fr.area, kMinAreaRatio * sum_sq);
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = p[(k + 2) % 3] - p[(k + 1) % 3];  // opposite corner k, counter-clockwise
      fr.grad[k] = Vec3(-e.y(), e.x(), 0.0) / (2.0 * fr.clamped_area);  // z x e / (2 A')
    }
  }
  return frames;
}

}  // namespace detail
}  // namespace ws
