// The jig (fabricate/jig.h) on procedural wires and in a pack made from the bundled model: one
// closed, manifold solid without self-intersections (read back from jig.stl), grooves on the
// wire's centre line, posts and clips clear of the rest of the wire, no unsupported stretch over
// the span, and bad options refused with their key.
#include "wiresculpt/fabricate/jig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "support/cli.h"
#include "support/mesh_checks.h"
#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/core/vectors.h"
#include "wiresculpt/export/curve_readers.h"
#include "wiresculpt/fabricate/solids.h"
#include "wiresculpt/mesh/closest_point.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/pipeline/params.h"

namespace ws {
namespace {

using test::quoted;
using test::run_cli;
using test::slurp;

// STL lists each triangle's corners; the same corner is written with the same bits each time.
TriMesh weld(const TriMesh& m) {
  std::map<std::array<double, 3>, int> index;
  TriMesh out;
  std::vector<Vec3> v;
  out.F.resize(m.F.rows(), 3);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.vertex(m.F(f, k));
      const auto [it, added] = index.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(v.size()));
      if (added) v.push_back(p);
      out.F(f, k) = it->second;
    }
  out.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return out;
}

bool in_stretch(double s, double from, double to, double margin, double length) {
  from -= margin, to += margin;
  auto wrap = [&](double a) { return std::fmod(std::fmod(a, length) + length, length); };
  const double a = wrap(s - from), span = wrap(to - from);
  return margin * 2.0 + 1.0 >= length || a <= span;
}

struct Grip {
  double from, to;
};

// Checks a jig against its wire: the solid, the grooves, the clearances and the spans.
// span_mm 0: the span is not checked.
void check_jig(const TriMesh& solid, const ClosedBSpline& wire, const std::vector<Grip>& grips,
               const std::vector<double>& arcs, double wire_mm, double clearance_mm, double span_mm,
               double post_clearance_mm) {
  const SolidCheck c = check_solid(solid);
  EXPECT_TRUE(c.valid()) << c.problem();
  EXPECT_EQ(c.components, 1);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(solid, &why)) << why;
  EXPECT_EQ(test::count_boundary_edges(solid), 0);
  EXPECT_GT(test::signed_volume(solid), 0.0);

  const double L = wire.length();
  ASSERT_FALSE(arcs.empty());
  double largest = 0.0;
  for (size_t k = 0; k < arcs.size(); ++k) {
    double d = arcs[(k + 1) % arcs.size()] - arcs[k];
    if (d <= 0.0) d += L;
    largest = std::max(largest, d);
  }
  if (span_mm > 0.0) {
    EXPECT_LE(largest, span_mm + 1e-6);
  }

  const ClosestPointQuery query(solid);
  const double r_wire = 0.5 * wire_mm, r_groove = 0.5 * (wire_mm + clearance_mm);
  const Eigen::MatrixX3d pts = wire.sample_by_arc_length(0.25);
  const int n = static_cast<int>(pts.rows());
  int in_grooves = 0;
  double worst_clear = INFINITY;
  for (int i = 0; i < n; ++i) {
    const double s = L * i / n;
    const Vec3 p = pts.row(i).transpose();
    const double dist = (position(solid, query.closest(p)) - p).norm();
    bool gripped = false, near_clip = false;
    for (const Grip& g : grips) {
      gripped = gripped || in_stretch(s, g.from, g.to, -0.5, L);  // half a mm inside the ends
      near_clip = near_clip || in_stretch(s, g.from, g.to, 10.0, L);
    }
    if (gripped) {
      // In a groove: the centre line is the groove's axis, within half the clearance.
      EXPECT_NEAR(dist, r_groove, 0.5 * clearance_mm + 0.02) << "at " << s << " mm of wire";
      EXPECT_GT(dist, r_wire) << "the wire cuts into the groove at " << s << " mm";
      ++in_grooves;
    } else if (!near_clip) {
      worst_clear = std::min(worst_clear, dist - r_wire);
    }
  }
  EXPECT_GT(in_grooves, 0);
  EXPECT_GE(worst_clear, post_clearance_mm - 0.05) << "a post or clip crowds the wire";
}

