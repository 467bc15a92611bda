#include "wiresculpt/mesh/working_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "support/mesh_checks.h"
#include "support/models.h"
#include "support/shapes.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/geometry/intrinsic_delaunay.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/repair.h"

namespace ws {
namespace {

TEST(WorkingMesh, SphereRemeshesToTargetEdgeLength) {
  const TriMesh sphere = test::octa_sphere(5);  // 4098 vertices
  WorkingMeshOptions o;
  o.resolution = 60.0;
  const WorkingMesh w = make_working_mesh(sphere, o);
  ASSERT_TRUE(w.remeshed);
  const double h = bounding_box(sphere.V).diagonal() / 60.0;
  EXPECT_DOUBLE_EQ(w.target_edge_length, h);
  EXPECT_NEAR(w.mean_edge_length, h, 0.2 * h);
  EXPECT_DOUBLE_EQ(w.mean_edge_length, mean_edge_length(w.mesh));
  EXPECT_NEAR(surface_area(w.mesh), surface_area(sphere), 0.01 * surface_area(sphere));
  test::expect_same_topology(sphere, w.mesh);
  EXPECT_EQ(mesh_topology(w.mesh).boundary_loops, 0);
  EXPECT_GT(test::signed_volume(w.mesh), 0.0);  // orientation kept
  // Vertices stay on the input surface (the sphere's chords lie within 1e-3 of radius 1).
  for (int i = 0; i < w.mesh.num_vertices(); ++i) {
    const double r = w.mesh.vertex(i).norm();
    ASSERT_GT(r, 0.998);
    ASSERT_LT(r, 1.0 + 1e-9);
  }
}

TEST(WorkingMesh, CoarseCubeIsRefined) {
  // 12 triangles only: every edge is far longer than h.
  const RepairResult cube = repair_mesh(
      test::make_mesh(
          {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
          {{0, 3, 2},
           {0, 2, 1},
           {4, 5, 6},
           {4, 6, 7},
           {0, 1, 5},
           {0, 5, 4},
           {2, 3, 7},
           {2, 7, 6},
           {1, 2, 6},
           {1, 6, 5},
           {0, 4, 7},
           {0, 7, 3}}),
      "cube.obj");
  WorkingMeshOptions o;
  o.resolution = 40.0;
  const WorkingMesh w = make_working_mesh(cube.mesh, o);
  const double h = std::sqrt(3.0) / 40.0;
  EXPECT_NEAR(w.mean_edge_length, h, 0.2 * h);
  EXPECT_NEAR(surface_area(w.mesh), 6.0, 0.01 * 6.0);
  test::expect_same_topology(cube.mesh, w.mesh);
  EXPECT_GT(w.mesh.num_vertices(), 1000);
  // Every vertex lies on the cube's surface.
  for (int i = 0; i < w.mesh.num_vertices(); ++i) {
    const Vec3 p = w.mesh.vertex(i);
    const double d = std::min(p.minCoeff(), 1.0 - p.maxCoeff());
    ASSERT_NEAR(d, 0.0, 1e-9) << p.transpose();
  }
  // The creases are kept: every face lies in a side of the cube (no chamfer across an edge).
  auto chamfers = [](const TriMesh& m) {
    const Eigen::MatrixX3d n = face_normals(m);
    int count = 0;
    for (int f = 0; f < m.num_faces(); ++f) count += n.row(f).cwiseAbs().maxCoeff() < 1.0 - 1e-9;
    return count;
  };
  EXPECT_EQ(chamfers(w.mesh), 0);
  EXPECT_NEAR(surface_area(w.mesh), 6.0, 1e-9);

  // Without creases the remesher cuts the cube's edges.
  o.feature_angle = 180.0;
  const WorkingMesh smooth = make_working_mesh(cube.mesh, o);
  EXPECT_GT(chamfers(smooth.mesh), 0);
  test::expect_same_topology(cube.mesh, smooth.mesh);
}

// Distance from p to the closed polyline through `loop`.
double distance_to_loop(const Vec3& p, const std::vector<Vec3>& loop) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3 a = loop[i], b = loop[(i + 1) % loop.size()];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

TEST(WorkingMesh, OpenHemisphereKeepsItsBoundary) {
  const int rings = 24, segments = 96;
  const TriMesh hemi = test::hemisphere(rings, segments);
  std::vector<Vec3> boundary;
  for (int j = 0; j < segments; ++j)
    boundary.push_back(hemi.vertex(1 + (rings - 1) * segments + j));
  WorkingMeshOptions o;
  o.resolution = 50.0;
  const WorkingMesh w = make_working_mesh(hemi, o);
  test::expect_same_topology(hemi, w.mesh);
  EXPECT_EQ(mesh_topology(w.mesh).boundary_loops, 1);
  const double diag = bounding_box(hemi.V).diagonal();
  const double h = diag / 50.0;
  EXPECT_NEAR(w.mean_edge_length, h, 0.2 * h);
  EXPECT_NEAR(surface_area(w.mesh), surface_area(hemi), 0.01 * surface_area(hemi));
  const EdgeTopology topo(w.mesh);
  int on_boundary = 0;
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    for (int v : topo.edges[e]) {
      ++on_boundary;
      EXPECT_LE(distance_to_loop(w.mesh.vertex(v), boundary), 1e-6 * diag) << "vertex " << v;
    }
  }
  EXPECT_GT(on_boundary, 0);
}

TEST(WorkingMesh, StanfordBunnyOpenKeepsItsHoles) {
  WS_REQUIRE_SHARED_MODEL(path, "stanford_bunny_open_35947v.obj");
  const RepairResult r = repair_mesh(read_mesh(path).mesh, path.string());
  const WorkingMesh w = make_working_mesh(r.mesh);
  test::expect_same_topology(r.mesh, w.mesh);
  EXPECT_GT(mesh_topology(w.mesh).boundary_loops, 0);
  // The default resolution puts an ordinary scan in the 10k-40k range.
  EXPECT_GE(w.mesh.num_vertices(), 10000);
  EXPECT_LE(w.mesh.num_vertices(), 40000);
}

// ResolutionMode::kAuto (docs/method.md §1): between diag / resolution and diag / 60, following
// the input's median edge length where nothing bends sharply.
double median_edge(const TriMesh& m) {
  const EdgeTopology topo(m);
  std::vector<double> l;
  for (const auto& e : topo.edges) l.push_back((m.vertex(e[0]) - m.vertex(e[1])).norm());
  std::nth_element(l.begin(), l.begin() + (l.size() - 1) / 2, l.end());
  return l[(l.size() - 1) / 2];
}

TEST(WorkingMesh, AutoResolutionFollowsTheInputsEdgesBetweenItsBounds) {
  WorkingMeshOptions fixed, autom;
  autom.mode = ResolutionMode::kAuto;
  // A clean sphere of medium density: h is its own median edge, coarser than the fixed default.
  const TriMesh medium = test::octa_sphere(5);  // 4098 vertices
  const double diag = bounding_box(medium.V).diagonal();
  const double h = working_edge_length(medium, autom);
  EXPECT_DOUBLE_EQ(working_edge_length(medium, fixed), diag / 150.0);
  EXPECT_GT(h, diag / 150.0);
  EXPECT_LT(h, diag / kAutoCoarsestResolution);
  EXPECT_NEAR(h, median_edge(medium), 0.01 * h);
  const WorkingMesh w = make_working_mesh(medium, autom);
  EXPECT_DOUBLE_EQ(w.target_edge_length, h);
  EXPECT_NEAR(w.mean_edge_length, h, 0.2 * h);
  // Not upsampled: about as many vertices as the input, far fewer than with the fixed default.
  EXPECT_LT(w.mesh.num_vertices(), 2 * medium.num_vertices());
  EXPECT_GT(make_working_mesh(medium, fixed).mesh.num_vertices(), 3 * w.mesh.num_vertices());
  test::expect_same_topology(medium, w.mesh);
  // Very coarse input: no coarser than diag / 60. Dense input: the fixed resolution.
  const TriMesh coarse = test::octa_sphere(2), dense = test::octa_sphere(7);
  EXPECT_DOUBLE_EQ(working_edge_length(coarse, autom),
                   bounding_box(coarse.V).diagonal() / kAutoCoarsestResolution);
  EXPECT_DOUBLE_EQ(working_edge_length(dense, autom), working_edge_length(dense, fixed));
  // A resolution below 60 is both bounds.
  autom.resolution = 30.0;
  EXPECT_DOUBLE_EQ(working_edge_length(coarse, autom), bounding_box(coarse.V).diagonal() / 30.0);
}

TEST(WorkingMesh, AutoResolutionKeepsAThinTubeSeveralEdgesAround) {
  // A long thin tube, finely divided around (64) but with long rows (0.5) along: the median edge
  // is long, but the surface bends 2 pi / 64 between neighbouring faces, radius 0.15; h then
  // comes from that radius (times 1 rad; on these slivers the centroid-based estimate is about
  // 2/3 of the radius, which errs on the fine side), so the tube keeps over 6 edges around.
  const double r = 0.15;
  const TriMesh tube = test::alternating_cylinder(64, 20, r, 10.0);
  WorkingMeshOptions autom;
  autom.mode = ResolutionMode::kAuto;
  const double h = working_edge_length(tube, autom);
  const double diag = bounding_box(tube.V).diagonal();
  EXPECT_GT(median_edge(tube), diag / kAutoCoarsestResolution);  // edges alone would allow more
  EXPECT_LT(h, diag / kAutoCoarsestResolution);
  EXPECT_GT(h, diag / 150.0);
  EXPECT_LE(h, r);
  EXPECT_GE(h, 0.5 * r);
  const WorkingMesh w = make_working_mesh(tube, autom);
  // Boundary vertices of one end: a ring of at least 6 edges.
  const TriMesh& m = w.mesh;
  const EdgeTopology topo(m);
  int ring = 0;
  for (int e = 0; e < topo.num_edges(); ++e)
    if (topo.is_boundary_edge(e) && m.vertex(topo.edges[e][0]).z() < 0.0) ++ring;
  EXPECT_GE(ring, 6);
  EXPECT_EQ(mesh_topology(m).boundary_loops, 2);
}

TEST(WorkingMesh, NoRemeshReturnsTheInput) {
  const TriMesh sphere = test::octa_sphere(3);
  WorkingMeshOptions o;
  o.remesh = false;
  const WorkingMesh w = make_working_mesh(sphere, o);
  EXPECT_FALSE(w.remeshed);
  EXPECT_EQ(w.target_edge_length, 0.0);
  EXPECT_EQ(w.mesh.V, sphere.V);
  EXPECT_EQ(w.mesh.F, sphere.F);
  EXPECT_DOUBLE_EQ(w.mean_edge_length, mean_edge_length(sphere));
}

TEST(WorkingMesh, RefusesResolutionOutOfRange) {
  const TriMesh sphere = test::octa_sphere(2);
  for (double res : {9.9, 2000.5, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    WorkingMeshOptions o;
    o.resolution = res;
    EXPECT_THROW(make_working_mesh(sphere, o), OptionError) << res;
  }
  for (double angle : {0.0, 181.0}) {
    WorkingMeshOptions o;
    o.feature_angle = angle;
    EXPECT_THROW(make_working_mesh(sphere, o), OptionError) << angle;
  }
  WorkingMeshOptions ok;
  ok.resolution = 10.0;
  EXPECT_NO_THROW(make_working_mesh(sphere, ok));
}

TEST(WorkingMesh, ReportsProgressPerIterationAndCancels) {
  const TriMesh sphere = test::octa_sphere(3);
  std::vector<double> fractions;
  Progress progress;
  progress.on_progress = [&](std::string_view stage, double f) {
    EXPECT_EQ(stage, "remesh");
    fractions.push_back(f);
  };
  WorkingMeshOptions o;
  o.resolution = 20.0;
  o.iterations = 4;
  make_working_mesh(sphere, o, progress);
  ASSERT_EQ(fractions.size(), 5u);
  for (std::size_t i = 0; i < fractions.size(); ++i) EXPECT_DOUBLE_EQ(fractions[i], i / 4.0);

  std::atomic<bool> cancel{true};
  Progress cancelled;
  cancelled.cancel = &cancel;
  EXPECT_THROW(make_working_mesh(sphere, o, cancelled), Cancelled);
}

// The working mesh, with `reported` set when making it reported progress stage `stage`.
WorkingMesh make_working_mesh_noting(const TriMesh& mesh, const WorkingMeshOptions& o,
                                     std::string_view stage, bool& reported) {
  Progress progress;
  progress.on_progress = [&](std::string_view s, double) { reported = reported || s == stage; };
  return make_working_mesh(mesh, o, progress);
}

// A dense input (16k vertices for an expected ~1.1k) is thinned by edge collapses before
// remeshing; the working mesh is the same in what matters as without the thinning: its size and
// edge length, its vertices on the input surface, its topology, its triangles' quality.
TEST(WorkingMesh, DenseInputIsThinnedFirstWithTheSameResult) {
  const TriMesh sphere = test::octa_sphere(6);  // 16386 vertices
  WorkingMeshOptions o;
  o.resolution = 30.0;
  bool simplified = false;
  const WorkingMesh thinned = make_working_mesh_noting(sphere, o, "simplify", simplified);
  EXPECT_TRUE(simplified);
  o.presimplify = false;
  const WorkingMesh direct = make_working_mesh(sphere, o);
  const double h = thinned.target_edge_length;
  EXPECT_NEAR(thinned.mean_edge_length, h, 0.2 * h);
  EXPECT_NEAR(thinned.mesh.num_vertices(), direct.mesh.num_vertices(),
              0.1 * direct.mesh.num_vertices());
  EXPECT_NEAR(surface_area(thinned.mesh), surface_area(sphere), 0.01 * surface_area(sphere));
  test::expect_same_topology(sphere, thinned.mesh);
  for (int i = 0; i < thinned.mesh.num_vertices(); ++i) {
    const double r = thinned.mesh.vertex(i).norm();
    ASSERT_GT(r, 0.998);
    ASSERT_LT(r, 1.0 + 1e-9);
  }
  EXPECT_LT(non_delaunay_edge_share(thinned.mesh), 0.01);
}

// A dense cube (60k vertices for an expected ~1.6k) is thinned by clustering before remeshing:
// its creases stay sharp (every face in a side of the cube), its vertices on its surface, and the
// working mesh has the edge length asked for.
TEST(WorkingMesh, DenseCubeIsClusteredAndKeepsItsCreases) {
  TriMesh cube = test::rounded_box(100, 1.0, 1e-4);  // [-1, 1]^3, 100 x 100 quads a side
  WorkingMeshOptions o;
  o.resolution = 40.0;
  bool simplified = false;
  const WorkingMesh w = make_working_mesh_noting(cube, o, "simplify", simplified);
  EXPECT_TRUE(simplified);
  test::expect_same_topology(cube, w.mesh);
  EXPECT_NEAR(w.mean_edge_length, w.target_edge_length, 0.2 * w.target_edge_length);
  const Eigen::MatrixX3d n = face_normals(w.mesh);
  int chamfers = 0;
  for (int f = 0; f < w.mesh.num_faces(); ++f) chamfers += n.row(f).cwiseAbs().maxCoeff() < 0.999;
  EXPECT_EQ(chamfers, 0);
  for (int i = 0; i < w.mesh.num_vertices(); ++i)
    ASSERT_NEAR(w.mesh.vertex(i).cwiseAbs().maxCoeff(), 1.0, 1e-3);
  EXPECT_NEAR(surface_area(w.mesh), 24.0, 0.01 * 24.0);
}

// A scan's noise (a third of the input's edge length) is not a crease: the working mesh of a noisy
// sphere has the size and the edge length of the clean sphere's, by either path (thinned first or
// remeshed directly).
TEST(WorkingMesh, ANoisySphereGetsTheWorkingMeshOfACleanOne) {
  const TriMesh clean = test::octa_sphere(6);  // 16386 vertices, edges about 0.025
  const TriMesh noisy = shapes::jittered(clean, 0.008, 7);
  for (bool presimplify : {true, false}) {
    WorkingMeshOptions o;
    o.resolution = 30.0;
    o.presimplify = presimplify;
    const WorkingMesh c = make_working_mesh(clean, o);
    const WorkingMesh n = make_working_mesh(noisy, o);
    const double h = n.target_edge_length;
    EXPECT_NEAR(n.mesh.num_vertices(), c.mesh.num_vertices(), 0.15 * c.mesh.num_vertices())
        << "presimplify " << presimplify;
    EXPECT_NEAR(n.mean_edge_length, h, 0.2 * h) << "presimplify " << presimplify;
    test::expect_same_topology(clean, n.mesh);
    EXPECT_TRUE(n.noisy);
    EXPECT_FALSE(c.noisy);
  }
}

}  // namespace
}  // namespace ws
