// The fabrication core (src/wiresculpt/fabricate/): sizing, tight spots, contacts, the bend list
// and relaxing tight bends, on constructed curves whose answers are known.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "wiresculpt/core/error.h"
#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/fabricate/bends.h"
#include "wiresculpt/fabricate/contacts.h"
#include "wiresculpt/fabricate/relax.h"
#include "wiresculpt/fabricate/sizing.h"
#include "wiresculpt/fabricate/tight_spots.h"

namespace ws {
namespace {

constexpr double kPi = std::numbers::pi;
using Shape = std::function<Vec3(double)>;  // a closed curve on θ in [0, 2π)

// The uniform cubic spline through X (m by 3, closed): C(k) = X_k. With C(i) = (P_i + 4 P_{i+1}
// + P_{i+2}) / 6, Q_i = P_{i+1} solves the cyclic system (Q_{i−1} + 4 Q_i + Q_{i+1}) / 6 = X_i,
// which Jacobi iteration solves (the matrix is diagonally dominant; error halves per sweep).
ClosedBSpline interpolating_spline(const Eigen::MatrixX3d& X) {
  const int m = static_cast<int>(X.rows());
  Eigen::MatrixX3d Q = X, next(m, 3);
  for (int it = 0; it < 80; ++it) {
    for (int i = 0; i < m; ++i) {
      next.row(i) = (6.0 * X.row(i) - Q.row((i + m - 1) % m) - Q.row((i + 1) % m)) / 4.0;
    }
    Q.swap(next);
  }
  Eigen::MatrixX3d P(m, 3);
  for (int j = 0; j < m; ++j) P.row(j) = Q.row((j + m - 1) % m);
  return make_closed_bspline(P);
}

ClosedBSpline spline_of(const Shape& f, int m) {
  Eigen::MatrixX3d X(m, 3);
  for (int k = 0; k < m; ++k) X.row(k) = f(2.0 * kPi * k / m).transpose();
  return interpolating_spline(X);
}

Shape circle(double r) {
  return [r](double a) { return Vec3(r * std::cos(a), r * std::sin(a), 0.0); };
}

// A figure-eight (lemniscate of Gerono) of half-width R whose two passes through the crossing are
// dz apart in z: the crossing is at θ = φ0 (z = +dz/2) and θ = φ0 + π (z = −dz/2), centred on
// the origin, and the two branches cross at right angles.
Shape figure_eight(double R, double dz, double phase = 0.3) {
  return [=](double a) {
    const double t = a - phase;
    return Vec3(R * std::sin(t), R * std::sin(t) * std::cos(t), 0.5 * dz * std::cos(t));
  };
}

// A teardrop: x = a cos θ, y = b sin θ (1 − c cos θ). Its tight end at θ = 0 has radius
// (c' b)² / a, c' = 1 − c, the round end (1 + c)² b² / a.
Shape teardrop(double a, double b, double c) {
  return [=](double th) {
    return Vec3(a * std::cos(th), b * std::sin(th) * (1.0 - c * std::cos(th)), 0.0);
  };
}

// The smallest radius of curvature of a planar shape, from its analytic derivatives by central
// differences (step 1e-4 in θ), on 200k samples: the reference value of the construction.
double analytic_min_radius(const Shape& f) {
  double best = 1e300;
  const int m = 200000;
  const double h = 1e-4;
  for (int k = 0; k < m; ++k) {
    const double a = 2.0 * kPi * k / m;
    const Vec3 d1 = (f(a + h) - f(a - h)) / (2 * h);
    const Vec3 d2 = (f(a + h) - 2.0 * f(a) + f(a - h)) / (h * h);
    const double kappa = d1.cross(d2).norm() / std::pow(d1.norm(), 3);
    best = std::min(best, 1.0 / kappa);
  }
  return best;
}

Vec3 trefoil(double a) {
  return {std::sin(a) + 2.0 * std::sin(2.0 * a), std::cos(a) - 2.0 * std::cos(2.0 * a),
          -std::sin(3.0 * a)};
}

double curve_distance(const ClosedBSpline& s, const Vec3& p) {
  return (s.evaluate(s.closest_parameter(p)) - p).norm();
}

// ---------------------------------------------------------------------------------------------
// Sizing

TEST(FabricateSizing, AwgDiametersFollowTheStandardFormula) {
  EXPECT_NEAR(awg_diameter_mm(10), 2.588, 0.0005);
  EXPECT_NEAR(awg_diameter_mm(18), 1.024, 0.0005);
  EXPECT_NEAR(awg_diameter_mm(36), 0.127, 1e-12);
  EXPECT_NEAR(awg_diameter_mm(0), 8.251, 0.001);
  EXPECT_NEAR(awg_diameter_mm(-3), 0.46 * 25.4, 0.001);  // 4/0 is 0.46 in
  // Six gauges halve the diameter, very nearly (92^(6/39) = 2.0050).
  EXPECT_NEAR(awg_diameter_mm(14) / awg_diameter_mm(20), 2.005, 0.001);
  const auto& table = awg_table();
  ASSERT_GE(table.size(), 31u);
  for (size_t k = 1; k < table.size(); ++k) {
    EXPECT_EQ(table[k].awg, table[k - 1].awg + 1);
    EXPECT_LT(table[k].diameter_mm, table[k - 1].diameter_mm);
  }
  EXPECT_THROW(awg_diameter_mm(41), OptionError);
  EXPECT_THROW(awg_diameter_mm(-4), OptionError);
}

TEST(FabricateSizing, LongestSideAndHeightAreExactOnTheCurve) {
  // An ellipse 2 × 6 × (tilted) 1: its curve extents are known, while its control points reach
  // beyond the curve.
  const Shape shape = [](double a) {
    return Vec3(1.0 * std::cos(a), 3.0 * std::sin(a), 0.5 * std::cos(a));
  };
  const ClosedBSpline model = spline_of(shape, 24);
  const CurveBox box = curve_bounding_box(model);
  // The control points lie outside the curve, so a box of them would be larger.
  EXPECT_GT(model.control_points.col(1).maxCoeff(), box.max.y() + 1e-3);

  SizeSpec longest;
  longest.mm = 150.0;
  const ScaledWire a = scale_to_size(model, longest);
  const CurveBox ba = curve_bounding_box(a.spline_mm);
  EXPECT_NEAR(ba.extent().maxCoeff(), 150.0, 1e-9);
  EXPECT_NEAR(ba.min.norm(), 0.0, 1e-9);
  EXPECT_NEAR(a.scale, 150.0 / box.extent().maxCoeff(), 1e-12);
  // Same curve: every point maps by scale and translation.
  for (double t : {0.0, 3.3, 17.9}) {
    EXPECT_LT((a.spline_mm.evaluate(t) - (a.scale * model.evaluate(t) + a.translation)).norm(),
              1e-9);
  }

  SizeSpec height;
  height.kind = SizeSpec::Kind::kHeight;
  height.mm = 40.0;
  height.up = Vec3(1.0, 0.0, 0.5);  // not unit: normalised
  const ScaledWire b = scale_to_size(model, height);
  const Eigen::Vector2d r = curve_range_along(b.spline_mm, height.up);
  EXPECT_NEAR(r[1] - r[0], 40.0, 1e-9);
  EXPECT_NEAR(curve_bounding_box(b.spline_mm).min.norm(), 0.0, 1e-9);

  SizeSpec bad;
  EXPECT_THROW(scale_to_size(model, bad), OptionError);  // mm = 0
  bad.mm = 10.0;
  bad.up = Vec3::Zero();
  EXPECT_THROW(scale_to_size(model, bad), OptionError);
  SizeSpec flat;
  flat.kind = SizeSpec::Kind::kHeight;
  flat.mm = 10.0;
  flat.up = Vec3::UnitZ();
  EXPECT_THROW(scale_to_size(spline_of(circle(5.0), 16), flat), OptionError);  // no height
}

// ---------------------------------------------------------------------------------------------
// Tight spots

TEST(FabricateTightSpots, HairpinFoundWithItsRadiusAndNoneOnABigCircle) {
  const Shape drop = teardrop(30.0, 20.0, 0.5);  // tight end r = (0.5·20)²/30 = 3.33 mm
  const double r_true = analytic_min_radius(drop);
  EXPECT_NEAR(r_true, 10.0 * 10.0 / 30.0, 0.05);
  const ClosedBSpline s = spline_of(drop, 400);
  const auto spots = find_tight_spots(s, 5.0);
  ASSERT_EQ(spots.size(), 1u);
  const TightSpot& t = spots[0];
  EXPECT_NEAR(t.radius_mm, r_true, 0.03 * r_true);
  EXPECT_LT((t.position_mm - Vec3(30.0, 0.0, 0.0)).norm(), 0.2);
  EXPECT_DOUBLE_EQ(t.required_radius_mm, 5.0);
  EXPECT_NEAR(t.too_tight_by_mm, 5.0 - t.radius_mm, 1e-12);
  EXPECT_NEAR(t.arc_mm, s.length(0.0, t.t_peak), 1e-9);
  // The run's ends are where the radius crosses 5 mm, on either side of the peak.
  EXPECT_NEAR(1.0 / s.curvature(t.t_start), 5.0, 1e-6);
  EXPECT_NEAR(1.0 / s.curvature(t.t_end), 5.0, 1e-6);
  EXPECT_GT(t.length_mm, 0.0);
  EXPECT_NEAR(min_bend_radius(s), t.radius_mm, 1e-6 * r_true);

  // The tight end sits at θ = 0, the seam t = 0: one spot across it, not two halves.
  EXPECT_GT(t.t_start, t.t_end);

  EXPECT_TRUE(find_tight_spots(spline_of(circle(40.0), 64), 5.0).empty());
  const auto all = find_tight_spots(spline_of(circle(4.0), 64), 5.0);  // the whole loop
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(all[0].radius_mm, 4.0, 0.01);
  EXPECT_THROW(find_tight_spots(s, 0.0), OptionError);
  EXPECT_THROW(find_tight_spots(s, 5.0, 2), OptionError);
}

TEST(FabricateTightSpots, ASpotAwayFromTheSeamAndTwoSpotsOnAnEllipse) {
  // Rotate the teardrop's parameter so the tight end is mid-curve.
  const Shape drop = teardrop(30.0, 20.0, 0.5);
  const ClosedBSpline s = spline_of([&](double a) { return drop(a + 2.0); }, 400);
  const auto spots = find_tight_spots(s, 5.0);
  ASSERT_EQ(spots.size(), 1u);
  EXPECT_LT(spots[0].t_start, spots[0].t_peak);
  EXPECT_LT(spots[0].t_peak, spots[0].t_end);
  // An ellipse 40 × 8 has radius b²/a = 1.6 mm at both ends of its long axis.
  const ClosedBSpline e = spline_of(
      [](double a) { return Vec3(20.0 * std::cos(a + 0.5), 4.0 * std::sin(a + 0.5), 0.0); }, 300);
  const auto two = find_tight_spots(e, 3.0);
  ASSERT_EQ(two.size(), 2u);
  for (const auto& t : two) EXPECT_NEAR(t.radius_mm, 0.8, 0.02);
  EXPECT_LT(two[0].arc_mm, two[1].arc_mm);
}

// ---------------------------------------------------------------------------------------------
// Contacts

TEST(FabricateContacts, FigureEightCrossingFoundWithItsGapAndPlace) {
  const double d = 1.0;
  const ClosedBSpline s = spline_of(figure_eight(40.0, 0.5 * d), 400);
  ContactOptions opt;
  opt.diameter_mm = d;
  const auto contacts = find_contacts(s, opt);
  ASSERT_EQ(contacts.size(), 1u);
  const Contact& c = contacts[0];
  EXPECT_NEAR(c.gap_mm, 0.5 * d, 0.01 * d);
  EXPECT_LT(c.midpoint_mm.norm(), 0.02);
  EXPECT_LT(c.arc_a_mm, c.arc_b_mm);
  EXPECT_NEAR((c.position_a_mm - c.position_b_mm).norm(), c.gap_mm, 1e-12);
  EXPECT_NEAR(std::abs(c.position_a_mm.z()), 0.25 * d, 0.01 * d);
  // The two passes are half the loop apart (by symmetry of the figure-eight).
  const double L = s.length();
  EXPECT_NEAR(c.separation_mm, 0.5 * L, 0.01 * L);
  EXPECT_NEAR(c.arc_a_mm, s.length(0.0, c.t_a), 1e-9);

  // The crossing placed on the seam t = 0 is found once.
  const auto at_seam = find_contacts(spline_of(figure_eight(40.0, 0.5 * d, 0.0), 400), opt);
  ASSERT_EQ(at_seam.size(), 1u);
  EXPECT_NEAR(at_seam[0].gap_mm, 0.5 * d, 0.01 * d);

  // Passes 1.5 d apart do not touch.
  EXPECT_TRUE(find_contacts(spline_of(figure_eight(40.0, 1.5 * d), 400), opt).empty());
  // …but a thicker wire does touch there.
  opt.diameter_mm = 2.0;
  ASSERT_EQ(find_contacts(spline_of(figure_eight(40.0, 1.5 * d), 400), opt).size(), 1u);
}

TEST(FabricateContacts, NoneOnACircleOrATightHairpinThatDoesNotTouchItself) {
  ContactOptions opt;
  opt.diameter_mm = 1.0;
  EXPECT_TRUE(find_contacts(spline_of(circle(30.0), 64), opt).empty());
  // A hairpin of radius ~0.83 mm: its legs start 1.67 mm apart and diverge. Rule (1) alone must
  // keep its bend from counting, so allow the smallest separation.
  const Shape pin = teardrop(30.0, 25.0, 0.8);
  const ClosedBSpline s = spline_of(pin, 1200);
  EXPECT_LT(min_bend_radius(s), 1.0);
  opt.min_separation_factor = 1.0;
  EXPECT_TRUE(find_contacts(s, opt).empty());
  // A circle smaller than the wire overlaps itself, but it is one bend: still no contact.
  EXPECT_TRUE(find_contacts(spline_of(circle(0.4), 32), opt).empty());
}

TEST(FabricateContacts, LegsSideBySideAreOneContact) {
  // A paperclip: legs 20 mm long, 0.8 mm apart (centre to centre) with U-turns of radius 0.4 mm:
  // with a 1 mm wire the legs overlap along their whole length: one touching place.
  const double r = 0.4, half = 10.0;
  const double L = 4.0 * half + 2.0 * kPi * r;
  const Shape clip = [=](double th) {
    double s = th / (2.0 * kPi) * L;
    if (s < 2.0 * half) return Vec3(-half + s, -r, 0.0);
    s -= 2.0 * half;
    if (s < kPi * r) {
      const double a = -0.5 * kPi + s / r;
      return Vec3(half + r * std::cos(a), r * std::sin(a), 0.0);
    }
    s -= kPi * r;
    if (s < 2.0 * half) return Vec3(half - s, r, 0.0);
    s -= 2.0 * half;
    const double a = 0.5 * kPi + s / r;
    return Vec3(-half + r * std::cos(a), r * std::sin(a), 0.0);
  };
  const ClosedBSpline s = spline_of(clip, 420);
  ContactOptions opt;
  opt.diameter_mm = 1.0;
  const auto c = find_contacts(s, opt);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].gap_mm, 2.0 * r, 0.01);
  EXPECT_LT(std::abs(c[0].midpoint_mm.y()), 0.01);
  EXPECT_LT(std::abs(c[0].midpoint_mm.x()), half);
  EXPECT_GE(c[0].separation_mm, 2.0 * opt.diameter_mm);
  // A thinner wire than the gap between the legs: nothing touches.
  opt.diameter_mm = 0.7;
  EXPECT_TRUE(find_contacts(s, opt).empty());
}

