// Landmark sites (landmarks/landmarks.h): extremities of procedural shapes with known tips (bumpy
// spheres, animals and figures), no crowd on shapes without extremities (sphere, torus), the
// hand-labelled extremities of the shared models, determinism, and the user edits and refusals.
#include "wiresculpt/landmarks/landmarks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/implicit_shapes.h"
#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/repair.h"
#include "wiresculpt/mesh/shapes.h"
#include "wiresculpt/mesh/working_mesh.h"

namespace ws {
namespace {

// An icosphere (unit radius, 10242 vertices) pushed out by smooth Gaussian bumps of height
// `height` and angular width `width` (radians) in the given unit directions. The tips are the
// directions times (1 + height).
TriMesh bumpy_sphere(const std::vector<Vec3>& directions, double height = 0.6,
                     double width = 0.25) {
  TriMesh m = shapes::icosphere(5);
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Vec3 u = m.vertex(i).normalized();
    double r = 1.0;
    for (const Vec3& d : directions) {
      const double angle = std::acos(std::clamp(u.dot(d), -1.0, 1.0));
      r += height * std::exp(-angle * angle / (2.0 * width * width));
    }
    m.V.row(i) = (r * u).transpose();
  }
  return m;
}

std::vector<Vec3> bump_directions(int n) {
  std::vector<Vec3> d;
  if (n == 3) {
    for (int k = 0; k < 3; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 3.0 + 0.1;
      d.emplace_back(std::cos(a), std::sin(a), 0.0);
    }
  } else if (n == 4) {  // tetrahedron, turned off the icosphere's symmetry axes
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitX()))
            .toRotationMatrix();
    for (const Vec3& v : {Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)})
      d.push_back(R * v.normalized());
  } else {  // octahedron
    for (int a = 0; a < 3; ++a)
      for (double s : {1.0, -1.0}) d.push_back(s * Vec3::Unit(a));
  }
  return d;
}

double distance_to_nearest_site(const LandmarkSet& set, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Landmark& l : set.sites) best = std::min(best, (l.position - p).norm());
  return best;
}

std::vector<int> site_vertices(const LandmarkSet& set) {
  std::vector<int> v;
  for (const Landmark& l : set.sites) v.push_back(l.vertex);
  return v;
}

class BumpySphere : public ::testing::TestWithParam<int> {};

TEST_P(BumpySphere, SitesAreExactlyTheBumpTips) {
  const int n = GetParam();
  const std::vector<Vec3> dirs = bump_directions(n);
  const TriMesh mesh = bumpy_sphere(dirs);
  const double h = mean_edge_length(mesh);
  const LandmarkSet set = detect_landmarks(mesh);
  ASSERT_EQ(set.sites.size(), static_cast<std::size_t>(n));
  // Tolerance: 2.5 mean edge lengths. The field's maximum on a smooth round bump can sit a
  // couple of edges off the geometric tip, where the samples around the bump are uneven
  // (measured: up to 2.3 edge lengths for N = 3).
  for (const Vec3& d : dirs) {
    const Vec3 tip = 1.6 * d;
    EXPECT_LT(distance_to_nearest_site(set, tip), 2.5 * h) << "tip " << tip.transpose();
  }
  for (const Landmark& l : set.sites) {
    EXPECT_FALSE(l.user_added);
    EXPECT_GT(l.prominence, 0.0);  // found as extremities, not as fill-ins
    EXPECT_EQ(l.position, mesh.vertex(l.vertex));
  }
}

INSTANTIATE_TEST_SUITE_P(Landmarks, BumpySphere, ::testing::Values(3, 4, 6));

TEST(Landmarks, PlainSphereHasNoExtremitiesOnlyFillIns) {
  const TriMesh mesh = shapes::icosphere(5);
  // The field is constant on a sphere up to discretisation: nothing stands out.
  LandmarkOptions none;
  none.min_count = 0;
  EXPECT_TRUE(detect_landmarks(mesh, none).sites.empty());
  // With the default min_count = 2 the fill-ins are two farthest points: antipodal.
  const LandmarkSet set = detect_landmarks(mesh);
  ASSERT_EQ(set.sites.size(), 2u);
  EXPECT_EQ(set.sites[0].prominence, 0.0);
  EXPECT_EQ(set.sites[1].prominence, 0.0);
  // Antipodal within 3 mean edge lengths.
  EXPECT_LT((set.sites[0].position + set.sites[1].position).norm(), 3.0 * mean_edge_length(mesh));
}

