// Printable 1:1 templates (export/templates.h): the layout (projection, tiles, ticks, scale bar)
// tested directly, and the PDF and SVG files checked for page count and true size.
#include "wiresculpt/export/templates.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/curve/bspline.h"

namespace ws {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPtPerMm = 72.0 / 25.4;

// A closed, non-planar wire about `size` mm wide (x), 0.7 size tall (y), 0.4 size deep (z).
ClosedBSpline wire_of_size(double size, int n = 16) {
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    P.row(i) << 0.5 * std::cos(a), 0.35 * std::sin(a) + 0.08 * std::sin(3.0 * a),
        0.2 * std::cos(2.0 * a);
  }
  return make_closed_bspline(P * size);
}

TemplateInput input_of_size(double size) {
  TemplateInput in;
  in.spline_mm = wire_of_size(size);
  in.title = "test wire";
  in.contacts_mm = {in.spline_mm.evaluate(2.5), in.spline_mm.evaluate(9.0)};
  in.tight_spots_mm = {in.spline_mm.evaluate(5.0)};
  return in;
}

std::filesystem::path temp_dir() {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("ws_templates_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
       "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// "/Type /Page" dictionaries (not "/Type /Pages").
int count_pdf_pages(const std::string& pdf) {
  int count = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos;
       at = pdf.find("/Type /Page", at + 1)) {
    const std::size_t next = at + 11;
    if (next < pdf.size() && pdf[next] != 's') ++count;
  }
  return count;
}

std::vector<Eigen::Vector4d> media_boxes(const std::string& pdf) {
  std::vector<Eigen::Vector4d> boxes;
  const std::regex box(
      "/MediaBox\\s*\\[\\s*([-0-9.]+)\\s+([-0-9.]+)\\s+([-0-9.]+)\\s+([-0-9.]+)\\s*\\]");
  for (auto it = std::sregex_iterator(pdf.begin(), pdf.end(), box); it != std::sregex_iterator();
       ++it) {
    boxes.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]),
                       std::stod((*it)[4]));
  }
  return boxes;
}