TEST(FabricateContacts, ACoilTouchingOnTheInsideHasOneContactPerTurn) {
  // 60 turns round a torus (R = 100, r = 10): neighbouring turns are 2π·90/60 = 9.42 mm apart on
  // the inside and 11.5 mm on the outside. With a 10 mm wire they touch on the inside only: 60
  // separate places, though the pairs 10..12.5 mm apart on the outside link them into one set.
  const int turns = 60;
  const ClosedBSpline coil = spline_of(
      [=](double th) {
        const double w = 100.0 + 10.0 * std::cos(turns * th);
        return Vec3(w * std::cos(th), w * std::sin(th), 10.0 * std::sin(turns * th));
      },
      turns * 24);
  ContactOptions opt;
  opt.diameter_mm = 10.0;
  const auto c = find_contacts(coil, opt);
  ASSERT_EQ(c.size(), static_cast<size_t>(turns));
  for (const Contact& k : c) {
    EXPECT_NEAR(k.gap_mm, c[0].gap_mm, 1e-3);
    EXPECT_LT(k.gap_mm, 2.0 * kPi * 90.0 / turns);
    EXPECT_NEAR(std::hypot(k.midpoint_mm.x(), k.midpoint_mm.y()), 90.0, 0.1);
    EXPECT_NEAR(k.midpoint_mm.z(), 0.0, 0.05);
  }
  for (size_t k = 1; k < c.size(); ++k) EXPECT_LT(c[k - 1].arc_a_mm, c[k].arc_a_mm);
  opt.diameter_mm = 8.0;  // thinner than the inner gap
  EXPECT_TRUE(find_contacts(coil, opt).empty());
}

