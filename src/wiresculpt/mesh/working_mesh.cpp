// The working mesh: CGAL isotropic remeshing (Botsch & Kobbelt, "A remeshing approach to
// multiresolution modeling", SGP 2004, as implemented in CGAL PMP) of the repaired mesh.
#include "wiresculpt/mesh/working_mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/union_find.h"
#include "wiresculpt/mesh/closest_point.h"
#include "wiresculpt/mesh/clustering.h"
#include "wiresculpt/mesh/creases.h"
#include "wiresculpt/mesh/repair.h"

namespace ws {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

// Projects remeshed vertices onto the surface remeshing started from (the repaired mesh, or its
// thinning), not onto the previous pass's result, so running the passes one by one does not let
// the surface drift.
struct ProjectToRepaired {
  const SurfaceMesh* mesh;
  const ClosestPointQuery* query;
  const TriMesh* repaired;
  Point operator()(VertexIndex v) const {
    const Point& p = mesh->point(v);
    const Vec3 q = position(*repaired, query->closest(Vec3(p.x(), p.y(), p.z())));
    return Point(q[0], q[1], q[2]);
  }
};

// True when every edge has at most two faces, no vertex is isolated and every vertex's faces form
// a single fan (one cycle, or one open chain on the boundary).
bool is_clean_manifold(const TriMesh& mesh) {
  const EdgeTopology topo(mesh);
  for (int c : topo.edge_face_count)
    if (c > 2) return false;
  const int nv = mesh.num_vertices();
  // Per vertex: its incident faces and, per face, the two other corners; count link components.
  std::vector<std::vector<std::array<int, 2>>> link(nv);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      link[mesh.F(f, k)].push_back({mesh.F(f, (k + 1) % 3), mesh.F(f, (k + 2) % 3)});
    }
  }
  for (int v = 0; v < nv; ++v) {
    const auto& l = link[v];
    if (l.empty()) return false;
    // Union-find over the link's edges (segments between neighbour vertices).
    std::vector<int> nodes;
    for (const auto& s : l) {
      nodes.push_back(s[0]);
      nodes.push_back(s[1]);
    }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    UnionFind link_sets(static_cast<int>(nodes.size()));
    auto id = [&](int n) {
      return static_cast<int>(std::lower_bound(nodes.begin(), nodes.end(), n) - nodes.begin());
    };
    int sets = static_cast<int>(nodes.size());
    for (const auto& s : l) {
      if (link_sets.unite(id(s[0]), id(s[1]))) --sets;
    }
    if (sets != 1) return false;
  }
  return true;
}

TriMesh to_tri_mesh(const SurfaceMesh& sm) {
  // sm has had its garbage collected: indices are contiguous.
  TriMesh out;
  out.V.resize(sm.number_of_vertices(), 3);
  for (VertexIndex v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.V.row(v.idx()) << p.x(), p.y(), p.z();
  }
  out.F.resize(sm.number_of_faces(), 3);
  for (auto f : sm.faces()) {
    int k = 0;
    for (VertexIndex v : sm.vertices_around_face(sm.halfedge(f))) {
      if (k < 3) out.F(f.idx(), k) = static_cast<int>(v.idx());
      ++k;
    }
  }
  return out;
}

// A dense input (far more vertices than the working mesh will have) is first thinned, by vertex
// clustering (mesh/clustering.h) or, where that is refused, by edge collapses, shortest edge
// first, each to its midpoint, until no edge is shorter than kPresimplifyEdge * h; constrained
// edges (boundaries, creases) are never collapsed and their vertices stay where they are.
// Remeshing then starts from a mesh a few times the working size instead of doing all the
// collapses in its own slower loop (docs/method.md §1).
constexpr double kPresimplifyEdge = 0.5;
// ...when the input has more than this many times the working mesh's expected vertex count.
constexpr double kPresimplifyFactor = 8.0;
// The clustering's cell, times h: a little finer than the working mesh, so remeshing still has
// vertices to choose from. Measured on three 750k-860k inputs against the edge collapses alone:
// landmarks within 1.2% of the diagonal, best E within 4% (docs/benchmark_notes.md).
constexpr double kClusterCell = 0.6;
// Creases are judged over the faces within this many h of each candidate edge (mesh/creases.h).
constexpr double kCreaseScale = 1.0;

void presimplify(SurfaceMesh& sm, SurfaceMesh::Property_map<SurfaceMesh::Edge_index, bool> ecm,
                 double h) {
  SMS::Edge_length_stop_predicate<double> stop(kPresimplifyEdge * h);
  SMS::Constrained_placement<SMS::Midpoint_placement<SurfaceMesh>, decltype(ecm)> placement(ecm);
  SMS::edge_collapse(sm, stop,
                     CGAL::parameters::edge_is_constrained_map(ecm)
                         .get_cost(SMS::Edge_length_cost<SurfaceMesh>())
                         .get_placement(placement));
  sm.collect_garbage();
}