bool on_some_tile(const TemplateLayout& L, const Vec2& p) {
  for (const TemplateTile& t : L.tiles) {
    if ((p.array() >= t.origin.array()).all() && (p.array() <= (t.origin + t.size).array()).all())
      return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------

TEST(TemplateAxes, ViewsAreMirrorFreeAndFollowTheHeader) {
  // y up, the front viewer looking along -Z.
  const Vec3 up = Vec3::UnitY(), front = -Vec3::UnitZ();
  const ProjectionAxes f = template_axes(TemplateView::kFront, up, front);
  EXPECT_LT((f.right - Vec3::UnitX()).norm(), 1e-12);
  EXPECT_LT((f.up - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_LT((f.toward_viewer - Vec3::UnitZ()).norm(), 1e-12);  // viewer on +Z
  const ProjectionAxes s = template_axes(TemplateView::kSide, up, front);
  EXPECT_LT((s.toward_viewer - Vec3::UnitX()).norm(), 1e-12);  // viewer on +X (right)
  EXPECT_LT((s.right + Vec3::UnitZ()).norm(), 1e-12);          // model's front on the left
  const ProjectionAxes t = template_axes(TemplateView::kTop, up, front);
  EXPECT_LT((t.toward_viewer - Vec3::UnitY()).norm(), 1e-12);  // viewer above
  EXPECT_LT((t.up + Vec3::UnitZ()).norm(), 1e-12);             // model's front at the bottom
  // z up, front viewer looking along +Y (view.h's z-up front camera): right is still +X.
  const ProjectionAxes z = template_axes(TemplateView::kFront, Vec3::UnitZ(), Vec3::UnitY());
  EXPECT_LT((z.right - Vec3::UnitX()).norm(), 1e-12);
  EXPECT_THROW(template_axes(TemplateView::kFront, Vec3::UnitY(), Vec3::UnitY()), OptionError);
  EXPECT_THROW(template_axes(TemplateView::kFront, Vec3::Zero(), Vec3::UnitY()), OptionError);
}

TEST(TemplateLayout, ProjectionIsOneToOne) {
  const TemplateInput in = input_of_size(100.0);
  for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop}) {
    const TemplateLayout L = plan_template(in, v);
    const Vec3 p0 = in.spline_mm.evaluate(0.0);
    // Sheet offsets between points equal the 3D offsets along the image axes, in mm (y down).
    auto sheet_of = [&](const Vec3& p) {
      const Vec3 d = p - p0;
      return Vec2(L.start.at + Vec2(d.dot(L.axes.right), -d.dot(L.axes.up)));
    };
    const int m = static_cast<int>(L.curve.size());
    const Eigen::VectorXd ts = in.spline_mm.parameters_by_arc_length(m);
    for (int i = 0; i < m; i += 97)
      EXPECT_LT((L.curve[i] - sheet_of(in.spline_mm.evaluate(ts[i]))).norm(), 1e-9);
    EXPECT_LT((L.contacts[0].at - sheet_of(in.contacts_mm[0])).norm(), 1e-9);
    EXPECT_LT((L.tight_spots[0].at - sheet_of(in.tight_spots_mm[0])).norm(), 1e-9);
    // The drawn curve's box spans the projection's extent exactly.
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (int k = 0; k < 4000; ++k) {
      const Vec3 p = in.spline_mm.evaluate(in.spline_mm.period() * k / 4000.0);
      lo_x = std::min(lo_x, p.dot(L.axes.right));
      hi_x = std::max(hi_x, p.dot(L.axes.right));
      lo_y = std::min(lo_y, p.dot(L.axes.up));
      hi_y = std::max(hi_y, p.dot(L.axes.up));
    }
    EXPECT_NEAR(L.curve_max.x() - L.curve_min.x(), hi_x - lo_x, 0.05);
    EXPECT_NEAR(L.curve_max.y() - L.curve_min.y(), hi_y - lo_y, 0.05);
    // Consecutive drawn points are at most 0.5 mm of wire apart.
    for (std::size_t i = 0; i < L.curve.size(); ++i)
      EXPECT_LE((L.curve[(i + 1) % L.curve.size()] - L.curve[i]).norm(), 0.5 + 1e-6);
  }
}

TEST(TemplateLayout, ScaleBarIsExactlyItsLength) {
  for (double bar : {50.0, 80.0}) {
    TemplateOptions o;
    o.scale_bar_mm = bar;
    const TemplateLayout L = plan_template(input_of_size(100.0), TemplateView::kFront, o);
    EXPECT_DOUBLE_EQ((L.scale_bar_end - L.scale_bar_start).norm(), bar);
    EXPECT_DOUBLE_EQ(L.scale_bar_end.y(), L.scale_bar_start.y());
    // On the page, below the window, inside the margins.
    EXPECT_GT(L.scale_bar_start.y(), L.window_corner_mm.y() + L.window_mm.y());
    EXPECT_LT(L.scale_bar_start.y() + 2.0, L.paper_mm.y() - o.margin_mm);
    EXPECT_LT(L.scale_bar_end.x(), L.paper_mm.x() - o.margin_mm);
  }
}

TEST(TemplateLayout, TicksEveryTenMillimetresOfWireLabelledEveryFifty) {
  const TemplateInput in = input_of_size(160.0);
  const TemplateLayout L = plan_template(in, TemplateView::kFront);
  const double length = in.spline_mm.length();
  EXPECT_NEAR(L.length_mm, length, 1e-9 * length);
  EXPECT_NEAR(static_cast<double>(L.ticks.size()), std::floor(length / 10.0), 1.0);
  const Vec3 p0 = in.spline_mm.evaluate(0.0);
  int labelled = 0;
  for (std::size_t i = 0; i < L.ticks.size(); ++i) {
    const CurveMark& k = L.ticks[i];
    EXPECT_NEAR(k.arc_mm, 10.0 * (i + 1), 1e-9);
    // At the right arc length along the wire...
    EXPECT_NEAR(in.spline_mm.length(0.0, k.t), k.arc_mm, 1e-6);
    EXPECT_NEAR(k.t, in.spline_mm.parameter_at_length(k.arc_mm), 1e-6);
    // ...drawn where that point projects...
    const Vec3 d = in.spline_mm.evaluate(k.t) - p0;
    EXPECT_LT((k.at - (L.start.at + Vec2(d.dot(L.axes.right), -d.dot(L.axes.up)))).norm(), 1e-9);
    // ...across the projected tangent.
    const Vec3 tan = in.spline_mm.derivative(k.t, 1);
    const Vec2 t2(tan.dot(L.axes.right), -tan.dot(L.axes.up));
    EXPECT_NEAR(k.direction.norm(), 1.0, 1e-12);
    EXPECT_NEAR(k.direction.dot(t2.normalized()), 1.0, 1e-12);
    if (!k.label.empty()) {
      ++labelled;
      EXPECT_NEAR(std::fmod(k.arc_mm, 50.0), 0.0, 1e-9);
      EXPECT_EQ(k.label, std::to_string(static_cast<int>(std::lround(k.arc_mm))));
    } else {
      EXPECT_GT(std::fmod(k.arc_mm + 1e-9, 50.0), 1e-6);
    }
  }
  EXPECT_EQ(labelled, static_cast<int>(std::floor((length - 1e-9) / 50.0)));
  // At least 4 arrows, in the direction of travel.
  EXPECT_GE(L.arrows.size(), 4u);
  for (const CurveMark& a : L.arrows) {
    const Vec3 tan = in.spline_mm.derivative(a.t, 1);
    EXPECT_GT(a.direction.dot(Vec2(tan.dot(L.axes.right), -tan.dot(L.axes.up))), 0.0);
  }
  EXPECT_EQ(L.start.label, "START");
  ASSERT_EQ(L.contacts.size(), 2u);
  EXPECT_EQ(L.contacts[1].label, "C2");
  ASSERT_EQ(L.tight_spots.size(), 1u);
  EXPECT_EQ(L.tight_spots[0].label, "T1");
}

TEST(TemplateLayout, CrossingsDrawTheNearerStrandOnTop) {
  // A trefoil knot (about 150 mm): its front view has exactly 3 crossings.
  const int n = 24;
  Eigen::MatrixX3d P(n, 3);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    P.row(i) << std::sin(a) + 2.0 * std::sin(2.0 * a), std::cos(a) - 2.0 * std::cos(2.0 * a),
        -std::sin(3.0 * a);
  }
  TemplateInput in;
  in.spline_mm = make_closed_bspline(P * 25.0);
  const TemplateLayout L = plan_template(in, TemplateView::kFront);
  ASSERT_EQ(L.over_runs.size(), 3u);
  const Eigen::VectorXd ts = in.spline_mm.parameters_by_arc_length(L.curve.size());
  for (const auto& [first, last] : L.over_runs) {
    ASSERT_LE(first, last);
    // The run is short (about 3 mm plus the crossing) and its middle passes over another strand
    // that lies farther from the viewer.
    const double run_mm = (last - first) * L.length_mm / L.curve.size();
    EXPECT_GT(run_mm, 3.0);
    EXPECT_LT(run_mm, 10.0);
    const int mid = (first + last) / 2;
    const double my_depth = in.spline_mm.evaluate(ts[mid]).dot(L.axes.toward_viewer);
    double nearest = INFINITY, other_depth = 0.0;
    for (std::size_t j = 0; j < L.curve.size(); ++j) {
      const int gap = std::abs(static_cast<int>(j) - mid);
      if (std::min<int>(gap, L.curve.size() - gap) * L.length_mm / L.curve.size() < 20.0) continue;
      const double d = (L.curve[j] - L.curve[mid]).norm();
      if (d < nearest) {
        nearest = d;
        other_depth = in.spline_mm.evaluate(ts[j]).dot(L.axes.toward_viewer);
      }
    }
    EXPECT_LT(nearest, 1.5);
    EXPECT_GT(my_depth, other_depth);
  }
  // A plane circle seen from the front never crosses itself.
  TemplateInput flat;
  Eigen::MatrixX3d C(12, 3);
  for (int i = 0; i < 12; ++i)
    C.row(i) << 50.0 * std::cos(kPi * i / 6), 50.0 * std::sin(kPi * i / 6), 0.0;
  flat.spline_mm = make_closed_bspline(C);
  EXPECT_TRUE(plan_template(flat, TemplateView::kFront).over_runs.empty());
}

TEST(TemplateLayout, SmallSculptureFitsOnePage) {
  const TemplateInput in = input_of_size(100.0);
  for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop}) {
    const TemplateLayout L = plan_template(in, v);
    EXPECT_EQ(L.num_pages(), 1) << template_view_name(v);
    EXPECT_FALSE(L.landscape);
    EXPECT_TRUE(L.registration.empty());
    EXPECT_EQ(L.tiles[0].label, "A1");
    for (const Vec2& p : L.curve) EXPECT_TRUE(on_some_tile(L, p));
  }
}