ClosedBSpline torus_knot(double scale) {
  const int samples = 90;
  Eigen::MatrixX3d P(samples, 3);
  for (int i = 0; i < samples; ++i) {
    const double t = 2.0 * M_PI * i / samples, rr = 40.0 + 15.0 * std::cos(3 * t);
    P.row(i) << scale * rr * std::cos(2 * t), scale * rr * std::sin(2 * t),
        scale * 15.0 * std::sin(3 * t);
  }
  return make_closed_bspline(P);
}

TEST(Jig, TorusKnotStandingOnItsSideAndFlat) {
  const ClosedBSpline knot = torus_knot(1.0);
  const Vec3 ups[] = {Vec3::UnitZ(), Vec3::UnitY()};
  for (const Vec3& up : ups) {
    SCOPED_TRACE("up " + std::to_string(up.y()));
    JigOptions o;
    o.wire_mm = 1.628;
    const Jig jig = make_jig(knot, up, o);
    std::vector<Grip> grips;
    std::vector<double> arcs;
    for (const JigSupport& s : jig.supports) {
      grips.push_back({s.grip_from_mm, s.grip_to_mm});
      arcs.push_back(s.arc_mm);
      EXPECT_GE(s.clearance_mm, o.post_clearance_mm);
      EXPECT_GT(s.post_radius_base_mm, s.post_radius_top_mm);
    }
    EXPECT_NEAR(
        jig.largest_span_mm,
        [&] {
          double g = 0.0;
          for (size_t k = 0; k < arcs.size(); ++k)
            g = std::max(
                g, std::fmod(arcs[(k + 1) % arcs.size()] - arcs[k] + knot.length(), knot.length()));
          return g;
        }(),
        1e-9);
    // Lying flat (z up) every stretch can be reached from below; standing on its side (y up)
    // the steep parts are held by side clips, so both keep within the span.
    const bool flat = up.z() == 1.0;
    int sides = 0;
    for (const JigSupport& s : jig.supports) sides += s.kind == JigSupportKind::Side;
    if (!flat) EXPECT_GT(sides, 0);
    check_jig(jig.solid, knot, grips, arcs, o.wire_mm, o.clearance_mm, o.span(),
              o.post_clearance_mm);
    EXPECT_EQ(jig.notes.empty(), jig.largest_span_mm <= o.span());
    // Taller posts are thicker.
    const auto [lo, hi] = std::minmax_element(jig.supports.begin(), jig.supports.end(),
                                              [](const JigSupport& a, const JigSupport& b) {
                                                return a.post_height_mm < b.post_height_mm;
                                              });
    if (hi->post_height_mm > lo->post_height_mm + 10.0) {
      EXPECT_GT(hi->post_radius_base_mm, lo->post_radius_base_mm);
    }
    EXPECT_GT(jig.volume_mm3, 0.0);
    // Written as STL (single precision) and read back, it is still a valid solid.
    const std::filesystem::path stl = test::temp_dir("jig_knot") / "jig.stl";
    write_stl(stl, jig.solid);
    const SolidCheck back = check_solid(weld(read_mesh(stl).mesh));
    EXPECT_TRUE(back.valid()) << back.problem();
    EXPECT_EQ(back.components, 1);
    EXPECT_NEAR(back.volume, jig.volume_mm3, 1e-6 * jig.volume_mm3);
    std::filesystem::remove_all(stl.parent_path());
  }
}

// A tall thin loop standing upright (120 mm high, 40 mm wide, a little out of its plane): most of
// it is steeper than an under clip allows, and a post under its top would meet its bottom. Side
// clips hold the steep legs, so no stretch is left over the span; every post stays clear of the
// whole wire, every arm and clip clear of it beyond its grip, the mouth of each side clip opens
// away from its post, and the solid holds the wire in its grooves.
ClosedBSpline tall_loop() {
  const int samples = 80;
  Eigen::MatrixX3d P(samples, 3);
  for (int i = 0; i < samples; ++i) {
    const double t = 2.0 * M_PI * i / samples;
    P.row(i) << 20.0 * std::cos(t), 60.0 + 60.0 * std::sin(t), 5.0 * std::sin(2.0 * t);
  }
  return make_closed_bspline(P);
}

