// Contacts: places where two parts of the wire that are far apart along it come closer than the
// wire's diameter, so their surfaces touch or overlap (docs/method.md §10). The artist wraps
// or solders the wire there; a 3D-printed tube is fused there.
//
// Definition. For two points C(a), C(b) of the centre line, the gap is |C(a) − C(b)|; the surfaces
// of a wire of diameter d touch when gap <= d. A contact is a pair (a, b) where
//   (1) the gap is a local minimum of |C(a) − C(b)| in both parameters (in practice: a sampled
//       pair no farther apart than any of its 8 neighbouring sample pairs, refined to a point
//       where (C(a) − C(b))·C'(a) = (C(a) − C(b))·C'(b) = 0, a "double normal");
//   (2) gap < d;
//   (3) the arc separation, the shorter way round the closed loop, is at least
//       min_separation_factor · d.
// Rule (1) is what keeps a smooth bend from counting: along a bend of radius r, points at arc
// separation s are at chord 2r·sin(s / 2r), which grows with s up to s = πr, so moving the two
// points towards each other along the wire always brings them closer and no pair on one bend is a
// local minimum (on a circle the opposite points, the only double normals, are farthest apart).
// A hairpin whose legs diverge after the U-turn is therefore never a contact, however tight (that
// is a tight spot); legs that run side by side closer than d are one contact (a valley of equal
// distances, reported once at its closest pair). Rule (3) keeps the contact between parts of the
// wire well apart along it (the default 2·d); it also guards the diagonal a = b numerically.
//
// Method: the curve is sampled at equal arc-length steps h <= sample_spacing_factor · d; sample
// pairs closer than d + h (every pair of curve points closer than d has sampled neighbours closer
// than d + h) and separated by nearly the arc in (3) (two samples less) are found with a uniform
// grid of cell d + h (a hash of cells; O(samples) for a curve that does not pile up in one place).
// These pairs are grouped into connected sets of neighbouring index pairs; in each set the pairs
// satisfying (1) on the samples, closest first, are refined by alternating closest-point
// projections (ClosedBSpline::closest_parameter within ±3 samples). Refined pairs are one touching
// place when the straight path between them in parameter space, checked about once per sample,
// stays among pairs that satisfy (2) and (3) (pairs a little farther than d apart join a set
// without touching, so a set may hold several places, as along a coil whose turns touch on the
// inside only); each place is reported once, at its smallest gap, if (2) and (3) hold. Approximate
// there: a valley of touching pairs that curves in parameter space may be reported as more than one
// place. Deterministic; contacts ordered by arc_a_mm.
#pragma once

#include <vector>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct Contact {
  // The two parameters, ordered so that arc_a_mm < arc_b_mm (arc lengths from t = 0 forward).
  double t_a = 0.0, t_b = 0.0;
  double arc_a_mm = 0.0, arc_b_mm = 0.0;
  // The shorter way round the loop between the two: min(arc_b − arc_a, L − (arc_b − arc_a)).
  double separation_mm = 0.0;
  Vec3 position_a_mm = Vec3::Zero(), position_b_mm = Vec3::Zero();
  Vec3 midpoint_mm = Vec3::Zero();  // where to wrap or solder
  // |position_a − position_b|, centre line to centre line: the surfaces overlap by
  // diameter − gap_mm (> 0 for every reported contact).
  double gap_mm = 0.0;
};

struct ContactOptions {
  double diameter_mm = 0.0;             // the wire's diameter, > 0
  double min_separation_factor = 2.0;   // rule (3): arc separation >= factor · d; >= 1
  double sample_spacing_factor = 0.25;  // h <= factor · d; in (0, 0.25]
  int max_samples = 4000000;            // refuse curves needing more samples (memory), >= 16

  // Throws OptionError naming the first option out of range.
  void validate() const;
};

// The contacts of the curve (in mm) for a wire of the given diameter.
std::vector<Contact> find_contacts(const ClosedBSpline& mm, const ContactOptions& options);

}  // namespace ws