TEST(TemplateLayout, LargeSculptureTilesWithOverlap) {
  const TemplateInput in = input_of_size(600.0);
  TemplateOptions o;
  o.overlap_mm = 12.0;
  const TemplateLayout L = plan_template(in, TemplateView::kFront, o);
  ASSERT_GT(L.num_pages(), 1);
  EXPECT_EQ(L.num_pages(), L.rows * L.cols);
  EXPECT_GE(L.cols, 3);  // 600 mm across a window of at most 277 mm
  // Neighbours share exactly the overlap; every tile is the page's window.
  for (const TemplateTile& t : L.tiles) {
    EXPECT_EQ(t.size, L.window_mm);
    if (t.col + 1 < L.cols)
      EXPECT_NEAR(L.tiles[t.row * L.cols + t.col + 1].origin.x() - t.origin.x(),
                  L.window_mm.x() - o.overlap_mm, 1e-9);
    if (t.row + 1 < L.rows)
      EXPECT_NEAR(L.tiles[(t.row + 1) * L.cols + t.col].origin.y() - t.origin.y(),
                  L.window_mm.y() - o.overlap_mm, 1e-9);
  }
  EXPECT_EQ(L.tiles[1].label, "A2");
  EXPECT_EQ(L.tiles[L.cols].label, "B1");
  // Every point of the drawing lies on a page, and the page grid covers the whole sheet.
  for (const Vec2& p : L.curve) EXPECT_TRUE(on_some_tile(L, p));
  for (const CurveMark& k : L.ticks) EXPECT_TRUE(on_some_tile(L, k.at));
  EXPECT_LE(L.tiles.front().origin.x(), 0.0);
  EXPECT_GE(L.tiles.back().origin.x() + L.window_mm.x(), L.sheet_size.x());
  // Registration crosses lie in the overlap of two neighbouring pages.
  ASSERT_FALSE(L.registration.empty());
  for (const Vec2& c : L.registration) {
    int on = 0;
    for (const TemplateTile& t : L.tiles)
      on +=
          (c.array() >= t.origin.array()).all() && (c.array() <= (t.origin + t.size).array()).all();
    EXPECT_GE(on, 2);
  }
  EXPECT_NE(L.page_label(1).find("page A2"), std::string::npos);
  EXPECT_NE(L.page_label(1).find("column 2 of " + std::to_string(L.cols)), std::string::npos);
}

