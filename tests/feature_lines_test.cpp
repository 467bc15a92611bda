// Feature lines on procedural shapes (features/feature_lines.h).
#include "wiresculpt/features/feature_lines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/shapes.h"
#include "wiresculpt/core/error.h"

namespace ws {
namespace {

constexpr FeatureFamily kAllFamilies[] = {FeatureFamily::kContours, FeatureFamily::kSuggestive,
                                          FeatureFamily::kRidges, FeatureFamily::kValleys,
                                          FeatureFamily::kApparent};

FeatureOptions all_families() {
  FeatureOptions o;
  o.families.assign(std::begin(kAllFamilies), std::end(kAllFamilies));
  return o;
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t =
      ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double distance_to_lines(const TriMesh& m, const FeatureLines& lines, FeatureFamily family,
                         const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const FeatureLine& l : lines.lines) {
    if (l.family != family) continue;
    for (std::size_t i = 1; i < l.points.size(); ++i)
      best = std::min(
          best, distance_to_segment(p, position(m, l.points[i - 1]), position(m, l.points[i])));
  }
  return best;
}

// Structural invariants of every line: points on edges, consecutive points on a common face,
// one strength per point, closed lines ending where they start, no line under min_length.
void check_polylines(const TriMesh& m, const FeatureLines& lines, const FeatureOptions& o) {
  const double lbar = mean_edge_length(m);
  for (const FeatureLine& l : lines.lines) {
    ASSERT_GE(l.points.size(), 2u);
    ASSERT_EQ(l.strengths.size(), l.points.size());
    EXPECT_GE(polyline_length(m, l.points), o.min_length * lbar * (1.0 - 1e-9));
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      const SurfacePoint& p = l.points[i];
      ASSERT_GE(p.face, 0);
      ASSERT_LT(p.face, m.num_faces());
      EXPECT_NEAR(p.bary.sum(), 1.0, 1e-12);
      EXPECT_GE(p.bary.minCoeff(), 0.0);
      EXPECT_EQ(p.bary.minCoeff(), 0.0) << "point " << i << " is not on an edge";
      EXPECT_GE(l.strengths[i], 0.0);
      if (i + 1 < l.points.size()) {
        // The next point lies on an edge of this point's face: both its nonzero corners are
        // vertices of this face.
        const SurfacePoint& q = l.points[i + 1];
        for (int k = 0; k < 3; ++k) {
          if (q.bary[k] == 0.0) continue;
          const int v = m.F(q.face, k);
          EXPECT_TRUE(v == m.F(p.face, 0) || v == m.F(p.face, 1) || v == m.F(p.face, 2))
              << "points " << i << " and " << i + 1 << " share no face";
        }
      }
    }
    if (l.closed)
      EXPECT_NEAR((position(m, l.points.front()) - position(m, l.points.back())).norm(), 0.0,
                  1e-12);
  }
}

TEST(FeatureLines, SphereHasOnlyTheContourOnItsCircleOfTangency) {
  const double r = 1.0;
  const TriMesh m = shapes::icosphere(5, r);
  const Curvature c = compute_curvature(m);
  const FeatureOptions o = all_families();
  for (const char* name : {"front", "30,15", "top", "-120,-40"}) {
    for (bool ortho : {false, true}) {
      SCOPED_TRACE(std::string(name) + (ortho ? " orthographic" : " perspective"));
      CameraOptions cam;
      cam.orthographic = ortho;
      const View view = make_view(parse_view(name), m.V, cam);
      const std::vector<View> views{view};
      const FeatureLines lines = compute_feature_lines(m, c, views, o);
      check_polylines(m, lines, o);
      EXPECT_EQ(lines.count(FeatureFamily::kRidges), 0);
      EXPECT_EQ(lines.count(FeatureFamily::kValleys), 0);
      EXPECT_EQ(lines.count(FeatureFamily::kSuggestive), 0);
      EXPECT_EQ(lines.count(FeatureFamily::kApparent), 0);
      ASSERT_EQ(lines.count(FeatureFamily::kContours), 1);
      // Perspective: the cone from the eye (distance D from the centre) touches the sphere on the
      // small circle in the plane (p - c) . d = r^2 / D, of radius r sqrt(1 - r^2 / D^2).
      // Orthographic: the great circle orthogonal to the view direction.
      const Vec3 ctr = view.target;
      const double D = view.distance;
      const double offset = ortho ? 0.0 : r * r / D;
      const double radius = ortho ? r : r * std::sqrt(1.0 - r * r / (D * D));
      const FeatureLine& line = lines.lines.front();
      EXPECT_TRUE(line.closed);
      double worst = 0.0;
      for (const SurfacePoint& sp : line.points) {
        const Vec3 q = position(m, sp) - ctr;
        const double h = q.dot(view.direction) - offset;
        const double rho = (q - q.dot(view.direction) * view.direction).norm() - radius;
        worst = std::max(worst, std::hypot(h, rho));
      }
      // Within 0.5% of the radius of the exact circle (the chords of a 10k-vertex sphere sag
      // by l-bar^2 / 8r ~ 0.02%; the contour is interpolated linearly within faces).
      EXPECT_LT(worst, 0.005 * r);
      EXPECT_NEAR(polyline_length(m, line.points), 2.0 * std::numbers::pi * radius, 0.01 * radius);
    }
  }
}

TEST(FeatureLines, CylinderFromTheSideHasTwoStraightContours) {
  const double r = 0.5, len = 3.0;
  const TriMesh m = test::alternating_cylinder(96, 90, r, len);
  const Curvature c = compute_curvature(m);
  FeatureOptions o;
  o.families = {FeatureFamily::kContours};
  for (bool ortho : {false, true}) {
    SCOPED_TRACE(ortho ? "orthographic" : "perspective");
    CameraOptions cam;
    cam.orthographic = ortho;
    const View view = make_view(parse_view("right"), m.V, cam);  // camera on +X
    const std::vector<View> views{view};
    const FeatureLines lines = compute_feature_lines(m, c, views, o);
    check_polylines(m, lines, o);
    ASSERT_EQ(lines.count(FeatureFamily::kContours), 2);
    // The planes through the eye tangent to the cylinder touch it along the lines
    // x = r^2 / D, y = +-r sqrt(1 - r^2 / D^2) (x = 0, y = +-r orthographically).
    const double D = view.distance;
    const double x0 = ortho ? 0.0 : r * r / D;
    const double y0 = ortho ? r : r * std::sqrt(1.0 - r * r / (D * D));
    std::array<int, 2> sides{0, 0};
    for (const FeatureLine& l : lines.lines) {
      const double side = position(m, l.points.front()).y() > 0.0 ? 1.0 : -1.0;
      ++sides[side > 0.0 ? 0 : 1];
      double worst = 0.0, zmin = 1e9, zmax = -1e9;
      for (const SurfacePoint& sp : l.points) {
        const Vec3 p = position(m, sp);
        worst = std::max(worst, std::hypot(p.x() - x0, p.y() - side * y0));
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
      }
      EXPECT_LT(worst, 0.005 * r);          // straight, on the exact line
      EXPECT_NEAR(zmax - zmin, len, 1e-9);  // over the whole length
      EXPECT_NEAR(polyline_length(m, l.points), len, 0.002 * len);
    }
    EXPECT_EQ(sides[0], 1);
    EXPECT_EQ(sides[1], 1);
  }
}

TEST(FeatureLines, RoundedBoxHasRidgesAlongItsTwelveEdges) {
  const double h = 1.0, rho = 0.2;
  const TriMesh m = test::rounded_box(40, h, rho);
  const Curvature c = compute_curvature(m);
  FeatureOptions o;
  o.families = {FeatureFamily::kRidges, FeatureFamily::kValleys};
  const FeatureLines lines = compute_feature_lines(m, c, {}, o);
  check_polylines(m, lines, o);
  EXPECT_EQ(lines.count(FeatureFamily::kValleys), 0);  // convex
  const double lbar = c.feature_size;
  // Each edge: the middle line of its quarter cylinder, core edge + rho * (bisector), over its
  // straight part. A sample is covered when a ridge passes within 1.5 l-bar.
  const double a = h - rho;
  int edges = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int s1 = -1; s1 <= 1; s1 += 2) {
      for (int s2 = -1; s2 <= 1; s2 += 2) {
        ++edges;
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        int covered = 0;
        const int samples = 40;
        for (int k = 0; k < samples; ++k) {
          Vec3 p = Vec3::Zero();
          p[axis] = -a + 2.0 * a * (k + 0.5) / samples;
          p[u] = s1 * (a + rho / std::sqrt(2.0));
          p[v] = s2 * (a + rho / std::sqrt(2.0));
          if (distance_to_lines(m, lines, FeatureFamily::kRidges, p) < 1.5 * lbar) ++covered;
        }
        EXPECT_GE(covered, 0.8 * samples) << "edge along axis " << axis << " at (" << s1 << ", "
                                          << s2 << "): " << covered << " of " << samples;
      }
    }
  }
  EXPECT_EQ(edges, 12);
  // Nothing on the flat faces: every ridge point lies on the rounded strips (farther than
  // rho / 2 from every face's flat part... i.e. at least one coordinate beyond a + rho / 4 and
  // a second one beyond a).
  for (const FeatureLine& l : lines.lines) {
    for (const SurfacePoint& sp : l.points) {
      const Vec3 p = position(m, sp).cwiseAbs();
      int beyond = 0;
      for (int k = 0; k < 3; ++k) beyond += p[k] > a + 1e-9;
      EXPECT_GE(beyond, 2) << "ridge point on a flat face at " << position(m, sp).transpose();
    }
  }
}

