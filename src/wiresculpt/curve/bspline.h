// The wire as a closed curve (docs/method.md §8): a uniform periodic cubic B-spline, C² everywhere
// including the seam where the closed wire meets itself. Basis functions and their derivatives
// are the uniform cubic B-spline blending functions (de Boor, "A Practical Guide to Splines",
// 1978; Piegl and Tiller, "The NURBS Book", 2nd ed. 1997, §2 and §12.2 for periodic curves).
//
// Parameter and knot convention (the one every export uses unchanged):
// - n distinct control points P_0 .. P_{n-1}, degree p = 3, n spans, parameter t in [0, n),
//   periodic: t and t + n are the same point. Span i is t in [i, i + 1) and is shaped by
//   P_i, P_{i+1}, P_{i+2}, P_{i+3} (indices mod n). The curve passes near, not through, the
//   control points: C(i) = (P_{i} + 4 P_{i+1} + P_{i+2}) / 6.
// - `knots` holds the n + 1 breakpoints of one period, 0, 1, ..., n (uniform, always).
// - The equivalent non-periodic ("unclamped, wrapped") representation, which OBJ and Maya read:
//   wrapped_control_points() = P_0 .. P_{n-1}, P_0, P_1, P_2 (n + p = n + 3 CVs: the first p
//   repeated at the end), with full_knot_vector() = -3, -2, ..., n + 3 (n + 2p + 1 = n + 7
//   knots, step 1). Its valid domain [knot p, knot n + p] = [0, n] is exactly this curve.
// Per format, for n distinct control points:
// - OBJ (`cstype bspline`, `deg 3`, `curv 0 n <n+3 CV indices>`, `parm u <knots>`): the n + 3
//   wrapped CVs and all n + 7 knots of full_knot_vector(); OBJ's rule #knots = #CVs + deg + 1.
// - Maya ASCII nurbsCurve, form 2 (periodic): `3 n 2 no 3`, spans = n, knot count
//   = spans + 2·degree − 1 = n + 5 (maya_knot_vector(): full_knot_vector() without its first and
//   last entries, -2 .. n + 2), CV count = spans + degree = n + 3 (wrapped_control_points()).
// - USD BasisCurves: type = cubic, basis = bspline, wrap = periodic, curveVertexCounts = [n],
//   points = control_points (the n distinct CVs, not wrapped), no knots; USD's segment i is
//   span i here, so the curves agree point for point.
// Units: those of the control points (the input model's until fabrication scales them).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct CurvaturePeak {
  double curvature = 0.0;  // 1 / length, the largest curvature found
  double t = 0.0;          // where, in [0, n)
};

struct ClosedBSpline {
  int degree = 3;                   // always 3
  Eigen::MatrixX3d control_points;  // n by 3 distinct control points, n >= 3
  std::vector<double> knots;        // n + 1 period breakpoints 0, 1, ..., n (see above)

  int num_control_points() const { return static_cast<int>(control_points.rows()); }
  int num_spans() const { return num_control_points(); }
  // The period: t in [0, period()) covers the curve once.
  double period() const { return static_cast<double>(num_spans()); }

  // Throws OptionError when degree != 3, n < 3, knots are not 0..n or a control point is not
  // finite.
  void validate() const;

  // Position C(t); t is taken modulo n.
  Vec3 evaluate(double t) const;
  // d^order C / dt^order for order 0..3 (order 3 is constant on each span; at a knot the span to
  // the right is used). Throws OptionError for another order.
  Vec3 derivative(double t, int order) const;
  // |C' x C''| / |C'|^3, in 1 / length; 0 where C' vanishes.
  double curvature(double t) const;
  // The largest curvature, found by sampling every span `samples_per_span` times and refining the
  // best sample by golden-section search; approximate (a lower bound, tight for smooth peaks).
  CurvaturePeak max_curvature(int samples_per_span = 16) const;

  // n_samples points at t = k·n / n_samples, k = 0 .. n_samples − 1 (the start is not repeated).
  Eigen::MatrixX3d sample(int n_samples) const;
  // Points at equal arc-length steps L / m with m = max(3, ceil(L / spacing)), starting at t = 0
  // (not repeated at the end); spacing in length units, > 0.
  Eigen::MatrixX3d sample_by_arc_length(double spacing) const;
  // m parameters at equal arc-length steps L / m from t = 0.
  Eigen::VectorXd parameters_by_arc_length(int m) const;
  // The parameters at arc lengths s (non-decreasing, in [0, L]) from t = 0, in one pass.
  Eigen::VectorXd parameters_at_lengths(const Eigen::VectorXd& s) const;

  // Total length, by adaptive Gauss-Legendre quadrature of |C'| per span (relative error < 1e-9
  // on smooth curves; at a cusp, where C' vanishes, refinement stops at a fixed budget).
  double length() const;
  // The n lengths of the spans, same quadrature.
  Eigen::VectorXd span_lengths() const;
  // Length from t0 forward to t1 (going through the seam when t1 < t0, mod n); 0 <= result < L.
  double length(double t0, double t1) const;
  // The parameter at arc length s from t = 0 (s taken modulo L).
  double parameter_at_length(double s) const;

  // The parameter of the point of the curve closest to p (global; spans are pruned with the
  // convex-hull property of their control points, then refined by safeguarded Newton).
  double closest_parameter(const Vec3& p) const;
  // The closest parameter among t in [t_lo, t_hi] (t_hi - t_lo < n; the interval may cross the
  // seam and is taken modulo n).
  double closest_parameter(const Vec3& p, double t_lo, double t_hi) const;

  // n + 3 CVs: P_0 .. P_{n-1}, P_0, P_1, P_2 (OBJ `curv`, Maya periodic nurbsCurve).
  Eigen::MatrixX3d wrapped_control_points() const;
  // n + 7 knots -3 .. n + 3 (OBJ `parm u`): with the wrapped CVs, the same curve on [0, n].
  std::vector<double> full_knot_vector() const;
  // n + 5 knots -2 .. n + 2 (Maya: spans + 2·degree − 1).
  std::vector<double> maya_knot_vector() const;
};

// A uniform periodic cubic B-spline on these control points (n by 3, n >= 3), knots filled in.
ClosedBSpline make_closed_bspline(Eigen::MatrixX3d control_points);

}  // namespace ws
