// Mesh repair: weld, drop degenerate/duplicate faces and unreferenced vertices, orient and split
// non-manifold simplices (CGAL PMP: orient_polygon_soup, polygon_soup_to_polygon_mesh,
// duplicate_non_manifold_vertices), orient closed components outward, keep the largest component.
#include "wiresculpt/mesh/repair.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <set>
#include <utility>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/triple_map.h"

namespace ws {

namespace {

// The largest and smallest span a model may have along its longest axis. Within these, the same
// model at any scale gives the same landmarks and a best E within the remesher's rounding (Spot
// scaled from 1e-40 to 1e35: 11 landmarks, E 0.96-1.01); beyond them, products of lengths in the
// method overflow or underflow (at 1e-60 the best E came out 25 times too large, at 1e40 40% off).
constexpr double kMaxModelExtent = 1e30;
constexpr double kMinModelExtent = 1e-30;

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;

// Welds vertices closer than `tol`: each vertex, in input order, joins the first earlier
// representative within `tol` or becomes a representative itself. Representatives are kept in a
// grid of cells kWeldCell times `tol` wide, so a vertex looks only in its own cell and, along
// each axis, in the neighbour it is within `tol` of (on average under two cells, not 27). Only the
// vertices flagged in `use` take part; others map to -1. Returns, per input vertex, the index of
// its representative among the representatives.
constexpr double kWeldCell = 8.0;

std::vector<int> weld_vertices(const Eigen::MatrixX3d& V, const std::vector<char>& use, double tol,
                               const Vec3& origin, int* num_representatives) {
  const int n = static_cast<int>(V.rows());
  std::vector<int> rep_of(n, -1);
  std::vector<int> rep_vertex;  // representative index -> input vertex
  // Cell coordinates must fit in 64 bits; below that resolution only exact copies are welded.
  const double extent =
      (V.rows() > 0 ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff() : 0.0) +
      (V.rows() > 0 ? (origin.transpose() - V.colwise().minCoeff()).cwiseAbs().maxCoeff() : 0.0);
  const double cell_size = kWeldCell * tol;
  if (tol > 0.0 && extent / cell_size < 1e15) {
    // Per cell its first representative; per representative the next one in its cell.
    TripleMap first(static_cast<std::size_t>(n) / 8 + 1024);  // grows as cells fill
    std::vector<int> next;
    const double tol2 = tol * tol;
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      const Vec3 p = V.row(i).transpose();
      std::array<std::int64_t, 3> cell;
      std::array<int, 3> lo, hi;  // the neighbour cells to look in, per axis
      for (int k = 0; k < 3; ++k) {
        const double x = (p[k] - origin[k]) / cell_size;
        cell[k] = static_cast<std::int64_t>(std::floor(x));
        const double frac = (x - static_cast<double>(cell[k])) * cell_size;
        lo[k] = frac <= tol ? -1 : 0;
        hi[k] = cell_size - frac <= tol ? 1 : 0;
      }
      int found = -1;
      for (int dx = lo[0]; dx <= hi[0]; ++dx) {
        for (int dy = lo[1]; dy <= hi[1]; ++dy) {
          for (int dz = lo[2]; dz <= hi[2]; ++dz) {
            const int* head = first.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
            if (!head) continue;
            for (int r = *head; r >= 0; r = next[r]) {
              if ((V.row(rep_vertex[r]).transpose() - p).squaredNorm() <= tol2) {
                // The earliest representative within tol.
                if (found < 0 || r < found) found = r;
              }
            }
          }
        }
      }
      if (found < 0) {
        found = static_cast<int>(rep_vertex.size());
        rep_vertex.push_back(i);
        auto [head, inserted] = first.emplace(cell, found);
        next.push_back(inserted ? -1 : *head);
        if (!inserted) *head = found;
      }
      rep_of[i] = found;
    }
  } else {
    // Exact coincidence only (tolerance 0, or a model reduced to one point).
    TripleMap exact(static_cast<std::size_t>(n) / 8 + 1024);
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      auto [rep, inserted] = exact.emplace(coordinate_key(V(i, 0), V(i, 1), V(i, 2)),
                                           static_cast<int>(rep_vertex.size()));
      if (inserted) rep_vertex.push_back(i);
      rep_of[i] = *rep;
    }
  }
  *num_representatives = static_cast<int>(rep_vertex.size());
  return rep_of;
}