TEST(Landmarks, ExtremityFieldIsNearlyConstantOnASphere) {
  const TriMesh mesh = shapes::icosphere(4);
  const HeatGeodesics heat(mesh);
  const Eigen::VectorXd f = extremity_field(heat, 12);
  ASSERT_EQ(f.size(), mesh.num_vertices());
  // The mean distance to well-spread samples on a unit sphere is about pi/2; its variation is
  // a small fraction of that (5% allowed), far below the variation on a bumpy sphere.
  EXPECT_NEAR(f.mean(), std::numbers::pi / 2.0, 0.1);
  EXPECT_LT((f.maxCoeff() - f.minCoeff()) / f.mean(), 0.05);
}

TEST(Landmarks, EllipsoidSitesAreTheEndsOfTheLongAxis) {
  TriMesh mesh = shapes::icosphere(5);
  mesh.V.col(0) *= 2.0;  // semi-axes 2, 1, 1
  const double h = mean_edge_length(mesh);
  const auto expect_ends = [&](const LandmarkSet& set) {
    ASSERT_EQ(set.sites.size(), 2u);
    EXPECT_LT(distance_to_nearest_site(set, Vec3(2, 0, 0)), 2.0 * h);
    EXPECT_LT(distance_to_nearest_site(set, Vec3(-2, 0, 0)), 2.0 * h);
  };
  // The ends of a 2:1 ellipsoid are blunt: their prominence (about 0.045) and the drop to their
  // ball's rim (about 0.026) are below the default max_val, and the surface within the ball
  // turns by less than a tenth of a cap (about 0.08), so with the defaults they come in as the
  // farthest-point fill-ins, which are the ends of the long axis as well.
  expect_ends(detect_landmarks(mesh));
  // A lower threshold finds them as extremities. Their drop to the rim is 0.017-0.026 depending
  // on the last bits of the field (the farthest-point samples of a symmetric shape break ties by
  // rounding; it differs between the reference BLAS and OpenBLAS), so the threshold is well
  // below that.
  LandmarkOptions options;
  options.min_count = 0;
  options.max_val = 0.01;
  const LandmarkSet detected = detect_landmarks(mesh, options);
  expect_ends(detected);
  for (const Landmark& l : detected.sites) EXPECT_GT(l.prominence, 0.01);
}

TEST(Landmarks, ConcaveCandidatesAreSkipped) {
  // Reversing every face turns the normals inward, so every bump tip reads as concave.
  TriMesh mesh = bumpy_sphere(bump_directions(4));
  mesh.F.col(1).swap(mesh.F.col(2));
  LandmarkOptions options;
  options.min_count = 0;
  EXPECT_TRUE(detect_landmarks(mesh, options).sites.empty());
  options.concavity_filter = false;
  EXPECT_EQ(detect_landmarks(mesh, options).sites.size(), 4u);
  // A generous threshold tolerates the (inverted) curvature of the tips again.
  options.concavity_filter = true;
  options.concavity_threshold = 100.0;
  EXPECT_EQ(detect_landmarks(mesh, options).sites.size(), 4u);
}

TEST(Landmarks, MinAndMaxCount) {
  const TriMesh mesh = bumpy_sphere(bump_directions(6));
  const double diag = bounding_box(mesh.V).diagonal();
  LandmarkOptions options;
  options.max_count = 4;
  const LandmarkSet capped = detect_landmarks(mesh, options);
  EXPECT_EQ(capped.sites.size(), 4u);

  // Fill-ins after the three tips of a three-bump sphere: prominence 0, and no closer than
  // `proximity` to anything already chosen.
  const TriMesh three = bumpy_sphere(bump_directions(3));
  options = {};
  options.min_count = 5;
  const LandmarkSet filled = detect_landmarks(three, options);
  ASSERT_EQ(filled.sites.size(), 5u);
  for (int i = 0; i < 3; ++i) EXPECT_GT(filled.sites[i].prominence, 0.0);
  for (int i = 3; i < 5; ++i) {
    EXPECT_EQ(filled.sites[i].prominence, 0.0);
    for (int j = 0; j < i; ++j)
      EXPECT_GT((filled.sites[i].position - filled.sites[j].position).norm(),
                options.proximity * diag * 0.5);
  }
}

