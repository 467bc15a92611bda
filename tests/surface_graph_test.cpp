#include "wiresculpt/route/surface_graph.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ws {
namespace {

// An n x n grid of unit squares in the z = 0 plane, each split along the same diagonal.
TriMesh grid(int n) {
  TriMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << i, j, 0.0;
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

TEST(SurfaceGraph, CsrHoldsEveryEdgeOnceEachWay) {
  const TriMesh m = grid(4);
  const SurfaceGraph g(m);
  ASSERT_EQ(g.num_vertices(), 25);
  int half_edges = 0;
  for (int v = 0; v < g.num_vertices(); ++v) {
    half_edges += static_cast<int>(g.neighbors(v).size());
    for (int u : g.neighbors(v)) EXPECT_DOUBLE_EQ(g.edge_length(v, u), g.edge_length(u, v));
  }
  // 4x4 grid: 2*4*5 axis edges + 16 diagonals = 56 edges.
  EXPECT_EQ(half_edges, 2 * 56);
  EXPECT_DOUBLE_EQ(g.edge_length(0, 6), std::sqrt(2.0));
  EXPECT_EQ(g.edge_length(0, 24), -1.0);
}

TEST(SurfaceGraph, UnwarpedDijkstraIsGraphDistance) {
  const TriMesh m = grid(6);
  const SurfaceGraph g(m);
  const int src = 0;
  const ShortestPathTree t = warped_dijkstra(g, std::span(&src, 1), Warp{});
  // Along the diagonal direction the graph has diagonal edges: (6,6) is 6*sqrt(2) away.
  EXPECT_NEAR(t.distance[48], 6 * std::sqrt(2.0), 1e-12);
  // (6, 0): straight along the x axis.
  EXPECT_NEAR(t.distance[6], 6.0, 1e-12);
  const std::vector<int> path = trace_path(t, 48);
  ASSERT_EQ(path.size(), 7u);
  EXPECT_EQ(path.front(), 0);
  EXPECT_EQ(path.back(), 48);
}

TEST(SurfaceGraph, AttractionPullsThePathOntoCheapVertices) {
  const int n = 10;
  const TriMesh m = grid(n);
  const SurfaceGraph g(m);
  // Cheap vertices along the row j = 5: a path from (0,0) to (10,0) detours through it.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(m.num_vertices());
  for (int i = 0; i <= n; ++i) w[5 * (n + 1) + i] = 0.01;
  const int src = 0;
  const ShortestPathTree t = warped_dijkstra(g, std::span(&src, 1), Warp{&w, nullptr});
  const std::vector<int> path = trace_path(t, n);
  bool used_row = false;
  for (int v : path) used_row |= (v / (n + 1) == 5);
  EXPECT_TRUE(used_row);
  EXPECT_LT(t.distance[n], 10.0);
}

TEST(SurfaceGraph, StopsAfterKTargetsInDistanceOrder) {
  const TriMesh m = grid(8);
  const SurfaceGraph g(m);
  std::vector<int> target_of(m.num_vertices(), -1);
  target_of[8] = 0;   // (8, 0): 8 away
  target_of[2] = 1;   // (2, 0): 2 away
  target_of[40] = 2;  // (4, 4): 4 sqrt 2 away
  const int src = 0;
  const ShortestPathTree t = warped_dijkstra(g, std::span(&src, 1), Warp{}, target_of, 2);
  ASSERT_EQ(t.settled_targets.size(), 2u);
  EXPECT_EQ(t.settled_targets[0], 2);
  EXPECT_EQ(t.settled_targets[1], 40);
}

TEST(SurfaceGraph, BlockedVerticesAreAvoided) {
  const int n = 6;
  const TriMesh m = grid(n);
  const SurfaceGraph g(m);
  std::vector<char> blocked(m.num_vertices(), 0);
  for (int j = 0; j < n; ++j)
    blocked[j * (n + 1) + 3] = 1;  // a wall at x = 3 with a gap at the top
  const int src = 0;
  const ShortestPathTree t = warped_dijkstra(g, std::span(&src, 1), Warp{}, {}, 0, blocked);
  for (int v : trace_path(t, 6)) EXPECT_FALSE(blocked[v]);
  EXPECT_GT(t.distance[6], 6.0);
}

}  // namespace
}  // namespace ws

namespace ws {
namespace {

TEST(SurfaceGraph, TargetGroupsCountOnceAndReportTheirFirstVertex) {
  const TriMesh m = grid(8);
  const SurfaceGraph g(m);
  std::vector<int> target_of(m.num_vertices(), -1);
  target_of[3] = 0;  // group 0 has two vertices: (3,0) first, (7,0) later
  target_of[7] = 0;
  target_of[5] = 1;  // (5,0)
  const int src = 0;
  const ShortestPathTree t = warped_dijkstra(g, std::span(&src, 1), Warp{}, target_of, 2);
  ASSERT_EQ(t.settled_targets.size(), 2u);
  EXPECT_EQ(t.settled_targets[0], 3);
  EXPECT_EQ(t.settled_targets[1], 5);
}

}  // namespace
}  // namespace ws
