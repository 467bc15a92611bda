// The bend list replayed from its text (bends.csv, and steps.md's rounded figures) by the
// independent replay of support/bend_replay.h, on long non-planar wires: the best candidate of
// every shared model and procedural knots, with and without a bend limit. The strand must stay
// within the pack's stated tolerance of the curve everywhere (both ways: every point of the strand
// near the curve and every point of the curve near the strand) and close within it.
#include "support/bend_replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "support/cli.h"
#include "support/models.h"
#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/pipeline/fabrication_pack.h"

namespace ws {
namespace {

using test::quoted;
using test::run_cli;
using test::slurp;

Vec3 vec(const nlohmann::json& a) { return Vec3(a[0], a[1], a[2]); }

// The distance from wire.obj's polyline (0.5 mm steps) to the spline is below 0.02 mm for the
// bend radii a wire takes, so the check allows that much on top of the tolerance.
constexpr double kPolylineSlack = 0.02;
// steps.md rounds feeds to 0.1 mm and angles to 1°, choosing each rounded figure from where the
// rounded strand is (fabricate/bends.h round_bends). docs/fabricate.md states the bound checked
// here: the strand bent by steps.md stays within the tolerance + 0.1 mm + 1% of the longest feed
// of the curve, and closes within that.
double steps_md_bound(double tol, const std::vector<test::BendRow>& rows) {
  double longest = 0.0;
  for (const test::BendRow& r : rows) longest = std::max(longest, r.feed);
  return tol + 0.1 + 0.01 * longest;
}

// Checks one pack folder: bends.csv replayed within the tolerance, steps.md within its bound.
void check_pack(const std::filesystem::path& pack, double bend_limit_deg) {
  const nlohmann::json rep = nlohmann::json::parse(slurp(pack / "report.json"));
  const auto& b = rep["bends"];
  const double tol = b["tolerance_mm"].get<double>();
  const Eigen::MatrixX3d wire = test::read_obj_polyline(pack / "wire.obj");
  ASSERT_GT(wire.rows(), 100);
  const std::vector<test::BendRow> rows = test::parse_bends_csv(slurp(pack / "bends.csv"));
  ASSERT_EQ(static_cast<int>(rows.size()), b["count"].get<int>() + 1);
  double largest = 0.0;
  for (const test::BendRow& r : rows) largest = std::max(largest, r.bend);
  EXPECT_NEAR(largest, b["largest_bend_deg"].get<double>(), 1e-4);
  if (bend_limit_deg > 0.0) {
    EXPECT_LE(largest, bend_limit_deg + 1e-4);
  }

  const Vec3 start = vec(b["start_mm"]), dir = vec(b["start_direction"]),
             nrm = vec(b["start_normal"]);
  const std::vector<Vec3> strand = test::replay_rows(rows, start, dir, nrm);
  const test::ReplayDistance d = test::replay_distance(strand, wire);
  EXPECT_TRUE(b["within_tolerance"].get<bool>());
  EXPECT_LE(b["max_deviation_mm"].get<double>(), tol);
  EXPECT_LE(d.strand_to_curve, tol + kPolylineSlack)
      << "bends.csv strand leaves the curve at step " << d.worst_step << " of " << rows.size();
  EXPECT_LE(d.curve_to_strand, tol + kPolylineSlack);
  // The report's deviation is the true one: what the replay measures, up to the polyline slack.
  EXPECT_LE(std::max(d.strand_to_curve, d.curve_to_strand),
            b["max_deviation_mm"].get<double>() + kPolylineSlack);
  EXPECT_LE((strand.back() - strand.front()).norm(), tol) << "bends.csv does not close";

  const std::vector<test::BendRow> md = test::parse_steps_md(slurp(pack / "steps.md"));
  ASSERT_EQ(md.size(), rows.size());
  const std::vector<Vec3> hand = test::replay_rows(md, start, dir, nrm);
  const test::ReplayDistance h = test::replay_distance(hand, wire);
  const double bound = steps_md_bound(tol, md);
  EXPECT_LE(h.strand_to_curve, bound)
      << "steps.md strand leaves the curve at step " << h.worst_step;
  EXPECT_LE(h.curve_to_strand, bound);
  EXPECT_LE((hand.back() - hand.front()).norm(), bound);
  std::cout << pack.filename().string() << ": " << rows.size() - 1 << " bends, largest " << largest
            << "°, csv off by " << d.strand_to_curve << " / " << d.curve_to_strand
            << " mm, closes within " << (strand.back() - strand.front()).norm()
            << " mm; steps.md off by " << h.strand_to_curve << " mm, closes within "
            << (hand.back() - hand.front()).norm() << " mm (bound " << bound << " mm)\n";
}

// Every shared model: generated once (quick settings), its best candidate fabricated at the
// default size and tolerance, and again with a 30° bend limit.
class SharedModelBends : public testing::TestWithParam<std::string> {};

TEST_P(SharedModelBends, BendListReplaysWithinTolerance) {
  WS_REQUIRE_SHARED_MODEL(model, GetParam());
  const std::filesystem::path dir = test::temp_dir("bends_" + model.stem().string());
  const auto r = run_cli("generate " + quoted(model) + " -o " + quoted(dir / "gen") +
                         " --resolution 60 -M 3 -K 2 --max-sites 8 --progress none -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const double limit : {0.0, 30.0}) {
    SCOPED_TRACE("max-bend-deg " + std::to_string(limit));
    const std::filesystem::path pack = dir / (limit > 0 ? "relaxed_bends" : "pack");
    std::string args = "fabricate " + quoted(dir / "gen") + " --candidate 1 -o " + quoted(pack) +
                       " --no-jig --progress none";
    if (limit > 0) args += " --max-bend-deg " + std::to_string(limit);
    const auto f = run_cli(args);
    ASSERT_EQ(f.exit_code, 0) << f.err;
    check_pack(pack, limit);
  }
  std::filesystem::remove_all(dir);
}

std::vector<std::string> shared_model_names() {
  std::vector<std::string> names;
  const std::filesystem::path dir = test::shared_models_dir();
  if (!dir.empty() && std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".obj") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) names.push_back("spot_2930v.obj");  // reported as skipped
  return names;
}

std::string param_name(const testing::TestParamInfo<std::string>& info) {
  std::string s = std::filesystem::path(info.param).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Models, SharedModelBends, testing::ValuesIn(shared_model_names()),
                         param_name);

// A (p, q) torus knot of tube radius r on a torus of radii R and a, with a wobble along z so that
// no two bends share a plane: long, non-planar, with tight and gentle turns.
ClosedBSpline torus_knot(int p, int q, double R, double a, double wobble, int samples) {
  Eigen::MatrixX3d P(samples, 3);
  for (int i = 0; i < samples; ++i) {
    const double t = 2.0 * M_PI * i / samples;
    const double rr = R + a * std::cos(q * t);
    P.row(i) << rr * std::cos(p * t), rr * std::sin(p * t),
        a * std::sin(q * t) + wobble * std::sin(7.0 * t);
  }
  return make_closed_bspline(P);
}

TEST(ProceduralBends, KnotsReplayWithinToleranceWithAndWithoutABendLimit) {
  const std::filesystem::path dir = test::temp_dir("bends_knots");
  const ClosedBSpline knots[] = {torus_knot(2, 3, 40.0, 15.0, 4.0, 90),
                                 torus_knot(3, 7, 60.0, 20.0, 6.0, 160)};
  int k = 0;
  for (const ClosedBSpline& knot : knots) {
    for (const double limit : {0.0, 25.0}) {
      SCOPED_TRACE("knot " + std::to_string(k) + ", max-bend-deg " + std::to_string(limit));
      FabricationParams params;
      params.max_bend_deg = limit;
      params.jig = false;
      const std::filesystem::path pack =
          dir / ("knot" + std::to_string(k) + (limit > 0 ? "_limit" : ""));
      write_fabrication_pack(knot, params, WireSource{"knot", "", 0, "", false}, WireFrame{}, pack,
                             {}, 1.0);
      check_pack(pack, limit);
    }
    ++k;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ws