TEST(FabricateContacts, FinerSamplingAgreesAndBadOptionsRefused) {
  const ClosedBSpline s = spline_of(figure_eight(40.0, 0.6), 800);
  ContactOptions opt;
  opt.diameter_mm = 1.0;
  opt.sample_spacing_factor = 0.1;
  const auto c = find_contacts(s, opt);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].gap_mm, 0.6, 0.01);
  ContactOptions bad;
  EXPECT_THROW(find_contacts(s, bad), OptionError);  // diameter 0
  bad.diameter_mm = 1.0;
  bad.min_separation_factor = 0.5;
  EXPECT_THROW(find_contacts(s, bad), OptionError);
  bad.min_separation_factor = 2.0;
  bad.sample_spacing_factor = 0.5;
  EXPECT_THROW(find_contacts(s, bad), OptionError);
  bad.sample_spacing_factor = 0.25;
  bad.max_samples = 100;
  EXPECT_THROW(find_contacts(s, bad), OptionError);
}

// ---------------------------------------------------------------------------------------------
// Bends

double size_of(const ClosedBSpline& s) { return curve_bounding_box(s).extent().maxCoeff(); }

// The checks every plan must pass: the replay rebuilds the polygon, closes, stays within
// tolerance and 1% of the size of the curve, feeds add up, angles in range.
void check_plan(const ClosedBSpline& s, const BendPlan& plan, const BendOptions& opt) {
  const Eigen::MatrixX3d R = replay_bends(plan);
  const int m = static_cast<int>(plan.vertices.rows());
  ASSERT_EQ(R.rows(), m + 1);
  ASSERT_EQ(static_cast<int>(plan.steps.size()), m - 1);
  for (int k = 0; k < m; ++k) {
    EXPECT_LT((R.row(k) - plan.vertices.row(k)).norm(), 1e-6) << "vertex " << k;
  }
  EXPECT_LT((R.row(m) - R.row(0)).norm(), 1e-6) << "the replay does not close";
  EXPECT_LE((plan.start_mm - s.evaluate(0.0)).norm(), opt.tolerance_mm);
  // Distance from the replayed polyline (vertices and points along each feed) to the curve.
  const double size = size_of(s);
  double worst = 0.0;
  for (int k = 0; k < m; ++k) {
    for (int j = 0; j < 8; ++j) {
      const Vec3 p = R.row(k).transpose() + (R.row(k + 1) - R.row(k)).transpose() * (j / 8.0);
      worst = std::max(worst, curve_distance(s, p));
    }
  }
  EXPECT_LE(worst, 0.01 * size);
  EXPECT_LE(worst, opt.tolerance_mm * (1.0 + 1e-6));
  EXPECT_LE(plan.max_deviation_mm, opt.tolerance_mm);
  EXPECT_TRUE(plan.within_tolerance);
  double feeds = plan.final_feed_mm;
  for (const BendStep& b : plan.steps) {
    feeds += b.feed_mm;
    EXPECT_GT(b.rotate_deg, -180.0);
    EXPECT_LE(b.rotate_deg, 180.0);
    EXPECT_GE(b.bend_deg, 0.0);
    EXPECT_LT(b.bend_deg, 180.0);
    if (opt.max_bend_deg > 0.0) {
      EXPECT_LE(b.bend_deg, opt.max_bend_deg + 1e-9);
    }
  }
  EXPECT_NEAR(feeds, plan.total_feed_mm, 1e-9 * feeds);
  EXPECT_NEAR(plan.total_feed_mm, s.length(), 0.005 * s.length());
  EXPECT_NEAR(plan.curve_length_mm, s.length(), 1e-9 * s.length());
  EXPECT_DOUBLE_EQ(plan.steps.front().rotate_deg, 0.0);
  for (size_t k = 1; k < plan.steps.size(); ++k) {
    EXPECT_GT(plan.steps[k].arc_mm, plan.steps[k - 1].arc_mm);
  }
}

