#include "wiresculpt/geometry/intrinsic_delaunay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "support/exact_geodesics.h"
#include "support/models.h"
#include "support/shapes.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/geometry/operators.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/shapes.h"
#include "wiresculpt/pipeline/model.h"
#include "wiresculpt/pipeline/params.h"

namespace ws {
namespace {

using test::mean_relative_error;


double heat_error(const TriMesh& m, HeatTriangulation tri, int source, const Eigen::VectorXd& ref,
                  double min_ref) {
  HeatOptions o;
  o.triangulation = tri;
  const HeatGeodesics heat(m, o);
  EXPECT_EQ(heat.intrinsic(), tri == HeatTriangulation::kIntrinsicDelaunay);
  const std::vector<int> src = {source};
  const Eigen::VectorXd d = heat.distance(src);
  for (Eigen::Index i = 0; i < d.size(); ++i) EXPECT_TRUE(d[i] >= 0.0 && std::isfinite(d[i]));
  return mean_relative_error(d, ref, min_ref);
}

// A kite whose diagonal a-b has two obtuse opposite angles: one flip replaces it by c-d, whose
// intrinsic length is the planar distance between c and d.
TEST(IntrinsicDelaunay, FlipsANonDelaunayDiagonal) {
  const TriMesh m = test::make_mesh({{0, 0, 0}, {2, 0, 0}, {1, 0.2, 0}, {1, -0.2, 0}},
                                    {{0, 1, 2}, {1, 0, 3}});
  EXPECT_DOUBLE_EQ(non_delaunay_edge_share(m), 1.0);
  IntrinsicOptions o;
  o.mollify = 0.0;
  const IntrinsicTriangulation t = intrinsic_delaunay(m, o);
  EXPECT_EQ(t.flips, 1);
  EXPECT_TRUE(t.converged);
  bool found = false;
  for (int f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = t.F(f, k), b = t.F(f, (k + 1) % 3);
      EXPECT_FALSE((a == 0 && b == 1) || (a == 1 && b == 0)) << "the old diagonal is still there";
      if ((a == 2 && b == 3) || (a == 3 && b == 2)) {
        found = true;
        EXPECT_NEAR(t.length(f, k), 0.4, 1e-12);
      }
    }
  EXPECT_TRUE(found);
  EXPECT_GE(min_cotan_weight(t), 0.0);
  // Same total area, and each new face has the planar area of its triangle (2 * 0.4 / 2 / 2).
  EXPECT_NEAR(lumped_mass_diagonal(t).sum(), surface_area(m), 1e-12);
  EXPECT_NEAR(lumped_mass_diagonal(t)[0], 0.2 / 3.0, 1e-12);
}

// A collinear (zero-area) face: mollification makes every triangle inequality hold with the
// margin, and the heat method on it stays finite.
TEST(IntrinsicDelaunay, MollificationOpensDegenerateFaces) {
  // A unit square split at its bottom edge's midpoint, plus a face with three collinear corners.
  const TriMesh m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0, 0}},
                                    {{0, 4, 3}, {4, 1, 2}, {4, 2, 3}, {0, 1, 4}});
  const IntrinsicTriangulation t = intrinsic_delaunay(m);
  // The collinear face has l_j + l_k - l_i = 0, so delta is the whole margin, eps times the mean
  // input edge length (between 0.5 and sqrt(2) here).
  EXPECT_GT(t.mollify_delta, IntrinsicOptions{}.mollify * 0.5);
  EXPECT_LT(t.mollify_delta, IntrinsicOptions{}.mollify * 1.5);
  for (int f = 0; f < t.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_GT(t.length(f, (k + 1) % 3) + t.length(f, (k + 2) % 3) - t.length(f, k), 0.0);
  EXPECT_GT(lumped_mass_diagonal(t).minCoeff(), 0.0);
  HeatOptions o;
  o.triangulation = HeatTriangulation::kIntrinsicDelaunay;
  const std::vector<int> src = {3};
  const Eigen::VectorXd d = HeatGeodesics(m, o).distance(src);
  EXPECT_TRUE(d.allFinite());
  EXPECT_EQ(d[3], 0.0);
  EXPECT_GT(d[2], 0.5);  // 1 exactly; the heat method on five vertices is coarse
  EXPECT_LT(d[2], 1.5);
  const SparseMatrix L = cotan_laplacian(t);
  EXPECT_TRUE(Eigen::MatrixXd(L).allFinite());
}