// ResolutionMode::kAuto (docs/method.md §1). The input's detail is read from two things: the
// length of its edges (the input's own sampling: a clean model is not refined beyond it) and how
// sharply the surface bends across its edges (a thin leg or ear bends a lot between neighbouring
// faces). h is the smaller of: the median edge length, and the radius of curvature at the
// kAutoRadiusQuantile-th quantile (the most curved 5% of the surface) times kAutoBend, the angle in
// radians the surface may turn across one working edge: a tube of radius r gets 2 pi / kAutoBend,
// over 6, edges around, so thin parts keep several edges across.
constexpr double kAutoEdgeQuantile = 0.5;
constexpr double kAutoRadiusQuantile = 0.05;
constexpr double kAutoBend = 1.0;

double quantile(std::vector<double>& v, double q) {
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

double detail_edge_length(const TriMesh& mesh, double feature_angle_deg) {
  const EdgeTopology topo(mesh);
  std::vector<double> lengths, radii;
  lengths.reserve(topo.edges.size());
  radii.reserve(topo.edges.size());
  const double crease = feature_angle_deg * M_PI / 180.0;
  auto normal = [&](int f) {
    const Vec3 a = mesh.vertex(mesh.F(f, 0)), b = mesh.vertex(mesh.F(f, 1)),
               c = mesh.vertex(mesh.F(f, 2));
    return Vec3((b - a).cross(c - a));
  };
  auto centroid = [&](int f) {
    return Vec3(
        (mesh.vertex(mesh.F(f, 0)) + mesh.vertex(mesh.F(f, 1)) + mesh.vertex(mesh.F(f, 2))) / 3.0);
  };
  for (int e = 0; e < topo.num_edges(); ++e) {
    const double l = (mesh.vertex(topo.edges[e][0]) - mesh.vertex(topo.edges[e][1])).norm();
    if (l > 0.0) lengths.push_back(l);
    if (topo.edge_face_count[e] != 2) continue;
    const Vec3 n0 = normal(topo.edge_faces[e][0]), n1 = normal(topo.edge_faces[e][1]);
    const double s = n0.cross(n1).norm(), c = n0.dot(n1);
    if (!(s > 0.0) && !(c < 0.0)) continue;  // flat, or a degenerate face
    const double angle = std::atan2(s, c);
    if (angle >= crease || angle < 1e-6) continue;  // creases stay as constraints; flat is no limit
    const double d = (centroid(topo.edge_faces[e][0]) - centroid(topo.edge_faces[e][1])).norm();
    if (d > 0.0) radii.push_back(d / angle);
  }
  double h = std::numeric_limits<double>::infinity();
  if (!lengths.empty()) h = quantile(lengths, kAutoEdgeQuantile);
  if (!radii.empty()) h = std::min(h, kAutoBend * quantile(radii, kAutoRadiusQuantile));
  return h;
}

}  // namespace

double working_edge_length(const TriMesh& repaired, const WorkingMeshOptions& options) {
  const double diag = bounding_box(repaired.V).diagonal();
  const double finest = diag / options.resolution;
  if (options.mode == ResolutionMode::kFixed || repaired.num_faces() == 0) return finest;
  const double coarsest = diag / std::min(kAutoCoarsestResolution, options.resolution);
  return std::clamp(detail_edge_length(repaired, options.feature_angle), finest, coarsest);
}