TEST(Jig, SideClipsHoldASteepLoop) {
  const ClosedBSpline loop = tall_loop();
  const Vec3 up = Vec3::UnitY();
  JigOptions o;
  const Jig jig = make_jig(loop, up, o);
  ASSERT_FALSE(jig.supports.empty());
  EXPECT_LE(jig.largest_span_mm, o.span()) << jig.supports.size() << " supports";
  EXPECT_TRUE(jig.notes.empty());
  std::vector<Grip> grips;
  std::vector<double> arcs;
  const Eigen::MatrixX3d pts = loop.sample_by_arc_length(0.25);
  const double L = loop.length(), r_wire = 0.5 * o.wire_mm;
  int steep_sides = 0;
  for (const JigSupport& s : jig.supports) {
    SCOPED_TRACE("support at " + std::to_string(s.arc_mm) + " mm, " +
                 jig_support_kind_name(s.kind));
    grips.push_back({s.grip_from_mm, s.grip_to_mm});
    arcs.push_back(s.arc_mm);
    EXPECT_GE(s.clearance_mm, o.post_clearance_mm);
    EXPECT_GT(s.post_radius_base_mm, s.post_radius_top_mm);
    const Vec3 tangent = loop.derivative(loop.parameter_at_length(s.arc_mm), 1).normalized();
    EXPECT_NEAR(s.mouth.norm(), 1.0, 1e-9);
    EXPECT_NEAR(s.mouth.dot(tangent), 0.0, 1e-9);
    // The post is straight and upright, from the plate to the support's height.
    const Vec3 foot = s.base_mm, top = s.post_top_mm;
    EXPECT_NEAR((top - foot).normalized().dot(up), 1.0, 1e-9);
    EXPECT_NEAR((top - foot).norm(), s.post_height_mm, 1e-9);
    if (s.kind == JigSupportKind::Side) {
      if (std::abs(tangent.dot(up)) > 0.8) ++steep_sides;
      // The arm is short and about horizontal (the post's top a little above its axis), and the
      // mouth opens away from it.
      Vec3 to_post = top - s.arm_end_mm;
      EXPECT_LT(std::abs(to_post.dot(up)), 1.0);
      to_post -= to_post.dot(up) * up;
      EXPECT_NEAR(to_post.norm(), s.arm_mm, 1e-9);
      EXPECT_GT(s.arm_mm, 0.0);
      EXPECT_LE(s.arm_mm, 25.0);
      EXPECT_LT(s.mouth.dot(to_post.normalized()), -0.5);
    }
    // The post clears the wire everywhere but at an under clip's own grip.
    for (int i = 0; i < pts.rows(); ++i) {
      const double arc = L * i / pts.rows();
      if (s.kind == JigSupportKind::Under && in_stretch(arc, s.grip_from_mm, s.grip_to_mm, 0.5, L))
        continue;
      double u = 0.0;
      const Vec3 p = pts.row(i).transpose();
      const double gap =
          point_segment_distance(p, foot, top, &u) -
          (s.post_radius_base_mm + u * (s.post_radius_top_mm - s.post_radius_base_mm));
      EXPECT_GE(gap - r_wire, o.post_clearance_mm - 0.05) << "at " << arc << " mm of wire";
    }
  }
  EXPECT_GE(steep_sides, 4) << jig.supports.size() << " supports";
  check_jig(jig.solid, loop, grips, arcs, o.wire_mm, o.clearance_mm, o.span(), o.post_clearance_mm);
  EXPECT_TRUE(jig.fits_bed);
  // Split for a small bed, every side post stands on one part (its foot within the part's plate).
  JigOptions small = o;
  small.bed_mm = 0.8 * std::max(jig.footprint_mm[0], jig.footprint_mm[1]);
  const Jig split = make_jig(loop, up, small);
  EXPECT_GT(split.parts, 1) << (split.notes.empty() ? "" : split.notes.back());
  {
    std::vector<int> held(split.supports.size(), 0);
    for (const JigPart& p : split.pieces) {
      const SolidCheck c = check_solid(p.solid);
      EXPECT_TRUE(c.valid()) << p.label << ": " << c.problem();
      EXPECT_EQ(c.components, 1) << p.label;
      for (int k : p.supports) ++held[k];
    }
    for (int n : held) EXPECT_EQ(n, 1);
  }
  // Written as STL (single precision) and read back, still a valid solid.
  const std::filesystem::path stl = test::temp_dir("jig_loop") / "jig.stl";
  write_stl(stl, jig.solid);
  const SolidCheck back = check_solid(weld(read_mesh(stl).mesh));
  EXPECT_TRUE(back.valid()) << back.problem();
  EXPECT_EQ(back.components, 1);
  std::filesystem::remove_all(stl.parent_path());
}

