// The ranking energies (rank/energy.h) against their own claims: E_c about 0 for a wire along the
// feature lines and about 1 for a wire unrelated to them, E_r 0 for a wire that never repeats
// itself (as one piece; the joints between pieces add a floor, measured here), growing with the
// share of it that is doubled and 1 for a wire entirely doubled on itself; the same values
// whatever the model's size. On a sphere, whose geodesic distances are known, and on Spot with
// the feature stage's own lines.
#include "wiresculpt/rank/energy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "support/models.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/geometry/operators.h"
#include "wiresculpt/mesh/shapes.h"
#include "wiresculpt/pipeline/features_stage.h"
#include "wiresculpt/pipeline/model.h"

namespace ws {
namespace {

constexpr double kPi = std::numbers::pi;

// A piece's distance field as the search keeps it (single precision, shared).
std::shared_ptr<const Eigen::VectorXf> as_piece(const Eigen::VectorXd& distance) {
  return std::make_shared<const Eigen::VectorXf>(distance.cast<float>());
}

// A unit sphere with what the energies need: its heat-method solver, mass and mean edge length.
struct Sphere {
  explicit Sphere(int subdivisions, double radius = 1.0)
      : mesh(shapes::icosphere(subdivisions, radius)),
        heat(mesh),
        mass(lumped_mass_diagonal(mesh)),
        lbar(mean_edge_length(mesh)),
        radius(radius) {}

  double latitude(int v) const { return std::asin(std::clamp(mesh.V(v, 1) / radius, -1.0, 1.0)); }

  // The vertices nearest to n points spread along the circle of latitude `lat` (radians), from
  // longitude `from` over `share` of the full turn, in order along the circle: a wire's path.
  std::vector<int> circle(double lat, double share = 1.0, double from = 0.0) const {
    const int n = std::max(2, static_cast<int>(share * 2.0 * kPi * std::cos(lat) * radius / lbar));
    std::vector<int> path;
    for (int k = 0; k < n; ++k) {
      const double lon = from + share * 2.0 * kPi * k / n;
      const Vec3 p = radius * Vec3(std::cos(lat) * std::cos(lon), std::sin(lat),
                                   std::cos(lat) * std::sin(lon));
      int best = 0;
      for (int i = 1; i < mesh.num_vertices(); ++i)
        if ((mesh.vertex(i) - p).squaredNorm() < (mesh.vertex(best) - p).squaredNorm()) best = i;
      if (path.empty() || path.back() != best) path.push_back(best);
    }
    return path;
  }

  // The feature field of the circle of latitude `lat` itself: on a sphere the geodesic distance
  // to it is radius * |latitude - lat|, exactly.
  Eigen::VectorXd feature_field(double lat, double sigma) const {
    Eigen::VectorXd d(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) d[v] = radius * std::abs(latitude(v) - lat);
    return gaussian_field(d, sigma);
  }

  // The exact geodesic distance to the arc of the circle of latitude `lat` between longitudes
  // `from` and `to` (radians, from < to): along the meridian where the point's longitude is
  // within the arc, else to the nearer end.
  Eigen::VectorXd arc_distance(double lat, double from, double to) const {
    const auto on_circle = [&](double lon) {
      return Vec3(std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon));
    };
    const Vec3 a = on_circle(from), b = on_circle(to);
    Eigen::VectorXd d(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const Vec3 p = mesh.vertex(v).normalized();
      double lon = std::atan2(p.z(), p.x());
      while (lon < from) lon += 2.0 * kPi;
      if (lon <= to) {
        d[v] = radius * std::abs(latitude(v) - lat);
      } else {
        const double da = std::acos(std::clamp(p.dot(a), -1.0, 1.0));
        const double db = std::acos(std::clamp(p.dot(b), -1.0, 1.0));
        d[v] = radius * std::min(da, db);
      }
    }
    return d;
  }

  Eigen::VectorXd distance(const std::vector<int>& path) const {
    return heat.distance(std::span<const int>(path));
  }

  // The energy of a wire given as pieces (their union is the wire).
  WireEnergy energy(const std::vector<std::vector<int>>& pieces, const Eigen::VectorXd& ff,
                    double sigma_factor = 4.0) const {
    RankOptions o;
    o.sigma_factor = sigma_factor;
    std::vector<int> all;
    std::vector<std::shared_ptr<const Eigen::VectorXf>> piece_distances;
    for (const std::vector<int>& p : pieces) {
      all.insert(all.end(), p.begin(), p.end());
      piece_distances.push_back(as_piece(distance(p)));
    }
    return wire_energy(distance(all), piece_distances, ff, mass, lbar, o);
  }

  // The path cut into `n` consecutive pieces sharing their ends.
  static std::vector<std::vector<int>> cut(const std::vector<int>& path, int n) {
    std::vector<std::vector<int>> pieces;
    const int m = static_cast<int>(path.size());
    for (int k = 0; k < n; ++k) {
      const int a = k * m / n, b = (k + 1) * m / n;
      std::vector<int> piece(path.begin() + a, path.begin() + std::min(b + 1, m));
      if (k + 1 == n) piece.push_back(path.front());  // closed: back to the start
      pieces.push_back(piece);
    }
    return pieces;
  }