TEST(FabricateBends, ConventionOnAHandMadePlan) {
  // Start at the origin heading +x with the reference normal +y. Step 1: feed 10, rotate +90°
  // (right-hand about +x turns +y into +z), bend 90° (towards +z). Step 2: feed 10, rotate 0,
  // bend 90° (keeps turning the same way, now towards −x). Final feed 10.
  BendPlan plan;
  plan.start_mm = Vec3::Zero();
  plan.start_direction = Vec3::UnitX();
  plan.start_normal = Vec3::UnitY();
  plan.steps = {{1, 10.0, 10.0, 90.0, 90.0}, {2, 20.0, 10.0, 0.0, 90.0}};
  plan.final_feed_mm = 10.0;
  const Eigen::MatrixX3d R = replay_bends(plan);
  ASSERT_EQ(R.rows(), 4);
  EXPECT_LT((R.row(1).transpose() - Vec3(10, 0, 0)).norm(), 1e-12);
  EXPECT_LT((R.row(2).transpose() - Vec3(10, 0, 10)).norm(), 1e-12);
  EXPECT_LT((R.row(3).transpose() - Vec3(0, 0, 10)).norm(), 1e-12);
  // Rotate 180 instead of 0 at step 2: the second bend goes back the other way (towards +x).
  plan.steps[1].rotate_deg = 180.0;
  const Eigen::MatrixX3d S = replay_bends(plan);
  EXPECT_LT((S.row(3).transpose() - Vec3(20, 0, 10)).norm(), 1e-12);
}

