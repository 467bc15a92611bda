#include "wiresculpt/fabricate/solids.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"

namespace ws {

namespace {

// Checks run on doubles (exact predicates); booleans construct their intersection points exactly
// (with inexact constructions, points rounded while the result is built can make it
// self-intersect), and the result is rounded to doubles once, at the end.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<ExactKernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

template <class M>
M to_cgal(const TriMesh& m) {
  using Point = typename M::Point;
  M out;
  std::vector<typename M::Vertex_index> v(static_cast<size_t>(m.num_vertices()));
  for (int i = 0; i < m.num_vertices(); ++i)
    v[i] = out.add_vertex(Point(m.V(i, 0), m.V(i, 1), m.V(i, 2)));
  for (int f = 0; f < m.num_faces(); ++f)
    if (out.add_face(v[m.F(f, 0)], v[m.F(f, 1)], v[m.F(f, 2)]) == M::null_face())
      throw SolverError("solid: face " + std::to_string(f) +
                        " cannot be added (the mesh is not an oriented manifold)");
  return out;
}

template <class M>
TriMesh from_cgal(const M& m) {
  TriMesh out;
  out.V.resize(static_cast<Eigen::Index>(m.number_of_vertices()), 3);
  std::map<typename M::Vertex_index, int> index;
  int i = 0;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    out.V.row(i) << CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z());
    index[v] = i++;
  }
  std::vector<std::array<int, 3>> faces;
  for (auto f : m.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k == 3) throw SolverError("solid: a boolean left a face that is not a triangle");
      tri[k++] = index[v];
    }
    faces.push_back(tri);
  }
  out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    out.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  return out;
}

// Whether moving both ends of h to `to` turns a face that keeps its three corners over (its
// normal reversed or lost): such a collapse would fold the surface into itself.
bool folds(const Mesh& m, Mesh::Halfedge_index h, const Kernel::Point_3& to) {
  const auto f0 = m.face(h), f1 = m.face(m.opposite(h));
  for (const auto v : {m.source(h), m.target(h)})
    for (const auto f : CGAL::faces_around_target(m.halfedge(v), m)) {
      if (f == Mesh::null_face() || f == f0 || f == f1) continue;
      std::array<Kernel::Point_3, 3> before, after;
      int k = 0;
      for (const auto w : CGAL::vertices_around_face(m.halfedge(f), m)) {
        before[k] = m.point(w);
        after[k] = (w == m.source(h) || w == m.target(h)) ? to : m.point(w);
        ++k;
      }
      const auto nb = CGAL::cross_product(before[1] - before[0], before[2] - before[0]);
      const auto na = CGAL::cross_product(after[1] - after[0], after[2] - after[0]);
      if (nb * na <= 0.0) return true;
    }
  return false;
}

// Collapses edges shorter than `shortest` to their midpoints, shortest first, where the collapse
// keeps the surface a manifold (the link condition) and folds no face over; repeated until none is
// left that can go.
void collapse_short_edges(Mesh& m, double shortest) {
  const double limit = shortest * shortest;
  auto length2 = [&](Mesh::Edge_index e) {
    return CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1)));
  };
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::pair<double, Mesh::Edge_index>> queue;
    for (auto e : m.edges())
      if (length2(e) < limit) queue.emplace_back(length2(e), e);
    std::sort(queue.begin(), queue.end());
    for (const auto& [l2, e] : queue) {
      if (m.is_removed(e) || length2(e) >= limit) continue;
      if (!CGAL::Euler::does_satisfy_link_condition(e, m)) continue;
      const auto h = m.halfedge(e);
      const Kernel::Point_3 mid = CGAL::midpoint(m.point(m.source(h)), m.point(m.target(h)));
      if (folds(m, h, mid)) continue;
      const auto v = CGAL::Euler::collapse_edge(e, m);
      m.point(v) = mid;
      changed = true;
    }
  }
  m.collect_garbage();
}

bool boxes_apart(const BoundingBox& a, const BoundingBox& b) {
  for (int k = 0; k < 3; ++k)
    if (a.max[k] < b.min[k] || b.max[k] < a.min[k]) return true;
  return false;
}

}  // namespace