TEST(Landmarks, ProximityMergesNearbyTips) {
  // Two bumps 0.5 rad apart (tips about 0.8 apart, diag about 3.8): a proximity above their
  // distance keeps only one of them.
  const std::vector<Vec3> dirs = {Vec3(1, 0, 0), Vec3(std::cos(0.5), std::sin(0.5), 0),
                                  Vec3(-1, 0, 0)};
  const TriMesh mesh = bumpy_sphere(dirs, 0.6, 0.12);
  LandmarkOptions options;
  options.min_count = 0;
  EXPECT_EQ(detect_landmarks(mesh, options).sites.size(), 3u);
  options.proximity = 0.3;
  EXPECT_EQ(detect_landmarks(mesh, options).sites.size(), 2u);
}

TEST(Landmarks, SharedSolverReportsProgressAndCancels) {
  const TriMesh mesh = bumpy_sphere(bump_directions(3));
  const HeatGeodesics heat(mesh);
  std::vector<double> fractions;
  Progress progress;
  progress.on_progress = [&](std::string_view stage, double fraction) {
    EXPECT_EQ(stage, "landmarks");
    fractions.push_back(fraction);
  };
  const LandmarkSet shared = detect_landmarks(mesh, {}, progress, &heat);
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_EQ(fractions.back(), 1.0);
  EXPECT_EQ(site_vertices(shared), site_vertices(detect_landmarks(mesh)));

  std::atomic<bool> cancel{true};
  Progress cancelled;
  cancelled.cancel = &cancel;
  EXPECT_THROW(detect_landmarks(mesh, {}, cancelled, &heat), Cancelled);

  const TriMesh other = shapes::icosphere(3);
  EXPECT_THROW(detect_landmarks(other, {}, {}, &heat), OptionError);
}