// A closed outline in the plane drawn piece by piece (points 0.5 mm apart along straight pieces,
// 16 along a half circle), as a closed spline lying nearly flat: each point the mean of itself and
// its two neighbours (corners rounded a little), lifted a little out of the plane so that the
// clips' tops are not all coplanar.
struct FlatOutline {
  std::vector<Vec2> pts;
  void line(const Vec2& a, const Vec2& b) {
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.5));
    for (int k = 0; k < n; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  // About `centre`, of radius r, from the angle `from`, anticlockwise (way +1) or clockwise (-1).
  void half_circle(const Vec2& centre, double r, double from, double way) {
    for (int k = 0; k < 16; ++k) {
      const double a = from + way * M_PI * k / 16.0;
      pts.push_back(centre + r * Vec2(std::cos(a), std::sin(a)));
    }
  }
  ClosedBSpline spline() const {
    const int n = static_cast<int>(pts.size());
    Eigen::MatrixX3d P(n, 3);
    for (int i = 0; i < n; ++i) {
      Vec2 sum = Vec2::Zero();
      for (int k = -1; k <= 1; ++k) sum += pts[((i + k) % n + n) % n];
      const Vec2 q = sum / 3.0;
      P.row(i) << q.x(), q.y(), 0.02 * q.x() + 0.01 * q.y();
    }
    return make_closed_bspline(P);
  }
};

// A flat loop with a narrow hairpin lying on the plate: the legs 4.7 mm apart, so that each
// crowds the other (a clip body 2.1 mm to the side of one leg would come within 2 mm of the
// other), and its tip bent to a radius of about 2.4 mm, where a clip of the nominal section
// swept along the bend would fold over itself (its inner side reaches 2.1 mm towards the bend's
// centre). The clip at the tip, its inner side narrowed, is the only one that can hold that
// stretch, and with it no stretch is longer than the span; its solid is valid, and the centre
// line stays on its groove's axis all round the bend.
ClosedBSpline hairpin_loop(double half_gap, double tip_x = 45.0) {
  // From the hairpin's root round a square and back, out along one leg, round the tip and back
  // along the other.
  const std::vector<Vec2> corners{{20.0, -half_gap}, {20.0, -30.0}, {-30.0, -30.0},
                                  {-30.0, 30.0},     {20.0, 30.0},  {20.0, half_gap},
                                  {tip_x, half_gap}};
  FlatOutline outline;
  for (size_t k = 0; k + 1 < corners.size(); ++k) outline.line(corners[k], corners[k + 1]);
  outline.half_circle({tip_x, 0.0}, half_gap, M_PI / 2.0, -1.0);
  outline.line({tip_x, -half_gap}, {20.0, -half_gap});
  return outline.spline();
}

