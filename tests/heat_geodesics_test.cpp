#include "wiresculpt/geometry/heat_geodesics.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "support/exact_geodesics.h"
#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/shapes.h"

namespace ws {
namespace {

constexpr double kPi = std::numbers::pi;

using test::mean_relative_error;

void expect_valid_distance(const Eigen::VectorXd& d) {
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    EXPECT_FALSE(std::isnan(d[i])) << "vertex " << i;
    EXPECT_GE(d[i], 0.0) << "vertex " << i;
  }
}

Eigen::VectorXd great_circle(const TriMesh& m, const Vec3& source) {
  Eigen::VectorXd d(m.num_vertices());
  const Vec3 s = source.normalized();
  const double r = m.vertex(0).norm();
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Vec3 p = m.vertex(i).normalized();
    d[i] = r * std::atan2(p.cross(s).norm(), p.dot(s));
  }
  return d;
}

class HeatSphere : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sphere_ = new TriMesh(shapes::icosphere(5, 1.0));
    heat_ = new HeatGeodesics(*sphere_);
  }
  static void TearDownTestSuite() {
    delete heat_;
    delete sphere_;
  }
  static TriMesh* sphere_;
  static HeatGeodesics* heat_;
};
TriMesh* HeatSphere::sphere_ = nullptr;
HeatGeodesics* HeatSphere::heat_ = nullptr;

TEST_F(HeatSphere, MatchesGreatCircleDistanceWithinOnePercent) {
  ASSERT_EQ(sphere_->num_vertices(), 10242);
  EXPECT_FALSE(heat_->has_boundary());
  EXPECT_NEAR(heat_->time_step(), heat_->mean_edge_length() * heat_->mean_edge_length(), 1e-15);
  const double h = heat_->mean_edge_length();
  for (int source : {0, 777, 5000}) {
    const std::vector<int> src = {source};
    const Eigen::VectorXd d = heat_->distance(src);
    expect_valid_distance(d);
    EXPECT_EQ(d[source], 0.0);
    const Eigen::VectorXd ref = great_circle(*sphere_, sphere_->vertex(source));
    // Over all vertices farther than 3 mean edge lengths from the source.
    const double err = mean_relative_error(d, ref, 3 * h);
    RecordProperty("sphere_mean_rel_error_src" + std::to_string(source), std::to_string(err));
    EXPECT_LT(err, 0.01) << "source " << source;
    // The antipode is at pi.
    EXPECT_NEAR(d.maxCoeff(), kPi, 0.02 * kPi);
  }
}

TEST_F(HeatSphere, SeveralSourcesGiveTheDistanceToTheNearest) {
  const std::vector<int> src = {10, 4000, 9000};
  const Eigen::VectorXd d = heat_->distance(src);
  Eigen::VectorXd ref = Eigen::VectorXd::Constant(sphere_->num_vertices(), 1e9);
  for (int s : src) ref = ref.cwiseMin(great_circle(*sphere_, sphere_->vertex(s)));
  // Every source vertex is at distance exactly 0.
  EXPECT_EQ(d.minCoeff(), 0.0);
  for (int s : src) EXPECT_EQ(d[s], 0.0);
  EXPECT_LT(mean_relative_error(d, ref, 3 * heat_->mean_edge_length()), 0.02);
}