TEST(TemplateLayout, TurnsThePaperOnlyWhenThatSavesPages) {
  // About 230 mm wide and 60 mm tall: two portrait A4 pages, or one landscape page.
  TemplateInput in = input_of_size(100.0);
  in.spline_mm = make_closed_bspline(wire_of_size(1.0).control_points *
                                     Eigen::Vector3d(230.0, 100.0, 100.0).asDiagonal());
  const TemplateLayout L = plan_template(in, TemplateView::kFront);
  EXPECT_TRUE(L.landscape);
  EXPECT_EQ(L.num_pages(), 1);
  EXPECT_EQ(L.paper_mm, Vec2(297.0, 210.0));
  TemplateOptions portrait;
  portrait.allow_landscape = false;
  const TemplateLayout P = plan_template(in, TemplateView::kFront, portrait);
  EXPECT_FALSE(P.landscape);
  EXPECT_GT(P.num_pages(), 1);
}

TEST(TemplateLayout, RefusesBadOptions) {
  const TemplateInput in = input_of_size(100.0);
  TemplateOptions o;
  o.overlap_mm = 200.0;
  EXPECT_THROW(plan_template(in, TemplateView::kFront, o), OptionError);
  o = {};
  o.tick_mm = 0.0;
  EXPECT_THROW(plan_template(in, TemplateView::kFront, o), OptionError);
  o = {};
  o.label_mm = 55.0;  // not a multiple of the tick spacing
  EXPECT_THROW(plan_template(in, TemplateView::kFront, o), OptionError);
  o = {};
  o.margin_mm = -1.0;
  EXPECT_THROW(plan_template(in, TemplateView::kFront, o), OptionError);
}

