// The bend list: the closed wire approximated by straight feeds and bends from its start point,
// the way a wire-bending machine (or a person with pliers) makes it (docs/method.md §10).
// Units: mm and degrees.
//
// Conventions (copied into steps.md and the docs):
// - The wire starts at start_mm (V_0 below, within the tolerance of the curve's start C(0)),
//   heading along start_direction.
// - Each step k = 1, 2, …: FEED the wire feed_mm straight ahead along its current direction d;
//   then ROTATE the wire about its own axis d by rotate_deg; then BEND it by bend_deg.
// - The bend turns d towards the reference normal n (a unit vector across the wire, n ⊥ d) by
//   bend_deg, in the plane of d and n: d ← cos θ·d + sin θ·n. The bend is in [0, 180).
// - The reference normal is carried by the wire: before step 1 it is start_normal; a rotation
//   turns it about d by rotate_deg; a bend turns it together with d, n ← −sin θ·d + cos θ·n, so
//   after a bend n lies in that bend's plane, perpendicular to the new d, on the inside of the
//   turn (towards the centre of the bend). rotate_deg is therefore the angle from the previous
//   bend's plane to this bend's plane: 0 bends again the same way in the same plane (a planar
//   arc), 180 bends back the other way in the same plane (an S), ±90 bends out of that plane.
// - rotate_deg sign: right-hand rule about the feed direction d. Positive is counter-clockwise
//   when seen from in front of the wire, looking back at the oncoming end (against the feed),
//   which is clockwise when looking along the feed from behind the wire. In (−180, 180].
// - start_normal is the first bend's direction, so step 1 has rotate_deg = 0.
// - After the last step, final_feed_mm brings the end back to the start point, where the two ends
//   are joined (the ends meet at closing_angle_deg; no bend is made there).
// - Feeds do not include any allowance for the ends. Machines with a bending head consume some
//   length in each bend (the bend is an arc, not a corner); that is not modelled.
//
// Polygon (the feeds are its edges): vertices V_0, V_1, …, V_{m−1} made from curve parameters
// 0 = t_0 < t_1 < … < t_{m−1} < n, closed (V_m = V_0). The parameters come from adaptive
// subdivision: start with 8 pieces of equal parameter length, split a piece at its parameter
// midpoint while the largest distance from the curve piece to its segment exceeds the tolerance
// (or, with max_bend_deg, while the turn at one of its ends exceeds the limit). The vertices are
// C(t_k) moved off the curve, away from the centre of curvature, by δ = κ·c̄² / 24 (c̄² the mean
// squared length of the two edges at the vertex, κ the curvature there): for a circle this puts the
// vertices at the radius where the polygon's length equals the circle's, and cuts the largest
// deviation from the sagitta κc²/8 to κc²/12. So feeds add up to the curve length to second order
// (measured: 0.01% short on a 10 mm radius at the default tolerance) instead of falling short by
// about κ·tolerance / 3,
// and fewer bends meet the tolerance. The deviation is two-sided: the largest distance from 16
// curve points per piece plus 8 per span it covers to its segment, and from 17 points of the
// segment (its ends, the vertices, included) to the polyline of those curve points. A piece is
// split while either exceeds the tolerance, so the vertices themselves stay within it, at sharp
// bends too, and max_deviation_mm is what a replay measures.
//
// The angles of each step are measured between the polygon's own edges (the reference normal,
// carried by the convention, is made perpendicular to the feed again at every step), so bend_deg
// is the polygon's real turn and replaying the list does not drift however long it is.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct BendStep {
  int step = 0;             // 1, 2, …
  double arc_mm = 0.0;      // arc length of the curve from the start to this bend's vertex
  double feed_mm = 0.0;     // straight length fed before this bend
  double rotate_deg = 0.0;  // turn of the wire about its axis before bending, in (−180, 180]
  double bend_deg = 0.0;    // the turn of the wire's direction, in [0, 180)
};

struct BendOptions {
  // The largest distance allowed between the polyline of feeds and the curve, in mm, > 0.
  double tolerance_mm = 0.2;
  // The largest bend a step may have, in degrees, in [0, 180); 0: no limit. With a limit the
  // polygon is refined until every turn is within it (the tolerance is then met too).
  double max_bend_deg = 0.0;
  // Cap on the number of polygon vertices (memory and time), >= 4. When refining stops at the
  // cap the plan is returned with its achieved deviation and largest bend.
  int max_vertices = 200000;

  // Throws OptionError naming the first option out of range.
  void validate() const;
};

struct BendPlan {
  std::vector<BendStep> steps;     // m − 1 steps: a bend at each vertex V_1 .. V_{m−1}
  double final_feed_mm = 0.0;      // from the last bend back to the start point
  double closing_angle_deg = 0.0;  // angle between the last feed's and the first feed's directions
  double max_deviation_mm = 0.0;   // largest distance between the polyline and the curve, measured
  double max_bend_achieved_deg = 0.0;  // the largest bend_deg of the plan
  double total_feed_mm = 0.0;          // Σ feed_mm + final_feed_mm: the polygon's length
  double curve_length_mm = 0.0;        // the spline's length, for comparison
  double tolerance_mm = 0.0;           // the tolerance asked for
  bool within_tolerance = false;       // max_deviation_mm <= tolerance_mm (and the bend limit met)
  // The initial frame that places the replay in the curve's coordinates: start_mm = V_0 (C(0)
  // moved by its offset δ_0 <= the tolerance),
  // start_direction = unit (V_1 − V_0), start_normal = the first bend's direction (unit, ⊥ the
  // start direction).
  Vec3 start_mm = Vec3::Zero();
  Vec3 start_direction = Vec3::UnitX();
  Vec3 start_normal = Vec3::UnitY();
  Eigen::MatrixX3d vertices;   // m by 3: the polygon V_0 .. V_{m−1}, in mm
  Eigen::VectorXd parameters;  // m: the curve parameters t_k the vertices were made from
};

// The bend plan of a closed curve (in mm). Throws OptionError for bad options or an invalid
// spline.
BendPlan plan_bends(const ClosedBSpline& mm, const BendOptions& options = {});

// Rebuilds the polygon from start_mm, start_direction, start_normal and the steps alone,
// following the conventions above: (m + 1) by 3, rows V_0 .. V_{m−1} and then the end of the final
// feed (which coincides with V_0 when the plan closes).
Eigen::MatrixX3d replay_bends(const BendPlan& plan);

// The steps rounded for reading (steps.md): feeds to multiples of feed_step_mm, turns and bends to
// multiples of angle_step_deg. Rounding each exact figure on its own would tilt everything after
// it, and the errors add up along the wire (to several mm over a hundred steps at 1°); instead each
// rounded figure is chosen from where the wire made with the rounded figures so far really is:
// feed to the point nearest the polygon's next vertex, then turn and bend towards the vertex after
// it. The strand then stays within the plan's deviation plus about half an angle step times the
// longest feed, plus half a feed step, of the curve, however many steps there are.
struct RoundedBends {
  std::vector<BendStep> steps;  // as plan.steps (same step numbers and arc_mm), rounded figures
  double final_feed_mm = 0.0;
};
RoundedBends round_bends(const BendPlan& plan, double feed_step_mm, double angle_step_deg);

}  // namespace ws