// Needles: a sphere tessellated with thousands of slivers (edges split near their ends) and then
// scrambled by random flips into needles and caps, a quarter of its edges not Delaunay. The intrinsic Delaunay triangulation
// has only non-negative cotan weights, the area it gives each vertex sums to the surface's, and
// the heat method on it matches exact geodesics to 1.5% where the plain cotan heat method on the
// same mesh is an order of magnitude worse.
class NeedleSphere : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new TriMesh(
        test::flipped_mesh(test::needle_mesh(shapes::icosphere(4), 3000, 7, 0.05), 20000, 7));
    ref_ = new Eigen::VectorXd(test::exact_geodesic_distances(*mesh_, 0));
  }
  static void TearDownTestSuite() {
    delete ref_;
    delete mesh_;
  }
  static TriMesh* mesh_;
  static Eigen::VectorXd* ref_;
};
TriMesh* NeedleSphere::mesh_ = nullptr;
Eigen::VectorXd* NeedleSphere::ref_ = nullptr;

TEST_F(NeedleSphere, IsBadlyShaped) {
  EXPECT_GT(non_delaunay_edge_share(*mesh_), 0.1);
  EXPECT_LT(non_delaunay_edge_share(shapes::icosphere(3)), kAutoIntrinsicShare);
  // kAuto picks the intrinsic triangulation here, and not on the clean sphere; the default
  // (kExtrinsic) never does.
  HeatOptions o;
  o.triangulation = HeatTriangulation::kAuto;
  EXPECT_TRUE(HeatGeodesics(*mesh_, o).intrinsic());
  EXPECT_FALSE(HeatGeodesics(shapes::icosphere(3), o).intrinsic());
  EXPECT_FALSE(HeatGeodesics(*mesh_).intrinsic());
}

