// Reading a closed wire back from a curve file, for a wire edited outside WireSculpt (`fabricate
// --curve`): the formats curve_files.h writes, and what other programs write in them.
// - OBJ: a `curv` free-form B-spline (`cstype bspline`, any degree, with its `parm u` knots) or
//   `l` polylines (one long `l`, or one `l` per segment chained end to end).
// - USD ASCII (.usda): the first BasisCurves prim: cubic bspline (periodic or not) or linear.
// - Maya ASCII (.ma): the first nurbsCurve's `.cc` (any degree and form, Maya's knot vector).
// - JSON: a list of points [[x, y, z], ...] along the wire, or {"points": [...]} or
//   {"control_points": [...]} (a closed uniform cubic B-spline's distinct control points).
// A closed uniform cubic B-spline (our own files; Blender's and Maya's periodic cubic curves)
// is taken exactly; any other curve is sampled densely and a closed spline is fitted to it within
// a small tolerance (curve/fit.h); a polyline is fitted the same way. Numbers are in the file's
// units; `units_mm` gives the file's own unit where it states one (USD metersPerUnit, Maya
// currentUnit), so a caller can take the curve in mm.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "wiresculpt/curve/bspline.h"

namespace ws {

struct CurveFile {
  ClosedBSpline spline;            // the wire, in the file's units
  bool exact = false;              // the file's own closed uniform cubic, not a fitted one
  std::string kind;                // "OBJ curv", "OBJ polyline", "USD BasisCurves", ...
  std::optional<double> units_mm;  // mm per file unit, when the file says (USD, Maya)
  double fit_deviation = 0.0;      // largest distance of the fitted spline to the file's curve
};

// Reads a curve by its extension (.obj .usda .ma .json). Throws InputError naming the file and
// what is wrong (no curve in it, an open curve, fewer than 4 distinct points, a malformed line).
CurveFile read_curve_file(const std::filesystem::path& file);

}  // namespace ws