TEST(Landmarks, InvalidOptionsAreRefusedByName) {
  const TriMesh mesh = shapes::icosphere(2);
  const auto expect_refused = [&](LandmarkOptions o, const std::string& name) {
    try {
      detect_landmarks(mesh, o);
      ADD_FAILURE() << name << " accepted";
    } catch (const OptionError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  LandmarkOptions o;
  o.proximity = 0.0;
  expect_refused(o, "proximity");
  o = {};
  o.proximity = std::nan("");
  expect_refused(o, "proximity");
  o = {};
  o.neighbourhood = -0.1;
  expect_refused(o, "neighbourhood");
  o = {};
  o.max_val = 1.0;
  expect_refused(o, "max_val");
  o = {};
  o.concavity_threshold = -1.0;
  expect_refused(o, "concavity_threshold");
  o = {};
  o.max_count = 0;
  expect_refused(o, "max_count");
  o = {};
  o.min_count = o.max_count + 1;
  expect_refused(o, "min_count");
  o = {};
  o.field_samples = 1;
  expect_refused(o, "field_samples");
  EXPECT_THROW(detect_landmarks(TriMesh{}), InputError);
}

TEST(Landmarks, AddSiteSnapsToTheNearestSurfaceVertex) {
  const TriMesh mesh = shapes::icosphere(3);
  LandmarkSet set;
  // A point far outside: its closest surface point is on the ray, near (0.6, 0.8, 0).
  const Vec3 point(1.8, 2.4, 0.0);
  set = add_site(set, mesh, point);
  ASSERT_EQ(set.sites.size(), 1u);
  int nearest = 0;
  for (int i = 1; i < mesh.num_vertices(); ++i)
    if ((mesh.vertex(i) - Vec3(0.6, 0.8, 0)).norm() <
        (mesh.vertex(nearest) - Vec3(0.6, 0.8, 0)).norm())
      nearest = i;
  EXPECT_EQ(set.sites[0].vertex, nearest);
  EXPECT_TRUE(set.sites[0].user_added);
  EXPECT_EQ(set.sites[0].position, mesh.vertex(nearest));
  // The same place again leaves the set as it is.
  EXPECT_EQ(add_site(set, mesh, Vec3(0.6, 0.8, 0.0)).sites.size(), 1u);
  EXPECT_THROW(add_site_at_vertex(set, mesh, mesh.num_vertices()), OptionError);
  EXPECT_THROW(add_site(set, mesh, Vec3(std::nan(""), 0, 0)), OptionError);
  EXPECT_EQ(add_site_at_vertex(set, mesh, 5).sites.back().vertex, 5);
}

TEST(Landmarks, RemoveSiteRefusesAnIndexOutOfRange) {
  LandmarkSet set;
  for (int i = 0; i < 5; ++i) set.sites.push_back(Landmark{i, Vec3(i, 0, 0), false, 0.0});
  const LandmarkSet removed = remove_site(set, 1);
  EXPECT_EQ(site_vertices(removed), (std::vector<int>{0, 2, 3, 4}));
  try {
    remove_site(set, 7);
    ADD_FAILURE() << "index 7 accepted";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "site index 7 is out of range: there are 5 sites (0-4)");
  }
  EXPECT_THROW(remove_site(set, -1), OptionError);
  EXPECT_THROW(remove_site(LandmarkSet{}, 0), OptionError);
}

TEST(Landmarks, ApplyEditsRemovesByOriginalIndexThenAdds) {
  const TriMesh mesh = shapes::icosphere(3);
  LandmarkSet set;
  for (int v : {10, 20, 30, 40}) set = add_site_at_vertex(set, mesh, v);
  LandmarkEdits edits;
  edits.remove = {3, 0};  // indices into the set as given, in any order
  edits.add = {Vec3(0, 0, 5)};
  const LandmarkSet edited = apply_edits(set, mesh, edits);
  ASSERT_EQ(edited.sites.size(), 3u);
  EXPECT_EQ(edited.sites[0].vertex, 20);
  EXPECT_EQ(edited.sites[1].vertex, 30);
  EXPECT_NEAR(edited.sites[2].position.z(), 1.0, 0.05);  // snapped to the north pole area
  edits.remove = {1, 1};
  EXPECT_THROW(apply_edits(set, mesh, edits), OptionError);
  edits.remove = {4};
  EXPECT_THROW(apply_edits(set, mesh, edits), OptionError);
}

// ---- Shapes without extremities ------------------------------------------------------------

// A torus has no extremities: its extremity field is a ridge along the outer equator, whose
// ripples (left by the field's finite samples) are ball maxima that neither fall away on every
// side nor cap the surface. Bound: at most 4 detected sites. Measured: none on the shared torus
// and on a thin one (8 before the ridge test), 4 on a fat one (as before), where the farthest
// points of samples that mirror each other meet on the torus's equator, as a blunt end's would.
TEST(Landmarks, TorusHasNoCrowdOfSites) {
  constexpr std::size_t kAtMost = 4;
  LandmarkOptions none;
  none.min_count = 0;
  for (const auto& [R, r] : {std::pair{1.0, 0.25}, std::pair{1.0, 0.5}}) {
    const TriMesh mesh = shapes::torus(160, static_cast<int>(160 * r), R, r);
    EXPECT_LE(detect_landmarks(mesh, none).sites.size(), kAtMost) << "torus " << R << ", " << r;
  }
  WS_REQUIRE_SHARED_MODEL(path, "torus_genus1_2304v.obj");
  const ReadResult read = read_mesh(path);
  const TriMesh working = make_working_mesh(repair_mesh(read.mesh, path.string()).mesh).mesh;
  EXPECT_LE(detect_landmarks(working, none).sites.size(), kAtMost);
}

// ---- Procedural animals ----------------------------------------------------------------------

struct AnimalCase {
  std::string name;
  test::ImplicitShape shape;
  double cell;  // marching-tetrahedra cell, model units
};

class LandmarksAnimals : public ::testing::TestWithParam<int> {
 public:
  static std::vector<AnimalCase> cases() {
    return {{"quadruped", test::quadruped(0.12), 0.02},
            {"quadruped with thin legs", test::quadruped(0.04), 0.012},
            {"quadruped with short ears", test::quadruped(0.12, 0.1), 0.02},
            {"standing figure", test::standing_figure(0.08), 0.02},
            {"standing figure, thin arms near the hips", test::standing_figure(0.04, 0.04), 0.015},
            {"sitting animal", test::sitting_animal(0.18), 0.02},
            {"sitting animal with short ears", test::sitting_animal(0.1), 0.02},
            {"fish", test::fish(), 0.02}};
  }
};

// Every tip of the shape's legs, ears, tails, hands, feet, fins has a site within 8% of the
// diagonal, and there is no crowd of others (at most 5 more sites than tips).
TEST_P(LandmarksAnimals, EveryTipHasASite) {
  const AnimalCase c = cases()[GetParam()];
  const TriMesh mesh = test::mesh_implicit(c.shape, c.cell);
  const double diag = bounding_box(mesh.V).diagonal();
  const LandmarkSet set = detect_landmarks(mesh);
  for (const auto& [tip, p] : c.shape.tips)
    EXPECT_LT(distance_to_nearest_site(set, p), 0.08 * diag) << c.name << ": " << tip;
  EXPECT_LE(set.sites.size(), c.shape.tips.size() + 5) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Landmarks, LandmarksAnimals,
                         ::testing::Range(0, static_cast<int>(LandmarksAnimals::cases().size())));

// ---- Shared models ---------------------------------------------------------------------------

// The extremities labelled by hand on the shared models (tests/data/extremities.txt, which says
// how they were labelled): model file, label, kind (tip or part), position.
struct Label {
  std::string model, name, kind;
  Vec3 position = Vec3::Zero();
};

std::vector<Label> read_labels() {
  std::ifstream in(std::filesystem::path(WS_TEST_DATA_DIR) / "extremities.txt");
  std::vector<Label> labels;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Label l;
    fields >> l.model >> l.name >> l.kind >> l.position.x() >> l.position.y() >> l.position.z();
    if (fields) labels.push_back(l);
  }
  return labels;
}

