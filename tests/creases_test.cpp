// Creases judged at the working scale, so that a scan's noise is not taken for sharp edges
// (mesh/creases.h, docs/method.md §1).
#include "wiresculpt/mesh/creases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/shapes.h"

namespace ws {
namespace {

// An edge of the cube [-1, 1]^3 lies where two coordinates are at +-1.
bool on_cube_edge(const TriMesh& m, int v, double tol) {
  int at = 0;
  for (int k = 0; k < 3; ++k) at += std::abs(std::abs(m.V(v, k)) - 1.0) < tol;
  return at >= 2;
}

struct Count {
  int on_edges = 0, elsewhere = 0;
};

Count count_creases(const TriMesh& m, const EdgeTopology& topo, const std::vector<char>& crease,
                    double tol) {
  Count c;
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (!crease[e]) continue;
    if (on_cube_edge(m, topo.edges[e][0], tol) && on_cube_edge(m, topo.edges[e][1], tol))
      ++c.on_edges;
    else
      ++c.elsewhere;
  }
  return c;
}

long count(const std::vector<char>& flags) { return std::count(flags.begin(), flags.end(), 1); }

TEST(Creases, ACleanCubesEdgesAreItsCreasesAtAnyScale) {
  // Edges 1/30 long, all shorter than twice the scales below but the plain test's: 720 creases
  // in 64,800 edges (1.1%), as a fine model's sharp edges are a small share of its edges.
  const TriMesh cube = test::rounded_box(60, 1.0, 1e-3);
  const EdgeTopology topo(cube);
  for (double scale : {0.0, 0.023, 0.1}) {
    const Creases c = crease_edges(cube, topo, {60.0, scale});
    EXPECT_FALSE(c.noisy);
    const Count n = count_creases(cube, topo, c.edge, 1e-2);
    EXPECT_GE(n.on_edges, 12 * 60) << "scale " << scale;
    EXPECT_EQ(n.elsewhere, 0) << "scale " << scale;
  }
  // 180 degrees turns the test off.
  EXPECT_EQ(count(crease_edges(cube, topo, {180.0, 0.3}).edge), 0);
}

TEST(Creases, ACoarseMeshsEdgesStandHoweverManyAreSharp) {
  // 12 triangles: 12 of the 18 edges are the cube's, each far longer than the scale.
  const TriMesh cube = test::rounded_box(1, 1.0, 1e-9);
  const EdgeTopology topo(cube);
  const Creases c = crease_edges(cube, topo, {60.0, 0.1});
  EXPECT_FALSE(c.noisy);
  EXPECT_EQ(count(c.edge), 12);
}

TEST(Creases, NoiseIsNotACreaseAtTheWorkingScale) {
  // A sphere with edges about 0.05 long, every vertex moved by noise of a third of that.
  const TriMesh sphere = shapes::jittered(test::octa_sphere(5), 0.015);
  const EdgeTopology topo(sphere);
  const Creases per_edge = crease_edges(sphere, topo, {60.0, 0.0});
  const Creases scaled = crease_edges(sphere, topo, {60.0, 0.15});
  // Neighbouring faces tilt by more than 60 degrees all over...
  EXPECT_GT(count(per_edge.edge), 0.05 * topo.num_edges());
  // ...but the surface on either side of those edges, a few faces wide, does not turn.
  EXPECT_TRUE(scaled.noisy);
  EXPECT_LT(count(scaled.edge), 0.002 * topo.num_edges());
}

TEST(Creases, ANoisyCubeKeepsPartOfItsEdges) {
  // Noise of a fifth of an edge length (0.05): 60 degree candidates all over the cube...
  const TriMesh cube = shapes::jittered(test::rounded_box(40, 1.0, 1e-3), 0.01, 3);
  const EdgeTopology topo(cube);
  const Creases per_edge = crease_edges(cube, topo, {60.0, 0.0});
  const Creases scaled = crease_edges(cube, topo, {60.0, 0.2});
  ASSERT_TRUE(scaled.noisy);
  const Count before = count_creases(cube, topo, per_edge.edge, 0.04);
  const Count after = count_creases(cube, topo, scaled.edge, 0.04);
  EXPECT_GT(before.elsewhere, 2 * before.on_edges);
  // ...of which hardly any noise stays, and of the 12 x 40 edges along the cube's edges, where
  // its sides meet at 90 degrees, about half (the rest: where the noise makes a side too rough
  // to fit a plane to; the remesher may round the cube's edges there by up to one working edge).
  EXPECT_GE(after.on_edges, 0.35 * 12 * 40);
  EXPECT_LT(after.elsewhere, 0.02 * after.on_edges);
}

}  // namespace
}  // namespace ws