WorkingMesh make_working_mesh(const TriMesh& repaired, const WorkingMeshOptions& options,
                              const Progress& progress) {
  if (!(options.resolution >= 10.0 && options.resolution <= 2000.0)) {
    throw OptionError("working mesh: resolution must be in [10, 2000], got " +
                      std::to_string(options.resolution));
  }
  if (!(options.feature_angle > 0.0 && options.feature_angle <= 180.0)) {
    throw OptionError("working mesh: feature angle must be in (0, 180] degrees, got " +
                      std::to_string(options.feature_angle));
  }
  if (options.iterations < 1 || options.iterations > 100) {
    throw OptionError("working mesh: remeshing iterations must be in [1, 100], got " +
                      std::to_string(options.iterations));
  }
  WorkingMesh out;
  if (!options.remesh || repaired.num_faces() == 0) {
    out.mesh = repaired;
    out.mean_edge_length = mean_edge_length(out.mesh);
    return out;
  }

  const double h = working_edge_length(repaired, options);
  // Expected working vertex count: area over the area per vertex of an equilateral mesh of edge h
  // (two triangles of area sqrt(3)/4 h^2 per vertex).
  const double expected_vertices = surface_area(repaired) / (std::sqrt(3.0) / 2.0 * h * h);
  const bool dense = options.presimplify && static_cast<double>(repaired.num_vertices()) >
                                                kPresimplifyFactor * expected_vertices;

  // A dense input is thinned first by vertex clustering (linear time); where that would change the
  // surface's topology or break its manifoldness, by edge collapses instead (below).
  std::optional<ClusteredMesh> clustered;
  if (dense) {
    progress.report("simplify", 0.0);
    clustered =
        cluster_vertices(repaired, {kClusterCell * h, options.feature_angle, kCreaseScale * h});
    progress.check_cancel();
  }
  const TriMesh& start = clustered ? clustered->mesh : repaired;

  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(start.num_vertices()),
             static_cast<SurfaceMesh::size_type>(3 * start.num_faces() / 2 + 3),
             static_cast<SurfaceMesh::size_type>(start.num_faces()));
  for (int i = 0; i < start.num_vertices(); ++i) {
    sm.add_vertex(Point(start.V(i, 0), start.V(i, 1), start.V(i, 2)));
  }
  for (int f = 0; f < start.num_faces(); ++f) {
    const auto face = sm.add_face(VertexIndex(static_cast<SurfaceMesh::size_type>(start.F(f, 0))),
                                  VertexIndex(static_cast<SurfaceMesh::size_type>(start.F(f, 1))),
                                  VertexIndex(static_cast<SurfaceMesh::size_type>(start.F(f, 2))));
    if (face == SurfaceMesh::null_face()) {
      throw Error("working mesh: the input is not a manifold mesh (face " + std::to_string(f) +
                  "); repair it first");
    }
  }
  // Boundary edges and creases are constraints: they may be split and collapsed (so they get
  // edges of about h too) but never flipped, and their vertices are not relaxed, so every
  // boundary vertex stays on the original boundary curve and creases stay sharp. Creases are
  // judged at the scale h (mesh/creases.h), so a scan's noise does not pin its vertices.
  auto ecm = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:ws_constrained", false).first;
  {
    const EdgeTopology topo(start);
    // On a clustered surface, the small folds clustering leaves are not creases: only edges
    // between two of the input's crease vertices (judged on the input) can be.
    const Creases creases =
        crease_edges(start, topo, {options.feature_angle, clustered ? 0.0 : kCreaseScale * h});
    const std::vector<char>& crease = creases.edge;
    out.noisy = clustered ? clustered->noisy : creases.noisy;
    for (int e = 0; e < topo.num_edges(); ++e) {
      const int a = topo.edges[e][0], b = topo.edges[e][1];
      if (!crease[e] || (clustered && !(clustered->on_feature[a] && clustered->on_feature[b])))
        continue;
      const auto he = sm.halfedge(VertexIndex(static_cast<SurfaceMesh::size_type>(a)),
                                  VertexIndex(static_cast<SurfaceMesh::size_type>(b)));
      if (he != SurfaceMesh::null_halfedge()) ecm[sm.edge(he)] = true;
    }
  }
  for (auto e : sm.edges())
    if (sm.is_border(e)) ecm[e] = true;
  // Isolated vertices (none in a repaired mesh) would otherwise stay in the result.
  for (VertexIndex v : sm.vertices())
    if (sm.is_isolated(v)) sm.remove_vertex(v);
  sm.collect_garbage();

  if (dense && !clustered) presimplify(sm, ecm, h);
  if (dense) progress.report("simplify", 1.0);

  // Projection onto the clustered surface when there is one: its vertices are the input's and
  // its edges a fraction of h, so it is within a few hundredths of h of the input's surface, and
  // the input's own (large) surface needs no search tree.
  const ClosestPointQuery query(start);
  const ProjectToRepaired project{&sm, &query, &start};
  progress.report("remesh", 0.0);
  for (int it = 0; it < options.iterations; ++it) {
    progress.check_cancel();
    PMP::isotropic_remeshing(faces(sm), h, sm,
                             CGAL::parameters::number_of_iterations(1)
                                 .edge_is_constrained_map(ecm)
                                 .protect_constraints(false)
                                 .relax_constraints(false)
                                 .projection_functor(project));
    progress.report("remesh", static_cast<double>(it + 1) / options.iterations);
  }
  progress.check_cancel();
  for (VertexIndex v : sm.vertices())
    if (sm.is_isolated(v)) sm.remove_vertex(v);
  sm.collect_garbage();

  out.mesh = to_tri_mesh(sm);
  if (!is_clean_manifold(out.mesh)) {
    // Not expected from CGAL's remesher; repair again rather than hand on a broken mesh.
    RepairOptions ro;
    ro.keep_all_components = true;
    RepairResult again = repair_mesh(out.mesh, "working mesh", ro, progress);
    out.mesh = std::move(again.mesh);
  }
  out.target_edge_length = h;
  out.mean_edge_length = mean_edge_length(out.mesh);
  out.remeshed = true;
  return out;
}

}  // namespace ws