// Fraction of the 12 edges' length (sampled along the middle of each rounded strip, over the
// whole edge) within `tol` of a line of `family`.
double box_edge_coverage(const TriMesh& m, const FeatureLines& lines, FeatureFamily family,
                         double h, double rho, double tol) {
  int covered = 0, total = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int s1 = -1; s1 <= 1; s1 += 2)
      for (int s2 = -1; s2 <= 1; s2 += 2)
        for (int k = 0; k < 50; ++k) {
          Vec3 p;
          p[axis] = -h + 2.0 * h * (k + 0.5) / 50;
          p[(axis + 1) % 3] = s1 * (h - rho + rho / std::sqrt(2.0));
          p[(axis + 2) % 3] = s2 * (h - rho + rho / std::sqrt(2.0));
          ++total;
          covered += distance_to_lines(m, lines, family, p) < tol;
        }
  return static_cast<double>(covered) / total;
}

TEST(FeatureLines, SharpCubeEdgesAreRidgesAndInsideOutValleys) {
  // A cube with sharp 90-degree edges (a CAD-like part): ridges cover its edges (the issue's
  // acceptance asks 70% of the sharp edges' length); turned inside out (faces flipped, the
  // edges become concave) the same edges are valleys and there are no ridges.
  TriMesh m = test::rounded_box(40, 1.0, 1e-9);
  FeatureOptions o;
  o.families = {FeatureFamily::kRidges, FeatureFamily::kValleys};
  for (bool inside_out : {false, true}) {
    SCOPED_TRACE(inside_out ? "inside out" : "outward");
    if (inside_out) m.F.col(1).swap(m.F.col(2));
    const Curvature c = compute_curvature(m);
    const FeatureLines lines = compute_feature_lines(m, c, {}, o);
    check_polylines(m, lines, o);
    const FeatureFamily want = inside_out ? FeatureFamily::kValleys : FeatureFamily::kRidges;
    const FeatureFamily other = inside_out ? FeatureFamily::kRidges : FeatureFamily::kValleys;
    EXPECT_EQ(lines.count(other), 0);
    // Within 2 l-bar of the edge: at least 90% (measured 100%).
    EXPECT_GE(box_edge_coverage(m, lines, want, 1.0, 0.0, 2.0 * c.feature_size), 0.9);
    // And nowhere else: the lines' total length is at most the edges' (24) plus 10%.
    EXPECT_LE(lines.length(m, want), 1.1 * 24.0);
  }
}

