// Relaxing tight bends: local smoothing of the wire's control points until every bend meets the
// minimum bend radius, or the curve would have to move farther than allowed (docs/method.md §10,
// `--relax-bends`). Units: mm.
//
// Method (local smoothing of the control polygon, as little as opens the bend; the smoother is
// Whittaker's, "On a new method of graduation", Proc. Edinburgh Math. Soc. 41, 1923, applied to
// the control points, as curve/fit.h's bending term is to the fit):
//   repeat up to max_iterations rounds:
//     find the tight spots for the target radius (find_tight_runs, with a 0.2% margin so the
//     result passes the check at exactly min_bend_radius_mm); stop when there are none;
//     for each spot in turn, its window: the control points shaping the run (span i is shaped by
//     P_i .. P_{i+3}) plus g points on either side; g starts at the number of control points
//     spanning an arc of π · min_bend_radius_mm (half a turn at the target radius) and grows by
//     half after a round that left a spot tight; at most n / 2 points, centred on the peak (so
//     the fixed ends stay apart and the smoothed window cannot fold back);
//     the smoothed window minimises Σ |P_{c−1} − 2 P_c + P_{c+1}|² + μ Σ |P_i − P_i^now|² over
//     the window's points, the two control points beyond either end held fixed (so the curve
//     stays C² where the window meets the rest): a low-pass filter whose cut-off wavelength,
//     about 2π·μ^(−1/4) control points, grows as μ falls; a sparse LDLᵀ solve per μ;
//     μ is tried from 1000 down by factors of √10 to 1e-4, then 0 (the fairest polygon), with
//     every control point clamped to the ball of radius max_displacement_mm around where it
//     started; the first (least smoothing) that opens the spot's spans is kept; failing that,
//     the one that lowers the spot's tightest curvature most; a trial is refused when it makes
//     any span of the window tighter than it was or than the target, or slows the curve below
//     10% of its mean speed L / n there (a cusp forming).
// What it can and cannot do: it opens isolated tight bends (a corner, a hairpin whose legs
// diverge, a dent) by spreading the turn over more wire. Smoothing shrinks a closed curve, so
// where the whole curve is near the limit (a trefoil asked for 1.05× its smallest radius) it
// cannot, and `remaining` says so: scaling the sculpture up is the remedy there (bend radii
// scale with the size).
// Only control points in windows move; the rest of the curve is unchanged exactly.
// Displacement bound: C(t) is a convex combination of four control points, so moving each control
// point by at most D moves every curve point C(t) by at most D (at the same parameter; the
// distance to the original curve is no larger). max_displacement_mm in the result is measured on
// 16 samples per span at equal parameters, so it is <= the limit.
// Where a spot cannot open within the displacement limit (legs of a hairpin held close together,
// say), it is reported in `remaining`; the rest of the curve is relaxed regardless.
#pragma once

#include <vector>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/fabricate/tight_spots.h"

namespace ws {

struct RelaxOptions {
  double min_bend_radius_mm = 0.0;  // the radius every bend should reach, > 0
  int max_iterations = 30;          // rounds (see above), >= 1
  // How far any point of the curve may move, in mm; 0: 3 · min_bend_radius_mm; +infinity: no
  // limit.
  double max_displacement_mm = 0.0;

  // Throws OptionError naming the first option out of range.
  void validate() const;
};

struct RelaxResult {
  ClosedBSpline spline;                // the relaxed curve (same number of control points)
  std::vector<TightSpot> remaining;    // tight spots left at min_bend_radius_mm
  int iterations = 0;                  // rounds made
  double max_displacement_mm = 0.0;    // the largest move of a curve point, measured (see above)
  double displacement_limit_mm = 0.0;  // the limit used
  int moved_control_points = 0;        // how many control points moved
};

// Relaxes the tight bends of the curve (in mm). A curve without tight spots is returned
// unchanged, with 0 iterations. Throws OptionError for bad options or an invalid spline.
RelaxResult relax_bends(const ClosedBSpline& mm, const RelaxOptions& options);

}  // namespace ws