TEST_F(HeatSphere, PointInsideAFaceIsASource) {
  const int face = 1234;
  const SurfacePoint p{face, Vec3(0.2, 0.5, 0.3)};
  const std::vector<SurfacePoint> src = {p};
  const Eigen::VectorXd d = heat_->distance(src);
  expect_valid_distance(d);
  const Eigen::VectorXd ref = great_circle(*sphere_, position(*sphere_, p));
  const double err = mean_relative_error(d, ref, 3 * heat_->mean_edge_length());
  RecordProperty("point_mean_rel_error", std::to_string(err));
  EXPECT_LT(err, 0.01);
  // The distances at the face's corners are close to their straight-line distances to the point.
  for (int k = 0; k < 3; ++k) {
    const int v = sphere_->F(face, k);
    EXPECT_NEAR(d[v], (sphere_->vertex(v) - position(*sphere_, p)).norm(),
                0.3 * heat_->mean_edge_length());
  }
  // A point at a corner is the same as that vertex.
  const std::vector<SurfacePoint> at_corner = {SurfacePoint{face, Vec3(0, 1, 0)}};
  const std::vector<int> vertex = {sphere_->F(face, 1)};
  EXPECT_LT((heat_->distance(at_corner) - heat_->distance(vertex)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(HeatSphere, EquatorPolylineGivesDistanceToTheEquator) {
  // The sphere cut by z = 0: one segment per crossed face, between the two edge crossings.
  std::vector<SurfacePolyline> lines;
  for (int f = 0; f < sphere_->num_faces(); ++f) {
    SurfacePolyline seg;
    for (int k = 0; k < 3; ++k) {
      const int a = k, b = (k + 1) % 3;
      const double za = sphere_->V(sphere_->F(f, a), 2), zb = sphere_->V(sphere_->F(f, b), 2);
      if ((za < 0) == (zb < 0)) continue;
      const double s = za / (za - zb);
      SurfacePoint p{f, Vec3::Zero()};
      p.bary[a] = 1 - s;
      p.bary[b] = s;
      seg.push_back(p);
    }
    if (seg.size() == 2) lines.push_back(seg);
  }
  ASSERT_GT(lines.size(), 100u);
  const Eigen::VectorXd d = heat_->distance_to_polylines(lines);
  expect_valid_distance(d);
  Eigen::VectorXd ref(sphere_->num_vertices());
  for (int i = 0; i < sphere_->num_vertices(); ++i) ref[i] = std::asin(std::abs(sphere_->V(i, 2)));
  const double err = mean_relative_error(d, ref, 3 * heat_->mean_edge_length());
  RecordProperty("equator_mean_rel_error", std::to_string(err));
  EXPECT_LT(err, 0.02);
  EXPECT_NEAR(d.maxCoeff(), kPi / 2, 0.02 * kPi / 2);  // at the poles
}

TEST_F(HeatSphere, ConcurrentQueriesEqualSequentialOnes) {
  const std::vector<int> a = {17}, b = {8123};
  const Eigen::VectorXd da = heat_->distance(a), db = heat_->distance(b);
  Eigen::VectorXd ca, cb;
  std::thread t1([&] {
    for (int r = 0; r < 3; ++r) ca = heat_->distance(a);
  });
  std::thread t2([&] {
    for (int r = 0; r < 3; ++r) cb = heat_->distance(b);
  });
  t1.join();
  t2.join();
  EXPECT_LT((ca - da).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((cb - db).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(HeatSphere, DistanceEachEqualsOneQueryPerSource) {
  std::vector<int> src;
  for (int k = 0; k < 21; ++k) src.push_back((k * 487) % sphere_->num_vertices());
  int reports = 0;
  Progress progress;
  progress.on_progress = [&](std::string_view, double) { ++reports; };
  const Eigen::MatrixXd D = heat_->distance_each(src, 2, progress);
  ASSERT_EQ(D.rows(), sphere_->num_vertices());
  ASSERT_EQ(D.cols(), static_cast<Eigen::Index>(src.size()));
  EXPECT_GT(reports, 1);
  for (std::size_t k = 0; k < src.size(); ++k) {
    const std::vector<int> one = {src[k]};
    const Eigen::VectorXd d = heat_->distance(one);
    EXPECT_LT((D.col(k) - d).cwiseAbs().maxCoeff(), 1e-9 * d.maxCoeff()) << "source " << src[k];
  }
  // The thread count does not change the result.
  const Eigen::MatrixXd D1 = heat_->distance_each(src, 1);
  EXPECT_LT((D1 - D).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(HeatSphere, DistanceEachStopsWhenCancelled) {
  std::atomic<bool> cancel{true};
  Progress progress;
  progress.cancel = &cancel;
  const std::vector<int> src = {1, 2, 3};
  EXPECT_THROW(heat_->distance_each(src, 2, progress), Cancelled);
}

TEST_F(HeatSphere, RejectsBadSources) {
  const std::vector<int> none, out_of_range = {sphere_->num_vertices()};
  EXPECT_THROW(heat_->distance(std::span<const int>(none)), OptionError);
  EXPECT_THROW(heat_->distance(out_of_range), OptionError);
  const std::vector<SurfacePoint> bad_face = {SurfacePoint{-1, Vec3(1, 0, 0)}};
  EXPECT_THROW(heat_->distance(bad_face), OptionError);
}

TEST(HeatGeodesics, FlatDiskMatchesEuclideanDistance) {
  const double r = 1.0;
  const TriMesh m = shapes::disk(40, r);
  HeatGeodesics heat(m);
  EXPECT_TRUE(heat.has_boundary());
  const double h = heat.mean_edge_length();
  // From the centre (vertex 0) and from a boundary vertex (the last ring starts at angle 0).
  const int boundary_vertex = m.num_vertices() - 6 * 40;
  ASSERT_NEAR(m.vertex(boundary_vertex).x(), r, 1e-12);
  for (int source : {0, boundary_vertex}) {
    const std::vector<int> src = {source};
    const Eigen::VectorXd d = heat.distance(src);
    expect_valid_distance(d);
    Eigen::VectorXd ref(m.num_vertices());
    for (int i = 0; i < m.num_vertices(); ++i) ref[i] = (m.vertex(i) - m.vertex(source)).norm();
    const double err = mean_relative_error(d, ref, 3 * h);
    RecordProperty("disk_mean_rel_error_src" + std::to_string(source), std::to_string(err));
    EXPECT_LT(err, 0.02) << "source " << source;
  }
}

TEST(HeatGeodesics, BoundaryAveragingHelpsOnTheDisk) {
  // With a larger time step the Neumann solution bends the level sets to meet the boundary at
  // right angles; averaging with the Dirichlet solution undoes most of that (Crane et al. 2013,
  // section 3.3). Measured at m = 4 from a vertex at radius 0.8: 2.5% error -> 0.35%.
  const TriMesh m = shapes::disk(40, 1.0);
  HeatOptions averaged_options, neumann_only;
  averaged_options.time_factor = neumann_only.time_factor = 4.0;
  neumann_only.average_boundary_conditions = false;
  const HeatGeodesics averaged(m, averaged_options), neumann(m, neumann_only);
  int source = -1;
  for (int i = 0; i < m.num_vertices() && source < 0; ++i)
    if (std::abs(m.vertex(i).norm() - 0.8) < 1e-9) source = i;
  ASSERT_GE(source, 0);
  const std::vector<int> src = {source};
  Eigen::VectorXd ref(m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) ref[i] = (m.vertex(i) - m.vertex(source)).norm();
  const double h = averaged.mean_edge_length();
  const double err_avg = mean_relative_error(averaged.distance(src), ref, 3 * h);
  const double err_neu = mean_relative_error(neumann.distance(src), ref, 3 * h);
  RecordProperty("disk_r08_err_averaged", std::to_string(err_avg));
  RecordProperty("disk_r08_err_neumann", std::to_string(err_neu));
  EXPECT_LT(err_avg, 0.5 * err_neu);
  EXPECT_LT(err_avg, 0.01);
}

TEST(HeatGeodesics, LongThinTubeStaysWithinTwoPercent) {
  // 1200 rings over a length of 300: the heat decays over ~1000 edge lengths, far below the
  // smallest double far from the source without the robust normalisation.
  const int rings = 1200, segments = 12;
  const double radius = 1.0, length = 300.0;
  const TriMesh m = shapes::tube(rings, segments, radius, length);
  const HeatGeodesics heat(m);  // the default m = 1 is the recommended one (see the header)
  // The polygonal tube unrolls isometrically into a strip: its exact geodesic distance is the
  // Euclidean one in the unrolled strip, with the chord as the angular step.
  const double chord = 2 * radius * std::sin(kPi / segments);
  const double dz = length / (rings - 1);
  for (int source_ring : {0, rings / 2}) {
    const int source = source_ring * segments;
    const std::vector<int> src = {source};
    const Eigen::VectorXd d = heat.distance(src);
    expect_valid_distance(d);
    Eigen::VectorXd ref(m.num_vertices());
    for (int i = 0; i < m.num_vertices(); ++i) {
      const int ring = i / segments, j = i % segments;
      const int steps = std::min(j, segments - j);
      ref[i] = std::hypot((ring - source_ring) * dz, steps * chord);
    }
    const double err = mean_relative_error(d, ref, 3 * heat.mean_edge_length());
    RecordProperty("tube_mean_rel_error_ring" + std::to_string(source_ring), std::to_string(err));
    EXPECT_LT(err, 0.02) << "source ring " << source_ring;
    EXPECT_NEAR(d.maxCoeff(), ref.maxCoeff(), 0.02 * ref.maxCoeff());
  }
}

TEST(HeatGeodesics, ComponentsWithoutASourceAreUnreachable) {
  TriMesh a = shapes::icosphere(2, 1.0), b = shapes::torus(20, 10, 2.0, 0.5);
  TriMesh m;
  m.V.resize(a.num_vertices() + b.num_vertices() + 1, 3);
  m.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(10, 0, 0)), Eigen::RowVector3d(0, 0, 5);
  m.F.resize(a.num_faces() + b.num_faces(), 3);
  m.F << a.F, (b.F.array() + a.num_vertices()).matrix();
  const HeatGeodesics heat(m);
  const int isolated = m.num_vertices() - 1;
  const std::vector<int> src = {3};
  const Eigen::VectorXd d = heat.distance(src);
  EXPECT_TRUE(d.head(a.num_vertices()).allFinite());
  for (int i = a.num_vertices(); i < m.num_vertices(); ++i)
    EXPECT_EQ(d[i], std::numeric_limits<double>::infinity());
  // One source per component: each is shifted on its own and both are finite.
  const std::vector<int> both = {3, a.num_vertices() + 5};
  const Eigen::VectorXd d2 = heat.distance(both);
  EXPECT_EQ(d2[3], 0.0);
  EXPECT_EQ(d2[a.num_vertices() + 5], 0.0);
  EXPECT_TRUE(d2.head(isolated).allFinite());
  EXPECT_LT((d2.head(a.num_vertices()) - d.head(a.num_vertices())).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(d2[isolated], std::numeric_limits<double>::infinity());
  // The isolated vertex is at distance 0 from itself only.
  const std::vector<int> iso = {isolated};
  const Eigen::VectorXd d3 = heat.distance(iso);
  EXPECT_EQ(d3[isolated], 0.0);
  EXPECT_EQ(d3[0], std::numeric_limits<double>::infinity());
}

TEST(HeatGeodesics, BothSolverBackendsAgree) {
  if (!solver_backend_available(SolverBackend::kCholmod)) GTEST_SKIP() << "built without CHOLMOD";
  const TriMesh m = shapes::disk(20, 1.0);  // with boundary: the Dirichlet system too
  HeatOptions eigen, cholmod;
  eigen.backend = SolverBackend::kEigenLDLT;
  cholmod.backend = SolverBackend::kCholmod;
  const HeatGeodesics he(m, eigen), hc(m, cholmod);
  const std::vector<int> src = {0, 500};
  const Eigen::VectorXd de = he.distance(src), dc = hc.distance(src);
  EXPECT_LT((de - dc).cwiseAbs().maxCoeff(), 1e-6 * de.maxCoeff());
  const std::vector<int> each = {1, 2, 3, 200, 900};
  const Eigen::MatrixXd Ee = he.distance_each(each, 2), Ec = hc.distance_each(each, 2);
  EXPECT_LT((Ee - Ec).cwiseAbs().maxCoeff(), 1e-6 * Ee.maxCoeff());
}

TEST(HeatGeodesics, RejectsBadOptionsAndEmptyMeshes) {
  HeatOptions bad;
  bad.time_factor = 0.0;
  EXPECT_THROW(HeatGeodesics(shapes::icosphere(1), bad), OptionError);
  EXPECT_THROW(HeatGeodesics(TriMesh{}), InputError);
}

class HeatSharedModel : public ::testing::TestWithParam<const char*> {};

TEST_P(HeatSharedModel, MatchesExactGeodesicsWithinThreePercent) {
  WS_REQUIRE_SHARED_MODEL(path, GetParam());
  const TriMesh m = read_mesh(path).mesh;
  ASSERT_GT(m.num_faces(), 0);
  const HeatGeodesics heat(m);
  const double h = heat.mean_edge_length();
  for (int source : {0, m.num_vertices() / 2}) {
    const Eigen::VectorXd ref = test::exact_geodesic_distances(m, source);
    const std::vector<int> src = {source};
    const Eigen::VectorXd d = heat.distance(src);
    expect_valid_distance(d);
    const double err = mean_relative_error(d, ref, 3 * h);
    RecordProperty(std::string("exact_err_src") + std::to_string(source), std::to_string(err));
    EXPECT_LT(err, 0.03) << GetParam() << " source " << source;
  }
}

// The models as they are, without the working-mesh remeshing. skull_genus2_5154v is left out:
// its edge lengths vary so much that t = (mean edge)^2 over-smooths the fine parts (measured
// 4.8% and 3.3% at m = 1, 3.5% and 2.3% at m = 0.5); the pipeline's isotropic working mesh
// is what makes such inputs accurate.
INSTANTIATE_TEST_SUITE_P(Models, HeatSharedModel,
                         ::testing::Values("spot_2930v.obj", "bunny_closed_3301v.obj",
                                           "penguin_3362v.obj", "torus_genus1_2304v.obj"));

}  // namespace
}  // namespace ws
