// Vertex clustering, the first thinning of dense inputs (docs/method.md §1).
#include "wiresculpt/mesh/clustering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "support/mesh_checks.h"
#include "support/shapes.h"
#include "wiresculpt/core/error.h"

namespace ws {
namespace {

std::set<std::array<double, 3>> vertex_set(const TriMesh& m) {
  std::set<std::array<double, 3>> s;
  for (int i = 0; i < m.num_vertices(); ++i) s.insert({m.V(i, 0), m.V(i, 1), m.V(i, 2)});
  return s;
}

TEST(Clustering, DenseSphereBecomesAboutOneVertexPerCell) {
  const TriMesh sphere = test::octa_sphere(6);  // 16386 vertices, edges about 0.025
  const double cell = 0.1;
  const auto c = cluster_vertices(sphere, {cell, 60.0});
  ASSERT_TRUE(c.has_value());
  const TriMesh& out = c->mesh;
  test::expect_same_topology(sphere, out);
  EXPECT_GT(test::signed_volume(out), 0.0);  // orientation kept
  // At least about one vertex per cell the surface passes through (area / cell^2), and far
  // fewer than the input's (where a cluster would fold the surface its cells are halved).
  EXPECT_GT(out.num_vertices(), 0.5 * surface_area(sphere) / (cell * cell));
  EXPECT_LT(out.num_vertices(), sphere.num_vertices() / 2);
  // Every vertex is one of the input's, so on its surface; none is on a feature.
  const auto in = vertex_set(sphere);
  for (const auto& p : vertex_set(out)) ASSERT_TRUE(in.count(p));
  EXPECT_NEAR(surface_area(out), surface_area(sphere), 0.02 * surface_area(sphere));
  ASSERT_EQ(c->on_feature.size(), static_cast<std::size_t>(out.num_vertices()));
  EXPECT_EQ(std::count(c->on_feature.begin(), c->on_feature.end(), 1), 0);
}

TEST(Clustering, KeepsHandlesAndBoundaries) {
  const TriMesh torus = test::alternating_torus(160, 60, 1.0, 0.3);
  const auto t = cluster_vertices(torus, {0.06, 60.0});
  ASSERT_TRUE(t.has_value());
  EXPECT_LT(t->mesh.num_vertices(), torus.num_vertices() / 2);
  test::expect_same_topology(torus, t->mesh);

  // An open hemisphere: the rim's vertices are all kept where they are.
  const TriMesh cap = test::hemisphere(60, 160);
  const auto c = cluster_vertices(cap, {0.08, 60.0});
  ASSERT_TRUE(c.has_value());
  EXPECT_LT(c->mesh.num_vertices(), cap.num_vertices() / 3);
  test::expect_same_topology(cap, c->mesh);
  const EdgeTopology topo(cap);
  const auto out = vertex_set(c->mesh);
  int rim = 0;
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    for (int v : topo.edges[e]) {
      ++rim;
      EXPECT_TRUE(out.count({cap.V(v, 0), cap.V(v, 1), cap.V(v, 2)}));
    }
  }
  EXPECT_GT(rim, 100);
}

TEST(Clustering, KeepsCreasesSharp) {
  // A cube with 40 x 40 quads a side: its 12 edges are creases of 90 degrees.
  const TriMesh cube = test::rounded_box(40, 1.0, 1e-3);
  const auto c = cluster_vertices(cube, {0.2, 60.0});
  ASSERT_TRUE(c.has_value());
  test::expect_same_topology(cube, c->mesh);
  EXPECT_LT(c->mesh.num_vertices(), cube.num_vertices() / 4);
  // Every vertex on a crease (two coordinates at +-1) is kept, and marked as on a feature.
  const auto out = vertex_set(c->mesh);
  const long marked = std::count(c->on_feature.begin(), c->on_feature.end(), 1);
  int crease = 0;
  for (int i = 0; i < cube.num_vertices(); ++i) {
    int at_face = 0;
    for (int k = 0; k < 3; ++k) at_face += std::abs(std::abs(cube.V(i, k)) - 1.0) < 1e-2;
    if (at_face < 2) continue;
    ++crease;
    EXPECT_TRUE(out.count({cube.V(i, 0), cube.V(i, 1), cube.V(i, 2)}));
  }
  EXPECT_GE(crease, 12 * 39);
  EXPECT_EQ(marked, crease);
}

TEST(Clustering, DoesNotMergeTheTwoSidesOfAThinPart) {
  // A flat box 0.02 thick, cells 5 times as large: each cell holds parts of both sides, which
  // meet only at the box's rim. Either the sides stay apart, or the result is refused.
  TriMesh slab = test::rounded_box(60, 1.0, 1e-3);
  slab.V.col(2) *= 0.01;
  const auto c = cluster_vertices(slab, {0.1, 60.0});
  if (c) {
    test::expect_same_topology(slab, c->mesh);
    EXPECT_NEAR(surface_area(c->mesh), surface_area(slab), 0.02 * surface_area(slab));
  }
}

TEST(Clustering, ANoisySurfaceClustersAsACleanOneDoes) {
  // Noise of a third of an edge length: a fifth of the edges are 60 degree creases face to face.
  const TriMesh clean = test::octa_sphere(6);  // edges about 0.025
  const TriMesh noisy = shapes::jittered(clean, 0.008, 5);
  const ClusterOptions options{0.1, 60.0, 0.17};
  const auto c = cluster_vertices(clean, options);
  const auto n = cluster_vertices(noisy, options);
  ASSERT_TRUE(c.has_value());
  ASSERT_TRUE(n.has_value());
  test::expect_same_topology(noisy, n->mesh);
  // Judged at the scale asked for, the noise pins no vertex, so the noisy sphere is thinned as
  // much as the clean one.
  EXPECT_EQ(std::count(n->on_feature.begin(), n->on_feature.end(), 1), 0);
  EXPECT_LT(n->mesh.num_vertices(), 1.3 * c->mesh.num_vertices());
  // Judged face to face, it would pin most of them.
  const auto pinned = cluster_vertices(noisy, {0.1, 60.0, 0.0});
  if (pinned) EXPECT_GT(pinned->mesh.num_vertices(), 2 * c->mesh.num_vertices());
}

TEST(Clustering, BadCellIsAnOptionError) {
  EXPECT_THROW(cluster_vertices(test::octa_sphere(2), {0.0, 60.0}), OptionError);
  EXPECT_THROW(cluster_vertices(test::octa_sphere(2), {-1.0, 60.0}), OptionError);
}

}  // namespace
}  // namespace ws
