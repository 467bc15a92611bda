// The wire as a closed tube mesh, for rendering and 3D printing (docs/method.md §10): a
// circle of `sides` vertices swept along the closed spline with rotation-minimising frames
// (curve/frames.h) that close exactly, so the last ring joins the first vertex for vertex with no
// twist seam. The result is a watertight, manifold, outward-oriented torus-like surface (genus
// 1, Euler characteristic 0), as long as the tube does not intersect itself: that needs radius <
// the smallest bend radius 1 / max curvature and parts of the wire at least 2·radius apart
// (fabrication reports the places where either fails).
//
// Ring spacing (adaptive to curvature): span i of the spline, of length h_i and largest curvature
// κ_i (sampled), gets k_i = max(1, ceil(h_i / max_segment_length), ceil(h_i κ_i / max_turn))
// rings at equal arc-length steps, so consecutive rings are at most max_segment_length apart and
// the tangent turns by at most about max_turn between them. If the total would exceed max_rings,
// the steps grow uniformly to fit.
// Ring vertices lie on the circle of the given radius (the cross-section is the inscribed
// polygon, area (sides / 2)·r²·sin(2π / sides), 1.1% less than π r² at 24 sides).
#pragma once

#include <Eigen/Core>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct TubeOptions {
  double radius = 0.0;  // tube radius, in the spline's units, > 0
  int sides = 24;       // vertices per ring, >= 3
  // Largest distance between consecutive rings, in the spline's units; 0: 2·radius.
  double max_segment_length = 0.0;
  double max_turn_degrees = 10.0;  // largest tangent turn between consecutive rings, degrees
  int max_rings = 200000;          // cap on the number of rings (memory), >= 3

  // Throws OptionError naming the first option out of range.
  void validate() const;
};

// Curve parameters of the rings of make_tube, following the spacing rule above.
Eigen::VectorXd tube_ring_parameters(const ClosedBSpline& spline, const TubeOptions& options);

// The tube mesh: #rings·sides vertices, ring r's vertex k at index r·sides + k, at angle 2πk/sides
// from the frame normal towards the binormal; 2·#rings·sides triangles, counter-clockwise seen
// from outside.
TriMesh make_tube(const ClosedBSpline& spline, const TubeOptions& options);

// Shorthand: make_tube with the given radius and sides, other options at their defaults.
TriMesh make_tube(const ClosedBSpline& spline, double radius, int sides = 24);

}  // namespace ws
