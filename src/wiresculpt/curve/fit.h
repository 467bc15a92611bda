// Fitting the closed wire curve to a closed path (docs/method.md §8; WireRoom, Yang et al. 2021,
// step 6 of the design document). The path is a polyline of mesh-edge pieces, so it zig-zags at
// the scale of the mean edge length l̄; the fitted spline is the smooth wire that follows it.
//
// Method:
// 1. Clean the path: drop consecutive repeated points (closer than 1e-9 of the path's bounding
//    box diagonal) and a last point that repeats the first.
// 2. Knots, as positions along the path (arc length from vertex 0): vertex 0 (the start of the
//    wire, t = 0); the path vertices whose discrete curvature exceeds
//    curvature_threshold_factor / l̄, strongest first, each at least l̄ from those kept; then
//    every gap longer than spacing_factor·l̄ (or than L / 4, so there are at least 4 spans) cut
//    into equal pieces. The gap knots are placed by arc length rather than snapped to vertices:
//    uneven spans make a uniform-knot spline's speed jump, which showed as curvature ripples of
//    up to +36% on an unevenly sampled trefoil. The discrete curvature at a vertex is the Menger
//    curvature (inverse circumradius) of the path points at arc length −w, 0, +w from it,
//    w = curvature_window_factor·l̄; at a corner turning by θ it is 2 sin(θ/2) / w, so with the
//    defaults (threshold 1/l̄, w = 1.2 l̄) corners turning more than ~74° get a knot while the
//    ±60° zig-zag of a mesh-edge path mostly does not.
// 3. Parameterisation: knot k at t = k, linear in arc length in between. The least squares fits
//    the path polyline through data points: its vertices plus points on its segments, at most
//    l̄ / 4 apart (so every span, at least l̄ / 2 long, holds data).
// 4. Penalised least squares for the n control points P, with B_i = ∫₀¹ |C''_i(u)|² du:
//      E(P) = (1/L) Σ_d Δs_d |C(t_d) − x_d|²  +  smoothness · (l̄⁴ / L) Σ_i w_i B_i / h_i³
//    Δs_d is the path length around data point x_d, h_i the arc length of span i and w_i its
//    relaxation weight (1 at first): the second term is l̄⁴ ∫ |d²C/ds²|² ds / L, so `smoothness`
//    is dimensionless and means the same at any scale and resolution. A wiggle of the path of
//    wavelength λ keeps the share 1 / (1 + (λc / λ)⁴) of its amplitude, λc = 2π·smoothness^¼·l̄
//    (a low-pass filter, from the continuous energy; measured: 0.94 at 2 λc, 0.38 at λc where
//    the knot spacing also filters). λc is 11 l̄ at the default 10: the zig-zag of mesh edges is
//    far below it, the shape of a model far above.
//    After each solve the data parameters are moved to their closest curve points (Hoschek 1988,
//    "Intrinsic parametrization for approximation", CAGD 5(1)), keeping their order, and the
//    system is solved again (parameter_corrections times).
// 5. Deviation: the distance from every path vertex to the curve, measured to the closest point
//    within ±1.5 spans of its parameter (an upper bound of the distance to the whole curve, and
//    what "the wire follows the path" means), and from 8 curve samples per span back to the
//    path (within the same window). Spans where either exceeds tolerance_factor·l̄ get a new knot
//    (at their worst path vertex, or their middle; spans shorter than l̄ are not split) and they
//    and their two neighbours on either side have their weight w_i halved; then refit, up to
//    max_refinements times. Tight spots (a tolerance met only by bending hard, as at a sharp
//    corner) are thus allowed: fabrication reports and relaxes them.
// Units: those of the path (l̄ in the same units).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wiresculpt/curve/bspline.h"

namespace ws {

struct FitOptions {
  // l̄, the mean edge length of the working mesh, in path units. 0: the mean segment length of the
  // (cleaned) path. Every length option below is a multiple of it.
  double mean_edge_length = 0.0;
  double curvature_threshold_factor = 1.0;  // knot where curvature > factor / l̄ (docs/method.md §8)
  double spacing_factor = 5.0;              // knots at most factor·l̄ apart (docs/method.md §8)
  double curvature_window_factor = 1.2;     // w = factor·l̄, the curvature window (step 2 above)
  double smoothness = 10.0;                 // weight of the bending term, dimensionless, >= 0
  double tolerance_factor = 1.0;            // the curve stays within factor·l̄ of the path
  int parameter_corrections = 2;            // closest-point reparameterisations per fit, >= 0
  int max_refinements = 10;                 // rounds of knot insertion, >= 0
  // Pins: indices into the path (as given, before cleaning) of points the curve must pass
  // closer to, within pin_tolerance_factor·l̄ (a point the user dragged the wire through). Their
  // data points weigh pin_weight times more in the least squares, and a span whose pinned vertex
  // is out of that tolerance is refined like any span out of tolerance.
  std::vector<int> pins;
  double pin_tolerance_factor = 0.25;
  double pin_weight = 50.0;

  // Throws OptionError naming the first option out of range.
  void validate() const;
};

struct FitResult {
  ClosedBSpline spline;
  double tolerance = 0.0;          // tolerance_factor·l̄, in path units
  double max_deviation = 0.0;      // max over path vertices of the distance to the curve
  double mean_deviation = 0.0;     // mean of the same distances
  double max_curve_to_path = 0.0;  // max over dense curve samples of the distance to the path
  bool within_tolerance = false;   // max(max_deviation, max_curve_to_path) <= tolerance, and
                                   // every pin within its own tolerance
  double max_pin_deviation = 0.0;  // the largest distance from a pinned point to the curve
  int iterations = 0;              // least-squares solves done
  int refinements = 0;             // rounds of knot insertion done
  double mean_edge_length = 0.0;   // l̄ as used
  // The cleaned path (what the deviations refer to) and its vertices' curve parameters.
  Eigen::MatrixX3d path;
  Eigen::VectorXd path_parameters;
  // Where each knot sits along the cleaned path: knot k (t = k) at arc length
  // knot_arc_lengths[k] from path vertex 0 (the first is 0).
  std::vector<double> knot_arc_lengths;
};

// Fits a closed uniform cubic B-spline to a closed path (m by 3 points, in order, the closing
// segment from the last point back to the first implied; a repeated first point at the end is
// dropped). Throws ws::Error when fewer than 4 distinct points remain and OptionError for bad
// options. Deterministic. When the tolerance cannot be met in max_refinements rounds the best
// fit found is returned with within_tolerance = false.
FitResult fit_closed_bspline(const Eigen::MatrixX3d& closed_path, const FitOptions& options = {});

}  // namespace ws