class LandmarksLabelled : public ::testing::TestWithParam<const char*> {};

// Every labelled tip has a site within 8% of the bounding-box diagonal (parts without a tip are
// not required, see the data file); there is no crowd of other sites (at most 5 more than
// labels); the detection is deterministic.
TEST_P(LandmarksLabelled, EveryLabelledTipHasASite) {
  const std::string file = GetParam();
  WS_REQUIRE_SHARED_MODEL(path, file);
  std::vector<Label> labels = read_labels();
  std::erase_if(labels, [&](const Label& l) { return l.model != file; });
  ASSERT_FALSE(labels.empty()) << "no labels for " << file;
  const ReadResult read = read_mesh(path);
  const TriMesh mesh = make_working_mesh(repair_mesh(read.mesh, path.string()).mesh).mesh;
  const double diag = bounding_box(mesh.V).diagonal();
  const HeatGeodesics heat(mesh);
  const LandmarkSet set = detect_landmarks(mesh, {}, {}, &heat);
  std::string sites;
  for (const Landmark& l : set.sites)
    sites += "\n  " + std::to_string(l.vertex) + ": " + std::to_string(l.position.x()) + " " +
             std::to_string(l.position.y()) + " " + std::to_string(l.position.z());
  for (const Label& l : labels)
    if (l.kind == "tip")
      EXPECT_LT(distance_to_nearest_site(set, l.position), 0.08 * diag)
          << file << ": no site near the " << l.name << " at " << l.position.transpose()
          << "; sites:" << sites;
  EXPECT_LE(set.sites.size(), labels.size() + 5) << file << sites;
  EXPECT_EQ(site_vertices(detect_landmarks(mesh, {}, {}, &heat)), site_vertices(set)) << file;
}

INSTANTIATE_TEST_SUITE_P(Landmarks, LandmarksLabelled,
                         ::testing::Values("spot_2930v.obj", "spot_low_829v.obj", "cat_7949v.obj",
                                           "bunny_closed_3301v.obj",
                                           "stanford_bunny_open_35947v.obj", "penguin_3362v.obj",
                                           "skull_genus2_5154v.obj", "blub_fish_10786v.obj",
                                           "nefertiti_49971v.obj"));

}  // namespace
}  // namespace ws