TEST(Jig, ANarrowedClipHoldsATightHairpin) {
  const ClosedBSpline wire = hairpin_loop(2.35);
  const double L = wire.length();
  double tip_arc = 0.0, tip_radius = INFINITY;
  for (double s = 0.0; s < L; s += 0.1) {
    const double t = wire.parameter_at_length(s);
    if (wire.evaluate(t).x() > 40.0 && 1.0 / wire.curvature(t) < tip_radius)
      tip_radius = 1.0 / wire.curvature(t), tip_arc = s;
  }
  JigOptions o;
  // The nominal section (2.11 mm to the side for this wire) folds on a bend under 2.84 mm.
  ASSERT_LT(tip_radius, 2.7);
  ASSERT_GT(tip_radius, 2.2);
  // Flat, and tilted by 20° across the legs (a tilt at which an earlier attempt at such clips
  // never finished).
  for (const Vec3& up : {Vec3(Vec3::UnitZ()), Vec3(std::sin(0.35), 0.0, std::cos(0.35))}) {
    SCOPED_TRACE("up " + std::to_string(up.x()));
    const Jig jig = make_jig(wire, up, o);
    ASSERT_FALSE(jig.supports.empty());
    EXPECT_LE(jig.largest_span_mm, o.span()) << jig.supports.size() << " supports";
    EXPECT_TRUE(jig.notes.empty()) << jig.notes.front();
    std::vector<Grip> grips;
    std::vector<double> arcs;
    const JigSupport* at_tip = nullptr;
    for (const JigSupport& s : jig.supports) {
      grips.push_back({s.grip_from_mm, s.grip_to_mm});
      arcs.push_back(s.arc_mm);
      EXPECT_GE(s.clearance_mm, o.post_clearance_mm);
      if (in_stretch(tip_arc, s.grip_from_mm, s.grip_to_mm, 0.0, L)) at_tip = &s;
    }
    check_jig(jig.solid, wire, grips, arcs, o.wire_mm, o.clearance_mm, o.span(),
              o.post_clearance_mm);
    // Tilted, the legs stand at other heights and the span may be kept without the tip.
    if (up.z() != 1.0) continue;
    ASSERT_NE(at_tip, nullptr) << "no clip holds the hairpin's tip";
    // Without it the legs would go unsupported: its neighbours are more than the span apart.
    {
      std::vector<double> others;
      for (double a : arcs)
        if (a != at_tip->arc_mm) others.push_back(a);
      double largest = 0.0;
      for (size_t k = 0; k < others.size(); ++k)
        largest = std::max(largest, std::fmod(others[(k + 1) % others.size()] - others[k] + L, L));
      EXPECT_GT(largest, o.span());
    }
    // All round the tip's grip, every 0.1 mm: the centre line on the groove's axis.
    const ClosestPointQuery query(jig.solid);
    const double r_groove = 0.5 * (o.wire_mm + o.clearance_mm);
    const double grip = std::fmod(at_tip->grip_to_mm - at_tip->grip_from_mm + L, L);
    for (double d = 0.5; d <= grip - 0.5; d += 0.1) {
      const Vec3 p =
          wire.evaluate(wire.parameter_at_length(std::fmod(at_tip->grip_from_mm + d, L)));
      EXPECT_NEAR((position(jig.solid, query.closest(p)) - p).norm(), r_groove,
                  0.5 * o.clearance_mm + 0.02)
          << d << " mm into the tip's grip";
    }
  }
}

// Three strands 4.6 mm apart for 80 mm, lying flat (a meander, closed round the outside): a clip
// of the nominal section on the middle one comes within 2 mm of both others (4.6 - 2.11 - 0.81 =
// 1.7 mm) and a side clip's arm would cross one, so the middle strand's clips are made thinner
// on both sides, and it is held within the span with every clip clear of the other strands.
ClosedBSpline meander(double gap) {
  FlatOutline outline;
  outline.line({-20.0, -gap}, {80.0, -gap});
  outline.half_circle({80.0, -0.5 * gap}, 0.5 * gap, -M_PI / 2.0, 1.0);  // round the right
  outline.line({80.0, 0.0}, {0.0, 0.0});
  outline.half_circle({0.0, 0.5 * gap}, 0.5 * gap, -M_PI / 2.0, -1.0);  // round the left
  outline.line({0.0, gap}, {100.0, gap});
  outline.line({100.0, gap}, {100.0, -30.0});
  outline.line({100.0, -30.0}, {-20.0, -30.0});
  outline.line({-20.0, -30.0}, {-20.0, -gap});
  return outline.spline();
}

