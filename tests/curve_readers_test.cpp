// Reading wires back from curve files (export/curve_readers.h): our own OBJ, USD and Maya files
// give the spline exactly; other programs' curves (non-uniform knots, polylines, points) are
// fitted closely; open or malformed curves are refused naming the file.
#include "wiresculpt/export/curve_readers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "support/cli.h"
#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/export/curve_files.h"

namespace ws {
namespace {

// A closed non-planar curve: a (2, 3) torus knot.
ClosedBSpline knot_spline(int n = 40) {
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    P.row(i) << (2 + std::cos(3 * t)) * std::cos(2 * t), (2 + std::cos(3 * t)) * std::sin(2 * t),
        std::sin(3 * t);
  }
  return make_closed_bspline(P);
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const std::filesystem::path p = test::temp_dir("curve_readers") / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

double max_distance_to(const ClosedBSpline& curve, const Eigen::MatrixX3d& points) {
  double d = 0.0;
  for (int i = 0; i < points.rows(); ++i) {
    const Vec3 p = points.row(i).transpose();
    d = std::max(d, (curve.evaluate(curve.closest_parameter(p)) - p).norm());
  }
  return d;
}

TEST(CurveReaders, OurOwnFilesGiveTheSplineExactly) {
  const ClosedBSpline s = knot_spline();
  const Eigen::MatrixX3d poly = s.sample_by_arc_length(0.05);
  const CurveFile obj = read_curve_file(write("w.obj", wire_obj(s, poly)));
  EXPECT_TRUE(obj.exact);
  EXPECT_EQ(obj.kind, "OBJ curv");
  EXPECT_EQ(obj.spline.control_points, s.control_points);
  const CurveFile usd = read_curve_file(write("w.usda", wire_usda(s, 1.0, UpAxis::kY)));
  EXPECT_TRUE(usd.exact);
  EXPECT_EQ(usd.spline.control_points, s.control_points);
  ASSERT_TRUE(usd.units_mm);
  EXPECT_DOUBLE_EQ(*usd.units_mm, 1.0);
  const CurveFile ma = read_curve_file(write("w.ma", wire_maya_ascii(s, 0.5, MayaOptions{})));
  EXPECT_TRUE(ma.exact);
  ASSERT_TRUE(ma.units_mm);
  EXPECT_DOUBLE_EQ(*ma.units_mm, 10.0);  // the .ma is in cm
  EXPECT_LT((10.0 * ma.spline.control_points - s.control_points).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CurveReaders, PolylinesAndPointsAreFittedClosely) {
  const ClosedBSpline s = knot_spline();
  const Eigen::MatrixX3d poly = s.sample_by_arc_length(0.05);
  // One `l` per segment (what wire_obj writes), with the curve element removed (its control
  // points stay as unused vertices): the polyline is read.
  std::string text = wire_obj(s, poly);
  text.erase(text.find("cstype"), text.find("end\n") + 4 - text.find("cstype"));
  std::string obj;
  for (int i = 0; i < poly.rows(); ++i)
    obj += "v " + std::to_string(poly(i, 0)) + " " + std::to_string(poly(i, 1)) + " " +
           std::to_string(poly(i, 2)) + "\n";
  std::string one_l = obj + "l";
  for (int i = 1; i <= poly.rows(); ++i) one_l += " " + std::to_string(i);
  one_l += " 1\n";
  for (const auto& [name, content] :
       {std::pair{std::string("segments.obj"), text}, std::pair{std::string("one_l.obj"), one_l}}) {
    const CurveFile c = read_curve_file(write(name, content));
    EXPECT_FALSE(c.exact) << name;
    EXPECT_EQ(c.kind, "OBJ polyline") << name;
    EXPECT_LT(max_distance_to(c.spline, poly), 0.02) << name;
    EXPECT_NEAR(c.spline.length(), s.length(), 0.005 * s.length()) << name;
  }
  std::string json = "[";
  for (int i = 0; i < poly.rows(); ++i)
    json += std::string(i ? "," : "") + "[" + std::to_string(poly(i, 0)) + "," +
            std::to_string(poly(i, 1)) + "," + std::to_string(poly(i, 2)) + "]";
  json += "]";
  const CurveFile j = read_curve_file(write("points.json", json));
  EXPECT_EQ(j.kind, "JSON points");
  EXPECT_LT(max_distance_to(j.spline, poly), 0.02);
}

TEST(CurveReaders, ANonUniformMayaCurveIsSampledAndFitted) {
  // A closed (periodic form) cubic with uneven knot spacing, as a rebuilt curve in Maya may have.
  const ClosedBSpline s = knot_spline(12);
  const Eigen::MatrixX3d w = s.wrapped_control_points();
  std::string ma =
      "currentUnit -l millimeter;\ncreateNode nurbsCurve -n \"c\";\n\tsetAttr \".cc\" -type "
      "\"nurbsCurve\"\n\t\t3 12 2 no 3\n\t\t17";
  const int spans = 12;
  std::vector<double> k;
  double t = -2.0;
  for (int i = 0; i < spans + 5; ++i, t += (i % 2 ? 0.7 : 1.3)) k.push_back(t);
  for (double v : k) ma += " " + std::to_string(v);
  ma += "\n\t\t15\n";
  for (int i = 0; i < w.rows(); ++i)
    ma += "\t\t" + std::to_string(w(i, 0)) + " " + std::to_string(w(i, 1)) + " " +
          std::to_string(w(i, 2)) + "\n";
  ma += "\t\t;\n";
  const CurveFile c = read_curve_file(write("uneven.ma", ma));
  EXPECT_FALSE(c.exact);
  EXPECT_DOUBLE_EQ(c.units_mm.value(), 1.0);
  EXPECT_LT(c.fit_deviation, 0.01);
}

TEST(CurveReaders, OpenEmptyAndMalformedCurvesAreRefusedNamingTheFile) {
  const std::string open_obj =
      "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 3 3 0\nv 4 4 1\ncstype bspline\ndeg 3\ncurv 0 1 1 2 3 4 "
      "5\nparm u 0 0 0 0 0.5 1 1 1 1\nend\n";
  const std::pair<std::string, std::string> cases[] = {
      {"open.obj", open_obj},
      {"nothing.obj", "v 0 0 0\nv 1 0 0\n"},
      {"three.json", "[[0,0,0],[1,0,0],[0,1,0]]"},
      {"bad.json", "[[0,0,0],[1,0,"},
      {"overflow.json", "[[0,0,0],[1,0,0],[0,1,0],[1e99999,1,0]]"},
      {"bad_index.obj", "v 0 0 0\nl 1 2\n"},
      {"nocurve.usda", "#usda 1.0\ndef Xform \"A\" {}\n"},
      {"empty.ma", ""},
      {"curve.svg", "<svg/>"}};
  for (const auto& [name, text] : cases) {
    const std::filesystem::path p = write(name, text);
    try {
      read_curve_file(p);
      ADD_FAILURE() << name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

TEST(CliFabricateCurve, ACurveFileMakesAPackAtTheGivenScale) {
  const ClosedBSpline s = knot_spline();
  const std::filesystem::path obj = write("edited.obj", wire_obj(s, s.sample_by_arc_length(0.1)));
  const std::filesystem::path pack = test::temp_dir("curve_pack");
  // In model units with the model: scaled so that the model's longest side is 100 mm.
  const test::RunResult r = test::run_cli(
      "fabricate --curve " + test::quoted(obj) + " --model " + test::quoted(test::bundled_spot()) +
      " --size-mm 100 -o " + test::quoted(pack) + " --progress none -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string report = test::slurp(pack / "report.json");
  EXPECT_NE(report.find("\"kind\": \"scale\""), std::string::npos);
  EXPECT_NE(report.find("curve edited.obj"), std::string::npos);
  // At real size, mm: the wire keeps its own length.
  const std::filesystem::path mm = test::temp_dir("curve_pack_mm");
  const test::RunResult r2 =
      test::run_cli("fabricate --curve " + test::quoted(obj) + " --curve-units mm -o " +
                    test::quoted(mm) + " --progress none -q");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(test::slurp(mm / "report.md").find("Curve edited.obj"), std::string::npos);
  // Refusals: a size with mm units, a bad file.
  EXPECT_EQ(test::run_cli("fabricate --curve " + test::quoted(obj) +
                          " --curve-units mm --size-mm 50 -o " + test::quoted(mm / "x"))
                .exit_code,
            2);
  const test::RunResult bad =
      test::run_cli("fabricate --curve " + test::quoted(write("bad.json", "{")) + " -o " +
                    test::quoted(mm / "y"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(mm / "y"));
}

}  // namespace
}  // namespace ws