TEST(FeatureLines, ConvexShapesHaveNoSuggestiveContours) {
  // kr > 0 everywhere on a convex surface: no zeros to keep, whatever the threshold.
  const TriMesh m = test::ellipsoid(5, 1.5, 1.0, 0.6);
  const Curvature c = compute_curvature(m);
  FeatureOptions o;
  o.families = {FeatureFamily::kSuggestive, FeatureFamily::kValleys};
  o.suggestive_threshold = 0.0;
  o.min_length = 0.0;
  std::vector<View> views;
  for (const char* name : {"front", "left", "top", "35,20", "-100,-60"})
    views.push_back(make_view(parse_view(name), m.V));
  const FeatureLines lines = compute_feature_lines(m, c, views, o);
  EXPECT_EQ(lines.count(FeatureFamily::kSuggestive), 0);
  EXPECT_EQ(lines.count(FeatureFamily::kValleys), 0);
}

// Analytic torus about z (centre-line radius R, tube radius r): normal and closest point.
struct Torus {
  double R, r;
  Vec3 centre_line(const Vec3& p) const {
    const Vec3 radial = Vec3(p.x(), p.y(), 0.0).normalized();
    return R * radial;
  }
  Vec3 normal(const Vec3& p) const { return (p - centre_line(p)).normalized(); }
  Vec3 project(const Vec3& p) const { return centre_line(p) + r * normal(p); }
};