TEST(FabricateBends, CircleIsAPlanarArcOfEqualBends) {
  const ClosedBSpline s = spline_of(circle(30.0), 64);
  BendOptions opt;
  const BendPlan plan = plan_bends(s, opt);
  check_plan(s, plan, opt);
  const double per = 360.0 / plan.vertices.rows();
  for (const BendStep& b : plan.steps) {
    EXPECT_NEAR(b.rotate_deg, 0.0, 1e-6);  // planar, always turning the same way
    EXPECT_NEAR(b.bend_deg, per, 0.02 * per);
  }
  EXPECT_NEAR(plan.closing_angle_deg, per, 0.02 * per);
  // The vertex offset makes the polygon as long as the circle, to second order.
  EXPECT_NEAR(plan.total_feed_mm, s.length(), 2e-4 * s.length());
}

TEST(FabricateBends, TrefoilAndFigureEightReplayWithinTolerance) {
  Eigen::MatrixX3d X(120, 3);
  for (int k = 0; k < 120; ++k) X.row(k) = (20.0 * trefoil(2.0 * kPi * k / 120)).transpose();
  const ClosedBSpline knot = interpolating_spline(X);  // about 100 mm across
  BendOptions opt;
  const BendPlan plan = plan_bends(knot, opt);
  check_plan(knot, plan, opt);
  // A knotted curve is not planar: some bends leave their predecessor's plane.
  double largest_rotate = 0.0;
  for (const BendStep& b : plan.steps)
    largest_rotate = std::max(largest_rotate, std::abs(b.rotate_deg));
  EXPECT_GT(largest_rotate, 1.0);

  // Planar, its inflections (at the crossing, θ = 1.5 and 1.5 + π) away from the start, where
  // the ends are joined without a bend.
  const ClosedBSpline eight = spline_of(figure_eight(40.0, 0.0, 1.5), 200);
  const BendPlan p8 = plan_bends(eight, opt);
  check_plan(eight, p8, opt);
  // Planar: every rotation keeps or reverses the plane; the two inflections reverse it.
  int reversals = 0;
  for (const BendStep& b : p8.steps) {
    const double r = std::abs(b.rotate_deg);
    EXPECT_TRUE(r < 1e-6 || r > 180.0 - 1e-6) << b.rotate_deg;
    if (r > 90.0) ++reversals;
  }
  EXPECT_EQ(reversals, 2);
}