std::string SolidCheck::problem() const {
  std::string s;
  auto add = [&](bool bad, const char* what) {
    if (!bad) return;
    if (!s.empty()) s += ", ";
    s += what;
  };
  add(!closed, "not closed");
  add(!manifold, "not manifold");
  add(!outward, "not outward-oriented");
  add(self_intersecting, "self-intersecting");
  if (degenerate_faces > 0)
    add(true, (std::to_string(degenerate_faces) + " degenerate faces").c_str());
  return s;
}

SolidCheck check_solid(const TriMesh& mesh) {
  SolidCheck c;
  if (mesh.num_faces() == 0) return c;
  Mesh m;
  try {
    m = to_cgal<Mesh>(mesh);
  } catch (const SolverError&) {
    return c;  // an edge on more than two faces or a flipped face: none of the checks hold
  }
  c.closed = CGAL::is_closed(m);
  std::vector<Mesh::Halfedge_index> pinched;
  PMP::non_manifold_vertices(m, std::back_inserter(pinched));
  c.manifold = pinched.empty();
  c.self_intersecting = PMP::does_self_intersect(m);
  for (auto f : m.faces()) c.degenerate_faces += PMP::is_degenerate_triangle_face(f, m) ? 1 : 0;
  auto fcc = m.add_property_map<Mesh::Face_index, std::size_t>("f:cc").first;
  c.components = static_cast<int>(PMP::connected_components(m, fcc));
  if (c.closed) {
    c.volume = PMP::volume(m);
    c.outward = c.volume > 0.0 && PMP::is_outward_oriented(m);
  }
  return c;
}

TriMesh weld_equal_vertices(const TriMesh& mesh) {
  std::map<std::array<double, 3>, int> index;
  TriMesh out;
  std::vector<int> remap(static_cast<size_t>(mesh.num_vertices()));
  std::vector<Vec3> kept;
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    const Vec3 p = mesh.vertex(i);
    const auto [it, added] =
        index.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(kept.size()));
    if (added) kept.push_back(p);
    remap[i] = it->second;
  }
  out.V.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i)
    out.V.row(static_cast<Eigen::Index>(i)) = kept[i].transpose();
  out.F.resize(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) out.F(f, k) = remap[mesh.F(f, k)];
  return out;
}

TriMesh float_safe_solid(const TriMesh& solid, double min_edge_mm) {
  Mesh m = to_cgal<Mesh>(solid);
  const double cap = std::cos(179.0 * CGAL_PI / 180.0), needle = 1e4;
  std::string last;
  // Each pass collapses edges twice as long as the last; the first is enough for the jigs tried.
  for (int pass = 0; pass < 4; ++pass) {
    const double shortest = min_edge_mm * (1 << pass);
    collapse_short_edges(m, shortest);
    if (pass > 0) PMP::experimental::remove_almost_degenerate_faces(m, cap, needle, shortest);
    m.collect_garbage();
    TriMesh out = from_cgal(m);
    for (Eigen::Index i = 0; i < out.V.size(); ++i)
      out.V.data()[i] = static_cast<double>(static_cast<float>(out.V.data()[i]));
    out = weld_equal_vertices(out);
    SolidCheck c = check_solid(out);
    if (c.valid()) return out;
    // Rounding turned nearly flat faces over: collapse the shortest edge of each face that now
    // crosses another (or has no area), to a point of single precision, until none does.
    if (c.closed && c.manifold) {
      Mesh r = to_cgal<Mesh>(out);
      for (int round = 0; round < 20 && !c.valid(); ++round) {
        std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
        PMP::self_intersections(r, std::back_inserter(pairs));
        std::vector<Mesh::Face_index> bad;
        for (const auto& [f, g] : pairs) bad.push_back(f), bad.push_back(g);
        for (auto f : r.faces())
          if (PMP::is_degenerate_triangle_face(f, r)) bad.push_back(f);
        bool changed = false;
        for (auto f : bad) {
          if (r.is_removed(f)) continue;
          Mesh::Halfedge_index best;
          double best_l2 = INFINITY;
          for (auto h : CGAL::halfedges_around_face(r.halfedge(f), r)) {
            const double l2 = CGAL::squared_distance(r.point(r.source(h)), r.point(r.target(h)));
            if (l2 < best_l2) best_l2 = l2, best = h;
          }
          const auto e = r.edge(best);
          if (!CGAL::Euler::does_satisfy_link_condition(e, r)) continue;
          const auto mid = CGAL::midpoint(r.point(r.source(best)), r.point(r.target(best)));
          const Kernel::Point_3 to(static_cast<float>(mid.x()), static_cast<float>(mid.y()),
                                   static_cast<float>(mid.z()));
          if (folds(r, best, to)) continue;
          r.point(CGAL::Euler::collapse_edge(e, r)) = to;
          changed = true;
        }
        r.collect_garbage();
        if (!changed) break;
        out = weld_equal_vertices(from_cgal(r));
        c = check_solid(out);
        if (c.valid()) return out;
        if (!(c.closed && c.manifold)) break;
        r = to_cgal<Mesh>(out);
      }
    }
    last = c.problem();
  }
  throw SolverError("solid: rounded to single precision it stays " + last);
}

