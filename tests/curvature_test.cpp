// Curvature against analytic values on procedural shapes (features/curvature.h).
#include "wiresculpt/features/curvature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "support/shapes.h"

namespace ws {
namespace {

struct ErrorStats {
  double mean = 0.0, max = 0.0;
  int n = 0;
  void add(double e) {
    mean += e;
    max = std::max(max, e);
    ++n;
  }
  double average() const { return n ? mean / n : 0.0; }
};

TEST(Curvature, SphereIsUmbilicWithCurvatureOneOverRadius) {
  const double r = 2.5;
  const TriMesh m = shapes::icosphere(5, r);  // 10242 vertices
  const Curvature c = compute_curvature(m);
  ASSERT_EQ(c.num_vertices(), m.num_vertices());
  ErrorStats e1, e2;
  double max_deriv = 0.0;
  for (int i = 0; i < c.num_vertices(); ++i) {
    e1.add(std::abs(c.k1[i] * r - 1.0));
    e2.add(std::abs(c.k2[i] * r - 1.0));
    EXPECT_GE(c.k1[i], c.k2[i]);
    max_deriv = std::max(max_deriv, c.dcurv.row(i).cwiseAbs().maxCoeff());
    // The frame is orthonormal and tangent, with dir1 x dir2 = normal = outward radial.
    const Vec3 n = c.normal.row(i).transpose(), d1 = c.dir1.row(i).transpose(),
               d2 = c.dir2.row(i).transpose();
    EXPECT_NEAR(n.dot(m.vertex(i).normalized()), 1.0, 1e-6);
    EXPECT_NEAR(d1.cross(d2).dot(n), 1.0, 1e-9);
  }
  // Vertices on the sphere with Max's normals make the fit exact up to rounding, and the
  // (transported) smoothing of equal tensors keeps them: relative errors below 1e-6 everywhere.
  EXPECT_LT(e1.max, 1e-6);
  EXPECT_LT(e2.max, 1e-6);
  // Constant curvature: the derivative tensor vanishes (|C| r l-bar below 1e-6).
  EXPECT_LT(max_deriv * r * c.feature_size, 1e-6);
  // Vertex areas sum to the surface area.
  EXPECT_NEAR(c.vertex_area.sum(), surface_area(m), 1e-9 * surface_area(m));
}

TEST(Curvature, CylinderHasCurvatureAroundAndZeroAlongTheAxis) {
  const double r = 0.5, len = 3.0;
  const TriMesh m = test::alternating_cylinder(100, 100, r, len);  // 10100 vertices
  const Curvature c = compute_curvature(m);
  ErrorStats ek1, ek2, edir1, edir2;
  for (int i = 0; i < c.num_vertices(); ++i) {
    const Vec3 p = m.vertex(i);
    if (std::abs(p.z()) > 0.5 * len - 3.0 * c.feature_size) continue;  // boundary rows
    ek1.add(std::abs(c.k1[i] * r - 1.0));
    ek2.add(std::abs(c.k2[i] * r));  // relative to 1/r
    const Vec3 around = Vec3(-p.y(), p.x(), 0.0).normalized();
    edir1.add(1.0 - std::abs(c.dir1.row(i).dot(around.transpose())));
    edir2.add(1.0 - std::abs(c.dir2.row(i).dot(Vec3::UnitZ().transpose())));
  }
  ASSERT_GT(ek1.n, 8000);
  // Vertices on circles: exact up to rounding (relative errors below 1e-6).
  EXPECT_LT(ek1.max, 1e-6);
  EXPECT_LT(ek2.max, 1e-6);
  // 1 - |cos| of the angle to the analytic directions: below 1e-3 (2.6 degrees) at every vertex.
  EXPECT_LT(edir1.max, 1e-3);
  EXPECT_LT(edir2.max, 1e-3);
}

TEST(Curvature, TorusMatchesThePerPointFormula) {
  const double R = 1.0, r = 0.4;
  const TriMesh m = test::alternating_torus(200, 50, R, r);  // 10000 vertices
  const Curvature c = compute_curvature(m);
  ErrorStats e_outer, e_along, e_grad;
  for (int i = 0; i < c.num_vertices(); ++i) {
    const Vec3 p = m.vertex(i);
    const double rho = std::hypot(p.x(), p.y());
    const double cos_t = (rho - R) / r;              // theta = tube angle, 0 on the outer equator
    const double k_outer = 1.0 / r;                  // around the tube
    const double k_along = cos_t / (R + r * cos_t);  // along the tube's centre line
    const double hi = std::max(k_outer, k_along), lo = std::min(k_outer, k_along);
    // Errors relative to the larger curvature 1/r (k_along passes through 0).
    e_outer.add(std::abs(c.k1[i] - hi) * r);
    e_along.add(std::abs(c.k2[i] - lo) * r);
    // dir1 (the larger, 1/r) runs around the tube: orthogonal to the direction about z.
    const Vec3 about_z = Vec3(-p.y(), p.x(), 0.0).normalized();
    e_grad.add(std::abs(c.dir1.row(i).dot(about_z.transpose())));
  }
  // Errors relative to 1/r, with the default smoothing (1.5 l-bar): mean below 1.5%, max below
  // 5% (measured: 0.19% / 0.38% for k1, 0.9% / 3.2% for k2; unsmoothed 0.02% / 0.04% and
  // 0.08% / 0.4%). The one-ring averaging drifts on this grid (valences alternate 4 and 8).
  EXPECT_LT(e_outer.average(), 0.015);
  EXPECT_LT(e_outer.max, 0.05);
  EXPECT_LT(e_along.average(), 0.015);
  EXPECT_LT(e_along.max, 0.05);
  EXPECT_LT(e_grad.max, 1e-3);  // |cos| of the angle to the analytic direction
}

TEST(Curvature, TorusDerivativeMatchesTheDerivativeOfKAlong) {
  // k_along(theta) = cos t / (R + r cos t) varies around the tube (along dir1, arc length
  // s = r theta): d k_along / ds = -R sin t / (r (R + r cos t)^2). The derivative of k2 along
  // e1 is (D_e1 II)(e2, e2) = C(e1, e2, e2), the coefficient c.
  const double R = 1.0, r = 0.4;
  const TriMesh m = test::alternating_torus(200, 50, R, r);
  const Curvature c = compute_curvature(m);
  ErrorStats e;
  for (int i = 0; i < c.num_vertices(); ++i) {
    const Vec3 p = m.vertex(i);
    const double rho = std::hypot(p.x(), p.y());
    const double cos_t = (rho - R) / r, sin_t = p.z() / r;
    const double analytic = -R * sin_t / (r * std::pow(R + r * cos_t, 2));
    // Orient dir1 toward increasing theta: d/dtheta of the position (in the meridian plane).
    const Vec3 radial = Vec3(p.x(), p.y(), 0.0) / rho;
    const Vec3 dtheta = -sin_t * radial + cos_t * Vec3::UnitZ();
    const double sign1 = c.dir1.row(i).dot(dtheta.transpose()) < 0.0 ? -1.0 : 1.0;
    const double c_coef = sign1 * c.dcurv(i, 2);  // flipping dir1 flips c
    e.add(std::abs(c_coef - analytic) * r * r);
  }
  // Relative to 1/r^2 (the scale of the derivative), default smoothing: mean below 4%, max
  // below 12% (measured 2.3% / 7.5%; without smoothing 0.23% / 0.7%).
  EXPECT_LT(e.average(), 0.04);
  EXPECT_LT(e.max, 0.12);
}

TEST(Curvature, IrregularEllipsoidMatchesTheClosedForm) {
  // On a sphere the fit is exact whatever the sampling (Max's normals are exactly radial), so
  // the least-squares estimate is tested on an ellipsoid with irregular faces: icosphere vertices
  // slid by up to 15% of an edge per coordinate (deterministic pseudo-random), then scaled to
  // semi-axes (a, b, c). Closed forms at p: with q = x^2/a^4 + y^2/b^4 + z^2/c^4,
  //   K = 1 / (a^2 b^2 c^2 q^2),  H = (a^2 + b^2 + c^2 - |p|^2) / (2 a^2 b^2 c^2 q^(3/2)),
  //   k1,2 = H +- sqrt(H^2 - K).
  const double a = 1.5, b = 1.0, c = 0.7;
  TriMesh m = shapes::icosphere(5, 1.0);  // 10242 vertices
  const double h = mean_edge_length(m);
  std::uint64_t state = 7;  // a fixed LCG, so the mesh is the same on every standard library
  auto u = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return 0.15 * h * (2.0 * static_cast<double>(state >> 11) / 9007199254740992.0 - 1.0);
  };
  for (int i = 0; i < m.num_vertices(); ++i) {
    const double dx = u(), dy = u(), dz = u();
    const Vec3 p = (m.vertex(i) + Vec3(dx, dy, dz)).normalized();
    m.V.row(i) = Eigen::RowVector3d(a * p.x(), b * p.y(), c * p.z());
  }
  const Curvature cv = compute_curvature(m);
  ErrorStats e1, e2;
  const double abc2 = a * a * b * b * c * c;
  for (int i = 0; i < cv.num_vertices(); ++i) {
    const Vec3 p = m.vertex(i);
    const double q = p.x() * p.x() / std::pow(a, 4) + p.y() * p.y() / std::pow(b, 4) +
                     p.z() * p.z() / std::pow(c, 4);
    const double K = 1.0 / (abc2 * q * q);
    const double H = (a * a + b * b + c * c - p.squaredNorm()) / (2.0 * abc2 * std::pow(q, 1.5));
    const double disc = std::sqrt(std::max(0.0, H * H - K));
    e1.add(std::abs(cv.k1[i] - (H + disc)) / (H + disc));
    e2.add(std::abs(cv.k2[i] - (H - disc)) / (H + disc));  // relative to the larger curvature
  }
  // Mean relative error below 2%, max below 15% (measured with the default smoothing: 0.7% /
  // 2.9% for k1, 0.3% / 4.3% for k2; unsmoothed 1.1% / 9.6% and 0.24% / 2.0%, the max at the
  // icosahedron's valence-5 vertices, where the anisotropic scaling leaves an error of ~6% that
  // does not shrink under refinement even without the jitter).
  EXPECT_LT(e1.average(), 0.02);
  EXPECT_LT(e2.average(), 0.02);
  EXPECT_LT(e1.max, 0.15);
  EXPECT_LT(e2.max, 0.15);
}

TEST(Curvature, ConcaveSideHasNegativeCurvature) {
  // The same sphere with its faces flipped (normals inward): k1 = k2 = -1/r.
  TriMesh m = shapes::icosphere(4, 1.0);
  m.F.col(1).swap(m.F.col(2));
  const Curvature c = compute_curvature(m);
  EXPECT_NEAR(c.k1.mean(), -1.0, 0.01);
  EXPECT_NEAR(c.k2.mean(), -1.0, 0.01);
}

TEST(Curvature, FeatureSizeIsTheMeanEdgeLength) {
  const TriMesh m = shapes::icosphere(3, 1.0);
  const double lbar = mean_edge_length(m);  // EdgeTopology's count, summed in another order
  EXPECT_NEAR(feature_size(m), lbar, 1e-12 * lbar);
  EXPECT_NEAR(compute_curvature(m).feature_size, lbar, 1e-12 * lbar);
  // An open mesh: boundary edges count once.
  const TriMesh tube = test::alternating_cylinder(12, 5, 1.0, 2.0);
  EXPECT_NEAR(feature_size(tube), mean_edge_length(tube), 1e-12);
}

TEST(Curvature, MixedAreasOfARightTriangle) {
  // Right angle at vertex 0 (not obtuse), legs 1, area 1/2: the circumcentre is the
  // hypotenuse's midpoint, so corner 0 gets 1/4 and each acute corner 1/8.
  TriMesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  const Eigen::VectorXd A = mixed_voronoi_areas(m);
  EXPECT_NEAR(A[0], 0.25, 1e-12);
  EXPECT_NEAR(A[1], 0.125, 1e-12);
  EXPECT_NEAR(A[2], 0.125, 1e-12);
  // Obtuse at vertex 0: half the area there, a quarter at the others.
  m.V << 0, 0, 0, 1, 0, 0, -1, 0.2, 0;
  const Eigen::VectorXd B = mixed_voronoi_areas(m);
  const double area = 0.1;
  EXPECT_NEAR(B[0], 0.5 * area, 1e-12);
  EXPECT_NEAR(B[1], 0.25 * area, 1e-12);
}

}  // namespace
}  // namespace ws
