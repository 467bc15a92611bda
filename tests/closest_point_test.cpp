#include "wiresculpt/mesh/closest_point.h"

#include <gtest/gtest.h>

#include <random>
#include <thread>
#include <vector>

#include "support/shapes.h"
#include "wiresculpt/core/error.h"

namespace ws {
namespace {

// A flat grid over [0, 1]^2 in the plane z = 0, n x n squares, each split in two.
TriMesh plane_grid(int n) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.emplace_back(double(i) / n, double(j) / n, 0.0);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return test::make_mesh(v, f);
}

void expect_valid_bary(const SurfacePoint& s, int num_faces) {
  ASSERT_GE(s.face, 0);
  ASSERT_LT(s.face, num_faces);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(s.bary[k], 0.0);
    EXPECT_LE(s.bary[k], 1.0);
  }
  EXPECT_NEAR(s.bary.sum(), 1.0, 1e-12);
}

TEST(ClosestPoint, PointsOnTheSurfaceMapToThemselves) {
  const TriMesh sphere = test::octa_sphere(3);
  const ClosestPointQuery query(sphere);
  const double diag = bounding_box(sphere.V).diagonal();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < sphere.num_vertices(); ++i) {
    const SurfacePoint s = query.closest(sphere.vertex(i));
    expect_valid_bary(s, sphere.num_faces());
    EXPECT_LT((position(sphere, s) - sphere.vertex(i)).norm(), 1e-9 * diag);
  }
  for (int f = 0; f < sphere.num_faces(); ++f) {
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
    const SurfacePoint in{f, Vec3(1.0 - a - b, a, b)};
    const Vec3 p = position(sphere, in);
    const SurfacePoint s = query.closest(p);
    expect_valid_bary(s, sphere.num_faces());
    EXPECT_LT((position(sphere, s) - p).norm(), 1e-9 * diag);
  }
}

TEST(ClosestPoint, PointsOffAPlaneProjectOrthogonally) {
  const TriMesh plane = plane_grid(10);
  const ClosestPointQuery query(plane);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0), z(-2.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(u(rng), u(rng), z(rng));
    const SurfacePoint s = query.closest(p);
    expect_valid_bary(s, plane.num_faces());
    EXPECT_LT((position(plane, s) - Vec3(p.x(), p.y(), 0.0)).norm(), 1e-12);
  }
  // Outside the square: the nearest point of its border.
  const SurfacePoint s = query.closest(Vec3(1.5, 0.5, 0.3));
  EXPECT_LT((position(plane, s) - Vec3(1.0, 0.5, 0.0)).norm(), 1e-12);
  const SurfacePoint c = query.closest(Vec3(-1.0, -2.0, 5.0));
  EXPECT_LT((position(plane, c) - Vec3(0.0, 0.0, 0.0)).norm(), 1e-12);
  expect_valid_bary(c, plane.num_faces());
}

TEST(ClosestPoint, BatchMatchesSingleQueries) {
  const TriMesh sphere = test::octa_sphere(2);
  const ClosestPointQuery query(sphere);
  Eigen::MatrixX3d pts = 1.3 * Eigen::MatrixX3d::Random(200, 3);
  const std::vector<SurfacePoint> batch = query.closest(pts);
  ASSERT_EQ(batch.size(), 200u);
  for (int i = 0; i < 200; ++i) {
    const SurfacePoint s = query.closest(Vec3(pts.row(i).transpose()));
    EXPECT_EQ(batch[i].face, s.face);
    EXPECT_EQ(batch[i].bary, s.bary);
  }
}

TEST(ClosestPoint, ConcurrentQueriesGiveIdenticalResults) {
  const TriMesh sphere = test::octa_sphere(4);
  const ClosestPointQuery query(sphere);
  const Eigen::MatrixX3d pts = 1.5 * Eigen::MatrixX3d::Random(4000, 3);
  const std::vector<SurfacePoint> serial = query.closest(pts);
  std::vector<SurfacePoint> a(pts.rows()), b(pts.rows());
  auto work = [&](std::vector<SurfacePoint>* out) {
    for (Eigen::Index i = 0; i < pts.rows(); ++i)
      (*out)[i] = query.closest(Vec3(pts.row(i).transpose()));
  };
  std::thread t1(work, &a), t2(work, &b);
  t1.join();
  t2.join();
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    ASSERT_EQ(a[i].face, serial[i].face);
    ASSERT_EQ(b[i].face, serial[i].face);
    ASSERT_EQ(a[i].bary, serial[i].bary);
    ASSERT_EQ(b[i].bary, serial[i].bary);
  }
}

TEST(ClosestPoint, SurvivesAMove) {
  const TriMesh plane = plane_grid(4);
  ClosestPointQuery q1(plane);
  ClosestPointQuery q2(std::move(q1));
  const SurfacePoint s = q2.closest(Vec3(0.3, 0.6, 1.0));
  EXPECT_LT((position(plane, s) - Vec3(0.3, 0.6, 0.0)).norm(), 1e-12);
}

TEST(ClosestPoint, InterpolateReproducesLinearFunctions) {
  const TriMesh sphere = test::octa_sphere(3);
  const Vec3 a(0.3, -1.2, 2.5);
  const double b = 0.7;
  Eigen::VectorXd values(sphere.num_vertices());
  for (int i = 0; i < sphere.num_vertices(); ++i) values[i] = a.dot(sphere.vertex(i)) + b;
  const ClosestPointQuery query(sphere);
  const std::vector<SurfacePoint> pts =
      query.closest(Eigen::MatrixX3d(1.2 * Eigen::MatrixX3d::Random(300, 3)));
  const Eigen::VectorXd got = interpolate(sphere, pts, values);
  ASSERT_EQ(got.size(), 300);
  for (int i = 0; i < 300; ++i) EXPECT_NEAR(got[i], a.dot(position(sphere, pts[i])) + b, 1e-12);
  EXPECT_THROW(interpolate(sphere, pts, Eigen::VectorXd::Zero(3)), Error);
}

}  // namespace
}  // namespace ws