// ---------------------------------------------------------------------------------------------
// Files

// With SOURCE_DATE_EPOCH set the PDF carries that date, so writing it again gives the same bytes
// (without it, cairo stamps the current time to the second).
TEST(TemplatePdf, SourceDateEpochMakesItReproducible) {
  const auto dir = temp_dir();
  const TemplateInput in = input_of_size(150.0);
  const TemplateOptions o;
  const char* before = std::getenv("SOURCE_DATE_EPOCH");
  const std::string saved = before ? before : "";
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);  // 2023-11-14 22:13:20 UTC
  write_template_pdf((dir / "a.pdf").string(), in, o);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_template_pdf((dir / "b.pdf").string(), in, o);
  const std::string a = read_all(dir / "a.pdf"), b = read_all(dir / "b.pdf");
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("/CreationDate (D:20231114221320"), std::string::npos);
  // A value that is not a number of seconds is ignored: the current year is stamped.
  setenv("SOURCE_DATE_EPOCH", "soon", 1);
  write_template_pdf((dir / "c.pdf").string(), in, o);
  EXPECT_EQ(read_all(dir / "c.pdf").find("/CreationDate (D:2023"), std::string::npos);
  if (before) {
    setenv("SOURCE_DATE_EPOCH", saved.c_str(), 1);
  } else {
    unsetenv("SOURCE_DATE_EPOCH");
  }
}

TEST(TemplatePdf, PagesHaveThePapersSizeAndTheLayoutsCount) {
  const auto dir = temp_dir();
  for (Paper paper : {Paper::kA4, Paper::kLetter}) {
    for (double size : {100.0, 600.0}) {
      const TemplateInput in = input_of_size(size);
      TemplateOptions o;
      o.paper = paper;
      const auto path = dir / ("t" + std::to_string(static_cast<int>(size)) + ".pdf");
      write_template_pdf(path.string(), in, o);
      const std::string pdf = read_all(path);
      ASSERT_EQ(pdf.rfind("%PDF", 0), 0u);
      std::vector<TemplateLayout> layouts;
      int expected = 0;
      for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop}) {
        layouts.push_back(plan_template(in, v, o));
        expected += layouts.back().num_pages();
      }
      EXPECT_EQ(count_pdf_pages(pdf), expected);
      const std::vector<Eigen::Vector4d> boxes = media_boxes(pdf);
      ASSERT_EQ(static_cast<int>(boxes.size()), expected);
      // Paper size in points, in page order (front pages, then side, then top).
      const Vec2 portrait = paper == Paper::kA4 ? Vec2(595.28, 841.89) : Vec2(612.0, 792.0);
      std::size_t b = 0;
      for (const TemplateLayout& L : layouts) {
        EXPECT_NEAR(L.paper_mm.x() * kPtPerMm, L.landscape ? portrait.y() : portrait.x(), 0.01);
        for (int p = 0; p < L.num_pages(); ++p, ++b) {
          EXPECT_NEAR(boxes[b][2] - boxes[b][0], L.paper_mm.x() * kPtPerMm, 0.01);
          EXPECT_NEAR(boxes[b][3] - boxes[b][1], L.paper_mm.y() * kPtPerMm, 0.01);
          const double w = boxes[b][2] - boxes[b][0], h = boxes[b][3] - boxes[b][1];
          EXPECT_NEAR(std::min(w, h), portrait.x(), 0.01);
          EXPECT_NEAR(std::max(w, h), portrait.y(), 0.01);
        }
      }
    }
  }
  std::filesystem::remove_all(dir);
}

