// Tight spots: where the wire would have to bend tighter than the wire allows (docs/method.md §10).
// The bend radius of the curve at t is 1 / κ(t), κ = |C' × C''| / |C'|³ (the radius of
// the osculating circle, measured to the wire's centre line); a tight spot is a maximal run of
// the curve where κ > 1 / min_bend_radius.
//
// Method: κ is sampled `samples_per_span` times per span; runs of samples above the threshold
// (cyclically, so a run through the seam t = 0 is one spot) have their ends refined by bisection
// on κ − 1 / min_bend_radius and their largest sample refined to a local maximum of κ by
// golden-section search. A local maximum of the samples that lies below the threshold is also
// refined, so a spike narrower than the sampling step is still found. Approximate only where two
// separate spikes fall within one sampling step (then one spot is reported).
// Units: mm (any length unit works; every length below is in the curve's unit).
#pragma once

#include <vector>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct TightSpot {
  // The run is t from t_start forward to t_end (through the seam when t_end < t_start); all
  // three in [0, n). When the whole curve is tighter than asked, there is one spot with
  // t_start = t_end = 0 and length_mm the whole length.
  double t_start = 0.0, t_end = 0.0;
  double t_peak = 0.0;              // where κ is largest in the run
  double arc_mm = 0.0;              // arc length from t = 0 forward to t_peak
  double length_mm = 0.0;           // arc length of the run, t_start to t_end
  Vec3 position_mm = Vec3::Zero();  // C(t_peak)
  double radius_mm = 0.0;           // smallest bend radius in the run, 1 / κ(t_peak)
  double required_radius_mm = 0.0;  // the minimum bend radius asked for
  double too_tight_by_mm = 0.0;     // required_radius_mm − radius_mm, > 0
};

// The tight spots of the curve for a minimum bend radius (> 0, in the curve's units), ordered by
// arc_mm. samples_per_span >= 4. Throws OptionError for bad arguments or an invalid spline.
std::vector<TightSpot> find_tight_spots(const ClosedBSpline& mm, double min_bend_radius_mm,
                                        int samples_per_span = 32);

// The same spots without arc_mm and length_mm (left 0), ordered by t_peak: cheaper, for loops.
std::vector<TightSpot> find_tight_runs(const ClosedBSpline& mm, double min_bend_radius_mm,
                                       int samples_per_span = 32);

// The smallest bend radius of the curve, 1 / max κ (ClosedBSpline::max_curvature with 32 samples
// per span); +infinity for a curve without curvature, 0 at a cusp.
double min_bend_radius(const ClosedBSpline& spline);

}  // namespace ws