TEST(FabricateBends, MaxBendLimitAndTighterTolerance) {
  Eigen::MatrixX3d X(120, 3);
  for (int k = 0; k < 120; ++k) X.row(k) = (20.0 * trefoil(2.0 * kPi * k / 120)).transpose();
  const ClosedBSpline knot = interpolating_spline(X);
  BendOptions loose;
  loose.tolerance_mm = 2.0;
  const BendPlan coarse = plan_bends(knot, loose);
  check_plan(knot, coarse, loose);
  EXPECT_GT(coarse.max_bend_achieved_deg, 30.0);  // so the limit below has work to do

  BendOptions limited = loose;
  limited.max_bend_deg = 30.0;
  const BendPlan p = plan_bends(knot, limited);
  check_plan(knot, p, limited);
  EXPECT_LE(p.max_bend_achieved_deg, 30.0 + 1e-9);
  EXPECT_GT(p.steps.size(), coarse.steps.size());

  BendOptions fine;
  fine.tolerance_mm = 0.05;
  const BendPlan pf = plan_bends(knot, fine);
  check_plan(knot, pf, fine);
  EXPECT_GT(pf.steps.size(), plan_bends(knot, {}).steps.size());

  BendOptions bad;
  bad.tolerance_mm = 0.0;
  EXPECT_THROW(plan_bends(knot, bad), OptionError);
  bad = {};
  bad.max_bend_deg = 180.0;
  EXPECT_THROW(plan_bends(knot, bad), OptionError);
  bad = {};
  bad.max_bend_deg = -1.0;
  EXPECT_THROW(plan_bends(knot, bad), OptionError);
}