// The text of a PDF as poppler's pdftotext extracts it (what a reader's search finds), or
// nullopt when pdftotext (Debian's poppler-utils) is not installed.
std::optional<std::string> pdf_text(const std::filesystem::path& pdf) {
  if (std::system("command -v pdftotext > /dev/null 2>&1") != 0) return std::nullopt;
  const std::filesystem::path txt = pdf.string() + ".txt";
  const std::string cmd = "pdftotext -enc UTF-8 '" + pdf.string() + "' '" + txt.string() + "'";
  if (std::system(cmd.c_str()) != 0) return std::string();
  return read_all(txt);
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(TemplatePdf, TextIsRealTextInAnEmbeddedFont) {
  const auto dir = temp_dir();
  const TemplateInput in = input_of_size(600.0);  // tiled: several pages per view
  const auto path = dir / "t.pdf";
  write_template_pdf(path.string(), in);
  const std::string pdf = read_all(path);
  // An embedded font program (TrueType or CFF) with a map back to Unicode: text, not outlines.
  EXPECT_TRUE(pdf.find("/FontFile2") != std::string::npos ||
              pdf.find("/FontFile3") != std::string::npos);
  EXPECT_NE(pdf.find("/ToUnicode"), std::string::npos);
  const std::optional<std::string> text = pdf_text(path);
  if (!text) GTEST_SKIP() << "pdftotext (poppler-utils) is not installed";
  int pages = 0;
  for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop}) {
    const TemplateLayout L = plan_template(in, v);
    pages += L.num_pages();
    for (int t = 0; t < L.num_pages(); ++t)
      EXPECT_NE(text->find(L.page_label(t)), std::string::npos) << L.page_label(t);
  }
  // Every page has its scale bar's note; the labels are there as written.
  EXPECT_EQ(count_of(*text, "this bar must measure 50 mm"), pages);
  EXPECT_NE(text->find("test wire \xe2\x80\x94 front view, 1:1 in mm"), std::string::npos);
  for (const char* label : {"START", "C1", "C2", "T1", "\xe2\x86\x92", "50"})
    EXPECT_NE(text->find(label), std::string::npos) << label;
  std::filesystem::remove_all(dir);
}

TEST(TemplatePdf, FailureNamesThePathAndLeavesNoFile) {
  const std::string path = "/nonexistent_ws_dir/sub/template.pdf";
  try {
    write_template_pdf(path, input_of_size(100.0));
    FAIL() << "expected ws::OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(TemplateSvg, TrueSizeMatchesTheLayout) {
  for (double size : {100.0, 600.0}) {
    const TemplateInput in = input_of_size(size);
    const TemplateOptions o;
    for (TemplateView v : {TemplateView::kFront, TemplateView::kTop}) {
      const TemplateLayout L = plan_template(in, v, o);
      const std::string svg = template_svg(in, v, o);
      std::smatch m;
      ASSERT_TRUE(std::regex_search(
          svg, m,
          std::regex("width=\"([0-9.]+)mm\" height=\"([0-9.]+)mm\" viewBox=\"0 0 ([0-9.]+) "
                     "([0-9.]+)\"")));
      EXPECT_NEAR(std::stod(m[1]), L.sheet_size.x(), 0.005);
      EXPECT_NEAR(std::stod(m[2]), L.sheet_size.y() + o.strip_mm, 0.005);
      EXPECT_EQ(m[1].str(), m[3].str());  // 1 user unit = 1 mm
      EXPECT_EQ(m[2].str(), m[4].str());
      EXPECT_NE(svg.find("this bar must measure 50 mm"), std::string::npos);
      EXPECT_NE(svg.find(">START<"), std::string::npos);
      EXPECT_NE(svg.find(">C1<"), std::string::npos);
      EXPECT_NE(svg.find(">50<"), std::string::npos);
      EXPECT_FALSE(std::regex_search(svg, std::regex("\\b(nan|inf)\\b")));
      // Tiled drawings show the pages as dashed frames with their labels.
      EXPECT_EQ(svg.find(">page A2<") != std::string::npos, L.num_pages() > 1);
      EXPECT_EQ(svg.find("stroke-dasharray") != std::string::npos, L.num_pages() > 1);
    }
  }
}

TEST(TemplateSvg, WritesAtomicallyAndPngPagesRender) {
  const auto dir = temp_dir();
  const TemplateInput in = input_of_size(600.0);
  write_template_svg((dir / "template_side.svg").string(), in, TemplateView::kSide);
  EXPECT_EQ(read_all(dir / "template_side.svg"), template_svg(in, TemplateView::kSide));
  write_template_page_png((dir / "p.png").string(), in, TemplateView::kFront, 1, {}, 2.0);
  const std::string png = read_all(dir / "p.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_THROW(write_template_page_png((dir / "q.png").string(), in, TemplateView::kFront, 99),
               OptionError);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_NE(e.path().filename().string()[0], '.') << "temporary left behind: " << e.path();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ws
