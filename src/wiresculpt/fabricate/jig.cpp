#include "wiresculpt/fabricate/jig.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <tuple>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/core/vectors.h"
#include "wiresculpt/fabricate/solids.h"

namespace ws {

const char* jig_support_kind_name(JigSupportKind kind) {
  return kind == JigSupportKind::Side ? "side" : "under";
}

double JigOptions::default_span_mm() const { return std::max(25.0, 25.0 * wire_mm); }

void JigOptions::validate() const {
  if (!(std::isfinite(wire_mm) && wire_mm > 0.0))
    throw OptionError("wire-mm", "wire-mm must be positive, got " + format_fixed(wire_mm, 3));
  if (!(std::isfinite(clearance_mm) && clearance_mm >= 0.0 && clearance_mm <= 2.0))
    throw OptionError("jig-clearance-mm",
                      "jig-clearance-mm must be in [0, 2], got " + format_fixed(clearance_mm, 3));
  if (!(std::isfinite(span_mm) && span_mm >= 0.0))
    throw OptionError("jig-span-mm", "jig-span-mm must be >= 0 (0: by the gauge), got " +
                                         format_fixed(span_mm, 3));
  if (span_mm > 0.0 && span_mm < 4.0 * (wire_mm + clearance_mm) + 8.0)
    throw OptionError("jig-span-mm", "jig-span-mm (" + format_fixed(span_mm, 1) +
                                         ") must leave room for the clips: at least " +
                                         format_fixed(4.0 * (wire_mm + clearance_mm) + 8.0, 1) +
                                         " mm for this wire");
  if (!(std::isfinite(bed_mm) && bed_mm >= 20.0))
    throw OptionError("jig-bed-mm",
                      "jig-bed-mm must be at least 20, got " + format_fixed(bed_mm, 1));
  if (!(post_clearance_mm >= 0.0 && plate_thickness_mm > 0.0 && segments >= 6))
    throw OptionError("jig: post clearance, plate thickness or segments out of range");
}

namespace {

constexpr double kSampleMm = 1.0;    // candidate spacing along the wire
constexpr double kMaxSlope = 0.8;    // |tangent · up| at a clip: 53° from horizontal
constexpr double kPostInClip = 0.6;  // how far a post reaches into its clip body
constexpr double kCutterOver = 1.5;  // the groove cutter runs past the body at each end
constexpr double kMaxArm = 15.0;     // a side clip's arm: at most this longer than the shortest

// The sizes of a clip for this wire. The body's section is the rectangle from -left to right
// across the wire (along mouth × tangent) and from bottom to top along the mouth, about the
// wire's centre; at a tight bend the side on the inside of the bend and the bottom may be
// narrower than the nominal half_width (clip_fits, body_clearance).
struct ClipShape {
  double r_wire = 0.0, r_groove = 0.0, wall = 0.0, half_width = 0.0, bottom = 0.0, top = 0.0;
  double left = 0.0, right = 0.0;
  ClipShape() = default;
  explicit ClipShape(const JigOptions& o)
      : r_wire(0.5 * o.wire_mm),
        r_groove(0.5 * (o.wire_mm + o.clearance_mm)),
        wall(std::max(1.2, 0.6 * o.wire_mm)),
        half_width(r_groove + wall),
        bottom(-(r_groove + wall)),
        // The mouth is 0.9 wire diameters wide: the wire snaps past it.
        top(std::sqrt(std::max(0.0, r_groove * r_groove - std::pow(0.45 * o.wire_mm, 2)))),
        left(half_width),
        right(half_width) {}
  // The thinnest wall left beside and under the groove at a tight bend.
  double min_side() const { return r_groove + 0.5 * wall; }
  double min_bottom() const { return r_groove + 0.7 * wall; }
};

// Wire samples every kSampleMm: parameter, position, unit tangent, arc length, and the largest
// curvature within half a spacing of the sample (found at quarter spacings) with the principal
// normal there (zero where the wire is straight).
struct WireSamples {
  std::vector<double> t, s, kappa;
  std::vector<Vec3> p, tangent, normal;
  double length = 0.0;
};

WireSamples sample_wire(const ClosedBSpline& w) {
  WireSamples ws;
  ws.length = w.length();
  const int n = std::max(16, static_cast<int>(std::ceil(ws.length / kSampleMm)));
  const Eigen::VectorXd t = w.parameters_by_arc_length(4 * n);
  std::vector<double> kappa(4 * n);
  for (int q = 0; q < 4 * n; ++q) kappa[q] = w.curvature(t[q]);
  for (int i = 0; i < n; ++i) {
    const double ti = t[4 * i];
    ws.t.push_back(ti);
    ws.s.push_back(ws.length * i / n);
    ws.p.push_back(w.evaluate(ti));
    ws.tangent.push_back(w.derivative(ti, 1).normalized());
    int peak = 4 * i;
    for (int d = -2; d <= 2; ++d) {
      const int q = ((4 * i + d) % (4 * n) + 4 * n) % (4 * n);
      if (kappa[q] > kappa[peak]) peak = q;
    }
    const Vec3 d1 = w.derivative(t[peak], 1).normalized(), d2 = w.derivative(t[peak], 2);
    const Vec3 across = d2 - d2.dot(d1) * d1;
    ws.normal.push_back(across.norm() > 1e-12 ? Vec3(across.normalized()) : Vec3::Zero());
    ws.kappa.push_back(kappa[peak]);
  }
  return ws;
}

double cyclic_gap(double a, double b, double length) {
  const double d = std::fmod(std::abs(a - b), length);
  return std::min(d, length - d);
}

// The open direction of a clip at a wire tangent: `toward` (up for an under clip, away from the
// arm for a side clip), made perpendicular to the tangent.
Vec3 open_direction(const Vec3& tangent, const Vec3& toward) {
  return (toward - toward.dot(tangent) * tangent).normalized();
}

// A box: centre ± half sizes along three orthonormal axes (the arms and braces of side clips).
struct Box3 {
  Vec3 centre = Vec3::Zero();
  Vec3 axes[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  Vec3 half = Vec3::Zero();
  // The box with square section of half side `half_side` from a to b (a ≠ b), its first axis
  // horizontal (across `up`) unless a→b is vertical.
  static Box3 along(const Vec3& a, const Vec3& b, double half_side, const Vec3& up) {
    Box3 x;
    x.centre = 0.5 * (a + b);
    x.axes[2] = (b - a).normalized();
    const Vec3 across = up.cross(x.axes[2]);
    x.axes[0] = across.norm() > 1e-6 ? across.normalized() : any_perpendicular(x.axes[2]);
    x.axes[1] = x.axes[2].cross(x.axes[0]).normalized();
    x.half = Vec3(half_side, half_side, 0.5 * (b - a).norm());
    return x;
  }
  double distance(const Vec3& p) const {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double out = std::abs((p - centre).dot(axes[k])) - half[k];
      if (out > 0.0) d2 += out * out;
    }
    return std::sqrt(d2);
  }
};

// One support at sample i, with its post and grip, if the wire there can take a clip; the
// smallest clearance to the rest of the wire is in clearance_mm.
struct Candidate {
  bool ok = false;
  JigSupport support;
  ClipShape shape;             // the clip's section, narrowed at a tight bend
  double grip = 0.0;           // half length of the clip body along the wire
  Vec3 toward = Vec3::Zero();  // the clip's open direction before it is made ⟂ the wire
  std::vector<Box3> arm;       // side clips: the arm and its brace
};

// Why candidates were turned down, for the message when none is left.
struct Rejections {
  int steep = 0, bent = 0, crowded = 0;
};

// A post's radii at the top and the foot for its height above the plate: thicker with height.
double post_radius_top(double height, double cap) { return std::min(cap, 1.2 + 0.01 * height); }
double post_radius_base(double height, double r_top) { return r_top + 0.3 + 0.015 * height; }

// The clip's frame at sample j: its mouth and the direction across the wire (the sweep's).
void clip_frame(const WireSamples& w, int j, const Vec3& toward, Vec3& open, Vec3& side) {
  open = open_direction(w.tangent[j], toward);
  side = open.cross(w.tangent[j]);
}

// Within `reach` samples of i the clip follows the wire: |tangent · toward| at most max_dot (an
// under clip: the wire not too steep; a side clip: the arm not along the wire, so the clip's
// frame does not turn over), and a body swept along the wire that does not fold over itself.
// A section swept along a bend of radius R folds where it reaches R towards the bend's centre,
// so every corner of it stays within 0.85 R - 0.3 mm that way (the groove's too): where the
// nominal section reaches further, the side on the inside of the bend and then the bottom are
// narrowed in `shape`, down to a wall of half and 0.7 the nominal; a bend tighter than that is
// refused. `shape` starts as `clip`.
bool clip_fits(const WireSamples& w, int i, int reach, const Vec3& toward, double max_dot,
               const ClipShape& clip, const JigOptions& o, ClipShape& shape, Rejections& why) {
  const int n = static_cast<int>(w.p.size());
  shape = clip;
  const double r_cut = clip.r_groove / std::cos(std::numbers::pi / o.segments);
  for (int k = -reach; k <= reach; ++k) {
    const int j = ((i + k) % n + n) % n;
    if (std::abs(w.tangent[j].dot(toward)) > max_dot) return ++why.steep, false;
    if (w.kappa[j] < 1e-9 || w.normal[j].squaredNorm() == 0.0) continue;
    const double limit = 0.85 / w.kappa[j] - 0.3;  // how far the section may reach inwards
    if (r_cut > limit) return ++why.bent, false;
    Vec3 open, side;
    clip_frame(w, j, toward, open, side);
    const double nx = w.normal[j].dot(side), ny = w.normal[j].dot(open);
    double& across = nx > 0.0 ? shape.right : shape.left;
    auto reach_y = [&] { return ny > 0.0 ? shape.top * ny : -shape.bottom * -ny; };
    if (across * std::abs(nx) + reach_y() > limit && std::abs(nx) > 1e-9)
      across = std::max(shape.min_side(), (limit - reach_y()) / std::abs(nx));
    if (across * std::abs(nx) + reach_y() > limit && ny < -1e-9)
      shape.bottom = -std::max(shape.min_bottom(), (limit - across * std::abs(nx)) / -ny);
    if (across * std::abs(nx) + reach_y() > limit + 1e-9) return ++why.bent, false;
  }
  return true;
}

// The distance from q to the clip's body around sample j: its section there (a rectangle across
// the wire) as a slab `thickness` thick along the wire.
double section_distance(const WireSamples& w, int j, const Vec3& toward, const ClipShape& shape,
                        double thickness, const Vec3& q) {
  Vec3 open, side;
  clip_frame(w, j, toward, open, side);
  const Vec3 d = q - w.p[j];
  const double x = d.dot(side), y = d.dot(open), z = d.dot(w.tangent[j]);
  const double dx = std::max({0.0, x - shape.right, -shape.left - x});
  const double dy = std::max({0.0, y - shape.top, shape.bottom - y});
  const double dz = std::max(0.0, std::abs(z) - 0.5 * thickness);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The smallest gap between the clip body at sample i (its sections at the samples it holds, as
// slabs as thick as their spacing) and the wire beyond the grip. Where the wire leaves the body
// (within kCutterOver + the clearance + 1 mm of the grip's ends) it only has to move away from the
// body at least half as fast as along a straight wire; wire that turns back there is -infinity.
// Where the closest wire is beside the body, the side facing it is narrowed (down to the thinnest
// wall, shape.min_side) until it clears, in up to three rounds.
double body_clearance(const WireSamples& w, int i, double grip, const Vec3& toward,
                      ClipShape& shape, const JigOptions& o) {
  const int n = static_cast<int>(w.p.size());
  const double spacing = w.length / n;
  const int held = static_cast<int>(std::floor(grip / spacing));
  const double leaving = kCutterOver + shape.r_wire + o.post_clearance_mm + 1.0;
  // Wire farther than this from the clip's centre is clear of it.
  const double body_reach =
      grip + std::hypot(std::max(shape.left, shape.right), std::max(-shape.bottom, shape.top));
  const double far = body_reach + shape.r_wire + o.post_clearance_mm + 1.0;
  for (int round = 0;; ++round) {
    double clearance = INFINITY;
    int worst_j = -1, worst_k = -1;
    for (int j = 0; j < n; ++j) {
      const double gap = cyclic_gap(w.s[j], w.s[i], w.length);
      if (gap <= grip || (w.p[j] - w.p[i]).norm() > far) continue;
      double d = INFINITY;
      int nearest = i;
      for (int k = -held; k <= held; ++k) {
        const int at = ((i + k) % n + n) % n;
        const double dk = section_distance(w, at, toward, shape, spacing, w.p[j]);
        if (dk < d) d = dk, nearest = at;
      }
      if (gap <= grip + leaving) {
        if (d < std::min(o.post_clearance_mm, 0.5 * (gap - grip))) return -INFINITY;
      } else if (d - shape.r_wire < clearance) {
        clearance = d - shape.r_wire, worst_j = j, worst_k = nearest;
      }
    }
    if (clearance >= o.post_clearance_mm || worst_j < 0 || round == 3) return clearance;
    Vec3 open, side;
    clip_frame(w, worst_k, toward, open, side);
    const double x = (w.p[worst_j] - w.p[worst_k]).dot(side);
    double& extent = x > 0.0 ? shape.right : shape.left;
    if (std::abs(x) <= extent) return clearance;  // above, below or past the end: no help
    const double narrowed =
        std::max(shape.min_side(), extent - (o.post_clearance_mm - clearance + 0.05));
    if (narrowed >= extent - 1e-6) return clearance;
    extent = narrowed;
  }
}

void fill_support(Candidate& c, const WireSamples& w, int i, double height, double r_top,
                  double r_base, double clearance) {
  JigSupport& s = c.support;
  s.arc_mm = w.s[i];
  s.grip_from_mm = std::fmod(w.s[i] - c.grip + w.length, w.length);
  s.grip_to_mm = std::fmod(w.s[i] + c.grip, w.length);
  s.point_mm = w.p[i];
  s.mouth = open_direction(w.tangent[i], c.toward);
  s.post_height_mm = height;
  s.post_radius_base_mm = r_base;
  s.post_radius_top_mm = r_top;
  s.clearance_mm = clearance;
  c.ok = true;
}

// An under clip at sample i: the post straight under the clip, the mouth up.
Candidate evaluate_under(const WireSamples& w, int i, const Vec3& up, double plate_top,
                         const ClipShape& clip, const JigOptions& o, Rejections& why) {
  Candidate c;
  const Vec3 p = w.p[i];
  const double slope = std::abs(w.tangent[i].dot(up));
  if (slope > kMaxSlope) return ++why.steep, c;
  const double cos_a = open_direction(w.tangent[i], up).dot(up);
  // The grip from the nominal section's post; a narrowed section's is no thicker.
  const double nominal_height = p.dot(up) + clip.bottom / cos_a + kPostInClip - plate_top;
  const double grip = post_radius_top(nominal_height, 0.8 * clip.half_width) + clip.r_wire +
                      o.post_clearance_mm + 0.5;
  const int reach = static_cast<int>(std::ceil((grip + kCutterOver) / kSampleMm));
  if (!clip_fits(w, i, reach, up, kMaxSlope + 0.1, clip, o, c.shape, why)) return c;
  ClipShape& shape = c.shape;
  const double top_depth = -shape.bottom / cos_a - kPostInClip;  // below the wire's centre
  const double height = p.dot(up) - top_depth - plate_top;       // above the plate
  const double r_top =
      post_radius_top(height, 0.8 * std::min(shape.left, shape.right));  // inside the clip
  const double r_base = post_radius_base(height, r_top);
  const Vec3 post_top = p - top_depth * up;
  const Vec3 post_base = p - (p.dot(up) - plate_top) * up;
  const int n = static_cast<int>(w.p.size());
  double clearance = INFINITY;
  for (int j = 0; j < n; ++j) {
    if (cyclic_gap(w.s[j], w.s[i], w.length) <= grip) continue;
    double u = 0.0;
    const double to_axis = point_segment_distance(w.p[j], post_top, post_base, &u);
    clearance = std::min(clearance, to_axis - (r_top + u * (r_base - r_top)) - clip.r_wire);
  }
  clearance = std::min(clearance, body_clearance(w, i, grip, up, shape, o));
  if (clearance < o.post_clearance_mm) return ++why.crowded, c;
  c.grip = grip;
  c.toward = up;
  c.support.kind = JigSupportKind::Under;
  c.support.base_mm = post_base;
  c.support.post_top_mm = post_top;
  c.support.arm_end_mm = post_top;
  fill_support(c, w, i, height, r_top, r_base, clearance);
  return c;
}

// Half the length of a side clip's body along the wire: where the wire leaves it, it is clear of
// the arm (the wire runs across the arm, which is as thick as 0.85 of the body).
double side_grip(const ClipShape& clip, const JigOptions& o) {
  return 1.2 * 0.85 * clip.half_width + clip.r_wire + o.post_clearance_mm + 0.5;
}

// A side clip's arm (docs/method.md §10): a box from inside the back of the clip body to just
// past the post's axis (`length` along a), as wide and as tall as the body's back seen along the
// arm (at least 0.85 of the body's width), so that no part of the body hangs below or beside it
// in the air when printed.
Box3 arm_web(const WireSamples& w, int i, const Vec3& a, const Vec3& arm_end, double length,
             double grip, const ClipShape& clip, const Vec3& up) {
  const int n = static_cast<int>(w.p.size());
  const double arm_half = 0.85 * clip.half_width;
  const Vec3 across = up.cross(a).normalized();
  double lo_x = -arm_half, hi_x = arm_half, lo_z = -arm_half, hi_z = arm_half;
  const int reach = static_cast<int>(std::floor((grip - 0.5) / kSampleMm));
  for (int k = -reach; k <= reach; ++k) {
    const int j = ((i + k) % n + n) % n;
    const Vec3 back =
        w.p[j] - (-clip.bottom - kPostInClip) * open_direction(w.tangent[j], -a) - arm_end;
    lo_x = std::min(lo_x, back.dot(across)), hi_x = std::max(hi_x, back.dot(across));
    lo_z = std::min(lo_z, back.dot(up)), hi_z = std::max(hi_z, back.dot(up));
  }
  Box3 b;
  b.axes[0] = across, b.axes[1] = up, b.axes[2] = a;
  b.half = Vec3(0.5 * (hi_x - lo_x), 0.5 * (hi_z - lo_z), 0.5 * length);
  b.centre = arm_end + 0.5 * (lo_x + hi_x) * across + 0.5 * (lo_z + hi_z) * up + 0.5 * length * a;
  return b;
}

// A side clip at sample i with its arm along the horizontal unit `a` (from the clip towards the
// post), `arm` mm from where it enters the clip body to the post's axis: the post, the arm and
// its brace, and their smallest gap to the wire (the post to all of it, the arm and brace beyond
// the grip, the body to the wire far along). Stops early once below post_clearance_mm. `clip`
// is the section fitted to the wire there (clip_fits).
Candidate side_at(const WireSamples& w, int i, const Vec3& up, const Vec3& a, double arm,
                  double plate_top, const ClipShape& clip, const JigOptions& o) {
  Candidate c;
  c.shape = clip;
  const Vec3 p = w.p[i];
  const Vec3 mouth = open_direction(w.tangent[i], -a);
  const double arm_half = 0.85 * clip.half_width;
  const Vec3 arm_end = p - (-clip.bottom - kPostInClip) * mouth;  // inside the body's back
  const Vec3 axis = arm_end + arm * a;                            // on the post's axis
  const double arm_z = arm_end.dot(up);
  const double height = arm_z + 0.3 * arm_half - plate_top;
  const double r_top = post_radius_top(height, arm_half - 0.35);  // inside the arm
  const double r_base = post_radius_base(height, r_top);
  const Vec3 post_top = axis + 0.3 * arm_half * up;
  const Vec3 post_base = axis - (arm_z - plate_top) * up;
  c.grip = side_grip(clip, o);
  c.arm.push_back(arm_web(w, i, a, arm_end, arm + r_top + 0.5, c.grip, clip, up));
  // The brace: from the post up to the arm's underside at 45° or steeper, 0.6 of the way to the
  // clip, so the arm's underside overhangs only its last 40 % (docs/method.md §10).
  const Box3& web = c.arm.front();
  const double web_low = web.centre.dot(up) - web.half.y();
  const double d = std::min(0.6 * arm, web_low - plate_top - 0.5);
  if (d > 1.5)
    c.arm.push_back(
        Box3::along(axis + (web_low - arm_z - d) * up + 0.5 * r_top * (a - up).normalized(),
                    axis + (web_low - arm_z + 0.35 * arm_half) * up - d * a, 0.6 * arm_half, up));
  const int n = static_cast<int>(w.p.size());
  double clearance = INFINITY;
  for (int j = 0; j < n && clearance >= o.post_clearance_mm; ++j) {
    double u = 0.0;
    const double to_axis = point_segment_distance(w.p[j], post_top, post_base, &u);
    clearance = std::min(clearance, to_axis - (r_top + u * (r_base - r_top)) - clip.r_wire);
    const double gap = cyclic_gap(w.s[j], w.s[i], w.length);
    if (gap <= c.grip) continue;
    // Where the wire leaves the body it passes the ends of the web behind it no closer than the
    // body's own ends; beyond that stretch the web, like the body, keeps its distance.
    if (gap > c.grip + kCutterOver + clip.r_wire + o.post_clearance_mm + 1.0)
      for (const Box3& b : c.arm) clearance = std::min(clearance, b.distance(w.p[j]) - clip.r_wire);
    else
      clearance = std::min(
          clearance, point_segment_distance(w.p[j], arm_end, axis) - 1.2 * arm_half - clip.r_wire);
  }
  if (clearance < o.post_clearance_mm) return c;
  clearance = std::min(clearance, body_clearance(w, i, c.grip, -a, c.shape, o));
  if (clearance < o.post_clearance_mm) return c;
  c.toward = -a;
  c.support.kind = JigSupportKind::Side;
  c.support.base_mm = post_base;
  c.support.post_top_mm = post_top;
  c.support.arm_end_mm = arm_end;
  c.support.arm_mm = arm;
  fill_support(c, w, i, height, r_top, r_base, clearance);
  return c;
}

// The arm directions tried around the wire at tangent t: square to the wire's horizontal part
// on either side and 30° either way from there, or for nearly vertical wire every 30°.
std::vector<Vec3> arm_directions(const Vec3& t, const Vec3& up) {
  const Vec3 flat = t - t.dot(up) * up;
  Vec3 e1, e2;
  if (flat.norm() > 0.3) {
    e1 = up.cross(flat).normalized();
    e2 = up.cross(e1);
  } else {
    e1 = any_perpendicular(up);
    e2 = up.cross(e1);
  }
  std::vector<Vec3> dirs;
  const int step = flat.norm() > 0.3 ? 180 : 30;
  for (int base = 0; base < 360; base += step)
    for (int turn : flat.norm() > 0.3 ? std::vector<int>{0, -30, 30} : std::vector<int>{0}) {
      const double angle = (base + turn) * std::numbers::pi / 180.0;
      const Vec3 a = std::cos(angle) * e1 + std::sin(angle) * e2;
      if (std::abs(a.dot(t)) <= 0.4) dirs.push_back(a);
    }
  return dirs;
}

// A side clip at sample i: of the arm directions, the one whose shortest clearing arm clears
// the rest of the wire best (gaps beyond 2 mm over the clearance count the same; then the
// shorter arm).
Candidate evaluate_side(const WireSamples& w, int i, const Vec3& up, double plate_top,
                        const ClipShape& clip, const JigOptions& o, Rejections& why) {
  const double arm_half = 0.85 * clip.half_width;
  const int reach = static_cast<int>(std::ceil((side_grip(clip, o) + kCutterOver) / kSampleMm));
  Candidate best;
  double best_key = -INFINITY;
  Rejections each;  // over the directions; the place counts once, for its likeliest reason
  bool fits = false;
  for (const Vec3& a : arm_directions(w.tangent[i], up)) {
    ClipShape shape;
    if (!clip_fits(w, i, reach, -a, 0.8, clip, o, shape, each)) continue;
    fits = true;
    for (double arm = arm_half + 1.0; arm <= arm_half + 1.0 + kMaxArm; arm += 1.0) {
      Candidate c = side_at(w, i, up, a, arm, plate_top, shape, o);
      if (!c.ok) continue;
      const double key = std::min(c.support.clearance_mm, o.post_clearance_mm + 2.0) - 0.01 * arm;
      if (key > best_key) best_key = key, best = std::move(c);
      break;
    }
  }
  if (!best.ok) ++(fits ? why.crowded : each.bent > 0 ? why.bent : why.steep);
  return best;
}

// A clip at sample i: under the wire where that works, else beside it.
Candidate evaluate_candidate(const WireSamples& w, int i, const Vec3& up, double plate_top,
                             const ClipShape& clip, const JigOptions& o, Rejections& why) {
  Rejections ignored;
  Candidate c = evaluate_under(w, i, up, plate_top, clip, o, ignored);
  return c.ok ? c : evaluate_side(w, i, up, plate_top, clip, o, why);
}

// The greedy walk from `first`: the farthest candidate within the span each time (the nearest
// one beyond it when none is within). Returns the chosen sample indices.
std::vector<int> walk(const std::vector<int>& ok, const WireSamples& w, int first, double span) {
  std::vector<int> chosen{first};
  const double L = w.length;
  const int m = static_cast<int>(ok.size());
  int at = static_cast<int>(std::find(ok.begin(), ok.end(), first) - ok.begin());
  double travelled = 0.0;  // from `first` to the last chosen
  for (;;) {
    // Candidates after `at`, in order, with their distance from the last chosen.
    int best = -1;
    double best_d = 0.0;
    for (int k = 1; k < m; ++k) {
      const int idx = ok[(at + k) % m];
      double d = w.s[idx] - w.s[ok[at]];
      if (d <= 0.0) d += L;
      if (travelled + d >= L - 1e-9) break;  // would pass the start again
      if (d <= span) {
        best = (at + k) % m, best_d = d;
      } else {
        if (best < 0) best = (at + k) % m, best_d = d;
        break;
      }
    }
    const double to_start = L - travelled;
    if (to_start <= span || best < 0) break;
    at = best;
    travelled += best_d;
    chosen.push_back(ok[at]);
  }
  return chosen;
}

// The longest arc between consecutive chosen samples; `from`, when given, is the position in
// `chosen` where the first such arc starts.
double largest_gap(const std::vector<int>& chosen, const WireSamples& w,
                   std::size_t* from = nullptr) {
  double g = 0.0;
  for (size_t k = 0; k < chosen.size(); ++k) {
    double d = w.s[chosen[(k + 1) % chosen.size()]] - w.s[chosen[k]];
    if (d <= 0.0) d += w.length;
    if (d > g) {
      g = d;
      if (from) *from = k;
    }
  }
  return g;
}

// The walk from up to 24 starts among the candidates within the first span, the best by its
// largest gap (any gap within the span counts the same) and then by its number of supports.
std::vector<int> best_walk(const std::vector<int>& ok, const WireSamples& w, double span) {
  size_t in_first_span = 1;
  while (in_first_span < ok.size() && w.s[ok[in_first_span]] - w.s[ok.front()] <= span)
    ++in_first_span;
  const size_t stride = std::max<size_t>(1, in_first_span / 24);
  auto key = [&](const std::vector<int>& plan) {
    return std::make_pair(std::max(largest_gap(plan, w), span), plan.size());
  };
  std::vector<int> best;
  for (size_t k = 0; k < in_first_span; k += stride) {
    std::vector<int> plan = walk(ok, w, ok[k], span);
    if (best.empty() || key(plan) < key(best)) best = std::move(plan);
  }
  return best;
}

// Meshes. Every builder returns an outward-oriented closed mesh.
void orient_outward(TriMesh& m) {
  double v = 0.0;
  for (int f = 0; f < m.num_faces(); ++f)
    v += m.vertex(m.F(f, 0)).dot(m.vertex(m.F(f, 1)).cross(m.vertex(m.F(f, 2))));
  if (v < 0.0) m.F.col(1).swap(m.F.col(2));
}

// A prism swept along the points `path` with the closed 2D profile `profile` (x along `side`, y
// along `open`, star-shaped about `centre`), capped at both ends by fans.
TriMesh sweep(const std::vector<Vec3>& path, const std::vector<Vec3>& side,
              const std::vector<Vec3>& open, const std::vector<Vec2>& profile, const Vec2& centre) {
  const int rings = static_cast<int>(path.size()), n = static_cast<int>(profile.size());
  TriMesh m;
  m.V.resize(rings * n + 2, 3);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < n; ++k)
      m.V.row(r * n + k) =
          (path[r] + profile[k].x() * side[r] + profile[k].y() * open[r]).transpose();
  const int c0 = rings * n, c1 = rings * n + 1;
  m.V.row(c0) = (path.front() + centre.x() * side.front() + centre.y() * open.front()).transpose();
  m.V.row(c1) = (path.back() + centre.x() * side.back() + centre.y() * open.back()).transpose();
  std::vector<Eigen::Vector3i> f;
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < n; ++k) {
      const int a = r * n + k, b = r * n + (k + 1) % n, c = a + n, d = b + n;
      f.emplace_back(a, b, d);
      f.emplace_back(a, d, c);
    }
  for (int k = 0; k < n; ++k) {
    f.emplace_back(c0, (k + 1) % n, k);
    f.emplace_back(c1, (rings - 1) * n + k, (rings - 1) * n + (k + 1) % n);
  }
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  orient_outward(m);
  return m;
}

// Two unit vectors making a right-handed frame with `axis`.
void perpendiculars(const Vec3& axis, Vec3& e1, Vec3& e2) {
  e1 = any_perpendicular(axis);
  e2 = axis.cross(e1).normalized();
}

TriMesh frustum(const Vec3& base, const Vec3& top, double r_base, double r_top, int segments) {
  const Vec3 axis = (top - base).normalized();
  Vec3 e1, e2;
  perpendiculars(axis, e1, e2);
  std::vector<Vec3> path{base, top}, side{e1, e1}, open{e2, e2};
  // Profiles scale along the path: sweep a unit circle and scale each ring.
  std::vector<Vec2> circle;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    circle.emplace_back(std::cos(a), std::sin(a));
  }
  TriMesh m = sweep(path, side, open, circle, Vec2::Zero());
  for (int k = 0; k < segments; ++k) {
    m.V.row(k) = (base + r_base * (circle[k].x() * e1 + circle[k].y() * e2)).transpose();
    m.V.row(segments + k) = (top + r_top * (circle[k].x() * e1 + circle[k].y() * e2)).transpose();
  }
  orient_outward(m);
  return m;
}

// A box spanned by centre ± half sizes along three orthonormal axes.
TriMesh box(const Vec3& centre, const Vec3 axes[3], const Vec3& half) {
  std::vector<Vec3> path{centre - half.z() * axes[2], centre + half.z() * axes[2]};
  std::vector<Vec3> side{axes[0], axes[0]}, open{axes[1], axes[1]};
  const std::vector<Vec2> rect{
      {-half.x(), -half.y()}, {half.x(), -half.y()}, {half.x(), half.y()}, {-half.x(), half.y()}};
  return sweep(path, side, open, rect, Vec2::Zero());
}

// The clip at a support: its body (a rectangle swept along the wire) and its groove cutter (a
// circle of the groove radius swept a little further).
void clip_meshes(const ClosedBSpline& wire, const JigSupport& s, double grip, const Vec3& toward,
                 const ClipShape& clip, const JigOptions& o, TriMesh& body, TriMesh& cutter) {
  auto along = [&](double from, double to, double step) {
    const int n = std::max(2, static_cast<int>(std::ceil((to - from) / step)) + 1);
    Eigen::VectorXd t(n);
    for (int k = 0; k < n; ++k) t[k] = wire.parameter_at_length(from + (to - from) * k / (n - 1));
    return t;
  };
  auto frames = [&](const Eigen::VectorXd& t, std::vector<Vec3>& path, std::vector<Vec3>& side,
                    std::vector<Vec3>& open) {
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      const Vec3 tan = wire.derivative(t[k], 1).normalized();
      const Vec3 op = open_direction(tan, toward);
      path.push_back(wire.evaluate(t[k]));
      open.push_back(op);
      side.push_back(op.cross(tan));
    }
  };
  {
    std::vector<Vec3> path, side, open;
    frames(along(s.arc_mm - grip, s.arc_mm + grip, 0.5), path, side, open);
    const std::vector<Vec2> rect{{-clip.left, clip.bottom},
                                 {clip.right, clip.bottom},
                                 {clip.right, clip.top},
                                 {-clip.left, clip.top}};
    body = sweep(path, side, open, rect,
                 Vec2(0.5 * (clip.right - clip.left), 0.5 * (clip.bottom + clip.top)));
  }
  {
    std::vector<Vec3> path, side, open;
    // Rings spaced and placed unlike the body's, so that no cutter ring lies in a body ring's
    // plane (coplanar edges make slivers when the result is rounded to doubles).
    frames(along(s.arc_mm - grip - kCutterOver, s.arc_mm + grip + 1.13 * kCutterOver, 0.43), path,
           side, open);
    // The polygon's flats at the groove radius, so the groove is at least that wide everywhere.
    const double r = clip.r_groove / std::cos(std::numbers::pi / o.segments);
    std::vector<Vec2> circle;
    for (int k = 0; k < o.segments; ++k) {
      const double a = 2.0 * std::numbers::pi * (k + 0.5) / o.segments;
      circle.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    cutter = sweep(path, side, open, circle, Vec2::Zero());
  }
}

// ---- Splitting a plate larger than the bed (docs/method.md §10) ----

// Capitals 5 wide and 7 high, top row first; '#' is engraved.
constexpr const char* kGlyphs[26][7] = {
    {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"},  // A
    {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."},  // B
    {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."},  // C
    {"####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."},  // D
    {"#####", "#....", "#....", "####.", "#....", "#....", "#####"},  // E
    {"#####", "#....", "#....", "####.", "#....", "#....", "#...."},  // F
    {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"},  // G
    {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"},  // H
    {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."},  // I
    {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."},  // J
    {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"},  // K
    {"#....", "#....", "#....", "#....", "#....", "#....", "#####"},  // L
    {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"},  // M
    {"#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#", "#...#"},  // N
    {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."},  // O
    {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."},  // P
    {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"},  // Q
    {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"},  // R
    {".####", "#....", "#....", ".###.", "....#", "....#", "####."},  // S
    {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."},  // T
    {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."},  // U
    {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."},  // V
    {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."},  // W
    {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"},  // X
    {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."},  // Y
    {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"},  // Z
};
constexpr double kCell = 1.5;       // a glyph's pixel, mm
constexpr double kEngrave = 0.8;    // engraving depth, mm
constexpr double kTabLength = 8.0;  // how far a key's tab reaches into the next tile
constexpr double kTabWidth = 10.0;

std::string part_label(int k) {
  std::string s;
  if (k >= 26) s += static_cast<char>('A' + k / 26 - 1);
  s += static_cast<char>('A' + k % 26);
  return s;
}

// A rectangle in the plate's (e1, e2) coordinates.
struct Rect {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  bool meets(const Rect& o, double margin) const {
    return x0 - margin < o.x1 && o.x0 - margin < x1 && y0 - margin < o.y1 && o.y0 - margin < y1;
  }
  double lo(int axis) const { return axis == 0 ? x0 : y0; }
  double hi(int axis) const { return axis == 0 ? x1 : y1; }
  double area() const { return (x1 - x0) * (y1 - y0); }
};

// A post with its clip: the solid, where it meets the plate (its foot: the part below the plate
// top + 0.5 mm, seen from above) and all it covers seen from above.
struct Held {
  TriMesh solid;
  Rect foot, reach;
  double base[2] = {0.0, 0.0};
};

// Cut positions along one axis of the plate [lo, hi] so that each tile, with a tab reaching past
// its far cut and the posts standing on it, spans at most bed; no cut within 1 mm of a foot.
// Returns false when no such cuts exist.
bool choose_cuts(double lo, double hi, int axis, const std::vector<Held>& held, double bed,
                 double key, std::vector<double>& cuts) {
  double start = lo;
  for (int guard = 0; guard < 1000; ++guard) {
    auto extent = [&](double from, double to, double far_end) {
      double a = from, b = far_end;
      for (const Held& h : held)
        if (h.base[axis] >= from && h.base[axis] < to)
          a = std::min(a, h.reach.lo(axis)), b = std::max(b, h.reach.hi(axis));
      return b - a;
    };
    if (extent(start, INFINITY, hi) <= bed) return true;
    bool found = false;
    for (double c = start + bed - key - 0.5; c > start + key + 5.0; c -= 0.5) {
      bool clear = true;
      for (const Held& h : held)
        clear = clear && !(h.foot.lo(axis) - 1.0 < c && c < h.foot.hi(axis) + 1.0);
      if (!clear || extent(start, c, c + key) > bed) continue;
      cuts.push_back(c);
      start = c;
      found = true;
      break;
    }
    if (!found) return false;
  }
  return false;
}

// A box over a rectangle of the plate, from height z0 to z1 along up.
TriMesh plate_box(const Rect& r, double z0, double z1, const Vec3& e1, const Vec3& e2,
                  const Vec3& up) {
  const Vec3 axes[3] = {e1, e2, up};
  const Vec3 centre = 0.5 * (r.x0 + r.x1) * e1 + 0.5 * (r.y0 + r.y1) * e2 + 0.5 * (z0 + z1) * up;
  return box(centre, axes, Vec3(0.5 * (r.x1 - r.x0), 0.5 * (r.y1 - r.y0), 0.5 * (z1 - z0)));
}

// The engraving of a label whose glyphs start at (x, y) (lower left, seen from the side it is
// read from), between heights z0 and z1; mirrored along e1 when read from below. Its volume is
// in volume.
TriMesh label_cutter(const std::string& label, double x, double y, bool mirrored, double z0,
                     double z1, double depth, const Vec3& e1, const Vec3& e2, const Vec3& up,
                     double& volume) {
  std::vector<TriMesh> runs;
  volume = 0.0;
  const double width = label.size() * 6.0 * kCell - kCell;
  for (size_t k = 0; k < label.size(); ++k)
    for (int row = 0; row < 7; ++row) {
      const char* bits = kGlyphs[label[k] - 'A'][row];
      for (int col = 0; col < 5;) {
        if (bits[col] != '#') {
          ++col;
          continue;
        }
        int end = col;
        while (end < 5 && bits[end] == '#') ++end;
        double a = (k * 6 + col) * kCell, b = (k * 6 + end) * kCell;
        if (mirrored) std::tie(a, b) = std::make_pair(width - b, width - a);
        // A little wider than the pixels, so runs meeting only corner to corner overlap (a
        // union touching along an edge only would not be a manifold).
        Rect r;
        r.add(x + a - 0.1, y + (6 - row) * kCell);
        r.add(x + b + 0.1, y + (7 - row) * kCell);
        runs.push_back(plate_box(r, z0, z1, e1, e2, up));
        col = end;
      }
    }
  TriMesh cutter = solid_union(runs);
  volume = check_solid(cutter).volume * depth / (z1 - z0);
  return cutter;
}

Rect intersection(const Rect& a, const Rect& b) {
  Rect r;
  r.x0 = std::max(a.x0, b.x0), r.x1 = std::min(a.x1, b.x1);
  r.y0 = std::max(a.y0, b.y0), r.y1 = std::min(a.y1, b.y1);
  if (r.x1 < r.x0 || r.y1 < r.y0) r.x1 = r.x0, r.y1 = r.y0;
  return r;
}

Rect label_rect(const std::string& label, double x, double y) {
  Rect r;
  r.add(x - 0.1, y);
  r.add(x + label.size() * 6.0 * kCell - kCell + 0.1, y + 7.0 * kCell);
  return r;
}

// The plate [lo1, hi1] x [lo2, hi2] (top at plate_top) cut into tiles that fit the bed, each
// with its posts; fills jig.pieces and jig.key_clearance_mm3. Returns false (and leaves the jig
// as it was) when no cuts between the posts' feet, or no room for a key, make parts that fit.
bool split_plate(Jig& jig, const std::vector<Held>& held, const Rect& plate, double plate_top,
                 const JigOptions& o, const Vec3& e1, const Vec3& e2, const Vec3& up,
                 const Progress& progress) {
  const double key = kTabLength + o.clearance_mm;
  std::vector<double> cuts[2];
  for (int axis = 0; axis < 2; ++axis)
    if (!choose_cuts(plate.lo(axis), plate.hi(axis), axis, held, o.bed_mm, key, cuts[axis]))
      return false;
  std::vector<double> lines[2];
  for (int axis = 0; axis < 2; ++axis) {
    lines[axis].push_back(plate.lo(axis));
    lines[axis].insert(lines[axis].end(), cuts[axis].begin(), cuts[axis].end());
    lines[axis].push_back(plate.hi(axis));
  }
  const int nx = static_cast<int>(lines[0].size()) - 1, ny = static_cast<int>(lines[1].size()) - 1;
  const double g = o.clearance_mm, cl = o.clearance_mm, t = o.plate_thickness_mm;
  const double z0 = plate_top - t, z1 = plate_top;
  auto tile_index = [&](int i, int j) { return j * nx + i; };
  std::vector<Rect> tiles(static_cast<size_t>(nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      Rect& r = tiles[tile_index(i, j)];
      r.add(lines[0][i] + (i > 0 ? 0.5 * g : 0.0), lines[1][j] + (j > 0 ? 0.5 * g : 0.0));
      r.add(lines[0][i + 1] - (i + 1 < nx ? 0.5 * g : 0.0),
            lines[1][j + 1] - (j + 1 < ny ? 0.5 * g : 0.0));
    }
  // Keys: on each cut between two tiles, a tab of the lower tile into a slot of the upper one.
  struct Key {
    int owner, other;
    Rect tab, slot;
  };
  std::vector<Key> keys;
  std::vector<Rect> taken;  // tab and slot areas, for later keys and labels
  for (int axis = 0; axis < 2; ++axis)
    for (int j = 0; j < (axis == 0 ? ny : nx); ++j)
      for (int c = 1; c + 1 < static_cast<int>(lines[axis].size()); ++c) {
        const int other_axis = 1 - axis;
        const double at = lines[axis][c];
        const double a = lines[other_axis][j], b = lines[other_axis][j + 1];
        const double mid = 0.5 * (a + b), room = 0.5 * (b - a) - 0.5 * kTabWidth - cl - 3.0;
        bool placed = false;
        for (int step = 0; !placed && (step + 1) / 2 <= room; ++step) {
          const double u = mid + (step % 2 ? -1.0 : 1.0) * ((step + 1) / 2);
          Key k;
          const int i0 = axis == 0 ? c - 1 : j, j0 = axis == 0 ? j : c - 1;
          k.owner = tile_index(i0, j0);
          k.other = axis == 0 ? tile_index(i0 + 1, j0) : tile_index(i0, j0 + 1);
          auto span = [&](double along0, double along1, double across0, double across1) {
            Rect r;
            if (axis == 0)
              r.add(along0, across0), r.add(along1, across1);
            else
              r.add(across0, along0), r.add(across1, along1);
            return r;
          };
          k.tab =
              span(at - 0.5 * g - 1.0, at + kTabLength, u - 0.5 * kTabWidth, u + 0.5 * kTabWidth);
          k.slot =
              span(at, at + kTabLength + cl, u - 0.5 * kTabWidth - cl, u + 0.5 * kTabWidth + cl);
          bool clear = true;
          for (const Held& h : held) clear = clear && !h.foot.meets(k.slot, 1.0);
          for (const Rect& r : taken) clear = clear && !r.meets(k.slot, 1.0);
          if (!clear) continue;
          taken.push_back(k.slot);
          keys.push_back(k);
          placed = true;
        }
        if (!placed) return false;
      }
  // The clearance the cuts and keys take: the plate less the tiles, the tabs outside their tile
  // and the slots inside theirs.
  double area = plate.area();
  for (const Rect& r : tiles) area -= r.area();
  for (const Key& k : keys)
    area += intersection(k.slot, tiles[k.other]).area() -
            (k.tab.area() - intersection(k.tab, tiles[k.owner]).area());
  jig.key_clearance_mm3 = area * t;

  for (int p = 0; p < nx * ny; ++p) {
    JigPart part;
    part.label = part_label(p);
    const Rect& tile = tiles[p];
    std::vector<TriMesh> pieces{plate_box(tile, z0, z1, e1, e2, up)};
    std::vector<TriMesh> cutters;
    for (const Key& k : keys) {
      if (k.owner == p) pieces.push_back(plate_box(k.tab, z0, z1, e1, e2, up));
      if (k.other == p) cutters.push_back(plate_box(k.slot, z0 - 1.0, z1 + 1.0, e1, e2, up));
    }
    TriMesh plate_part = solid_union(pieces);
    // The label: on top where no post, clip or key is in the way, else underneath, mirrored.
    const Rect size = label_rect(part.label, 0.0, 0.0);
    bool found = false;
    double lx = 0.0, ly = 0.0;
    for (double y = tile.y0 + 2.0; y + size.y1 <= tile.y1 - 2.0 && !found; y += 1.0)
      for (double x = tile.x0 + 2.0; x + size.x1 <= tile.x1 - 2.0 && !found; x += 1.0) {
        const Rect r = label_rect(part.label, x, y);
        bool clear = true;
        for (const Held& h : held) clear = clear && !h.foot.meets(r, 1.5);
        for (const Rect& k : taken) clear = clear && !k.meets(r, 1.0);
        if (clear) found = true, lx = x, ly = y;
      }
    part.label_on_top = found;
    if (!found)
      for (double y = tile.y0 + 2.0; y + size.y1 <= tile.y1 - 2.0 && !found; y += 1.0)
        for (double x = tile.x0 + 2.0; x + size.x1 <= tile.x1 - 2.0 && !found; x += 1.0) {
          bool clear = true;
          for (const Rect& k : taken) clear = clear && !k.meets(label_rect(part.label, x, y), 1.0);
          if (clear) found = true, lx = x, ly = y;
        }
    if (found) {
      cutters.push_back(part.label_on_top
                            ? label_cutter(part.label, lx, ly, false, z1 - kEngrave, z1 + 1.0,
                                           kEngrave, e1, e2, up, part.label_mm3)
                            : label_cutter(part.label, lx, ly, true, z0 - 1.0, z0 + kEngrave,
                                           kEngrave, e1, e2, up, part.label_mm3));
    }
    for (const TriMesh& c : cutters) plate_part = solid_difference(plate_part, c);
    std::vector<TriMesh> all{plate_part};
    for (size_t h = 0; h < held.size(); ++h) {
      const double bx = held[h].base[0], by = held[h].base[1];
      if (bx >= tile.x0 && bx <= tile.x1 && by >= tile.y0 && by <= tile.y1) {
        all.push_back(held[h].solid);
        part.supports.push_back(static_cast<int>(h));
      }
    }
    part.solid = float_safe_solid(solid_union(all));
    const SolidCheck check = check_solid(part.solid);
    if (!check.valid() || check.components != 1)
      throw SolverError("jig: part " + part.label + " came out " +
                        (check.valid() ? std::string("in pieces") : check.problem()));
    part.volume_mm3 = check.volume;
    part.box = bounding_box(part.solid.V);
    jig.pieces.push_back(std::move(part));
    progress.report("jig", 0.95 + 0.05 * (p + 1) / (nx * ny));
    progress.check_cancel();
  }
  jig.parts = nx * ny;
  return true;
}

}  // namespace

namespace {

// What keeps clips off the longest unsupported stretch, for the note: the tightest bend in it
// against the tightest a clip's section follows (clip_fits, sideways), and the nearest other
// strand against the room a clip needs beside the wire.
std::string span_note(const WireSamples& w, const ClipShape& clip, const JigOptions& o,
                      const Jig& jig) {
  const int n = static_cast<int>(w.p.size());
  double radius = INFINITY, nearest = INFINITY;
  const double from = jig.largest_span_from_mm, length = jig.largest_span_mm;
  for (int i = 0; i < n; ++i) {
    const double into = std::fmod(w.s[i] - from + w.length, w.length);
    if (into <= 0.0 || into >= length) continue;
    radius = std::min(radius, 1.0 / std::max(w.kappa[i], 1e-12));
    for (int j = 0; j < n; ++j)
      if (cyclic_gap(w.s[j], w.s[i], w.length) > 10.0)
        nearest = std::min(nearest, (w.p[j] - w.p[i]).norm());
  }
  const double clip_radius = (clip.min_side() + 0.3) / 0.85;
  const double room = clip.min_side() + clip.r_wire + o.post_clearance_mm;
  std::string note = "the wire could not be supported every " + format_fixed(jig.span_limit_mm, 0) +
                     " mm: the longest unsupported stretch is " + format_fixed(length, 0) +
                     " mm, from " + format_fixed(from, 0) + " to " +
                     format_fixed(jig.largest_span_to_mm, 0) + " mm along the wire";
  std::vector<std::string> why;
  if (radius < clip_radius)
    why.push_back("bends to a radius of " + format_fixed(radius, 1) +
                  " mm (a clip follows bends down to about " + format_fixed(clip_radius, 1) +
                  " mm)");
  if (nearest < room + 1.0)
    why.push_back("comes within " + format_fixed(nearest, 1) +
                  " mm of another strand (a clip needs about " + format_fixed(room, 1) +
                  " mm beside the wire)");
  if (why.empty())
    return note + " (there the wire is too steep, bent or crowded for a post and clip)";
  note += ": there it " + why[0];
  if (why.size() > 1) note += " and " + why[1];
  return note;
}

// A support's post (and arm) with its clip body, less its groove. Empty when a piece does not
// check out as a solid or a boolean fails (a clip at a bend its sweep could not follow): the
// support is then left out.
TriMesh holder_solid(const ClosedBSpline& wire, const Candidate& c, const Vec3& up,
                     const JigOptions& o) {
  const JigSupport& s = c.support;
  TriMesh body, cutter;
  clip_meshes(wire, s, c.grip, c.toward, c.shape, o, body, cutter);
  if (!check_solid(body).valid() || !check_solid(cutter).valid()) return {};
  std::vector<TriMesh> holder{frustum(s.base_mm - 1.0 * up, s.post_top_mm, s.post_radius_base_mm,
                                      s.post_radius_top_mm, o.segments),
                              body};
  for (const Box3& b : c.arm) holder.push_back(box(b.centre, b.axes, b.half));
  try {
    return solid_difference(solid_union(holder), cutter);
  } catch (const SolverError&) {
    return {};
  }
}

// Step 1: the supports. Every place 1 mm apart along the wire that can take a clip, then the walk
// that keeps the unsupported stretches shortest, and each chosen support's solid (holder_solid);
// a support whose solid fails is left out and the walk made again without it. The notes say what
// could not be met. Returns the chosen places in arc order with their solids in `held` (empty
// when none can take a clip).
std::vector<int> choose_supports(const ClosedBSpline& wire, const WireSamples& w, const Vec3& up,
                                 double plate_top, const ClipShape& clip, const JigOptions& o,
                                 std::vector<Candidate>& cand, std::vector<TriMesh>& held, Jig& jig,
                                 const Progress& progress) {
  const int n = static_cast<int>(w.p.size());
  cand.assign(static_cast<size_t>(n), Candidate{});
  std::vector<int> ok;
  Rejections why;
  for (int i = 0; i < n; ++i) {
    cand[i] = evaluate_candidate(w, i, up, plate_top, clip, o, why);
    if (cand[i].ok) ok.push_back(i);
  }
  std::map<int, TriMesh> made;  // by sample
  int left_out = 0;
  std::vector<int> best;
  while (!ok.empty()) {
    best = best_walk(ok, w, jig.span_limit_mm);
    bool all_made = true;
    for (int i : best) {
      if (made.count(i)) continue;
      TriMesh solid = holder_solid(wire, cand[i], up, o);
      progress.check_cancel();
      if (solid.num_faces() == 0) {
        ok.erase(std::find(ok.begin(), ok.end(), i));
        ++left_out, all_made = false;
        continue;
      }
      made.emplace(i, std::move(solid));
      progress.report("jig", 0.8 * std::min(1.0, static_cast<double>(made.size()) / best.size()));
    }
    if (all_made) break;
  }
  if (left_out > 0)
    jig.notes.push_back(std::to_string(left_out) + " place" + (left_out > 1 ? "s" : "") +
                        " whose clip did not come out a valid solid " +
                        (left_out > 1 ? "were" : "was") + " left out");
  if (ok.empty()) {
    jig.notes.push_back("no place on the wire can take a clip: of " + std::to_string(n) +
                        " places 1 mm apart, " + std::to_string(why.steep) + " are steep, " +
                        std::to_string(why.bent) + " tightly bent and " +
                        std::to_string(why.crowded) + " crowded by other parts of the wire");
    return {};
  }
  std::sort(best.begin(), best.end());
  held.clear();
  for (int i : best) held.push_back(std::move(made.at(i)));
  std::size_t from = 0;
  jig.largest_span_mm = largest_gap(best, w, &from);
  jig.largest_span_from_mm = w.s[best[from]];
  jig.largest_span_to_mm = w.s[best[(from + 1) % best.size()]];
  if (!jig.span_met()) jig.notes.push_back(span_note(w, clip, o, jig));
  return best;
}

// Step 2: the supports' solids (held[k] for support k), and the plate under them all (a box a
// little larger than the posts' feet), first in the returned list.
std::vector<TriMesh> held_parts(const std::vector<Candidate>& cand, const std::vector<int>& best,
                                std::vector<TriMesh>& held, double plate_top, const JigOptions& o,
                                Jig& jig, Rect& plate) {
  const Vec3& up = jig.up;
  Vec3 e1, e2;
  perpendiculars(up, e1, e2);
  std::vector<TriMesh> parts;
  double lo1 = INFINITY, hi1 = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
  for (size_t k = 0; k < best.size(); ++k) {
    const JigSupport& s = cand[best[k]].support;
    jig.supports.push_back(s);
    parts.push_back(std::move(held[k]));
    const double r = s.post_radius_base_mm + 3.0;
    lo1 = std::min(lo1, s.base_mm.dot(e1) - r), hi1 = std::max(hi1, s.base_mm.dot(e1) + r);
    lo2 = std::min(lo2, s.base_mm.dot(e2) - r), hi2 = std::max(hi2, s.base_mm.dot(e2) + r);
  }
  const Vec3 axes[3] = {e1, e2, up};
  const Vec3 centre = 0.5 * (lo1 + hi1) * e1 + 0.5 * (lo2 + hi2) * e2 +
                      (plate_top - 0.5 * o.plate_thickness_mm) * up;
  parts.insert(
      parts.begin(),
      box(centre, axes, Vec3(0.5 * (hi1 - lo1), 0.5 * (hi2 - lo2), 0.5 * o.plate_thickness_mm)));
  plate.add(lo1, lo2), plate.add(hi1, hi2);
  jig.footprint_mm[0] = hi1 - lo1;
  jig.footprint_mm[1] = hi2 - lo2;
  return parts;
}

// Step 3, for a plate larger than the bed: the parts standing on each tile (what reaches past
// the tile and what stands on the plate), then the cuts; a note says how it went.
void split_for_bed(Jig& jig, const std::vector<TriMesh>& parts, const Rect& plate, double plate_top,
                   const JigOptions& o, const Progress& progress) {
  const Vec3& up = jig.up;
  Vec3 e1, e2;
  perpendiculars(up, e1, e2);
  std::vector<Held> held(jig.supports.size());
  for (size_t k = 0; k < held.size(); ++k) {
    Held& h = held[k];
    h.solid = parts[k + 1];
    for (int v = 0; v < h.solid.num_vertices(); ++v) {
      const Vec3 p = h.solid.vertex(v);
      h.reach.add(p.dot(e1), p.dot(e2));
      if (p.dot(up) < plate_top + 0.5) h.foot.add(p.dot(e1), p.dot(e2));
    }
    h.base[0] = jig.supports[k].base_mm.dot(e1), h.base[1] = jig.supports[k].base_mm.dot(e2);
  }
  const std::string plate_is = "the plate (" + format_fixed(jig.footprint_mm[0], 0) + " x " +
                               format_fixed(jig.footprint_mm[1], 0) + " mm) is larger than the " +
                               format_fixed(o.bed_mm, 0) + " mm bed";
  if (split_plate(jig, held, plate, plate_top, o, e1, e2, up, progress))
    jig.notes.push_back(plate_is + ": it is split into " + std::to_string(jig.parts) +
                        " parts that key together");
  else
    jig.notes.push_back(plate_is +
                        " and cannot be cut between its posts into parts that fit: "
                        "cut it in the slicer, or print the sculpture smaller");
}

}  // namespace

Jig make_jig(const ClosedBSpline& wire, const Vec3& up_in, const JigOptions& o,
             const Progress& progress) {
  o.validate();
  wire.validate();
  progress.report("jig", 0.0);
  const ClipShape clip(o);
  const WireSamples w = sample_wire(wire);
  Jig jig;
  jig.up = up_in.normalized();
  jig.span_limit_mm = o.span();
  jig.groove_diameter_mm = 2.0 * clip.r_groove;
  double low = INFINITY;
  for (const Vec3& p : w.p) low = std::min(low, p.dot(jig.up));
  const double plate_top = low - clip.r_wire - o.post_clearance_mm;

  std::vector<Candidate> cand;
  std::vector<TriMesh> held;
  const std::vector<int> best =
      choose_supports(wire, w, jig.up, plate_top, clip, o, cand, held, jig, progress);
  progress.check_cancel();
  if (best.empty()) {
    jig.parts = 0;
    return jig;
  }
  Rect plate;
  const std::vector<TriMesh> parts = held_parts(cand, best, held, plate_top, o, jig, plate);
  jig.fits_bed = std::max(jig.footprint_mm[0], jig.footprint_mm[1]) <= o.bed_mm;
  jig.solid = float_safe_solid(solid_union(parts));
  progress.report("jig", 0.95);
  if (!jig.fits_bed) split_for_bed(jig, parts, plate, plate_top, o, progress);
  const SolidCheck check = check_solid(jig.solid);
  if (!check.valid()) throw SolverError("jig: the solid came out " + check.problem());
  jig.volume_mm3 = check.volume;
  jig.box = bounding_box(jig.solid.V);
  progress.report("jig", 1.0);
  return jig;
}

}  // namespace ws