TEST(Jig, ClipsBetweenCloseStrandsAreNarrowed) {
  const ClosedBSpline wire = meander(4.6);
  JigOptions o;
  const Jig jig = make_jig(wire, Vec3::UnitZ(), o);
  ASSERT_FALSE(jig.supports.empty());
  EXPECT_LE(jig.largest_span_mm, o.span()) << jig.supports.size() << " supports";
  std::vector<Grip> grips;
  std::vector<double> arcs;
  int on_middle = 0;
  for (const JigSupport& s : jig.supports) {
    grips.push_back({s.grip_from_mm, s.grip_to_mm});
    arcs.push_back(s.arc_mm);
    EXPECT_GE(s.clearance_mm, o.post_clearance_mm);
    on_middle += std::abs(s.point_mm.y()) < 1.0 && s.point_mm.x() > 5.0 && s.point_mm.x() < 75.0;
  }
  EXPECT_GE(on_middle, 1);
  check_jig(jig.solid, wire, grips, arcs, o.wire_mm, o.clearance_mm, o.span(), o.post_clearance_mm);

  // 3.6 mm apart there is no room even for the thinnest wall: the middle strand is left
  // unsupported, and the note says where and why.
  const ClosedBSpline tight = meander(3.6);
  const Jig crowded = make_jig(tight, Vec3::UnitZ(), o);
  EXPECT_GT(crowded.largest_span_mm, 60.0);
  ASSERT_FALSE(crowded.notes.empty());
  EXPECT_NE(crowded.notes.front().find("comes within 3.6 mm of another strand"), std::string::npos)
      << crowded.notes.front();
  const double L = tight.length();
  double middle = 0.0;  // the arc length at the middle strand's midpoint
  for (double s = 0.0; s < L; s += 0.1) {
    const Vec3 p = tight.evaluate(tight.parameter_at_length(s));
    if (std::abs(p.x() - 40.0) < 0.1 && std::abs(p.y()) < 0.5) middle = s;
  }
  EXPECT_TRUE(in_stretch(middle, crowded.largest_span_from_mm, crowded.largest_span_to_mm, 0.0, L))
      << middle << " not in " << crowded.largest_span_from_mm << " .. "
      << crowded.largest_span_to_mm;
  EXPECT_NEAR(std::fmod(crowded.largest_span_to_mm - crowded.largest_span_from_mm + L, L),
              crowded.largest_span_mm, 1e-6);
}

// A plate larger than the bed is cut into labelled parts: each fits the bed and is one closed,
// manifold solid (also read back from STL), the parts do not overlap, lie within the whole, and
// together are the whole less the cuts' and keys' clearance and the engraved labels.
TEST(Jig, SplitsAPlateLargerThanTheBed) {
  const ClosedBSpline knot = torus_knot(1.0);
  JigOptions o;
  const Jig whole = make_jig(knot, Vec3::UnitZ(), o);
  ASSERT_TRUE(whole.fits_bed);
  ASSERT_TRUE(whole.pieces.empty());
  o.bed_mm = 70.0;
  ASSERT_GT(std::max(whole.footprint_mm[0], whole.footprint_mm[1]), o.bed_mm);
  const Jig jig = make_jig(knot, Vec3::UnitZ(), o);
  EXPECT_FALSE(jig.fits_bed);
  ASSERT_GE(jig.parts, 2);
  ASSERT_EQ(static_cast<int>(jig.pieces.size()), jig.parts);
  EXPECT_EQ(jig.supports.size(), whole.supports.size());
  std::set<std::string> labels;
  std::vector<int> held(jig.supports.size(), 0);
  double sum = 0.0, engraved = 0.0;
  std::vector<TriMesh> solids;
  for (const JigPart& p : jig.pieces) {
    SCOPED_TRACE("part " + p.label);
    labels.insert(p.label);
    const BoundingBox b = bounding_box(p.solid.V);
    EXPECT_LE(b.extent().x(), o.bed_mm);
    EXPECT_LE(b.extent().y(), o.bed_mm);
    const SolidCheck c = check_solid(p.solid);
    EXPECT_TRUE(c.valid()) << c.problem();
    EXPECT_EQ(c.components, 1);
    const std::filesystem::path stl = test::temp_dir("jig_part") / "part.stl";
    write_stl(stl, p.solid);
    const SolidCheck back = check_solid(weld(read_mesh(stl).mesh));
    EXPECT_TRUE(back.valid()) << back.problem();
    std::filesystem::remove_all(stl.parent_path());
    EXPECT_GT(p.label_mm3, 0.0);
    for (int s : p.supports) ++held[s];
    sum += c.volume;
    engraved += p.label_mm3;
    solids.push_back(p.solid);
  }
  EXPECT_EQ(labels.size(), jig.pieces.size());
  for (int n : held) EXPECT_EQ(n, 1);  // every post on exactly one part
  // Apart from each other, spanning the whole's box, and the whole less the
  // clearance and the labels.
  const TriMesh together = concatenate_meshes(solids);
  EXPECT_FALSE(check_solid(together).self_intersecting);
  const BoundingBox all = bounding_box(together.V);
  EXPECT_TRUE(all.min.isApprox(whole.box.min, 1e-6) && all.max.isApprox(whole.box.max, 1e-6))
      << all.min.transpose() << " / " << all.max.transpose();
  EXPECT_GT(jig.key_clearance_mm3, 0.0);
  EXPECT_NEAR(sum, whole.volume_mm3 - jig.key_clearance_mm3 - engraved, 1e-4 * whole.volume_mm3);
}