TEST_F(NeedleSphere, FlipsToNonNegativeWeightsKeepingTheArea) {
  IntrinsicOptions no_mollification;
  no_mollification.mollify = 0.0;  // which would add a little area
  const IntrinsicTriangulation t = intrinsic_delaunay(*mesh_, no_mollification);
  EXPECT_TRUE(t.converged);
  EXPECT_GT(t.flips, 1000);
  EXPECT_GE(min_cotan_weight(t), -1e-8);
  const SparseMatrix L = cotan_laplacian(t);
  double most_positive_off_diagonal = -1.0;
  for (int j = 0; j < L.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(L, j); it; ++it)
      if (it.row() != it.col()) most_positive_off_diagonal = std::max(most_positive_off_diagonal, it.value());
  EXPECT_LE(most_positive_off_diagonal, 1e-8);  // L_ij = -(cot a + cot b) / 2 <= 0
  const SparseMatrix L0 = cotan_laplacian(*mesh_);
  double worst_extrinsic = 0.0;
  for (int j = 0; j < L0.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(L0, j); it; ++it)
      if (it.row() != it.col()) worst_extrinsic = std::max(worst_extrinsic, it.value());
  EXPECT_GT(worst_extrinsic, 1.0);  // the input's own Laplacian has large negative weights
  EXPECT_NEAR(lumped_mass_diagonal(t).sum(), surface_area(*mesh_), 1e-9 * surface_area(*mesh_));
  // The Laplacian still annihilates constants.
  EXPECT_LT((L * Eigen::VectorXd::Ones(mesh_->num_vertices())).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(NeedleSphere, IntrinsicHeatMatchesExactGeodesicsAndBeatsThePlainMethod) {
  const double h = HeatGeodesics(*mesh_, {}).mean_edge_length();
  const double intrinsic =
      heat_error(*mesh_, HeatTriangulation::kIntrinsicDelaunay, 0, *ref_, 3 * h);
  const double plain = heat_error(*mesh_, HeatTriangulation::kExtrinsic, 0, *ref_, 3 * h);
  RecordProperty("intrinsic_err", std::to_string(intrinsic));
  RecordProperty("plain_err", std::to_string(plain));
  EXPECT_LT(intrinsic, 0.015);
  EXPECT_GT(plain, 0.1);  // measured 26%
  EXPECT_GT(plain, 5.0 * intrinsic);
}

// The shared models as they are (what `--no-remesh` uses): within 1.5% of exact geodesics with
// the intrinsic triangulation, from two sources each.
class IntrinsicSharedModel
    : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(IntrinsicSharedModel, MatchesExactGeodesicsAtLeastAsWellAsThePlainMethod) {
  const auto [name, bound] = GetParam();
  WS_REQUIRE_SHARED_MODEL(path, name);
  const TriMesh m = read_mesh(path).mesh;
  HeatOptions o;
  o.triangulation = HeatTriangulation::kIntrinsicDelaunay;
  const HeatGeodesics heat(m, o);
  ASSERT_TRUE(heat.intrinsic());
  o.triangulation = HeatTriangulation::kExtrinsic;
  const HeatGeodesics plain(m, o);
  for (int source : {0, m.num_vertices() / 2}) {
    const Eigen::VectorXd ref = test::exact_geodesic_distances(m, source);
    const std::vector<int> src = {source};
    const double err = mean_relative_error(heat.distance(src), ref, 3 * heat.mean_edge_length());
    const double err_plain =
        mean_relative_error(plain.distance(src), ref, 3 * heat.mean_edge_length());
    RecordProperty(std::string("intrinsic_err_src") + std::to_string(source), std::to_string(err));
    RecordProperty(std::string("plain_err_src") + std::to_string(source), std::to_string(err_plain));
    EXPECT_LT(err, bound) << name << " source " << source;
    EXPECT_LT(err, err_plain + 0.002) << name << " source " << source;
  }
}

// Bounds: 1.5% on the models of 8k vertices and more; on the coarse ones (under 6k vertices) the
// error is that of the resolution, not of the triangles' shape (the plain method on the same mesh
// is no better, measured 1.2-2.6%), so they are held to 3% and to the plain method's error.
INSTANTIATE_TEST_SUITE_P(
    Models, IntrinsicSharedModel,
    ::testing::Values(std::pair{"cat_7949v.obj", 0.015}, std::pair{"blub_fish_10786v.obj", 0.015},
                      std::pair{"spot_2930v.obj", 0.03}, std::pair{"bunny_closed_3301v.obj", 0.03},
                      std::pair{"penguin_3362v.obj", 0.03}, std::pair{"torus_genus1_2304v.obj", 0.03}));

// The coarse models, as `--no-remesh` solves them (GenerateParams::heat_options): on the 1-to-4
// split of their triangles (twice, for these 2-3k-vertex models), read back at their vertices.
// Within 1.5% of the exact geodesics (measured 0.6-1.43%), and closer than without the split
// (1.2-2.1%).
class RefinedSharedModel : public ::testing::TestWithParam<const char*> {};

TEST_P(RefinedSharedModel, MatchesExactGeodesicsWithinOnePointFivePercent) {
  WS_REQUIRE_SHARED_MODEL(path, GetParam());
  const TriMesh m = read_mesh(path).mesh;
  GenerateParams params;
  params.model.working.remesh = false;
  HeatOptions o = params.heat_options();
  ASSERT_GT(o.refine_below, m.num_vertices());
  const HeatGeodesics refined(m, o);
  ASSERT_TRUE(refined.refined());
  EXPECT_EQ(refined.mesh().num_vertices(), m.num_vertices());
  o.refine_below = 0;
  const HeatGeodesics plain(m, o);
  ASSERT_FALSE(plain.refined());
  // Errors are measured beyond 3 edge lengths of the input, as in the test above.
  const double near = 3 * plain.mean_edge_length();
  for (int source : {0, m.num_vertices() / 2}) {
    const Eigen::VectorXd ref = test::exact_geodesic_distances(m, source);
    const std::vector<int> src = {source};
    const Eigen::VectorXd d = refined.distance(src);
    ASSERT_EQ(d.size(), m.num_vertices());
    EXPECT_EQ(d[source], 0.0);
    const double err = mean_relative_error(d, ref, near);
    const double err_plain = mean_relative_error(plain.distance(src), ref, near);
    RecordProperty("err_src" + std::to_string(source), std::to_string(err));
    EXPECT_LT(err, 0.015) << GetParam() << " source " << source;
    EXPECT_LT(err, err_plain) << GetParam() << " source " << source;
    // The batched solve gives the same field.
    const Eigen::MatrixXd each = refined.distance_each(std::span<const int>(src), 1);
    ASSERT_EQ(each.rows(), m.num_vertices());
    EXPECT_LT((each.col(0) - d).cwiseAbs().maxCoeff(), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, RefinedSharedModel,
                         ::testing::Values("spot_2930v.obj", "bunny_closed_3301v.obj",
                                           "penguin_3362v.obj", "torus_genus1_2304v.obj"));

// Sources inside faces land on the right faces of the split: a point at a corner, at an edge's
// midpoint and inside each of the four sub-faces gives the distance the unsplit solver gives
// (within the resolution) and 0 nearest to it.
TEST(RefinedHeat, PointSourcesMapOntoTheSplitFaces) {
  const TriMesh sphere = test::octa_sphere(3);  // 258 vertices
  HeatOptions o;
  o.refine_below = 1000;
  const HeatGeodesics refined(sphere, o);
  ASSERT_TRUE(refined.refined());
  o.refine_below = 0;
  const HeatGeodesics plain(sphere, o);
  const int f = 17;
  for (const Vec3& b : {Vec3(1, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.7, 0.2, 0.1), Vec3(0.1, 0.8, 0.1),
                        Vec3(0.15, 0.15, 0.7), Vec3(0.3, 0.35, 0.35)}) {
    const std::vector<SurfacePoint> src = {SurfacePoint{f, b}};
    const Vec3 x = position(sphere, src[0]).normalized();
    const Eigen::VectorXd d = refined.distance(std::span<const SurfacePoint>(src));
    ASSERT_EQ(d.size(), sphere.num_vertices());
    double err = 0.0;
    int n = 0;
    for (int v = 0; v < sphere.num_vertices(); ++v) {
      const double exact = std::acos(std::clamp(sphere.vertex(v).normalized().dot(x), -1.0, 1.0));
      if (exact < 0.3) continue;
      err += std::abs(d[v] - exact) / exact;
      ++n;
    }
    EXPECT_LT(err / n, 0.02) << b.transpose();
    const Eigen::VectorXd p = plain.distance(std::span<const SurfacePoint>(src));
    EXPECT_LT((d - p).cwiseAbs().maxCoeff(), 0.1) << b.transpose();
  }
  // Out-of-range sources are refused as without the split.
  const std::vector<SurfacePoint> bad = {SurfacePoint{sphere.num_faces(), Vec3(1, 0, 0)}};
  EXPECT_THROW(refined.distance(std::span<const SurfacePoint>(bad)), OptionError);
  const std::vector<int> bad_v = {sphere.num_vertices()};
  EXPECT_THROW(refined.distance(std::span<const int>(bad_v)), OptionError);
}

// kAuto's measure stays under its threshold on the isotropic working meshes, so the default
// pipeline keeps the working mesh's own triangles (and its wires as they were); `--no-remesh`
// asks for the intrinsic triangulation explicitly.
class AutoTriangulation : public ::testing::TestWithParam<const char*> {};

TEST_P(AutoTriangulation, SeparatesRawModelsFromWorkingMeshes) {
  WS_REQUIRE_SHARED_MODEL(path, GetParam());
  ModelOptions o;
  o.map_input_vertices = false;
  const Model model = load_model(path, o);
  const double raw = non_delaunay_edge_share(model.repaired.mesh);
  const double working = non_delaunay_edge_share(model.working.mesh);
  RecordProperty("raw_share", std::to_string(raw));
  RecordProperty("working_share", std::to_string(working));
  EXPECT_LT(working, kAutoIntrinsicShare) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Models, AutoTriangulation,
                         ::testing::Values("spot_2930v.obj", "cat_7949v.obj",
                                           "skull_genus2_5154v.obj", "torus_genus1_2304v.obj"));

}  // namespace
}  // namespace ws
