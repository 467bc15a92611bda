// `wiresculpt fabricate` end to end, and pipeline/fabricate on constructed wires: the bend list
// replayed from bends.csv alone rebuilds the wire, the tube is watertight with the right volume,
// the Maya and USD files follow their formats' counting rules, the PDF has the paper's size, and
// bad options are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "support/bend_replay.h"
#include "support/cli.h"
#include "support/mesh_checks.h"
#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/pipeline/fabricate.h"

namespace ws {
namespace {

using test::quoted;
using test::run_cli;
using test::RunResult;
using test::slurp;

// The candidates of the bundled model, made once for the whole suite (quick settings).
const std::filesystem::path& generated_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = test::temp_dir("fab_gen");
    const RunResult r = run_cli("generate " + quoted(test::bundled_spot()) + " -o " + quoted(d) +
                                " --resolution 60 -M 3 -K 3 --max-sites 8 --progress none -q");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }();
  return dir;
}

Vec3 vec(const nlohmann::json& a) { return Vec3(a[0], a[1], a[2]); }

// The same candidate and options give the same pack, file for file and byte for byte (the
// PDF's creation date from SOURCE_DATE_EPOCH), jig included.
TEST(CliFabricate, TheSamePackTwiceIsTheSameBytes) {
  const char* before = std::getenv("SOURCE_DATE_EPOCH");
  const std::string saved = before ? before : "";
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  std::vector<std::filesystem::path> packs;
  for (int k = 0; k < 2; ++k) {
    packs.push_back(test::temp_dir("fab_twice_" + std::to_string(k)));
    const RunResult r = run_cli("fabricate " + quoted(generated_dir()) + " -o " +
                                quoted(packs.back()) + " --size-mm 120 --progress none -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  if (before) {
    setenv("SOURCE_DATE_EPOCH", saved.c_str(), 1);
  } else {
    unsetenv("SOURCE_DATE_EPOCH");
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(packs[0])) {
    const std::filesystem::path other = packs[1] / e.path().filename();
    ASSERT_TRUE(std::filesystem::exists(other)) << e.path().filename();
    EXPECT_TRUE(slurp(e.path()) == slurp(other)) << e.path().filename() << " differs";
    ++files;
  }
  EXPECT_GE(files, 15);
  EXPECT_TRUE(std::filesystem::exists(packs[0] / "jig.stl"));
  EXPECT_TRUE(std::filesystem::exists(packs[0] / "template.pdf"));
}

TEST(CliFabricate, PackIsCompleteAndTheBendListRebuildsTheWire) {
  const std::filesystem::path pack = test::temp_dir("fab_pack");
  const RunResult r = run_cli("fabricate " + quoted(generated_dir()) + " --candidate 1 -o " +
                              quoted(pack) + " --size-mm 150 --gauge 16 --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"wire.obj", "wire.ma", "wire.usda", "wire.svg", "tube.stl", "tube.obj", "tube.ply",
        "report.json", "report.md", "bends.csv", "steps.md", "template.pdf", "template_front.svg",
        "template_side.svg", "template_top.svg"})
    EXPECT_TRUE(std::filesystem::exists(pack / f)) << f;
  const nlohmann::json rep = nlohmann::json::parse(slurp(pack / "report.json"));
  for (const char* k :
       {"wire_length_mm", "allowance_mm", "cut_length_mm", "bends", "tight_spots", "contacts"})
    EXPECT_TRUE(rep.contains(k)) << k;
  const double L = rep["wire_length_mm"].get<double>();
  EXPECT_NEAR(rep["cut_length_mm"].get<double>(), L + rep["allowance_mm"].get<double>(), 1e-9);
  EXPECT_NEAR(rep["wire"]["diameter_mm"].get<double>(), 1.291, 0.001);  // AWG 16
  const Vec3 extent = vec(rep["size"]["extent_mm"]);
  EXPECT_NEAR(extent.maxCoeff(), 150.0, 1e-6);
  // The report's scale and translation take the candidate (model units) to the pack's wire (mm):
  // wire.obj's first vertices are the wire's control points.
  const nlohmann::json cands = nlohmann::json::parse(slurp(generated_dir() / "candidates.json"));
  const nlohmann::json& cps = cands["candidates"][0]["spline"]["control_points"];
  const double scale = rep["size"]["mm_per_model_unit"].get<double>();
  const Vec3 translation = vec(rep["size"]["translation_mm"]);
  std::istringstream obj(slurp(pack / "wire.obj"));
  std::string line;
  size_t checked = 0;
  while (checked < cps.size() && std::getline(obj, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream v(line.substr(2));
    Vec3 p;
    v >> p.x() >> p.y() >> p.z();
    EXPECT_LT((scale * vec(cps[checked]) + translation - p).norm(), 1e-4) << line;
    ++checked;
  }
  EXPECT_EQ(checked, cps.size());

  // Replay bends.csv from the start frame alone.
  const std::vector<test::BendRow> rows = test::parse_bends_csv(slurp(pack / "bends.csv"));
  ASSERT_GT(rows.size(), 10u);
  EXPECT_EQ(static_cast<int>(rows.size()), rep["bends"]["count"].get<int>() + 1);
  double feeds = 0.0;
  for (const test::BendRow& row : rows) {
    feeds += row.feed;
    EXPECT_GE(row.bend, 0.0);
    EXPECT_LT(row.bend, 180.0);
    EXPECT_GT(row.rotate, -180.0 - 1e-9);
    EXPECT_LE(row.rotate, 180.0 + 1e-9);
  }
  EXPECT_NEAR(feeds, L, 0.005 * L) << "the feeds must add up to the wire length";
  const auto& b = rep["bends"];
  const std::vector<Vec3> pts = test::replay_rows(
      rows, vec(b["start_mm"]), vec(b["start_direction"]), vec(b["start_normal"]));
  // Every rebuilt point near the wire (its polyline in wire.obj, 0.5 mm steps), and the replay
  // closes.
  const Eigen::MatrixX3d wire = test::read_obj_polyline(pack / "wire.obj");
  ASSERT_GT(wire.rows(), 100);
  const double size = extent.maxCoeff();
  double worst = 0.0;
  for (const Vec3& p : pts)
    worst = std::max(
        worst, std::sqrt((wire.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff()));
  EXPECT_LT(worst, 0.01 * size);
  EXPECT_LT((pts.back() - pts.front()).norm(), 0.01 * size);

  // The tube: watertight, manifold, with the volume of the wire.
  const TriMesh tube = read_mesh(pack / "tube.stl").mesh;
  const TriMesh tube_obj = read_mesh(pack / "tube.obj").mesh;
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(tube_obj, &why)) << why;
  EXPECT_EQ(test::count_boundary_edges(tube_obj), 0);
  const double r0 = 0.5 * rep["wire"]["diameter_mm"].get<double>();
  EXPECT_NEAR(test::signed_volume(tube_obj), M_PI * r0 * r0 * L, 0.03 * M_PI * r0 * r0 * L);
  EXPECT_EQ(tube.num_faces(), tube_obj.num_faces());

  // Maya: spans, form 2 (periodic), knot count = spans + 2·3 − 1, CV count = spans + 3.
  const std::string ma = slurp(pack / "wire.ma");
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(ma, m, std::regex(R"(\.cc" -type "nurbsCurve"\s+3 (\d+) 2 no 3\s+(\d+))")));
  const int spans = std::stoi(m[1]), knots = std::stoi(m[2]);
  EXPECT_EQ(knots, spans + 5);
  const std::string after_knots = m.suffix();
  std::istringstream ks(after_knots);
  double k;
  for (int i = 0; i < knots; ++i) ASSERT_TRUE(static_cast<bool>(ks >> k));
  int cvs = 0;
  ks >> cvs;
  EXPECT_EQ(cvs, spans + 3);
  EXPECT_NE(ma.find("currentUnit -l centimeter"), std::string::npos);
  // USD: one periodic cubic B-spline curve of as many points as its count says.
  const std::string usd = slurp(pack / "wire.usda");
  ASSERT_TRUE(std::regex_search(usd, m, std::regex(R"(curveVertexCounts = \[(\d+)\])")));
  const int n_usd = std::stoi(m[1]);
  EXPECT_EQ(n_usd, spans);
  EXPECT_NE(usd.find("uniform token wrap = \"periodic\""), std::string::npos);
  EXPECT_NE(usd.find("uniform token basis = \"bspline\""), std::string::npos);
  // PDF pages are A4.
  const std::string pdf = slurp(pack / "template.pdf");
  EXPECT_EQ(pdf.rfind("%PDF", 0), 0u);
  EXPECT_NE(pdf.find("595.2"), std::string::npos);
  std::filesystem::remove_all(pack);
}

TEST(CliFabricate, MaxBendAndLetterPaperAndHeight) {
  const std::filesystem::path pack = test::temp_dir("fab_opts");
  const RunResult r = run_cli("fabricate " + quoted(generated_dir()) + " -o " + quoted(pack) +
                              " --height-mm 120 --wire-mm 1 --max-bend-deg 12 --paper letter "
                              "--allowance-mm 35 --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const test::BendRow& row : test::parse_bends_csv(slurp(pack / "bends.csv")))
    EXPECT_LE(row.bend, 12.0 + 1e-6);
  const nlohmann::json rep = nlohmann::json::parse(slurp(pack / "report.json"));
  EXPECT_EQ(rep["size"]["kind"], "height");
  EXPECT_NEAR(rep["size"]["extent_mm"][1].get<double>(), 120.0, 1e-6);  // spot is y-up
  EXPECT_EQ(rep["allowance_mm"].get<double>(), 35.0);
  const std::string pdf = slurp(pack / "template.pdf");
  EXPECT_NE(pdf.find("612 792"), std::string::npos);
  std::filesystem::remove_all(pack);
}

TEST(CliFabricate, BadInputAndOptionsAreRefusedClearly) {
  const std::filesystem::path tmp = test::temp_dir("fab_bad");
  const std::string dir = quoted(generated_dir());
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {dir + " -o " + quoted(tmp / "p") + " --size-mm 0", "--size-mm"},
      {dir + " -o " + quoted(tmp / "p") + " --size-mm 100 --height-mm 100", "--height-mm"},
      {dir + " -o " + quoted(tmp / "p") + " --gauge 99", "--gauge"},
      {dir + " -o " + quoted(tmp / "p") + " --wire-mm 1 --gauge 12", "--gauge"},
      {dir + " -o " + quoted(tmp / "p") + " --candidate 99", "--candidate 99"},
      {dir + " -o " + quoted(tmp / "p") + " --paper a3", "--paper"},
      {dir + " -o " + quoted(tmp / "p") + " --size-mm 5 --wire-mm 2", "10 wire diameters"},
      {quoted(tmp / "nowhere") + " -o " + quoted(tmp / "p"), "candidates.json"}};
  for (const Case& c : cases) {
    const RunResult r = run_cli("fabricate " + c.args + " --progress none");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
  }
  // A broken candidates.json is named.
  std::filesystem::create_directories(tmp / "broken");
  std::ofstream(tmp / "broken" / "candidates.json") << R"({"schema": "wiresculpt.candidates/1",)";
  const RunResult r = run_cli("fabricate " + quoted(tmp / "broken") + " -o " + quoted(tmp / "p"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken/candidates.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "p"));
  std::filesystem::remove_all(tmp);
}

TEST(CliFabricate, GenerateFabricateWritesAPackPerCandidate) {
  const std::filesystem::path d = test::temp_dir("fab_all");
  const RunResult r = run_cli("generate " + quoted(test::bundled_spot()) + " -o " + quoted(d) +
                              " --resolution 50 -M 2 -K 2 --max-sites 6 --fabricate "
                              "--size-mm 100 --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(d / "candidates.json"));
  for (std::size_t i = 1; i <= j["candidates"].size(); ++i) {
    const std::filesystem::path pack = d / ("fabricate_0" + std::to_string(i));
    EXPECT_TRUE(std::filesystem::exists(pack / "report.json")) << pack;
    EXPECT_TRUE(std::filesystem::exists(pack / "template.pdf")) << pack;
  }
  std::filesystem::remove_all(d);
}

// A hairpin in model units: two long legs joined by a tight U-turn and a wide one.
ClosedBSpline hairpin(double tight_radius) {
  std::vector<Vec3> pts;
  const int n = 40;
  for (int i = 0; i < n; ++i) pts.emplace_back(-5.0 + 10.0 * i / n, -tight_radius, 0.0);
  for (int i = 0; i < 12; ++i) {
    const double a = -M_PI / 2 + M_PI * i / 12;
    pts.emplace_back(5.0 + tight_radius * std::cos(a), tight_radius * std::sin(a), 0.0);
  }
  for (int i = 0; i < n; ++i) pts.emplace_back(5.0 - 10.0 * i / n, tight_radius, 0.0);
  for (int i = 0; i < 12; ++i) {
    const double a = M_PI / 2 + M_PI * i / 12;
    pts.emplace_back(-5.0 + 3.0 * std::cos(a), 3.0 * std::sin(a) + tight_radius - 3.0, 0.0);
  }
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    P.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
  return make_closed_bspline(P);
}

TEST(Fabricate, RelaxBendsOpensATightSpotAndKeepsTheLengthHonest) {
  const ClosedBSpline wire = hairpin(0.4);
  FabricateOptions o;
  o.size.mm = 120.0;
  o.wire_mm = 1.0;
  const Fabrication plain = fabricate_wire(wire, o);
  ASSERT_FALSE(plain.tight_spots.empty()) << "the hairpin should be too tight for 2 mm";
  EXPECT_NEAR(plain.wire_length_mm, plain.wire_mm.length(), 1e-9);
  EXPECT_NEAR(plain.cut_length_mm, plain.wire_length_mm + 20.0, 1e-9);
  o.relax_bends = true;
  o.relax_max_displacement_mm = 20.0;
  const Fabrication relaxed = fabricate_wire(wire, o);
  EXPECT_TRUE(relaxed.tight_spots.empty());
  EXPECT_GE(relaxed.min_bend_radius_found_mm, 0.99 * o.min_bend_radius());
  // A 0.05 mm limit cannot open it: the spot is still reported.
  o.relax_max_displacement_mm = 0.05;
  const Fabrication held = fabricate_wire(wire, o);
  EXPECT_FALSE(held.tight_spots.empty());
  EXPECT_FALSE(held.relax.remaining.empty());
}

TEST(Fabricate, InvalidOptionsAreRefused) {
  const ClosedBSpline wire = hairpin(1.0);
  FabricateOptions o;
  o.wire_mm = 0.0;
  EXPECT_THROW(fabricate_wire(wire, o), OptionError);
  o = FabricateOptions{};
  o.allowance_mm = -1.0;
  EXPECT_THROW(fabricate_wire(wire, o), OptionError);
  o = FabricateOptions{};
  o.tube_sides = 2;
  EXPECT_THROW(fabricate_wire(wire, o), OptionError);
  o = FabricateOptions{};
  o.size.mm = -5.0;
  EXPECT_THROW(fabricate_wire(wire, o), OptionError);
}

}  // namespace
}  // namespace ws
