#include "wiresculpt/export/svg.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ws {
namespace {

// A flat annulus r in [r0, r1] in the z = 0 plane.
TriMesh annulus(double r0, double r1, int segments, int rings) {
  TriMesh m;
  m.V.resize(segments * (rings + 1), 3);
  for (int k = 0; k <= rings; ++k)
    for (int s = 0; s < segments; ++s) {
      const double r = r0 + (r1 - r0) * k / rings, a = 2 * M_PI * s / segments;
      m.V.row(k * segments + s) << r * std::cos(a), r * std::sin(a), 0.0;
    }
  m.F.resize(2 * segments * rings, 3);
  int f = 0;
  for (int k = 0; k < rings; ++k)
    for (int s = 0; s < segments; ++s) {
      const int a = k * segments + s, b = k * segments + (s + 1) % segments;
      m.F.row(f++) << a, b, a + segments;
      m.F.row(f++) << b, b + segments, a + segments;
    }
  return m;
}

double signed_area(const Polygon2& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

Vec2 top_view(const Vec3& p) { return Vec2(p.x(), p.y()); }

TEST(Svg, SilhouetteOfAnnulusIsOuterCircleAndHole) {
  const TriMesh m = annulus(0.5, 1.0, 128, 8);
  const auto loops = silhouette_outline(m, top_view, 400);
  ASSERT_EQ(loops.size(), 2u);
  double outer = 0.0, inner = 0.0;
  for (const auto& l : loops) {
    const double a = std::abs(signed_area(l));
    (a > 1.5 ? outer : inner) = a;
    // Every outline point lies on one of the two circles, within two raster cells.
    for (const Vec2& p : l) {
      const double r = p.norm();
      EXPECT_LT(std::min(std::abs(r - 1.0), std::abs(r - 0.5)), 2.0 * 2.0 / 400) << r;
    }
  }
  EXPECT_NEAR(outer, M_PI * 1.0, 0.02 * M_PI);
  EXPECT_NEAR(inner, M_PI * 0.25, 0.04 * M_PI * 0.25);
  // Simplification keeps the outlines compact.
  for (const auto& l : loops) EXPECT_LT(l.size(), 600u);
}

TEST(Svg, SilhouetteSeenEdgeOnIsThin) {
  const TriMesh m = annulus(0.5, 1.0, 64, 4);
  // Seen from the side, the flat annulus projects to a segment: nearly zero area.
  const auto loops = silhouette_outline(
      m, [](const Vec3& p) { return Vec2(p.x(), p.z()); }, 200);
  double area = 0.0;
  for (const auto& l : loops) area += std::abs(signed_area(l));
  EXPECT_LT(area, 0.05);
}

TEST(Svg, DocumentIsWellFormedAndEscapesText) {
  SvgDocument doc(100, 50);
  doc.polyline({Vec2(0, 0), Vec2(10, 10)}, "#f00", 1.0);
  doc.text(Vec2(5, 5), "a<b & \"c\"", 4.0);
  doc.circle(Vec2(1, 2), 3, "#000");
  const std::string s = doc.str();
  EXPECT_NE(s.find("viewBox=\"0 0 100.00 50.00\""), std::string::npos);
  EXPECT_NE(s.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_EQ(s.rfind("</svg>\n"), s.size() - 7);
}

TEST(Svg, ElementsKeepTheirAttributeOrderAndDecimals) {
  const std::string e = SvgElement("line")
                            .attr("x1", 5.0, 0)
                            .attr("y1", 1.005)
                            .attr("x2", -0.001)
                            .attr("stroke", "#000000")
                            .attr("w", 0.1234567, 6)
                            .str();
  EXPECT_EQ(e, "<line x1=\"5\" y1=\"1.00\" x2=\"0.00\" stroke=\"#000000\" w=\"0.123457\"/>\n");
  const std::string t = SvgElement("text").attr("title", "a\"b").str("x < y & z");
  EXPECT_EQ(t, "<text title=\"a&quot;b\">x &lt; y &amp; z</text>\n");
  const std::string p = SvgElement("polyline").points({Vec2(0, 0), Vec2(1.25, -2)}).str();
  EXPECT_EQ(p, "<polyline points=\"0.00,0.00 1.25,-2.00\"/>\n");
}

TEST(Svg, DocumentHeaderWithPhysicalSizeAndTitle) {
  SvgDocument doc(120.5, 80, "#ffffff");
  doc.set_physical_size_mm(120.5, 80);
  doc.set_title("front & side");
  doc.add(SvgElement("circle").attr("r", 2.0));
  const std::string s = doc.str();
  EXPECT_EQ(s,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"120.50mm\" "
            "height=\"80.00mm\" viewBox=\"0 0 120.50 80.00\">\n"
            "<title>front &amp; side</title>\n"
            "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
            "<circle r=\"2.00\"/>\n"
            "</svg>\n");
}

TEST(Svg, FitKeepsAspectAndFlipsY) {
  const Fit2 fit(Vec2(0, 0), Vec2(2, 1), 200, 200, 10);
  EXPECT_NEAR(fit.scale, 90.0, 1e-12);
  const Vec2 lo = fit(Vec2(0, 0)), hi = fit(Vec2(2, 1));
  EXPECT_NEAR(hi.x() - lo.x(), 180.0, 1e-9);
  EXPECT_LT(hi.y(), lo.y());  // +y up in the projection is up in the picture
}

}  // namespace
}  // namespace ws

#include "wiresculpt/export/colormap.h"

namespace ws {
namespace {

TEST(Colormap, BlueLowRedHighGreyForNonFinite) {
  Eigen::VectorXd v(4);
  v << 0.0, 1.0, 5.0, std::nan("");
  const Eigen::MatrixX3d c = colorize(v, 0.0, 1.0);
  EXPECT_GT(c(0, 2), c(0, 0));    // low: blue dominates
  EXPECT_GT(c(1, 0), c(1, 2));    // high: red dominates
  EXPECT_EQ(c.row(2), c.row(1));  // clamped above hi
  EXPECT_EQ(c(3, 0), 0.5);
  EXPECT_EQ(c(3, 1), 0.5);
  EXPECT_TRUE((c.array() >= 0.0).all() && (c.block(0, 0, 3, 3).array() <= 1.0).all());
}

}  // namespace
}  // namespace ws
