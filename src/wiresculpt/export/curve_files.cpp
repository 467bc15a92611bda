#include "wiresculpt/export/curve_files.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/export/svg.h"
#include "wiresculpt/export/templates.h"

namespace ws {
namespace {

// Appends "x y z" (or with another separator), each coordinate in its shortest round-trip text.
void append_xyz(std::string& out, const Eigen::RowVector3d& p, const char* sep = " ") {
  append_shortest(out, p.x());
  out += sep;
  append_shortest(out, p.y());
  out += sep;
  append_shortest(out, p.z());
}

// Appends " k" for every number of a list.
void append_list(std::string& out, const std::vector<double>& values) {
  for (double v : values) {
    out += ' ';
    append_shortest(out, v);
  }
}

void require_positive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw OptionError(std::string(what) + " must be positive and finite, got " +
                      format_shortest(v));
  }
}

// One view of the wire for wire_svg: its projection on the view's (right, up) plane, in mm.
struct Panel {
  std::string name;
  std::vector<Vec2> xy;
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  double width = 0.0, height = 0.0;  // of the panel, with its padding and title band
};

constexpr double kPanelHeadMm = 8.0, kStripMm = 16.0;

// The front, side and top panels of points along the wire.
std::vector<Panel> wire_panels(const std::vector<Vec3>& pts, const Vec3& up, const Vec3& front,
                               double pad) {
  std::vector<Panel> panels;
  for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop}) {
    const ProjectionAxes axes = template_axes(v, up, front);
    Panel p;
    p.name = template_view_name(v);
    for (const Vec3& q : pts) {
      const Vec2 xy(q.dot(axes.right), q.dot(axes.up));
      p.xy.push_back(xy);
      p.lo = p.lo.cwiseMin(xy);
      p.hi = p.hi.cwiseMax(xy);
    }
    p.width = std::max(p.hi.x() - p.lo.x() + 2.0 * pad, 60.0);
    p.height = p.hi.y() - p.lo.y() + 2.0 * pad + kPanelHeadMm;
    panels.push_back(std::move(p));
  }
  return panels;
}

// Panel p at x0, the curve centred in it (y flips so the image's up is up on paper), its name,
// its start, and the line that separates it from the next panel.
void draw_panel(SvgDocument& doc, const Panel& p, double x0, double panel_h, double total_w,
                double wire_diameter_mm) {
  const Vec2 offset(x0 + 0.5 * (p.width - (p.hi.x() - p.lo.x())),
                    kPanelHeadMm + 0.5 * (panel_h - kPanelHeadMm + (p.hi.y() - p.lo.y())));
  auto map = [&](const Vec2& q) {
    return Vec2(offset.x() + q.x() - p.lo.x(), offset.y() - (q.y() - p.lo.y()));
  };
  doc.add(SvgElement("text")
              .attr("x", x0 + 4.0)
              .attr("y", 6.0, 0)
              .attr("font-size", 4.0, 0)
              .attr("font-family", "sans-serif"),
          p.name);
  std::vector<Vec2> pts;
  pts.reserve(p.xy.size());
  for (const Vec2& q : p.xy) pts.push_back(map(q));
  doc.add(SvgElement("polygon")
              .attr("fill", "none")
              .attr("stroke", "#333333")
              .attr("stroke-width", wire_diameter_mm)
              .attr("stroke-linejoin", "round")
              .points(pts));
  const Vec2 s0 = pts.front();
  doc.add(SvgElement("circle")
              .attr("cx", s0.x())
              .attr("cy", s0.y())
              .attr("r", std::max(1.5, wire_diameter_mm))
              .attr("fill", "#1a7f37"));
  doc.add(SvgElement("text")
              .attr("x", s0.x() + 3.0)
              .attr("y", s0.y() - 3.0)
              .attr("font-size", 3.0, 0)
              .attr("font-family", "sans-serif")
              .attr("fill", "#1a7f37"),
          "START");
  const double x1 = x0 + p.width;
  if (x1 < total_w - 1e-9) {
    doc.add(SvgElement("line")
                .attr("x1", x1)
                .attr("y1", 0.0, 0)
                .attr("x2", x1)
                .attr("y2", panel_h)
                .attr("stroke", "#bbbbbb")
                .attr("stroke-width", 0.2, 1));
  }
}

