// The wire as a curve for other programs (docs/method.md §10): the closed cubic B-spline as an
// OBJ free-form curve, a Maya ASCII scene, a USD BasisCurves prim and an SVG picture. Each
// function returns the file's text; the caller writes it (write_file_atomically, mesh/io.h).
//
// Every format carries the spline exactly, following the knot conventions fixed in
// curve/bspline.h (n distinct control points, degree 3, n spans, t in [0, n)):
// - OBJ: `cstype bspline`, `deg 3`, `curv 0 n` over the n + 3 wrapped CVs (the first three
//   repeated at the end, written as repeated vertex indices, so the file holds n `v` lines for
//   the curve), `parm u` with the n + 7 knots of full_knot_vector() (#knots = #CVs + deg + 1).
//   OBJ free-form geometry: Wavefront, "Object Files (.obj)", Advanced Visualizer manual,
//   appendix B1, sections "Free-form curve/surface attributes" and "curv".
// - Maya ASCII: a nurbsCurve in form 2 (periodic), `.cc` = `3 n 2 no 3`, then the n + 5 knots
//   of maya_knot_vector() (Maya stores spans + 2·degree − 1 knots: the usual vector without its
//   first and last entries), then the n + 3 wrapped CVs. Autodesk Maya node reference,
//   "nurbsCurve" (attribute cached / cc) and MFnNurbsCurve (forms, knot count).
// - USD: BasisCurves with type cubic, basis bspline, wrap periodic, the n distinct control
//   points and no knots (USD's periodic uniform B-spline segment i is span i here). OpenUSD,
//   UsdGeomBasisCurves schema.
// Numbers are written with std::to_chars, the shortest text that reads back to the same double,
// independent of the C locale (never a decimal comma).
//
// Units: the spline is in millimetres. OBJ, USD (metersPerUnit = 0.001) and SVG are in mm; the
// Maya file is in centimetres (Maya's internal unit: every coordinate is mm / 10), with
// `currentUnit -l centimeter`.
#pragma once

#include <Eigen/Core>
#include <string>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

// The OBJ text: comments with the units and counts, then group `wire_curve` (n vertices and the
// periodic cubic as a `curv` ... `end` block) and, when `polyline` is not empty, group
// `wire_polyline` (its points as vertices and one two-point `l` element per segment, the last
// ending at the first point: importers that read only the first segment of an `l` line, as
// Blender 3.4's does, still get the whole wire). `polyline`: #P by 3 points along the wire in mm,
// the start not repeated (as ClosedBSpline::sample gives them). `name` prefixes the two group
// names. Throws OptionError for an invalid spline or a non-finite polyline point. `units` is
// written in the header
// ("mm" for fabrication; `generate` writes its candidates in the model's units).
std::string wire_obj(const ClosedBSpline& mm, const Eigen::MatrixX3d& polyline,
                     const std::string& name = "wire", const std::string& units = "mm");

struct MayaOptions {
  std::string file_name = "wire.ma";  // for the `//Name:` header line only
  // Also write the circle profile and the extrude node that sweeps it along the curve into the
  // NURBS tube "wireTube"; false: the curve alone.
  bool tube = true;
  int profile_sections = 8;  // spans of the profile circle (makeNurbCircle.s), >= 4
};

// A Maya ASCII 2018 scene in centimetres:
// - transform "wireCurve" with nurbsCurve "wireCurveShape": the periodic cubic (see above);
// - with options.tube, transform "wireProfile" with nurbsCurve "wireProfileShape", driven by
//   makeNurbCircle "makeNurbCircle1" (radius = wire_radius_mm / 10, centre C(0), normal C'(0) /
//   |C'(0)|: the circle is the wire's cross-section at its start), and transform "wireTube"
//   with nurbsSurface "wireTubeShape", driven by extrude "extrude1" in tube mode (extrudeType
//   2, fixedPath on so the surface lies on the path, useProfileNormal on) from profile
//   (`.pr` <- wireProfileShape.ws) and path (`.pt` <- wireCurveShape.ws); the tube is assigned
//   to the initial shading group so it renders.
// Throws OptionError for an invalid spline, a radius that is not positive and finite, or
// profile_sections < 4.
std::string wire_maya_ascii(const ClosedBSpline& mm, double wire_radius_mm,
                            const MayaOptions& options = {});

// A USD layer: `metersPerUnit = 0.001` (coordinates in mm), `upAxis` "Y" or "Z" from `up`,
// `defaultPrim = "Wire"`; Xform "Wire" holding BasisCurves "Curve" (cubic, bspline, periodic,
// curveVertexCounts = [n], the n control points, constant width wire_width_mm, and an extent:
// the control points' box grown by half the width, which contains the curve by the convex-hull
// property). Throws OptionError for an invalid spline or a width that is not positive and finite.
std::string wire_usda(const ClosedBSpline& mm, double wire_width_mm, UpAxis up = UpAxis::kY);

// An SVG at true size (width and height in mm, viewBox in mm): the front, side and top
// orthographic views side by side (the projections of export/templates.h, template_axes), the
// wire drawn with its real diameter, its start marked, each view named, with a 50 mm scale bar
// and the note "1:1 when printed at 100 %". `up` and `front` as in TemplateInput.
// Throws OptionError for an invalid spline, a diameter that is not positive and finite, or
// degenerate axes.
std::string wire_svg(const ClosedBSpline& mm, const Vec3& up, const Vec3& front,
                     double wire_diameter_mm, const std::string& title = "");

}  // namespace ws