// ---------------------------------------------------------------------------------------------
// Relaxing

TEST(FabricateRelax, OpensTheHairpinWhenAllowedAndReportsItWhenNot) {
  const ClosedBSpline s = spline_of(teardrop(30.0, 20.0, 0.5), 400);  // tight end 3.33 mm
  ASSERT_EQ(find_tight_spots(s, 5.0).size(), 1u);
  RelaxOptions opt;
  opt.min_bend_radius_mm = 5.0;
  const RelaxResult r = relax_bends(s, opt);
  EXPECT_TRUE(r.remaining.empty());
  EXPECT_GE(min_bend_radius(r.spline), 5.0 * (1.0 - 1e-6));
  EXPECT_LE(r.max_displacement_mm, r.displacement_limit_mm + 1e-9);
  EXPECT_DOUBLE_EQ(r.displacement_limit_mm, 15.0);  // the default 3 · min radius
  EXPECT_GT(r.iterations, 0);
  // Local: the round end (x = −30) has not moved.
  EXPECT_LT(r.moved_control_points, s.num_control_points() / 2);
  const double t_round = s.closest_parameter(Vec3(-30.0, 0.0, 0.0));
  EXPECT_LT((r.spline.evaluate(t_round) - s.evaluate(t_round)).norm(), 1e-12);

  RelaxOptions held = opt;
  held.max_displacement_mm = 0.05;
  const RelaxResult h = relax_bends(s, held);
  ASSERT_EQ(h.remaining.size(), 1u);
  EXPECT_LT(h.remaining[0].radius_mm, 5.0);
  EXPECT_LE(h.max_displacement_mm, 0.05 + 1e-9);

  // Nothing to do: unchanged.
  const ClosedBSpline c = spline_of(circle(30.0), 32);
  const RelaxResult none = relax_bends(c, opt);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.moved_control_points, 0);
  EXPECT_TRUE(none.remaining.empty());

  RelaxOptions bad;
  EXPECT_THROW(relax_bends(s, bad), OptionError);
  bad.min_bend_radius_mm = 5.0;
  bad.max_iterations = 0;
  EXPECT_THROW(relax_bends(s, bad), OptionError);
  bad.max_iterations = 10;
  bad.max_displacement_mm = -1.0;
  EXPECT_THROW(relax_bends(s, bad), OptionError);
}