// The 50 mm scale bar and the note under the panels.
void draw_scale_and_note(SvgDocument& doc, double panel_h, const std::string& note) {
  const double bar_y = panel_h + 9.0;
  doc.add(SvgElement("line")
              .attr("x1", 5.0, 0)
              .attr("y1", bar_y)
              .attr("x2", 55.0, 0)
              .attr("y2", bar_y)
              .attr("stroke", "#000000")
              .attr("stroke-width", 0.5, 1));
  for (double x : {5.0, 55.0}) {
    doc.add(SvgElement("line")
                .attr("x1", x)
                .attr("y1", bar_y - 2.0)
                .attr("x2", x)
                .attr("y2", bar_y + 2.0)
                .attr("stroke", "#000000")
                .attr("stroke-width", 0.3, 1));
  }
  doc.add(SvgElement("text")
              .attr("x", 30.0, 0)
              .attr("y", bar_y + 5.5)
              .attr("font-size", 3.0, 0)
              .attr("font-family", "sans-serif")
              .attr("text-anchor", "middle"),
          "50 mm");
  doc.add(SvgElement("text")
              .attr("x", 60.0, 0)
              .attr("y", bar_y + 1.2)
              .attr("font-size", 3.2, 1)
              .attr("font-family", "sans-serif"),
          note);
}

constexpr double kCmPerMm = 0.1;  // Maya files are in centimetres

// The profile circle (the wire's cross-section at its start) and the extrude node that sweeps it
// along wireCurveShape into the NURBS tube wireTube (see wire_maya_ascii).
void append_maya_tube(std::string& out, const ClosedBSpline& mm, double wire_radius_mm,
                      int profile_sections) {
  const Vec3 c0 = mm.evaluate(0.0) * kCmPerMm;
  Vec3 tangent = mm.derivative(0.0, 1);
  if (tangent.norm() < 1e-12) {
    // A cusp at the start: the chord to a nearby point gives the direction instead.
    tangent = mm.evaluate(1e-3) - mm.evaluate(0.0);
  }
  tangent.normalize();
  out += "createNode transform -n \"wireProfile\";\n";
  out += "createNode nurbsCurve -n \"wireProfileShape\" -p \"wireProfile\";\n";
  out += "\tsetAttr -k off \".v\";\n";
  out += "createNode transform -n \"wireTube\";\n";
  out += "createNode nurbsSurface -n \"wireTubeShape\" -p \"wireTube\";\n";
  out += "\tsetAttr -k off \".v\";\n";
  out += "createNode makeNurbCircle -n \"makeNurbCircle1\";\n";
  out += "\tsetAttr \".c\" -type \"double3\" ";
  append_xyz(out, c0.transpose());
  out += " ;\n\tsetAttr \".nr\" -type \"double3\" ";
  append_xyz(out, tangent.transpose());
  out += " ;\n";
  out += "\tsetAttr \".r\" " + format_shortest(wire_radius_mm * kCmPerMm) + ";\n";
  out += "\tsetAttr \".s\" " + std::to_string(profile_sections) + ";\n";
  out += "createNode extrude -n \"extrude1\";\n";
  out += "\tsetAttr \".et\" 2;\n";     // tube: the profile turns with the path
  out += "\tsetAttr \".fpt\" yes;\n";  // the surface lies on the path, not at the profile
  out += "\tsetAttr \".ucp\" 1;\n";
  out += "\tsetAttr \".upn\" yes;\n";
  out += "connectAttr \"makeNurbCircle1.oc\" \"wireProfileShape.cr\";\n";
  out += "connectAttr \"wireProfileShape.ws\" \"extrude1.pr\";\n";
  out += "connectAttr \"wireCurveShape.ws\" \"extrude1.pt\";\n";
  out += "connectAttr \"extrude1.os\" \"wireTubeShape.cr\";\n";
  out += "connectAttr \"wireTubeShape.iog\" \":initialShadingGroup.dsm\" -na;\n";
}

}  // namespace