TEST(Jig, PackHasAJigThatHoldsItsWire) {
  const std::filesystem::path d = test::temp_dir("jig_pack");
  auto r = run_cli("generate " + quoted(test::bundled_spot()) + " -o " + quoted(d / "gen") +
                   " --resolution 60 -M 3 -K 2 --max-sites 8 --progress none -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("fabricate " + quoted(d / "gen") + " -o " + quoted(d / "pack") +
              " --size-mm 150 --jig-span-mm 30 --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rep = nlohmann::json::parse(slurp(d / "pack" / "report.json"));
  ASSERT_TRUE(rep.contains("jig"));
  const auto& j = rep["jig"];
  std::vector<Grip> grips;
  std::vector<double> arcs;
  for (const auto& s : j["supports"]) {
    grips.push_back({s["grip_from_mm"].get<double>(), s["grip_to_mm"].get<double>()});
    arcs.push_back(s["arc_mm"].get<double>());
  }
  // Spot's wire runs steeply down and up the legs, where no clip can hold it from below: side
  // clips hold it there, and no stretch is left longer than the limit.
  EXPECT_EQ(j["span_limit_mm"].get<double>(), 30.0);
  const double largest = j["largest_unsupported_span_mm"].get<double>();
  EXPECT_LE(largest, 30.0);
  EXPECT_EQ(largest > 30.0, !j["notes"].empty()) << largest;
  int sides = 0;
  for (const auto& s : j["supports"]) {
    const std::string kind = s["kind"].get<std::string>();
    EXPECT_TRUE(kind == "under" || kind == "side") << kind;
    sides += kind == "side";
  }
  EXPECT_GT(sides, 0);
  EXPECT_TRUE(j["fits_bed"].get<bool>());
  EXPECT_EQ(j["parts"].get<int>(), 1);
  // The wire as the pack's curve file has it (the same spline the jig was made for).
  const std::string md = slurp(d / "pack" / "report.md");
  EXPECT_NE(md.find("| J1 |"), std::string::npos);
  EXPECT_NE(md.find("| side: arm "), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(d / "pack" / "jig.svg"));
  // jig.obj and jig.stl hold the same triangles, with vertices already at single precision.
  const TriMesh solid = read_mesh(d / "pack" / "jig.obj").mesh;
  const TriMesh stl = weld(read_mesh(d / "pack" / "jig.stl").mesh);
  EXPECT_EQ(stl.num_faces(), solid.num_faces());
  {
    // Read back at single precision, jig.stl itself is a closed manifold solid.
    const SolidCheck back = check_solid(stl);
    EXPECT_TRUE(back.valid()) << back.problem();
    EXPECT_EQ(back.components, 1);
  }
  EXPECT_NEAR(test::signed_volume(stl), j["volume_mm3"].get<double>(),
              1e-4 * j["volume_mm3"].get<double>());
  const ClosedBSpline wire = read_curve_file(d / "pack" / "wire.obj").spline;
  check_jig(solid, wire, grips, arcs, rep["wire"]["diameter_mm"].get<double>(),
            j["clearance_mm"].get<double>(), 0.0, j["post_clearance_mm"].get<double>());
  const SolidCheck c = check_solid(solid);
  EXPECT_TRUE(c.valid()) << c.problem();
  EXPECT_EQ(c.components, 1);
  // On a bed smaller than the plate the jig comes as parts, each in its file, listed in the report.
  r = run_cli("fabricate " + quoted(d / "gen") + " -o " + quoted(d / "split") +
              " --size-mm 150 --jig-span-mm 30 --jig-bed-mm 100 --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  {
    const nlohmann::json js = nlohmann::json::parse(slurp(d / "split" / "report.json"))["jig"];
    EXPECT_FALSE(js["fits_bed"].get<bool>());
    EXPECT_GE(js["parts"].get<int>(), 2);
    EXPECT_EQ(js["part_list"].size(), js["parts"].get<size_t>());
    EXPECT_FALSE(std::filesystem::exists(d / "split" / "jig.stl"));
    const std::string split_md = slurp(d / "split" / "report.md");
    for (const auto& p : js["part_list"]) {
      const std::string file = p["file"].get<std::string>();
      EXPECT_NE(split_md.find(file), std::string::npos) << file;
      const SolidCheck back = check_solid(weld(read_mesh(d / "split" / file).mesh));
      EXPECT_TRUE(back.valid()) << file << ": " << back.problem();
      const BoundingBox b = bounding_box(read_mesh(d / "split" / file).mesh.V);
      const Vec3 up(js["up"][0].get<double>(), js["up"][1].get<double>(),
                    js["up"][2].get<double>());
      const Vec3 e = b.extent();
      // The two sides across the up axis fit the bed.
      for (int k = 0; k < 3; ++k)
        if (std::abs(up[k]) < 0.5) EXPECT_LE(e[k], 100.0) << file;
    }
  }
  // No jig with --no-jig.
  r = run_cli("fabricate " + quoted(d / "gen") + " -o " + quoted(d / "nojig") +
              " --no-jig --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "nojig" / "jig.stl"));
  EXPECT_FALSE(nlohmann::json::parse(slurp(d / "nojig" / "report.json")).contains("jig"));
  // Bad options name their key.
  for (const char* bad : {"--jig-span-mm 3", "--jig-clearance-mm 5", "--jig-bed-mm 1"}) {
    r = run_cli("fabricate " + quoted(d / "gen") + " -o " + quoted(d / "bad") + " " + bad +
                " --progress none");
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos)
        << bad << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(d / "bad"));
  }
  std::filesystem::remove_all(d);
}

