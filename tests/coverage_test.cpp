// Coverage metrics (rank/coverage.h): the share of the feature lines a wire covers, in all and per
// view (view-independent lines counting for every view), and the share of a wire running beside
// itself.
#include "wiresculpt/rank/coverage.h"

#include <gtest/gtest.h>

#include "wiresculpt/core/error.h"

namespace ws {
namespace {

// A flat n x n grid of unit squares in the z = 0 plane, two triangles each.
TriMesh grid(int n) {
  TriMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.V.row(y * (n + 1) + x) << x, y, 0.0;
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  return m;
}

// The surface point at vertex v of `mesh`.
SurfacePoint at_vertex(const TriMesh& mesh, int v) {
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) == v) {
        SurfacePoint p;
        p.face = f;
        p.bary = Vec3::Unit(k);
        return p;
      }
  return {};
}

// A straight line through grid vertices from (x0, y0) to (x1, y1), one point per unit step.
FeatureLine line(const TriMesh& mesh, int n, int x0, int y0, int x1, int y1, int view) {
  FeatureLine l;
  l.view = view;
  const int steps = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  for (int k = 0; k <= steps; ++k) {
    const int x = x0 + (x1 - x0) * k / steps, y = y0 + (y1 - y0) * k / steps;
    l.points.push_back(at_vertex(mesh, y * (n + 1) + x));
    l.strengths.push_back(1.0);
  }
  return l;
}

// Samples every 0.25 along the segment from a to b.
Eigen::MatrixX3d samples(const Vec3& a, const Vec3& b) {
  const int n = static_cast<int>((b - a).norm() / 0.25) + 1;
  Eigen::MatrixX3d s(n, 3);
  for (int i = 0; i < n; ++i) s.row(i) = (a + (b - a) * i / (n - 1)).transpose();
  return s;
}

TEST(Coverage, PerViewCountsTheViewsLinesAndTheViewIndependentOnes) {
  const int n = 20;
  const TriMesh mesh = grid(n);
  FeatureLines lines;
  lines.lines.push_back(line(mesh, n, 0, 5, 20, 5, 0));     // view 0: y = 5, length 20
  lines.lines.push_back(line(mesh, n, 10, 0, 10, 20, 1));   // view 1: x = 10, length 20
  lines.lines.push_back(line(mesh, n, 0, 15, 10, 15, -1));  // a ridge: y = 15, length 10
  // A wire along view 0's line.
  const Eigen::MatrixX3d wire = samples(Vec3(0, 5, 0), Vec3(20, 5, 0));
  const std::vector<double> per_view = feature_coverage_per_view(mesh, lines, 2, wire, 0.5);
  ASSERT_EQ(per_view.size(), 2u);
  EXPECT_NEAR(per_view[0], 20.0 / 30.0, 1e-12);  // its own line, not the ridge
  // Where it crosses x = 10: the two unit segments whose midpoints are 0.5 from it.
  EXPECT_NEAR(per_view[1], 2.0 / 30.0, 1e-12);
  EXPECT_NEAR(feature_coverage(mesh, lines, wire, 0.5), 22.0 / 50.0, 1e-12);
  // Both in one pass: the same figures.
  const FeatureCoverage both = feature_coverage_by_view(mesh, lines, 2, wire, 0.5);
  EXPECT_EQ(both.all, feature_coverage(mesh, lines, wire, 0.5));
  EXPECT_EQ(both.per_view, per_view);
  EXPECT_THROW(feature_coverage_by_view(mesh, lines, 1, wire, 0.5), OptionError);  // view 1
  // A wire along all three covers every view fully.
  Eigen::MatrixX3d all(3 * wire.rows(), 3);
  all << wire, samples(Vec3(10, 0, 0), Vec3(10, 20, 0)), samples(Vec3(0, 15, 0), Vec3(10, 15, 0));
  for (double share : feature_coverage_per_view(mesh, lines, 2, all, 0.5))
    EXPECT_NEAR(share, 1.0, 1e-12);
  // A view without lines of its own still has the ridge; no lines at all: 0.
  EXPECT_NEAR(feature_coverage_per_view(mesh, lines, 3, all, 0.5)[2], 1.0, 1e-12);
  EXPECT_EQ(feature_coverage_per_view(mesh, FeatureLines{}, 2, wire, 0.5),
            (std::vector<double>{0.0, 0.0}));
  // Refusals.
  EXPECT_THROW(feature_coverage_per_view(mesh, lines, 1, wire, 0.5), OptionError);  // view 1
  EXPECT_THROW(feature_coverage_per_view(mesh, lines, 2, wire, 0.0), OptionError);
  EXPECT_THROW(feature_coverage_per_view(mesh, lines, -1, wire, 0.5), OptionError);
  EXPECT_THROW(feature_coverage(mesh, lines, wire, -1.0), OptionError);
}

TEST(Coverage, RedundancyOfAWireBesideItself) {
  // A hairpin: out along y = 0 and back along y = 0.2, closed; beside itself nearly everywhere.
  Eigen::MatrixX3d out = samples(Vec3(0, 0, 0), Vec3(10, 0, 0));
  Eigen::MatrixX3d back = samples(Vec3(10, 0.2, 0), Vec3(0, 0.2, 0));
  Eigen::MatrixX3d hairpin(out.rows() + back.rows(), 3);
  hairpin << out, back;
  EXPECT_GT(wire_redundancy(hairpin, 0.25, 0.5, 2.0), 0.8);
  // A square of side 10 never comes near itself.
  Eigen::MatrixX3d square(4 * out.rows(), 3);
  square << out, samples(Vec3(10, 0, 0), Vec3(10, 10, 0)), samples(Vec3(10, 10, 0), Vec3(0, 10, 0)),
      samples(Vec3(0, 10, 0), Vec3(0, 0, 0));
  EXPECT_LT(wire_redundancy(square, 0.25, 0.5, 2.0), 0.05);
  EXPECT_THROW(wire_redundancy(square, 0.0, 0.5, 2.0), OptionError);
}

}  // namespace
}  // namespace ws