std::string wire_obj(const ClosedBSpline& mm, const Eigen::MatrixX3d& polyline,
                     const std::string& name, const std::string& units) {
  mm.validate();
  if (!polyline.allFinite()) throw OptionError("wire_obj: a polyline point is not finite");
  const int n = mm.num_control_points();
  const Eigen::MatrixX3d wrapped = mm.wrapped_control_points();
  const std::vector<double> knots = mm.full_knot_vector();

  std::string out;
  out += "# WireSculpt wire: a closed (periodic) uniform cubic B-spline and its polyline.\n";
  out += "# Units: " + (units == "mm" ? std::string("millimetres") : units) + ".\n";
  out += "# Curve: " + std::to_string(n) + " distinct control points; `curv` lists the " +
         std::to_string(wrapped.rows()) +
         " wrapped CVs (the first 3 repeated at the end) over t in [0, " + std::to_string(n) +
         "], with " + std::to_string(knots.size()) + " knots (#CVs + degree + 1).\n";
  out += "# Wire length: " + format_shortest(mm.length()) + (units == "mm" ? " mm" : "") + ".\n";

  out += "o " + name + "_curve\ng " + name + "_curve\n";
  for (int i = 0; i < n; ++i) {
    out += "v ";
    append_xyz(out, mm.control_points.row(i));
    out += '\n';
  }
  out += "cstype bspline\ndeg 3\ncurv 0 " + std::to_string(n);
  // The wrapped CVs are P_0 .. P_{n-1}, P_0, P_1, P_2: OBJ indices 1..n, then 1, 2, 3.
  for (int i = 0; i < wrapped.rows(); ++i) {
    out += ' ';
    out += std::to_string(i % n + 1);
  }
  out += "\nparm u";
  append_list(out, knots);
  out += "\nend\n";

  if (polyline.rows() > 0) {
    out += "o " + name + "_polyline\ng " + name + "_polyline\n";
    for (int i = 0; i < polyline.rows(); ++i) {
      out += "v ";
      append_xyz(out, polyline.row(i));
      out += '\n';
    }
    // One `l` element per segment: some importers (Blender 3.4's) read only the first segment of
    // a longer `l`. Closed: the last segment ends at the first point again.
    const int m = static_cast<int>(polyline.rows());
    for (int i = 0; i < m; ++i)
      out += "l " + std::to_string(n + 1 + i) + ' ' + std::to_string(n + 1 + (i + 1) % m) + '\n';
  }
  return out;
}

std::string wire_maya_ascii(const ClosedBSpline& mm, double wire_radius_mm,
                            const MayaOptions& options) {
  mm.validate();
  require_positive(wire_radius_mm, "wire_maya_ascii: the wire radius");
  if (options.profile_sections < 4) {
    throw OptionError("wire_maya_ascii: profile_sections must be at least 4, got " +
                      std::to_string(options.profile_sections));
  }
  const int n = mm.num_spans();
  const Eigen::MatrixX3d cvs = mm.wrapped_control_points() * kCmPerMm;
  const std::vector<double> knots = mm.maya_knot_vector();

  std::string out;
  out += "//Maya ASCII 2018 scene\n";
  out += "//Name: " + options.file_name + "\n";
  out += "//Codeset: UTF-8\n";
  out += "// Written by WireSculpt: the wire as a periodic cubic NURBS curve, in centimetres.\n";
  out += "// Wire length " + format_shortest(mm.length()) + " mm, radius " +
         format_shortest(wire_radius_mm) + " mm.\n";
  out += "requires maya \"2018\";\n";
  out += "currentUnit -l centimeter -a degree -t film;\n";
  out += "fileInfo \"application\" \"maya\";\n";

  out += "createNode transform -n \"wireCurve\";\n";
  out += "createNode nurbsCurve -n \"wireCurveShape\" -p \"wireCurve\";\n";
  out += "\tsetAttr -k off \".v\";\n";
  // degree, spans, form (2 = periodic), rational, dimension; knots; CVs.
  out += "\tsetAttr \".cc\" -type \"nurbsCurve\"\n";
  out += "\t\t3 " + std::to_string(n) + " 2 no 3\n";
  out += "\t\t" + std::to_string(knots.size());
  append_list(out, knots);
  out += "\n\t\t" + std::to_string(cvs.rows()) + "\n";
  for (int i = 0; i < cvs.rows(); ++i) {
    out += "\t\t";
    append_xyz(out, cvs.row(i));
    out += '\n';
  }
  out += "\t\t;\n";

  if (options.tube) append_maya_tube(out, mm, wire_radius_mm, options.profile_sections);
  out += "// End of " + options.file_name + "\n";
  return out;
}

