// End-to-end tests of the wiresculpt command-line tool: exit codes, messages, outputs.
#include "support/cli.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/models.h"
#include "support/shapes.h"
#include "wiresculpt/mesh/io.h"

namespace ws {
namespace {

using test::quoted;
using test::run_cli;
using test::RunResult;
using test::slurp;

TEST(Cli, InfoJsonReportsSpotCounts) {
  const RunResult r = run_cli("info " + quoted(test::bundled_spot()) + " --json --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["vertices"].get<int>(), 2930);
  EXPECT_EQ(j["input"]["triangles"].get<int>(), 5856);
  EXPECT_EQ(j["repaired"]["vertices"].get<int>(), 2930);
  EXPECT_EQ(j["repaired"]["triangles"].get<int>(), 5856);
  EXPECT_EQ(j["repaired"]["genus"].get<int>(), 0);
  EXPECT_EQ(j["repaired"]["boundary_loops"].get<int>(), 0);
  EXPECT_TRUE(j["repairs"].is_array());
  EXPECT_TRUE(j["working"]["remeshed"].get<bool>());
  EXPECT_GT(j["working"]["vertices"].get<int>(), 5000);
  EXPECT_GT(j["working"]["mean_edge_length"].get<double>(), 0.0);
}

TEST(Cli, InfoSaysWhenTheSurfaceLooksNoisy) {
  const std::filesystem::path dir = test::temp_dir("cli_noisy");
  const std::filesystem::path noisy = dir / "noisy_sphere.obj";
  write_obj(noisy, shapes::jittered(test::octa_sphere(6), 0.008));
  const RunResult text = run_cli("info " + quoted(noisy) + " --progress none");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("noisy:"), std::string::npos) << text.out;
  const RunResult j = run_cli("info " + quoted(noisy) + " --json --progress none");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_TRUE(nlohmann::json::parse(j.out)["working"]["noisy"].get<bool>());
  const RunResult spot = run_cli("info " + quoted(test::bundled_spot()) + " --progress none");
  ASSERT_EQ(spot.exit_code, 0) << spot.err;
  EXPECT_EQ(spot.out.find("noisy:"), std::string::npos) << spot.out;
}

TEST(Cli, InfoNoRemeshKeepsRepairedMesh) {
  const RunResult r =
      run_cli("info " + quoted(test::bundled_spot()) + " --json --no-remesh --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["working"]["remeshed"].get<bool>());
  EXPECT_EQ(j["working"]["vertices"].get<int>(), 2930);
}

TEST(Cli, InfoResolutionModeAutoFollowsTheModel) {
  // The 2930-vertex Spot: the fixed default upsamples it to ~25k; auto stays near its own size.
  const RunResult fixed =
      run_cli("info " + quoted(test::bundled_spot()) + " --json --progress none");
  const RunResult autom = run_cli("info " + quoted(test::bundled_spot()) +
                                  " --json --resolution-mode auto --progress none");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  ASSERT_EQ(autom.exit_code, 0) << autom.err;
  const int n_fixed = nlohmann::json::parse(fixed.out)["working"]["vertices"].get<int>();
  const int n_auto = nlohmann::json::parse(autom.out)["working"]["vertices"].get<int>();
  EXPECT_GT(n_fixed, 20000);
  EXPECT_GT(n_auto, 2930);
  EXPECT_LT(n_auto, 3 * 2930);
  const RunResult bad =
      run_cli("info " + quoted(test::bundled_spot()) + " --resolution-mode coarse");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("resolution-mode"), std::string::npos) << bad.err;
}

TEST(Cli, MissingFileIsExitTwoNamingTheFile) {
  const RunResult r = run_cli("info /nonexistent/dir/model.obj");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/dir/model.obj"), std::string::npos) << r.err;
}

TEST(Cli, MalformedFileIsExitTwoAndNamesTheFile) {
  const std::filesystem::path dir = test::temp_dir("cli_bad");
  const std::filesystem::path bad = dir / "broken.ply";
  std::ofstream(bad) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                        "property float y\nproperty float z\nelement face 1\n"
                        "property list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  const RunResult r = run_cli("info " + quoted(bad));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("broken.ply"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadOptionIsExitTwo) {
  const RunResult r = run_cli("info " + quoted(test::bundled_spot()) + " --resolution 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("resolution"), std::string::npos) << r.err;
}

TEST(Cli, HelpListsEveryGeodesicOption) {
  const RunResult r = run_cli("geodesic --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt :
       {"--source", "--each", "--output", "--ply", "--time-factor", "--threads", "--resolution",
        "--no-remesh", "--components", "--max-faces", "--progress"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

// Parses the CSV written by `geodesic`: header, then rows "vertex,d..." (empty cells allowed).
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

TEST(Cli, GeodesicEachWritesOneColumnPerSourceInFileOrder) {
  const std::filesystem::path dir = test::temp_dir("cli_geo");
  const std::filesystem::path csv = dir / "d.csv";
  const RunResult r = run_cli("geodesic " + quoted(test::bundled_spot()) +
                              " --source 0 --source 100 --each --progress none -o " + quoted(csv));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 2931u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"vertex", "d0", "d100"}));
  // Each column is zero at its own source (transferred back through the working mesh: small)
  // and positive elsewhere.
  const double diag = 2.59;  // Spot's bounding-box diagonal
  EXPECT_LT(std::stod(rows[1][1]), 0.01 * diag);
  EXPECT_LT(std::stod(rows[101][2]), 0.01 * diag);
  EXPECT_GT(std::stod(rows[101][1]), 0.05 * diag);
  EXPECT_GT(std::stod(rows[1][2]), 0.05 * diag);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i][0], std::to_string(i - 1));
  std::filesystem::remove_all(dir);
}

TEST(Cli, GeodesicNearestIsMinimumOfEach) {
  const std::filesystem::path dir = test::temp_dir("cli_geo2");
  const std::string model = quoted(test::bundled_spot());
  ASSERT_EQ(run_cli("geodesic " + model + " -s 5 -s 2000 --no-remesh --progress none -o " +
                    quoted(dir / "near.csv"))
                .exit_code,
            0);
  ASSERT_EQ(run_cli("geodesic " + model + " -s 5 -s 2000 --each --no-remesh --progress none -o " +
                    quoted(dir / "each.csv"))
                .exit_code,
            0);
  const auto near = read_csv(dir / "near.csv");
  const auto each = read_csv(dir / "each.csv");
  ASSERT_EQ(near.size(), each.size());
  EXPECT_EQ(near[0], (std::vector<std::string>{"vertex", "d"}));
  double max_gap = 0.0;
  for (std::size_t i = 1; i < near.size(); ++i) {
    const double m = std::min(std::stod(each[i][1]), std::stod(each[i][2]));
    max_gap = std::max(max_gap, std::abs(std::stod(near[i][1]) - m));
  }
  // Multi-source heat is not exactly the min of single-source fields; it agrees to a few
  // percent of the model size.
  EXPECT_LT(max_gap, 0.05 * 2.59);
  std::filesystem::remove_all(dir);
}

TEST(Cli, GeodesicSourceOutOfRangeIsRefusedWithoutOutput) {
  const std::filesystem::path dir = test::temp_dir("cli_geo3");
  const RunResult r = run_cli("geodesic " + quoted(test::bundled_spot()) +
                              " --source 2930 --progress none -o " + quoted(dir / "d.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("2930"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "d.csv"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, RefusesToOverwriteTheInput) {
  const std::filesystem::path dir = test::temp_dir("cli_over");
  const std::filesystem::path copy = dir / "spot.obj";
  std::filesystem::copy_file(test::bundled_spot(), copy);
  const std::string before = slurp(copy);
  const RunResult r =
      run_cli("geodesic " + quoted(copy) + " -s 0 --progress none -o " + quoted(copy));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(slurp(copy), before);
  std::filesystem::remove_all(dir);
}

TEST(Cli, GeodesicPlyIsWritten) {
  const std::filesystem::path dir = test::temp_dir("cli_ply");
  const RunResult r =
      run_cli("geodesic " + quoted(test::bundled_spot()) + " -s 0 --progress none -o " +
              quoted(dir / "d.csv") + " --ply " + quoted(dir / "d.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string ply = slurp(dir / "d.ply");
  EXPECT_EQ(ply.rfind("ply\n", 0), 0u);
  EXPECT_NE(ply.find("element vertex 2930"), std::string::npos);
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ws

namespace ws {
namespace {

TEST(CliFeatures, WritesJsonSvgAndPly) {
  const std::filesystem::path dir = test::temp_dir("cli_feat");
  const RunResult r = run_cli("features " + quoted(test::bundled_spot()) + " --view left -q -o " +
                              quoted(dir / "out") + " --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "features.json"));
  EXPECT_EQ(j["schema"], "wiresculpt.features/2");
  ASSERT_GE(j["landmarks"].size(), 4u);
  for (const auto& l : j["landmarks"]) {
    ASSERT_EQ(l["position"].size(), 3u);
    EXPECT_GE(l["vertex"].get<int>(), 0);
  }
  ASSERT_GE(j["feature_lines"].size(), 1u);
  bool has_contour = false;
  for (const auto& l : j["feature_lines"]) {
    has_contour |= l["family"] == "contours";
    EXPECT_EQ(l["points"].size(), l["strengths"].size());
  }
  EXPECT_TRUE(has_contour);
  EXPECT_EQ(j["options"]["view"][0], "left");
  EXPECT_EQ(j["options"]["max-sites"].get<int>(), 24);
  const std::string svg = slurp(dir / "out" / "features.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("polyline"), std::string::npos);
  const std::string ply = slurp(dir / "out" / "attraction.ply");
  EXPECT_EQ(ply.rfind("ply\n", 0), 0u);
  EXPECT_NE(ply.find("property uchar red"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(CliFeatures, SiteEditsAreApplied) {
  const std::filesystem::path dir = test::temp_dir("cli_feat_edit");
  const std::string base = "features " + quoted(test::bundled_spot()) + " -q --progress none -o ";
  ASSERT_EQ(run_cli(base + quoted(dir / "a")).exit_code, 0);
  const auto a = nlohmann::json::parse(slurp(dir / "a" / "features.json"));
  // Remove site 0 and add one above Spot's back (snapped onto the surface).
  const RunResult r = run_cli(base + quoted(dir / "b") + " --remove-site 0 --add-site 0,2,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto b = nlohmann::json::parse(slurp(dir / "b" / "features.json"));
  ASSERT_EQ(b["landmarks"].size(), a["landmarks"].size());
  const auto& added = b["landmarks"].back();
  EXPECT_TRUE(added["user_added"].get<bool>());
  // Snapped: on the surface, below the requested point (Spot's top is at y = 0.95).
  EXPECT_LT(added["position"][1].get<double>(), 1.0);
  EXPECT_GT(added["position"][1].get<double>(), 0.3);
  std::filesystem::remove_all(dir);
}

TEST(CliFeatures, BadOptionsAreRefusedWithExitTwo) {
  const std::filesystem::path dir = test::temp_dir("cli_feat_bad");
  const std::string base =
      "features " + quoted(test::bundled_spot()) + " --progress none -o " + quoted(dir / "o") + " ";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c :
       {Case{"--view sideways", "sideways"}, Case{"--features ridges,edges", "edges"},
        Case{"--ridge-threshold -1", "ridge-threshold"}, Case{"--remove-site 999", "999"},
        Case{"--add-site 1,2", "add-site"}, Case{"--up x", "x"}}) {
    const RunResult r = run_cli(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "o" / "features.json"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ws