TEST(FabricateRelax, RoundsTheCornersOfASquareWithoutFlatteningIt) {
  // A 40 mm square with corners of radius 2 mm, asked for 5 mm: opening a corner moves its apex
  // by about (5 − 2)(√2 − 1) = 1.2 mm; the sides must stay where they are, near enough.
  const double side = 40.0, rc = 2.0;
  const double seg = side - 2.0 * rc, arc = 0.5 * kPi * rc, L = 4.0 * (seg + arc);
  const Shape square = [=](double th) {
    const double s = th / (2.0 * kPi) * L;
    const int q = std::min(3, static_cast<int>(s / (seg + arc)));
    const double u = s - q * (seg + arc);
    Vec3 p;
    if (u < seg) {
      p = Vec3(-0.5 * seg + u, -0.5 * side, 0.0);
    } else {
      const double a = -0.5 * kPi + (u - seg) / rc;
      p = Vec3(0.5 * seg + rc * std::cos(a), -0.5 * side + rc + rc * std::sin(a), 0.0);
    }
    const double ang = q * 0.5 * kPi;
    return Vec3(std::cos(ang) * p.x() - std::sin(ang) * p.y(),
                std::sin(ang) * p.x() + std::cos(ang) * p.y(), 0.0);
  };
  const ClosedBSpline s = spline_of(square, 150);
  ASSERT_EQ(find_tight_spots(s, 5.0).size(), 4u);
  RelaxOptions opt;
  opt.min_bend_radius_mm = 5.0;
  const RelaxResult r = relax_bends(s, opt);
  EXPECT_TRUE(r.remaining.empty());
  EXPECT_GE(min_bend_radius(r.spline), 5.0 * (1.0 - 1e-6));
  EXPECT_LT(r.max_displacement_mm, 3.0);
  // The middle of each side stays within 0.5 mm.
  for (int q = 0; q < 4; ++q) {
    const double t = s.closest_parameter(square(2.0 * kPi * (q + 0.5 * seg / (seg + arc)) / 4.0));
    EXPECT_LT((r.spline.evaluate(t) - s.evaluate(t)).norm(), 0.5) << "side " << q;
  }
}

}  // namespace
}  // namespace ws