std::string wire_usda(const ClosedBSpline& mm, double wire_width_mm, UpAxis up) {
  mm.validate();
  require_positive(wire_width_mm, "wire_usda: the wire width");
  const int n = mm.num_control_points();
  const Eigen::MatrixX3d& P = mm.control_points;
  const Eigen::RowVector3d lo = P.colwise().minCoeff().array() - 0.5 * wire_width_mm;
  const Eigen::RowVector3d hi = P.colwise().maxCoeff().array() + 0.5 * wire_width_mm;

  std::string out;
  out += "#usda 1.0\n(\n";
  out += "    doc = \"WireSculpt wire: a periodic uniform cubic B-spline, in millimetres\"\n";
  out += "    defaultPrim = \"Wire\"\n";
  out += "    metersPerUnit = 0.001\n";
  out += std::string("    upAxis = \"") + (up == UpAxis::kZ ? "Z" : "Y") + "\"\n)\n\n";
  out += "def Xform \"Wire\"\n{\n";
  out += "    def BasisCurves \"Curve\"\n    {\n";
  out += "        uniform token type = \"cubic\"\n";
  out += "        uniform token basis = \"bspline\"\n";
  out += "        uniform token wrap = \"periodic\"\n";
  out += "        int[] curveVertexCounts = [" + std::to_string(n) + "]\n";
  out += "        point3f[] points = [";
  for (int i = 0; i < n; ++i) {
    if (i) out += ", ";
    out += '(';
    append_xyz(out, P.row(i), ", ");
    out += ')';
  }
  out += "]\n";
  out += "        float[] widths = [" + format_shortest(wire_width_mm) +
         "] (\n            interpolation = \"constant\"\n        )\n";
  out += "        float3[] extent = [(";
  append_xyz(out, lo, ", ");
  out += "), (";
  append_xyz(out, hi, ", ");
  out += ")]\n";
  out += "    }\n}\n";
  return out;
}

std::string wire_svg(const ClosedBSpline& mm, const Vec3& up, const Vec3& front,
                     double wire_diameter_mm, const std::string& title) {
  mm.validate();
  require_positive(wire_diameter_mm, "wire_svg: the wire diameter");
  const double length = mm.length();
  const int m = std::max(64, static_cast<int>(std::ceil(length / 0.5)));
  const Eigen::VectorXd ts = mm.parameters_by_arc_length(m);
  std::vector<Vec3> pts(m);
  for (int i = 0; i < m; ++i) pts[i] = mm.evaluate(ts[i]);

  const std::vector<Panel> panels = wire_panels(pts, up, front, 10.0 + 0.5 * wire_diameter_mm);
  double total_w = 0.0, panel_h = 0.0;
  for (const Panel& p : panels) {
    total_w += p.width;
    panel_h = std::max(panel_h, p.height);
  }
  total_w = std::max(total_w, 150.0);
  const double total_h = panel_h + kStripMm;

  SvgDocument doc(total_w, total_h);
  doc.set_physical_size_mm(total_w, total_h);
  double x0 = 0.0;
  for (const Panel& p : panels) {
    draw_panel(doc, p, x0, panel_h, total_w, wire_diameter_mm);
    x0 += p.width;
  }
  std::string note = "Drawing in mm, 1:1 when printed at 100 %; wire length " +
                     format_fixed(length, 2) + " mm, diameter " +
                     format_fixed(wire_diameter_mm, 2) + " mm.";
  if (!title.empty()) note = title + " \xe2\x80\x94 " + note;
  draw_scale_and_note(doc, panel_h, note);
  return doc.str();
}

}  // namespace ws