TEST(FeatureLines, SuggestiveContoursAreMinimaOfNDotVAlongW) {
  // Definition II of DeCarlo et al.: suggestive contours are the minima of n . v along w. The
  // zeros of kr with D_w kr < 0 (maxima of n . v) must be the ones the derivative test removes.
  // Checked on the torus with the analytic normal: at each kept point, n . v at +-delta along w
  // on the torus is not below its value at the point.
  const Torus torus{1.0, 0.4};
  const TriMesh m = test::alternating_torus(200, 60, torus.R, torus.r);
  const Curvature c = compute_curvature(m);
  FeatureOptions o;
  o.families = {FeatureFamily::kSuggestive};
  // A tenth of the default: the derivative's sign with a margin that leaves out the degenerate
  // zeros on the parabolic circles (top and bottom of the tube: k2 = 0 and D_w kr ~ 0 there).
  o.suggestive_threshold = 0.001;
  o.min_length = 0.0;
  CameraOptions cam;
  cam.orthographic = true;  // v constant: n . v is a function of the point only
  const View view = make_view(parse_view("0,35"), m.V, cam);
  const std::vector<View> views{view};
  const FeatureLines lines = compute_feature_lines(m, c, views, o);
  ASSERT_GT(lines.count(FeatureFamily::kSuggestive), 0);
  int minima = 0, total = 0;
  const double delta = 3.0 * c.feature_size;
  for (const FeatureLine& l : lines.lines) {
    for (const SurfacePoint& sp : l.points) {
      const Vec3 p = torus.project(position(m, sp));
      const Vec3 n = torus.normal(p), v = view.direction;
      const Vec3 w = (v - v.dot(n) * n).normalized();
      const double here = n.dot(v);
      const double ahead = torus.normal(torus.project(p + delta * w)).dot(v);
      const double behind = torus.normal(torus.project(p - delta * w)).dot(v);
      ++total;
      if (ahead >= here - 1e-6 && behind >= here - 1e-6) ++minima;
    }
  }
  EXPECT_GE(minima, 0.9 * total) << minima << " minima of " << total << " points";
}

TEST(FeatureLines, LinesAreWellFormedOnATorusForEveryFamily) {
  const TriMesh m = test::alternating_torus(160, 48, 1.0, 0.35);
  const Curvature c = compute_curvature(m);
  const FeatureOptions o = all_families();
  const std::vector<View> views{make_view(parse_view("20,30"), m.V),
                                make_view(parse_view("left"), m.V)};
  const FeatureLines lines = compute_feature_lines(m, c, views, o);
  check_polylines(m, lines, o);
  EXPECT_GT(lines.count(FeatureFamily::kContours), 0);
  // Deterministic.
  const FeatureLines again = compute_feature_lines(m, c, views, o);
  ASSERT_EQ(again.lines.size(), lines.lines.size());
  for (std::size_t i = 0; i < lines.lines.size(); ++i) {
    ASSERT_EQ(again.lines[i].points.size(), lines.lines[i].points.size());
    EXPECT_EQ(again.lines[i].family, lines.lines[i].family);
    EXPECT_EQ(again.lines[i].points.back().face, lines.lines[i].points.back().face);
  }
  // Several views are united: the lines of each view, tagged with its index.
  int from_view[2] = {0, 0};
  for (const FeatureLine& l : lines.lines) {
    if (is_view_dependent(l.family)) {
      ASSERT_TRUE(l.view == 0 || l.view == 1);
      ++from_view[l.view];
    } else {
      EXPECT_EQ(l.view, -1);
    }
  }
  EXPECT_GT(from_view[0], 0);
  EXPECT_GT(from_view[1], 0);
  const FeatureLines single = occluding_contours(m, c, views[1], o, 1);
  int contours_view1 = 0;
  for (const FeatureLine& l : lines.lines)
    contours_view1 += l.family == FeatureFamily::kContours && l.view == 1;
  EXPECT_EQ(contours_view1, single.count(FeatureFamily::kContours));
}