TriMesh concatenate_meshes(std::span<const TriMesh> parts) {
  TriMesh out;
  Eigen::Index nv = 0, nf = 0;
  for (const TriMesh& p : parts) nv += p.V.rows(), nf += p.F.rows();
  out.V.resize(nv, 3);
  out.F.resize(nf, 3);
  nv = nf = 0;
  for (const TriMesh& p : parts) {
    out.V.middleRows(nv, p.V.rows()) = p.V;
    out.F.middleRows(nf, p.F.rows()) = p.F.array() + static_cast<int>(nv);
    nv += p.V.rows(), nf += p.F.rows();
  }
  return out;
}

namespace {

// A corefinement, with CGAL's own failures (a precondition, or constraints that cross where an
// input touches itself) as SolverError naming `what`, so that callers can leave a part out.
template <class F>
bool corefine(const char* what, F&& run) {
  try {
    return run();
  } catch (const std::exception& e) {  // CGAL::Failure_exception and the triangulation's own
    throw SolverError(std::string(what) + ": CGAL failed (" + e.what() + ")");
  }
}

}  // namespace

TriMesh solid_union(std::span<const TriMesh> parts) {
  // Batches of parts with pairwise apart boxes, in order: each batch is one corefinement.
  std::vector<std::vector<const TriMesh*>> batches;
  std::vector<std::vector<BoundingBox>> boxes;
  for (const TriMesh& p : parts) {
    if (p.num_faces() == 0) continue;
    const BoundingBox b = bounding_box(p.V);
    size_t k = 0;
    for (; k < batches.size(); ++k) {
      bool apart = true;
      for (const BoundingBox& o : boxes[k]) apart = apart && boxes_apart(b, o);
      if (apart) break;
    }
    if (k == batches.size()) batches.emplace_back(), boxes.emplace_back();
    batches[k].push_back(&p);
    boxes[k].push_back(b);
  }
  if (batches.empty()) return {};
  ExactMesh acc;
  for (size_t k = 0; k < batches.size(); ++k) {
    std::vector<TriMesh> batch;
    for (const TriMesh* p : batches[k]) batch.push_back(*p);
    ExactMesh next = to_cgal<ExactMesh>(concatenate_meshes(batch));
    if (k == 0) {
      acc = std::move(next);
      continue;
    }
    ExactMesh out;
    if (!corefine("solid union", [&] { return PMP::corefine_and_compute_union(acc, next, out); }))
      throw SolverError("solid union: the result would not be a manifold solid");
    acc = std::move(out);
  }
  return from_cgal(acc);
}

TriMesh solid_difference(const TriMesh& a, const TriMesh& b) {
  ExactMesh ma = to_cgal<ExactMesh>(a), mb = to_cgal<ExactMesh>(b), out;
  if (!corefine("solid difference",
                [&] { return PMP::corefine_and_compute_difference(ma, mb, out); }))
    throw SolverError("solid difference: the result would not be a manifold solid");
  return from_cgal(out);
}

}  // namespace ws
