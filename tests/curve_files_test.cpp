// The wire's curve files (export/curve_files.h): each is parsed back and its curve evaluated
// with an independent general de Boor evaluator over the file's own knots and CVs.
#include "wiresculpt/export/curve_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/curve/bspline.h"

namespace ws {
namespace {

constexpr double kPi = std::numbers::pi;

// A non-planar closed spline about 120 mm across, with coordinates that do not print short.
ClosedBSpline test_spline(int n = 11) {
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    const double r = 50.0 + 13.7 * std::sin(3.0 * a);
    P.row(i) << r * std::cos(a) + 0.123, r * std::sin(a) - 7.77, 21.3 * std::cos(2.0 * a) + 1e-3;
  }
  return make_closed_bspline(P);
}

// De Boor's algorithm for a general non-periodic B-spline of degree p (knots U, CVs P),
// t in [U[p], U[#CV]]: written from the recurrence, independent of bspline.cpp.
Vec3 de_boor(const std::vector<double>& U, const std::vector<Vec3>& P, int p, double t) {
  const int ncv = static_cast<int>(P.size());
  int k = p;
  while (k < ncv - 1 && U[k + 1] <= t) ++k;
  std::vector<Vec3> d(p + 1);
  for (int j = 0; j <= p; ++j) d[j] = P[j + k - p];
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const double denom = U[j + 1 + k - r] - U[j + k - p];
      const double alpha = (t - U[j + k - p]) / denom;
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[p];
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

double parse_double(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << "not a whole number: " << s;
  EXPECT_TRUE(std::isfinite(v)) << s;
  return v;
}

// No decimal commas and no nan/inf anywhere.
void expect_plain_numbers(const std::string& text) {
  EXPECT_FALSE(std::regex_search(text, std::regex("[0-9],[0-9]"))) << "a decimal comma";
  EXPECT_FALSE(std::regex_search(text, std::regex("\\b(nan|inf|NaN|Inf)\\b")));
}

// ---------------------------------------------------------------------------------------------
// OBJ

struct ObjCurve {
  std::vector<Vec3> v;
  int degree = 0;
  double u0 = 0, u1 = 0;
  std::vector<int> curv;  // 1-based vertex indices
  std::vector<double> parm;
  std::vector<int> l;
  bool ended = false;
  std::vector<std::string> groups;
};

ObjCurve parse_obj(const std::string& text) {
  ObjCurve o;
  for (const std::string& line : lines_of(text)) {
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "v") {
      EXPECT_EQ(w.size(), 4u) << line;
      o.v.emplace_back(parse_double(w[1]), parse_double(w[2]), parse_double(w[3]));
    } else if (w[0] == "deg") {
      o.degree = std::stoi(w[1]);
    } else if (w[0] == "curv") {
      o.u0 = parse_double(w[1]);
      o.u1 = parse_double(w[2]);
      for (std::size_t i = 3; i < w.size(); ++i) o.curv.push_back(std::stoi(w[i]));
    } else if (w[0] == "parm") {
      EXPECT_EQ(w[1], "u");
      for (std::size_t i = 2; i < w.size(); ++i) o.parm.push_back(parse_double(w[i]));
    } else if (w[0] == "l") {  // segments chained: a shared end point is listed once
      for (std::size_t i = 1; i < w.size(); ++i) {
        const int index = std::stoi(w[i]);
        if (i == 1 && !o.l.empty() && o.l.back() == index) continue;
        o.l.push_back(index);
      }
    } else if (w[0] == "end") {
      o.ended = true;
    } else if (w[0] == "g") {
      o.groups.push_back(w.at(1));
    } else {
      EXPECT_TRUE(w[0] == "o" || w[0] == "cstype") << "unexpected OBJ line: " << line;
      if (w[0] == "cstype") EXPECT_EQ(w.at(1), "bspline");
    }
  }
  return o;
}

TEST(WireObj, CurvFollowsTheObjCountRulesAndTheSplineKnots) {
  const ClosedBSpline s = test_spline();
  const int n = s.num_control_points();
  const Eigen::MatrixX3d poly = s.sample(40);
  const std::string text = wire_obj(s, poly);
  expect_plain_numbers(text);
  EXPECT_NE(text.find("millimetres"), std::string::npos);
  const ObjCurve o = parse_obj(text);
  EXPECT_EQ(o.degree, 3);
  EXPECT_TRUE(o.ended);
  EXPECT_EQ(o.u0, 0.0);
  EXPECT_EQ(o.u1, static_cast<double>(n));
  ASSERT_EQ(static_cast<int>(o.curv.size()), n + 3);
  ASSERT_EQ(static_cast<int>(o.parm.size()), n + 7);
  EXPECT_EQ(o.parm.size(), o.curv.size() + 3 + 1);  // #knots = #CVs + degree + 1
  EXPECT_EQ(o.parm, s.full_knot_vector());
  EXPECT_EQ(o.groups, (std::vector<std::string>{"wire_curve", "wire_polyline"}));
  // The control points come first, in order, exactly as doubles.
  for (int i = 0; i < n; ++i) EXPECT_EQ(o.v[i], Vec3(s.control_points.row(i).transpose()));
}

TEST(WireObj, DeBoorOnTheFileMatchesTheSpline) {
  const ClosedBSpline s = test_spline(13);
  const ObjCurve o = parse_obj(wire_obj(s, Eigen::MatrixX3d()));
  std::vector<Vec3> cvs;
  for (int idx : o.curv) cvs.push_back(o.v.at(idx - 1));
  double worst = 0.0;
  for (int k = 0; k <= 997; ++k) {
    const double t = o.u0 + (o.u1 - o.u0) * k / 997.0 * (1.0 - 1e-15);
    worst = std::max(worst, (de_boor(o.parm, cvs, o.degree, t) - s.evaluate(t)).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(WireObj, PolylineIsOneClosedLineOverItsOwnVertices) {
  const ClosedBSpline s = test_spline();
  const int n = s.num_control_points();
  const Eigen::MatrixX3d poly = s.sample(57);
  const ObjCurve o = parse_obj(wire_obj(s, poly));
  ASSERT_EQ(static_cast<int>(o.v.size()), n + 57);
  ASSERT_EQ(o.l.size(), 58u);
  EXPECT_EQ(o.l.front(), o.l.back());
  for (int i = 0; i < 57; ++i) {
    EXPECT_EQ(o.l[i], n + 1 + i);
    EXPECT_EQ(o.v[o.l[i] - 1], Vec3(poly.row(i).transpose()));
  }
}

TEST(WireObj, RefusesNonFinitePolyline) {
  Eigen::MatrixX3d poly = test_spline().sample(10);
  poly(3, 1) = NAN;
  EXPECT_THROW(wire_obj(test_spline(), poly), OptionError);
}

// ---------------------------------------------------------------------------------------------
// Maya ASCII

struct MayaCurve {
  int degree = 0, spans = 0, form = -1, dimension = 0;
  std::string rational;
  std::vector<double> knots;
  std::vector<Vec3> cvs;
};

// Parses the value of `setAttr ".cc" -type "nurbsCurve" ...;` following Maya's documented
// layout: degree spans form rational dimension, knot count and knots, CV count and CVs.
MayaCurve parse_cc(const std::string& text) {
  MayaCurve c;
  const std::string key = "setAttr \".cc\" -type \"nurbsCurve\"";
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return c;
  const std::size_t end = text.find(';', at);
  const auto w = words(text.substr(at + key.size(), end - at - key.size()));
  std::size_t i = 0;
  c.degree = std::stoi(w.at(i++));
  c.spans = std::stoi(w.at(i++));
  c.form = std::stoi(w.at(i++));
  c.rational = w.at(i++);
  c.dimension = std::stoi(w.at(i++));
  const int nk = std::stoi(w.at(i++));
  for (int k = 0; k < nk; ++k) c.knots.push_back(parse_double(w.at(i++)));
  const int ncv = std::stoi(w.at(i++));
  for (int k = 0; k < ncv; ++k, i += 3)
    c.cvs.emplace_back(parse_double(w.at(i)), parse_double(w.at(i + 1)), parse_double(w.at(i + 2)));
  EXPECT_EQ(i, w.size()) << "trailing values in .cc";
  return c;
}

TEST(WireMaya, PeriodicCurveFollowsMayasCountsInCentimetres) {
  const ClosedBSpline s = test_spline();
  const int n = s.num_spans();
  const std::string text = wire_maya_ascii(s, 0.8);
  expect_plain_numbers(text);
  EXPECT_EQ(text.rfind("//Maya ASCII 2018 scene\n", 0), 0u);
  EXPECT_NE(text.find("requires maya \"2018\";"), std::string::npos);
  EXPECT_NE(text.find("currentUnit -l centimeter -a degree -t film;"), std::string::npos);
  EXPECT_NE(text.find("createNode nurbsCurve -n \"wireCurveShape\" -p \"wireCurve\";"),
            std::string::npos);
  const MayaCurve c = parse_cc(text);
  EXPECT_EQ(c.degree, 3);
  EXPECT_EQ(c.spans, n);
  EXPECT_EQ(c.form, 2);
  EXPECT_EQ(c.rational, "no");
  EXPECT_EQ(c.dimension, 3);
  EXPECT_EQ(static_cast<int>(c.knots.size()), c.spans + 2 * c.degree - 1);
  ASSERT_EQ(static_cast<int>(c.cvs.size()), c.spans + c.degree);
  EXPECT_EQ(c.knots, s.maya_knot_vector());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.cvs[k], c.cvs[n + k]) << "periodic overlap " << k;
  for (int i = 0; i < n; ++i) {
    const Vec3 cm = s.control_points.row(i).transpose() / 10.0;
    EXPECT_LT((c.cvs[i] - cm).norm(), 1e-12 * cm.norm()) << i;
  }
}

TEST(WireMaya, DeBoorWithImpliedEndKnotsMatchesTheSpline) {
  const ClosedBSpline s = test_spline(9);
  const MayaCurve c = parse_cc(wire_maya_ascii(s, 1.0));
  // Maya leaves out the first and last knot of the usual vector; they never enter the curve on
  // its domain [knots[p - 1], knots[#CV - 1]] (Maya indexing), so any values do: repeat the ends.
  std::vector<double> U = c.knots;
  U.insert(U.begin(), U.front());
  U.push_back(U.back());
  const double t0 = c.knots[c.degree - 1], t1 = c.knots[c.cvs.size() - 1];
  EXPECT_EQ(t0, 0.0);
  EXPECT_EQ(t1, static_cast<double>(s.num_spans()));
  double worst = 0.0;
  for (int k = 0; k <= 500; ++k) {
    const double t = t0 + (t1 - t0) * k / 500.0 * (1.0 - 1e-15);
    worst = std::max(worst, (de_boor(U, c.cvs, c.degree, t) * 10.0 - s.evaluate(t)).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(WireMaya, TubeIsACircleProfileExtrudedAlongTheCurve) {
  const ClosedBSpline s = test_spline();
  const std::string text = wire_maya_ascii(s, 0.75);
  for (const char* needle :
       {"createNode makeNurbCircle -n \"makeNurbCircle1\";", "createNode extrude -n \"extrude1\";",
        "setAttr \".et\" 2;", "setAttr \".fpt\" yes;", "setAttr \".upn\" yes;",
        "createNode nurbsSurface -n \"wireTubeShape\" -p \"wireTube\";",
        "connectAttr \"makeNurbCircle1.oc\" \"wireProfileShape.cr\";",
        "connectAttr \"wireProfileShape.ws\" \"extrude1.pr\";",
        "connectAttr \"wireCurveShape.ws\" \"extrude1.pt\";",
        "connectAttr \"extrude1.os\" \"wireTubeShape.cr\";"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  }
  // The profile sits at the curve's start, facing along its tangent.
  auto double3 = [&](const std::string& attr) {
    const std::string key = "setAttr \"" + attr + "\" -type \"double3\" ";
    const std::size_t at = text.find(key);
    EXPECT_NE(at, std::string::npos) << attr;
    const auto w = words(text.substr(at + key.size(), text.find(';', at) - at - key.size()));
    return Vec3(parse_double(w.at(0)), parse_double(w.at(1)), parse_double(w.at(2)));
  };
  EXPECT_LT((double3(".c") - s.evaluate(0.0) / 10.0).norm(), 1e-12);
  const std::string r_key = "setAttr \".r\" ";
  const std::size_t r_at = text.find(r_key);
  ASSERT_NE(r_at, std::string::npos);
  EXPECT_NEAR(
      parse_double(text.substr(r_at + r_key.size(), text.find(';', r_at) - r_at - r_key.size())),
      0.075, 1e-15);  // radius in cm
  EXPECT_LT((double3(".nr") - s.derivative(0.0, 1).normalized()).norm(), 1e-12);
  // Without the tube: the curve alone.
  MayaOptions bare;
  bare.tube = false;
  const std::string curve_only = wire_maya_ascii(s, 0.75, bare);
  EXPECT_EQ(curve_only.find("extrude"), std::string::npos);
  EXPECT_EQ(parse_cc(curve_only).cvs.size(), parse_cc(text).cvs.size());
}

TEST(WireMaya, RefusesBadRadius) {
  EXPECT_THROW(wire_maya_ascii(test_spline(), 0.0), OptionError);
  EXPECT_THROW(wire_maya_ascii(test_spline(), NAN), OptionError);
}

// ---------------------------------------------------------------------------------------------
// USD

bool balanced(const std::string& s) {
  std::string stack;
  bool in_string = false;
  for (char ch : s) {
    if (ch == '"') in_string = !in_string;
    if (in_string) continue;
    if (ch == '(' || ch == '[' || ch == '{') stack.push_back(ch);
    if (ch == ')' || ch == ']' || ch == '}') {
      const char open = ch == ')' ? '(' : ch == ']' ? '[' : '{';
      if (stack.empty() || stack.back() != open) return false;
      stack.pop_back();
    }
  }
  return stack.empty() && !in_string;
}

std::string line_with(const std::string& text, const std::string& key) {
  for (const std::string& l : lines_of(text))
    if (l.find(key) != std::string::npos) return l;
  ADD_FAILURE() << "no line with " << key;
  return "";
}

// The numbers right of the '=' of a USD attribute line.
std::vector<double> numbers_in(const std::string& line) {
  const std::string s = line.substr(line.find('=') + 1);
  std::vector<double> out;
  const std::regex number("-?[0-9]+(\\.[0-9]+)?(e[-+]?[0-9]+)?");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator();
       ++it)
    out.push_back(parse_double(it->str()));
  return out;
}

TEST(WireUsd, BasisCurvesPrimFollowsTheSchema) {
  const ClosedBSpline s = test_spline(12);
  const std::string text = wire_usda(s, 1.6, UpAxis::kZ);
  expect_plain_numbers(text);
  EXPECT_EQ(text.rfind("#usda 1.0\n", 0), 0u);
  EXPECT_TRUE(balanced(text));
  for (const char* needle : {"metersPerUnit = 0.001", "upAxis = \"Z\"", "defaultPrim = \"Wire\"",
                             "def Xform \"Wire\"", "def BasisCurves \"Curve\"",
                             "uniform token type = \"cubic\"", "uniform token basis = \"bspline\"",
                             "uniform token wrap = \"periodic\"", "interpolation = \"constant\""}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle;
  }
  const std::vector<double> counts = numbers_in(line_with(text, "int[] curveVertexCounts"));
  ASSERT_EQ(counts.size(), 1u);
  const std::vector<double> pts = numbers_in(line_with(text, "point3f[] points"));
  ASSERT_EQ(pts.size() % 3, 0u);
  EXPECT_EQ(counts[0], static_cast<double>(pts.size() / 3));
  ASSERT_EQ(static_cast<int>(pts.size() / 3), s.num_control_points());
  for (int i = 0; i < s.num_control_points(); ++i)
    EXPECT_EQ(Vec3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]),
              Vec3(s.control_points.row(i).transpose()));
  EXPECT_EQ(numbers_in(line_with(text, "float[] widths")), std::vector<double>{1.6});
  // The extent contains the curve and its width.
  const std::vector<double> ext = numbers_in(line_with(text, "float3[] extent"));
  ASSERT_EQ(ext.size(), 6u);
  for (int k = 0; k < 400; ++k) {
    const Vec3 p = s.evaluate(s.period() * k / 400.0);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(ext[a], p[a] - 0.8 + 1e-9);
      EXPECT_GE(ext[3 + a], p[a] + 0.8 - 1e-9);
    }
  }
  EXPECT_NE(wire_usda(s, 1.6).find("upAxis = \"Y\""), std::string::npos);
  EXPECT_THROW(wire_usda(s, -1.0), OptionError);
}

// ---------------------------------------------------------------------------------------------
// SVG

TEST(WireSvg, ThreeViewsAtTrueSize) {
  const ClosedBSpline s = test_spline();
  const std::string text = wire_svg(s, Vec3::UnitY(), -Vec3::UnitZ(), 1.2, "Test & <wire>");
  EXPECT_TRUE(std::regex_search(text, std::regex("width=\"[0-9]+\\.[0-9]{2}mm\"")));
  EXPECT_TRUE(std::regex_search(text, std::regex("height=\"[0-9]+\\.[0-9]{2}mm\"")));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m,
                                std::regex("width=\"([0-9.]+)mm\" height=\"([0-9.]+)mm\" "
                                           "viewBox=\"0 0 ([0-9.]+) ([0-9.]+)\"")));
  EXPECT_EQ(m[1].str(), m[3].str());
  EXPECT_EQ(m[2].str(), m[4].str());
  // The three panels are at least as wide as the curve's extent in each view (true size).
  const double width = parse_double(m[1].str());
  const Eigen::MatrixX3d pts = s.sample(400);
  const double ex = pts.col(0).maxCoeff() - pts.col(0).minCoeff();
  const double ez = pts.col(2).maxCoeff() - pts.col(2).minCoeff();
  EXPECT_GE(width, ex + ez + ex);
  // The wire is drawn with its real diameter, and the scale bar is 50 user units = 50 mm.
  EXPECT_NE(text.find("stroke-width=\"1.20\""), std::string::npos);
  std::smatch bar;
  ASSERT_TRUE(std::regex_search(
      text, bar,
      std::regex("<line x1=\"([0-9.]+)\" y1=\"([0-9.]+)\" x2=\"([0-9.]+)\" y2=\"\\2\"")));
  EXPECT_DOUBLE_EQ(parse_double(bar[3].str()) - parse_double(bar[1].str()), 50.0);
  EXPECT_NE(text.find(">50 mm<"), std::string::npos);
  for (const char* name : {">front<", ">side<", ">top<", "START", "Test &amp; &lt;wire&gt;"})
    EXPECT_NE(text.find(name), std::string::npos) << name;
  EXPECT_EQ(std::count(text.begin(), text.end(), '<') - std::count(text.begin(), text.end(), '>'),
            0);
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

}  // namespace
}  // namespace ws