TEST(FeatureLines, ShortFragmentsAreDropped) {
  const TriMesh m = test::alternating_torus(160, 48, 1.0, 0.35);
  const Curvature c = compute_curvature(m);
  const View view = make_view(parse_view("20,30"), m.V);
  FeatureOptions o;
  o.min_length = 0.0;
  o.suggestive_threshold = 0.001;
  const FeatureLines all = suggestive_contours(m, c, view, o);
  ASSERT_GT(all.lines.size(), 0u);
  double longest = 0.0;
  for (const FeatureLine& l : all.lines) longest = std::max(longest, polyline_length(m, l.points));
  o.min_length = 1.01 * longest / c.feature_size;
  EXPECT_EQ(suggestive_contours(m, c, view, o).lines.size(), 0u);
  o.min_length = 0.99 * longest / c.feature_size;
  EXPECT_EQ(suggestive_contours(m, c, view, o).lines.size(), 1u);
}

TEST(FeatureOptions, FamiliesParse) {
  EXPECT_EQ(parse_feature_families("contours,suggestive"),
            (std::vector<FeatureFamily>{FeatureFamily::kContours, FeatureFamily::kSuggestive}));
  EXPECT_EQ(parse_feature_families(" Ridges , valleys,ridges "),
            (std::vector<FeatureFamily>{FeatureFamily::kRidges, FeatureFamily::kValleys}));
  EXPECT_EQ(parse_feature_families("apparent").size(), 1u);
  for (FeatureFamily f : kAllFamilies)
    EXPECT_EQ(parse_feature_families(feature_family_name(f)).front(), f);
  try {
    parse_feature_families("contours,bogus");
    ADD_FAILURE() << "accepted an unknown family";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("'bogus'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_feature_families(""), OptionError);
  EXPECT_THROW(parse_feature_families("contours,,ridges"), OptionError);
  // Default: occluding + suggestive contours (docs/method.md §3).
  EXPECT_EQ(FeatureOptions().families,
            (std::vector<FeatureFamily>{FeatureFamily::kContours, FeatureFamily::kSuggestive}));
}

TEST(FeatureOptions, NegativeThresholdsAreRefusedByName) {
  const TriMesh m = shapes::icosphere(2, 1.0);
  const Curvature c = compute_curvature(m);
  const std::vector<View> views{make_view(parse_view("front"), m.V)};
  struct Case {
    const char* name;
    double FeatureOptions::*member;
  };
  const Case cases[] = {{"ridge_threshold", &FeatureOptions::ridge_threshold},
                        {"suggestive_threshold", &FeatureOptions::suggestive_threshold},
                        {"suggestive_min_ndotv", &FeatureOptions::suggestive_min_ndotv},
                        {"apparent_threshold", &FeatureOptions::apparent_threshold},
                        {"min_length", &FeatureOptions::min_length}};
  for (const Case& cs : cases) {
    for (double bad : {-0.1, std::nan("")}) {
      FeatureOptions o;
      o.*cs.member = bad;
      try {
        compute_feature_lines(m, c, views, o);
        ADD_FAILURE() << cs.name << " = " << bad << " accepted";
      } catch (const OptionError& e) {
        EXPECT_NE(std::string(e.what()).find(cs.name), std::string::npos) << e.what();
      }
    }
  }
  FeatureOptions none;
  none.families.clear();
  EXPECT_THROW(compute_feature_lines(m, c, views, none), OptionError);
  CurvatureOptions co;
  co.smoothing = -1.0;
  EXPECT_THROW(compute_curvature(m, co), OptionError);
}

}  // namespace
}  // namespace ws