TEST(Jig, BadOptionsAreOptionErrorsNamingTheirKey) {
  FabricationParams p;
  const std::pair<const char*, nlohmann::json> cases[] = {
      {"jig-span-mm", 3.0}, {"jig-clearance-mm", -1.0}, {"jig-bed-mm", 5.0}, {"jig", 3}};
  for (const auto& [key, value] : cases) {
    try {
      set_params(p, {{key, value}});
      ADD_FAILURE() << key << " = " << value.dump() << " was taken";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  }
  JigOptions o;
  o.span_mm = 2.0;
  EXPECT_THROW(o.validate(), OptionError);
}

TEST(Solids, UnionAndDifferenceOfBoxesAreValidSolids) {
  auto cube = [](const Vec3& lo, double side) {
    TriMesh m;
    m.V.resize(8, 3);
    for (int i = 0; i < 8; ++i)
      m.V.row(i) = (lo + side * Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)).transpose();
    m.F.resize(12, 3);
    m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
        1, 3, 5, 3, 7, 5;
    return m;
  };
  const TriMesh a = cube(Vec3::Zero(), 2.0), b = cube(Vec3(1, 1, 1), 2.0),
                far = cube(Vec3(10, 0, 0), 1.0);
  ASSERT_TRUE(check_solid(a).valid()) << check_solid(a).problem();
  const TriMesh parts[] = {a, b, far};
  const SolidCheck u = check_solid(solid_union(parts));
  EXPECT_TRUE(u.valid()) << u.problem();
  EXPECT_NEAR(u.volume, 8.0 + 8.0 - 1.0 + 1.0, 1e-9);
  EXPECT_EQ(u.components, 2);
  const SolidCheck d = check_solid(solid_difference(a, b));
  EXPECT_TRUE(d.valid()) << d.problem();
  EXPECT_NEAR(d.volume, 7.0, 1e-9);
  // Two overlapping cubes side by side without a boolean: self-intersecting.
  const TriMesh both[] = {a, b};
  EXPECT_TRUE(check_solid(concatenate_meshes(both)).self_intersecting);
}

}  // namespace
}  // namespace ws