  TriMesh mesh;
  HeatGeodesics heat;
  Eigen::VectorXd mass;
  double lbar, radius;
};

const Sphere& sphere() {
  static const Sphere s(5);
  return s;
}

TEST(Energy, GaussianFieldAndMassNorm) {
  const Eigen::VectorXd d = (Eigen::VectorXd(4) << 0.0, 1.0, 2.0, INFINITY).finished();
  const Eigen::VectorXd g = gaussian_field(d, 1.0);
  EXPECT_DOUBLE_EQ(g[0], 1.0);
  EXPECT_DOUBLE_EQ(g[1], std::exp(-0.5));
  EXPECT_DOUBLE_EQ(g[2], std::exp(-2.0));
  EXPECT_EQ(g[3], 0.0);  // never reached
  // On a sphere the mass-weighted norm of 1 is the square root of the area.
  const Sphere& s = sphere();
  EXPECT_NEAR(mass_norm(Eigen::VectorXd::Ones(s.mesh.num_vertices()), s.mass), std::sqrt(4.0 * kPi),
              0.01);
}

// A wire on the feature line: E_c near 0 (the wire's path runs within half an edge of the exact
// circle, a small fraction of sigma = 4 l-bar).
TEST(Energy, AWireAlongTheFeatureLinesScoresNearZero) {
  const Sphere& s = sphere();
  const double lat = kPi / 6.0, sigma = 4.0 * s.lbar;
  const Eigen::VectorXd ff = s.feature_field(lat, sigma);
  const WireEnergy e = s.energy({s.circle(lat)}, ff);
  EXPECT_LT(e.Ec, 0.1);
  EXPECT_DOUBLE_EQ(e.E, e.Ec + e.Er);  // lambda = 1
}

// A wire that never repeats itself has E_r = 0 as one piece. Cut into n pieces that share their
// ends, it is not 0: within about sigma of each joint both pieces' fields are near 1, so
// E_r^2 = n pi sigma^2 / (L sqrt(pi) sigma) = n sqrt(pi) sigma / L for a wire of length L: a floor
// that grows as the pieces get shorter (0.3 for pieces of 60 l-bar). Checked with the exact
// distances to arcs of a circle; the heat method's distances (the pipeline's) give 60-80% of
// it, as they overestimate short distances.
TEST(Energy, RedundancyOfAWireThatNeverRepeatsItself) {
  const Sphere& s = sphere();
  const double lat = kPi / 6.0, sigma = 4.0 * s.lbar;
  const Eigen::VectorXd ff = s.feature_field(lat, sigma);
  const Eigen::VectorXd whole = s.arc_distance(lat, 0.0, 2.0 * kPi);
  const Eigen::VectorXd fp = gaussian_field(whole, sigma);
  const auto er = [&](int n) {
    std::vector<std::shared_ptr<const Eigen::VectorXf>> pieces;
    for (int k = 0; k < n; ++k)
      pieces.push_back(as_piece(s.arc_distance(lat, 2.0 * kPi * k / n, 2.0 * kPi * (k + 1) / n)));
    return wire_energy(whole, pieces, ff, s.mass, s.lbar, RankOptions{}).Er;
  };
  EXPECT_LT(er(1), 1e-6);  // pieces are kept in single precision
  const double length = 2.0 * kPi * std::cos(lat);
  for (int n : {2, 4, 8})
    EXPECT_NEAR(er(n), std::sqrt(n * std::sqrt(kPi) * sigma / length), 0.05 * er(n)) << n;
  EXPECT_LT(er(2), er(4));
  EXPECT_LT(er(4), er(8));
  EXPECT_NEAR(mass_norm(fp - ff, s.mass), 0.0, 1e-9);  // this wire is the feature line
}

// A wire far from the feature line: the fields do not overlap, so E_c = sqrt(1 + rho^2) with rho
// = |F_p| / |F_f|, the ratio of the two fields' norms (about the square root of the wire's length
// over the lines' length): about 1 for a wire shorter than the lines, sqrt 2 for one as long.
TEST(Energy, AnUnrelatedWireScoresNearOne) {
  const Sphere& s = sphere();
  const double lat = kPi / 6.0, sigma = 4.0 * s.lbar;
  const Eigen::VectorXd ff = s.feature_field(lat, sigma);
  const auto check = [&](const std::vector<int>& path, double lo, double hi) {
    const WireEnergy e = s.energy({path}, ff);
    const double rho =
        mass_norm(gaussian_field(s.distance(path), sigma), s.mass) / mass_norm(ff, s.mass);
    EXPECT_NEAR(e.Ec, std::sqrt(1.0 + rho * rho), 0.01);
    EXPECT_GE(e.Ec, lo);
    EXPECT_LE(e.Ec, hi);
  };
  check(s.circle(-5.0 * kPi / 12.0), 1.0, 1.15);  // at -75 degrees: a quarter of the length
  check(s.circle(-lat), 1.3, 1.5);                // the mirror circle: the same length
}

// E_r against the share of the wire that is doubled: a circle plus a piece retracing a stretch
// of it. E_r = |F_stretch| / |F_circle| there, so it grows with the stretch, about as the square
// root of its share, to 1 when the whole wire is doubled.
TEST(Energy, RedundancyGrowsWithDoubledStretches) {
  const Sphere& s = sphere();
  const double lat = 0.0;
  const Eigen::VectorXd ff = s.feature_field(lat, 4.0 * s.lbar);
  const std::vector<int> circle = s.circle(lat);
  double previous = s.energy({circle}, ff).Er;
  EXPECT_LT(previous, 1e-6);  // one piece: the field is its own sum
  for (double share : {0.125, 0.25, 0.5}) {
    const WireEnergy e = s.energy({circle, s.circle(lat, share)}, ff);
    EXPECT_GT(e.Er, previous) << "share " << share;
    EXPECT_NEAR(e.Er, std::sqrt(share), 0.1) << "share " << share;
    previous = e.Er;
  }
  const WireEnergy twice = s.energy({circle, circle}, ff);
  EXPECT_NEAR(twice.Er, 1.0, 1e-6);
  EXPECT_GT(twice.Er, previous);
  // The doubling does not change the wire, so it does not change E_c.
  EXPECT_NEAR(twice.Ec, s.energy({circle}, ff).Ec, 1e-9);
}

// Lengths are relative to the mean edge length and norms relative to the fields compared: the
// energies are the same on a sphere 10 times larger, and about the same on a coarser one.
TEST(Energy, IndependentOfSizeAndNearlyOfResolution) {
  const auto energies = [](const Sphere& s) {
    const double lat = kPi / 6.0;
    const Eigen::VectorXd ff = s.feature_field(lat, 4.0 * s.lbar);
    const std::vector<int> along = s.circle(lat), away = s.circle(-lat);
    return std::vector<double>{s.energy(Sphere::cut(along, 4), ff).Ec, s.energy({away}, ff).Ec,
                               s.energy({along, s.circle(lat, 0.5)}, ff).Er};
  };
  const std::vector<double> unit = energies(sphere());
  const std::vector<double> large = energies(Sphere(5, 10.0));
  const std::vector<double> coarse = energies(Sphere(4));
  for (std::size_t i = 0; i < unit.size(); ++i) {
    EXPECT_NEAR(large[i], unit[i], 1e-6) << i;
    EXPECT_NEAR(coarse[i], unit[i], 0.1) << i;
  }
}

// On Spot with the feature stage's own lines (from the left) and distances: a wire through the
// vertices on the feature lines scores E_c near 0, a short loop far from every line near 1.
TEST(Energy, SpotWithItsFeatureLines) {
  WS_REQUIRE_SHARED_MODEL(path, "spot_2930v.obj");
  const Model model = load_model(path);
  const TriMesh& mesh = model.working.mesh;
  const HeatGeodesics heat(mesh);
  FeatureStageOptions options;
  options.views = {parse_view("left")};
  const FeatureStage fs = compute_feature_stage(model, heat, options);
  const double lbar = model.working.mean_edge_length;
  const Eigen::VectorXd mass = lumped_mass_diagonal(mesh);
  const Eigen::VectorXd ff = gaussian_field(fs.distance_to_features, 4.0 * lbar);
  const auto energy = [&](const std::vector<int>& wire) {
    const Eigen::VectorXd d = heat.distance(std::span<const int>(wire));
    return wire_energy(d, {as_piece(d)}, ff, mass, lbar, RankOptions{});
  };
  // Along: the vertex nearest each point of every line.
  std::vector<int> along;
  for (const FeatureLine& line : fs.lines.lines)
    for (const SurfacePoint& p : line.points) {
      int k = 0;
      for (int j = 1; j < 3; ++j)
        if (p.bary[j] > p.bary[k]) k = j;
      along.push_back(mesh.F(p.face, k));
    }
  EXPECT_LT(energy(along).Ec, 0.1);
  // Far: a ring of vertices 2-3 l-bar around the vertex farthest from every line.
  int far = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (fs.distance_to_features[v] > fs.distance_to_features[far]) far = v;
  ASSERT_GT(fs.distance_to_features[far], 12.0 * lbar);  // farther than 3 sigma
  const std::vector<int> centre = {far};
  const Eigen::VectorXd from_far = heat.distance(std::span<const int>(centre));
  std::vector<int> ring;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (from_far[v] > 2.0 * lbar && from_far[v] < 3.0 * lbar) ring.push_back(v);
  const WireEnergy e = energy(ring);
  EXPECT_GE(e.Ec, 1.0);
  EXPECT_LT(e.Ec, 1.05);
}

}  // namespace
}  // namespace ws