// Records the points orient_polygon_soup duplicates and the non-manifold edges it finds. CGAL
// copies the visitor, so it writes through pointers.
struct OrientVisitor : PMP::Default_orientation_visitor {
  std::vector<std::size_t>* origin = nullptr;  // point -> the point it was copied from
  std::set<std::pair<std::size_t, std::size_t>>* non_manifold_edges = nullptr;

  void non_manifold_edge(std::size_t a, std::size_t b, std::size_t) {
    non_manifold_edges->insert({std::min(a, b), std::max(a, b)});
  }
  void duplicated_vertex(std::size_t original, std::size_t copy) {
    if (origin->size() <= copy) origin->resize(copy + 1);
    (*origin)[copy] = (*origin)[original];
  }
};

// True when (a, b, c) is (x, y, z) up to a cyclic shift.
bool same_cyclic_order(const std::array<int, 3>& t, const std::array<int, 3>& u) {
  for (int s = 0; s < 3; ++s) {
    if (t[0] == u[s] && t[1] == u[(s + 1) % 3] && t[2] == u[(s + 2) % 3]) return true;
  }
  return false;
}

// True when the faces already form an oriented manifold: no directed edge is used twice (so
// every edge has at most two faces, traversed in opposite directions) and the faces around every
// vertex form a single fan. Such input needs no orientation or splitting, which is what CGAL's
// polygon-soup round trip costs the most time on for clean models.
bool is_oriented_manifold(const std::vector<std::array<int, 3>>& faces, std::size_t num_vertices) {
  std::vector<std::uint64_t> directed;
  directed.reserve(faces.size() * 3);
  for (const auto& t : faces)
    for (int k = 0; k < 3; ++k)
      directed.push_back((static_cast<std::uint64_t>(t[k]) << 32) |
                         static_cast<std::uint32_t>(t[(k + 1) % 3]));
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;

  // Vertex links: for face (v, a, b) in cyclic order, the link of v has the directed edge a -> b.
  // With unique directed edges every link vertex has in- and out-degree <= 1; the link is one fan
  // when it is a single path or a single cycle.
  std::vector<int> offsets(num_vertices + 1, 0);
  for (const auto& t : faces)
    for (int v : t) ++offsets[v + 1];
  for (std::size_t v = 0; v < num_vertices; ++v) offsets[v + 1] += offsets[v];
  std::vector<std::pair<int, int>> link(offsets.back());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (const auto& t : faces)
    for (int k = 0; k < 3; ++k) link[fill[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
  std::vector<std::pair<int, int>> edges;
  std::vector<int> targets;
  for (std::size_t v = 0; v < num_vertices; ++v) {
    edges.assign(link.begin() + offsets[v], link.begin() + offsets[v + 1]);
    const std::size_t n = edges.size();
    if (n <= 1) continue;
    std::sort(edges.begin(), edges.end());
    auto out_of = [&](int a) -> int {
      const auto it = std::lower_bound(edges.begin(), edges.end(), std::pair{a, INT32_MIN});
      return it != edges.end() && it->first == a ? it->second : -1;
    };
    // A path starts at the link vertex no edge points to; a cycle may start anywhere.
    targets.resize(n);
    for (std::size_t i = 0; i < n; ++i) targets[i] = edges[i].second;
    std::sort(targets.begin(), targets.end());
    int start = edges[0].first;
    for (const auto& e : edges)
      if (!std::binary_search(targets.begin(), targets.end(), e.first)) {
        start = e.first;
        break;
      }
    std::size_t steps = 0;
    for (int a = out_of(start); a >= 0 && steps < n; a = out_of(a)) {
      ++steps;
      if (a == start) break;
    }
    if (steps != n) return false;
  }
  return true;
}

}  // namespace

RepairResult repair_mesh(const TriMesh& mesh, const std::string& file, const RepairOptions& options,
                         const Progress& progress) {
  if (!std::isfinite(options.weld_tolerance) || options.weld_tolerance < 0.0) {
    throw OptionError("repair: weld tolerance must be a finite number >= 0, got " +
                      std::to_string(options.weld_tolerance));
  }
  const int nv_in = mesh.num_vertices();
  const int nf_in = mesh.num_faces();
  RepairResult result;
  auto record = [&](const std::string& what, std::size_t count, const std::string& detail = "") {
    if (count == 0) return;
    result.repairs.push_back({what, count});
    progress.info("repair: " + what + ": " + std::to_string(count) + detail);
  };

  // --- Validation: coordinates and indices.
  for (int i = 0; i < nv_in; ++i) {
    if (!mesh.V.row(i).allFinite()) {
      throw InputError(file,
                       "vertex " + std::to_string(i + 1) + " has a NaN or infinite coordinate");
    }
  }
  for (int f = 0; f < nf_in; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      if (v < 0 || v >= nv_in) {
        throw InputError(file, "face " + std::to_string(f + 1) + " refers to vertex " +
                                   std::to_string(v) + ", but the mesh has " +
                                   std::to_string(nv_in) + " vertices");
      }
    }
  }
  if (nf_in == 0) throw InputError(file, "no faces left after repair: the model has no faces");
  progress.report("repair", 0.0);

  // --- 1. Weld coincident vertices. The tolerance is relative to the diagonal of the referenced
  // vertices, so stray unreferenced points far away do not loosen it.
  std::vector<char> referenced(nv_in, 0);
  for (int f = 0; f < nf_in; ++f)
    for (int k = 0; k < 3; ++k) referenced[mesh.F(f, k)] = 1;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (int i = 0; i < nv_in; ++i) {
    if (!referenced[i]) continue;
    lo = lo.cwiseMin(mesh.vertex(i));
    hi = hi.cwiseMax(mesh.vertex(i));
  }
  const double diag = (hi - lo).norm();
  // Finite coordinates can still be too large or small to measure (kMaxModelExtent).
  const double span = (hi - lo).cwiseAbs().maxCoeff();
  if (!std::isfinite(diag) || span > kMaxModelExtent) {
    throw InputError(file,
                     "coordinates too large: the model spans more than 1e30 units along an axis "
                     "(scale it down first)");
  }
  if (span > 0.0 && span < kMinModelExtent) {
    throw InputError(file,
                     "coordinates too small: the model spans less than 1e-30 units along every "
                     "axis (scale it up first)");
  }
  const double tol = options.weld_tolerance * diag;
  // Welding runs over every vertex, so an unreferenced copy of a used vertex maps onto it.
  const std::vector<char> all(nv_in, 1);
  int nw = 0;
  const std::vector<int> weld = weld_vertices(mesh.V, all, tol, lo, &nw);
  record("welded coincident vertices", static_cast<std::size_t>(nv_in - nw));
  std::vector<Point> welded_points(nw);
  {
    std::vector<char> set(nw, 0);
    for (int i = 0; i < nv_in; ++i) {
      if (set[weld[i]]) continue;
      set[weld[i]] = 1;
      welded_points[weld[i]] = Point(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
    }
  }
  progress.report("repair", 0.15);

  // --- 2. Degenerate faces: repeated vertices, or three collinear points (exact predicate).
  std::vector<std::array<int, 3>> faces;
  faces.reserve(nf_in);
  std::size_t repeated = 0, collinear = 0;
  for (int f = 0; f < nf_in; ++f) {
    const std::array<int, 3> t{weld[mesh.F(f, 0)], weld[mesh.F(f, 1)], weld[mesh.F(f, 2)]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++repeated;
    } else if (CGAL::collinear(welded_points[t[0]], welded_points[t[1]], welded_points[t[2]])) {
      ++collinear;
    } else {
      faces.push_back(t);
    }
  }
  if (faces.empty()) {
    if (collinear > 0) {
      throw InputError(
          file, "the model has zero area: all " + std::to_string(nf_in) + " faces are degenerate");
    }
    throw InputError(file, "no faces left after repair: all " + std::to_string(nf_in) +
                               " faces are degenerate (repeated vertices)");
  }
  record("removed degenerate faces", repeated + collinear,
         " (" + std::to_string(repeated) + " with repeated vertices, " + std::to_string(collinear) +
             " of zero area)");

  // --- 3. Duplicate faces: the same three vertices in any order or orientation; the first stays.
  {
    TripleMap seen(faces.size());
    std::size_t kept = 0;
    for (const auto& t : faces) {
      std::array<std::int64_t, 3> key{t[0], t[1], t[2]};
      std::sort(key.begin(), key.end());
      if (seen.emplace(key, 0).second) faces[kept++] = t;
    }
    record("removed duplicate faces", faces.size() - kept);
    faces.resize(kept);
  }

  // --- 4. Unreferenced vertices. The others keep their input order.
  std::vector<int> compact(nw, -1);
  for (const auto& t : faces)
    for (int v : t) compact[v] = 0;
  std::vector<Point> points;
  points.reserve(nw);
  for (int w = 0; w < nw; ++w) {
    if (compact[w] < 0) continue;
    compact[w] = static_cast<int>(points.size());
    points.push_back(welded_points[w]);
  }
  for (auto& t : faces)
    for (int& v : t) v = compact[v];
  record("removed unreferenced vertices", static_cast<std::size_t>(nw) - points.size());
  const std::size_t num_points = points.size();
  progress.report("repair", 0.3);

  std::vector<std::size_t> origin(num_points);
  std::iota(origin.begin(), origin.end(), std::size_t{0});
  std::vector<std::size_t> face_polygon;
  TriMesh out;
  if (is_oriented_manifold(faces, num_points)) {
    out.V.resize(static_cast<Eigen::Index>(num_points), 3);
    for (std::size_t v = 0; v < num_points; ++v)
      out.V.row(static_cast<Eigen::Index>(v)) << points[v].x(), points[v].y(), points[v].z();
    out.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (std::size_t f = 0; f < faces.size(); ++f)
      out.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
    face_polygon.resize(faces.size());
    std::iota(face_polygon.begin(), face_polygon.end(), std::size_t{0});
    progress.report("repair", 0.7);
  } else {
    // --- 5. Consistent orientation; orient_polygon_soup also cuts the soup at non-manifold edges,
    // at vertices whose link is not one fan and along seams of non-orientable strips, duplicating
    // the points there.
    std::vector<std::vector<std::size_t>> polygons(faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      polygons[f] = {static_cast<std::size_t>(faces[f][0]), static_cast<std::size_t>(faces[f][1]),
                     static_cast<std::size_t>(faces[f][2])};
    }
    std::set<std::pair<std::size_t, std::size_t>> non_manifold_edges;
    OrientVisitor visitor;
    visitor.origin = &origin;
    visitor.non_manifold_edges = &non_manifold_edges;
    PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(visitor));
    origin.resize(points.size());
    record("split non-manifold edges", non_manifold_edges.size());
    std::size_t split_vertices = points.size() - num_points;
    progress.report("repair", 0.55);

    // Polygon soup to a halfedge mesh. face_polygon[f] is the soup polygon of mesh face f.
    SurfaceMesh sm;
    std::size_t rejected = 0;
    if (PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
      PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
      face_polygon.resize(polygons.size());
      std::iota(face_polygon.begin(), face_polygon.end(), std::size_t{0});
    } else {
      // Not expected after orient_polygon_soup; a guard so that odd input never aborts: faces are
      // added one by one and those the halfedge structure cannot take are dropped.
      for (const Point& p : points) sm.add_vertex(p);
      for (std::size_t i = 0; i < polygons.size(); ++i) {
        const auto& q = polygons[i];
        const auto f = sm.add_face(VertexIndex(static_cast<SurfaceMesh::size_type>(q[0])),
                                   VertexIndex(static_cast<SurfaceMesh::size_type>(q[1])),
                                   VertexIndex(static_cast<SurfaceMesh::size_type>(q[2])));
        if (f == SurfaceMesh::null_face()) {
          ++rejected;
        } else {
          face_polygon.push_back(i);
        }
      }
    }
    record("removed faces that could not be made manifold", rejected);

    // --- 6. Any vertex still pinched (several fans) is duplicated, one copy per fan.
    std::vector<std::vector<VertexIndex>> pinched;
    split_vertices += PMP::duplicate_non_manifold_vertices(
        sm, CGAL::parameters::output_iterator(std::back_inserter(pinched)));
    origin.resize(sm.number_of_vertices());
    for (const auto& group : pinched) {
      for (std::size_t k = 1; k < group.size(); ++k) origin[group[k]] = origin[group[0]];
    }
    record("split non-manifold vertices", split_vertices);
    progress.report("repair", 0.7);

    // Back to plain arrays: vertex i of sm is row i (sm has had no removals).
    out.V.resize(sm.number_of_vertices(), 3);
    for (VertexIndex v : sm.vertices()) {
      const Point& p = sm.point(v);
      out.V.row(v.idx()) << p.x(), p.y(), p.z();
    }
    out.F.resize(sm.number_of_faces(), 3);
    for (auto f : sm.faces()) {
      int k = 0;
      for (VertexIndex v : sm.vertices_around_face(sm.halfedge(f))) out.F(f.idx(), k++) = v.idx();
    }
  }

  // --- 7. Closed components point outward: positive signed volume (divergence theorem).
  int num_components = 0;
  std::vector<int> comp = face_components(out, &num_components);
  {
    const EdgeTopology topo(out);
    std::vector<char> closed(num_components, 1);
    for (int e = 0; e < topo.num_edges(); ++e) {
      if (topo.edge_face_count[e] != 2) closed[comp[topo.edge_faces[e][0]]] = 0;
    }
    // Relative to the box centre, so far-off models do not lose the sign to cancellation.
    const Vec3 centre = 0.5 * (lo + hi);
    std::vector<double> volume(num_components, 0.0);
    for (int f = 0; f < out.num_faces(); ++f) {
      const Vec3 a = out.vertex(out.F(f, 0)) - centre;
      const Vec3 b = out.vertex(out.F(f, 1)) - centre;
      const Vec3 c = out.vertex(out.F(f, 2)) - centre;
      volume[comp[f]] += a.dot(b.cross(c));
    }
    for (int f = 0; f < out.num_faces(); ++f) {
      if (closed[comp[f]] && volume[comp[f]] < 0.0) std::swap(out.F(f, 1), out.F(f, 2));
    }
  }
  // Faces whose final orientation differs from the input's.
  std::size_t reoriented = 0;
  for (int f = 0; f < out.num_faces(); ++f) {
    const std::array<int, 3> now{static_cast<int>(origin[out.F(f, 0)]),
                                 static_cast<int>(origin[out.F(f, 1)]),
                                 static_cast<int>(origin[out.F(f, 2)])};
    if (!same_cyclic_order(now, faces[face_polygon[f]])) ++reoriented;
  }
  record("reoriented faces", reoriented);

  // --- 8. Components: the largest by area stays unless all are kept.
  result.components_in_input = num_components;
  std::vector<char> keep_vertex(out.num_vertices(), 0);
  std::vector<int> kept_faces;
  {
    const Eigen::VectorXd area = face_areas(out);
    std::vector<double> comp_area(num_components, 0.0);
    for (int f = 0; f < out.num_faces(); ++f) comp_area[comp[f]] += area[f];
    const int largest =
        static_cast<int>(std::max_element(comp_area.begin(), comp_area.end()) - comp_area.begin());
    std::size_t dropped_faces = 0;
    for (int f = 0; f < out.num_faces(); ++f) {
      if (options.keep_all_components || comp[f] == largest) {
        kept_faces.push_back(f);
      } else {
        ++dropped_faces;
      }
    }
    if (!options.keep_all_components) {
      record("removed small components", static_cast<std::size_t>(num_components - 1),
             " (" + std::to_string(dropped_faces) + " faces)");
    }
  }
  // Surviving vertices keep their order.
  std::vector<int> final_index(out.num_vertices(), -1);
  for (int f : kept_faces)
    for (int k = 0; k < 3; ++k) final_index[out.F(f, k)] = 0;
  int nv_out = 0;
  for (int& idx : final_index)
    if (idx == 0) idx = nv_out++;
  TriMesh repaired;
  repaired.F.resize(static_cast<Eigen::Index>(kept_faces.size()), 3);
  for (std::size_t i = 0; i < kept_faces.size(); ++i)
    for (int k = 0; k < 3; ++k)
      repaired.F(static_cast<Eigen::Index>(i), k) = final_index[out.F(kept_faces[i], k)];
  repaired.V.resize(nv_out, 3);
  for (int v = 0; v < out.num_vertices(); ++v) {
    if (final_index[v] >= 0) repaired.V.row(final_index[v]) = out.V.row(v);
  }

  // input -> welded -> compact point -> final; a split vertex maps to its first surviving copy,
  // the original point preferred.
  std::vector<int> point_to_final(num_points, -1);
  for (int v = 0; v < out.num_vertices(); ++v) {
    const std::size_t o = origin[v];
    if (final_index[v] >= 0 && (point_to_final[o] < 0 || static_cast<std::size_t>(v) == o)) {
      point_to_final[o] = final_index[v];
    }
  }
  result.input_to_repaired.assign(nv_in, -1);
  for (int i = 0; i < nv_in; ++i) {
    const int c = compact[weld[i]];
    if (c >= 0) result.input_to_repaired[i] = point_to_final[c];
  }

  const double total_area = surface_area(repaired);
  if (!(total_area > 0.0) || !std::isfinite(total_area)) {
    throw InputError(file, "the model has zero area");
  }
  result.mesh = std::move(repaired);
  progress.report("repair", 1.0);
  return result;
}

}  // namespace ws
