// The whole generation (pipeline/generate.h) on procedural shapes and shared models: closed wires
// through every site on the surface, splines within tolerance, candidates in order of E, and the
// parameters moving the result the way the design document says.
#include "wiresculpt/pipeline/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/closest_point.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/shapes.h"
#include "wiresculpt/route/surface_graph.h"

namespace ws {
namespace {

// A sphere with five smooth limbs (four legs and a head, roughly an animal's extremities).
TriMesh limbed_blob() {
  TriMesh m = shapes::icosphere(4);
  const Vec3 dirs[] = {Vec3(0.6, -1, 0.5), Vec3(-0.6, -1, 0.5), Vec3(0.6, -1, -0.5),
                       Vec3(-0.6, -1, -0.5), Vec3(0, 0.3, 1)};
  for (int v = 0; v < m.num_vertices(); ++v) {
    const Vec3 p = m.vertex(v).normalized();
    double r = 1.0;
    for (const Vec3& d : dirs) r += 0.7 * std::exp(-(p - d.normalized()).squaredNorm() / 0.03);
    m.V.row(v) = (r * p).transpose();
  }
  return m;
}

std::filesystem::path write_temp_model(const TriMesh& mesh, const std::string& name) {
  const std::filesystem::path dir = test::temp_dir("generate");
  const std::filesystem::path file = dir / (name + ".obj");
  write_obj(file, mesh);
  return file;
}

// Small and quick: a coarse working mesh and a narrow beam.
GenerateOptions quick_options() {
  GenerateOptions o;
  o.search.beam_width = 5;
  o.search.k_nearest = 3;
  o.features.landmarks.max_count = 10;
  return o;
}

ModelOptions coarse_model(double resolution = 70.0) {
  ModelOptions m;
  m.working.resolution = resolution;
  return m;
}

struct GenRun {
  Model model;
  GenerateResult result;
};

GenRun generate(const std::filesystem::path& file, const GenerateOptions& options,
                const ModelOptions& model_options = coarse_model()) {
  GenRun r{load_model(file, model_options), {}};
  const HeatGeodesics heat(r.model.working.mesh);
  r.result = generate_candidates(r.model, heat, options);
  return r;
}

// Every candidate: a closed chain of mesh edges through every site, on the input surface, its
// spline within the fit's tolerance (checked here, not taken from the fit's report).
void expect_valid_candidates(const GenRun& r, const TriMesh& input) {
  const TriMesh& mesh = r.model.working.mesh;
  const SurfaceGraph graph(mesh);
  const ClosestPointQuery on_input(input);
  const double lbar = r.result.mean_edge_length;
  const int n_sites = static_cast<int>(r.result.features.landmarks.sites.size());
  ASSERT_GE(n_sites, 2);
  ASSERT_FALSE(r.result.candidates.empty());
  for (const Candidate& c : r.result.candidates) {
    const std::vector<int>& v = c.path.vertices;
    ASSERT_GE(v.size(), 4u);
    EXPECT_EQ(v.front(), v.back()) << "not closed";
    for (std::size_t i = 1; i < v.size(); ++i)
      ASSERT_GT(graph.edge_length(v[i - 1], v[i]), 0.0) << "the path jumps at " << i;
    std::vector<int> order = c.path.site_order;
    std::sort(order.begin(), order.end());
    std::vector<int> all(n_sites);
    std::iota(all.begin(), all.end(), 0);
    EXPECT_EQ(order, all) << "not every site visited exactly once";
    EXPECT_EQ(c.metrics.sites_visited, n_sites);
    // On the surface: the path's points on the input mesh (the working mesh is projected onto
    // it), up to the remeshing's chordal error.
    for (int i = 0; i < c.path_points.rows(); i += 7) {
      const Vec3 p = c.path_points.row(i).transpose();
      EXPECT_LT((position(input, on_input.closest(p)) - p).norm(), 0.2 * lbar);
    }
    // Spline within tolerance: every path vertex near a dense sample of the curve.
    const Eigen::MatrixX3d s = c.fit.spline.sample_by_arc_length(0.05 * lbar);
    double worst = 0.0;
    for (int i = 0; i < c.path_points.rows(); ++i) {
      double best = INFINITY;
      for (int k = 0; k < s.rows(); ++k)
        best = std::min(best, (s.row(k) - c.path_points.row(i)).squaredNorm());
      worst = std::max(worst, std::sqrt(best));
    }
    EXPECT_LE(worst, c.fit.tolerance + 0.05 * lbar);
    EXPECT_TRUE(c.metrics.spline_within_tolerance);
    EXPECT_GT(c.metrics.wire_length, 0.0);
    EXPECT_GE(c.metrics.feature_coverage, 0.0);
    EXPECT_LE(c.metrics.feature_coverage, 1.0);
    // One view: its coverage is the whole coverage.
    ASSERT_EQ(c.metrics.view_coverage.size(), r.result.features.views.size());
    if (c.metrics.view_coverage.size() == 1)
      EXPECT_NEAR(c.metrics.view_coverage[0], c.metrics.feature_coverage, 1e-12);
    EXPECT_GE(c.metrics.redundancy, 0.0);
    EXPECT_LE(c.metrics.redundancy, 1.0);
    EXPECT_NEAR(c.energy.E, c.energy.Ec + 1.0 * c.energy.Er, 1e-12);
  }
  for (std::size_t i = 1; i < r.result.candidates.size(); ++i)
    EXPECT_LE(r.result.candidates[i - 1].energy.E, r.result.candidates[i].energy.E);
}

TEST(Generate, LimbedBlobCandidatesAreClosedOnTheSurfaceAndSorted) {
  const TriMesh blob = limbed_blob();
  const GenRun r = generate(write_temp_model(blob, "blob"), quick_options());
  expect_valid_candidates(r, blob);
  EXPECT_GE(r.result.candidates.size(), 2u);
  // Timings cover every stage, in order.
  std::vector<std::string> stages;
  for (const StageTiming& t : r.result.timings) stages.push_back(t.stage);
  EXPECT_EQ(stages, (std::vector<std::string>{"features", "search", "rank", "spline"}));
}

TEST(Generate, SharedModelsCandidatesAreValid) {
  for (const char* name : {"spot_2930v.obj", "penguin_3362v.obj"}) {
    WS_REQUIRE_SHARED_MODEL(file, name);
    SCOPED_TRACE(name);
    const GenRun r = generate(file, quick_options());
    expect_valid_candidates(r, read_mesh(file).mesh);
    EXPECT_GE(r.result.candidates.size(), 3u);
  }
}

TEST(Generate, TourBaselineGivesOneValidCandidate) {
  const TriMesh blob = limbed_blob();
  GenerateOptions o = quick_options();
  o.method = SearchMethod::kTour;
  const GenRun r = generate(write_temp_model(blob, "blob"), o);
  ASSERT_EQ(r.result.candidates.size(), 1u);
  expect_valid_candidates(r, blob);
}

TEST(Generate, ResultDoesNotDependOnThreads) {
  const std::filesystem::path file = write_temp_model(limbed_blob(), "blob");
  GenerateOptions o = quick_options();
  o.search.threads = 1;
  const GenRun a = generate(file, o);
  o.search.threads = 2;
  const GenRun b = generate(file, o);
  ASSERT_EQ(a.result.candidates.size(), b.result.candidates.size());
  for (std::size_t i = 0; i < a.result.candidates.size(); ++i) {
    EXPECT_EQ(a.result.candidates[i].path.vertices, b.result.candidates[i].path.vertices);
    EXPECT_EQ(a.result.candidates[i].energy.E, b.result.candidates[i].energy.E);
    EXPECT_EQ(a.result.candidates[i].fit.spline.control_points,
              b.result.candidates[i].fit.spline.control_points);
  }
}

TEST(Generate, CandidatesCountIsCapped) {
  GenerateOptions o = quick_options();
  o.candidates = 2;
  const GenRun r = generate(write_temp_model(limbed_blob(), "blob"), o);
  EXPECT_LE(r.result.candidates.size(), 2u);
  EXPECT_GE(r.result.candidates.size(), 1u);
}

TEST(Generate, InvalidOptionsAreRefused) {
  GenerateOptions o;
  o.search.k_nearest = 0;
  EXPECT_THROW(o.validate(), OptionError);
  o = GenerateOptions{};
  o.features.attraction.a = 2.5;
  EXPECT_THROW(o.validate(), OptionError);
  o = GenerateOptions{};
  o.search.repulsion.a_star = 2.0;
  EXPECT_THROW(o.validate(), OptionError);
  o = GenerateOptions{};
  o.rank.lambda = -1;
  EXPECT_THROW(o.validate(), OptionError);
  o = GenerateOptions{};
  o.candidates = -1;
  EXPECT_THROW(o.validate(), OptionError);
  EXPECT_THROW(parse_search_method("greedy"), OptionError);
  EXPECT_NO_THROW(GenerateOptions{}.validate());
}

TEST(Generate, RedundancyAndCoverageMetrics) {
  // A circle of radius 1 sampled every 0.01: nothing within 0.05 of a part >= 0.5 away.
  const int n = 628;
  Eigen::MatrixX3d circle(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    circle.row(i) = Vec3(std::cos(t), std::sin(t), 0).transpose();
  }
  const double step = 2 * M_PI / n;
  EXPECT_EQ(wire_redundancy(circle, step, 0.05, 0.5), 0.0);
  // The same circle run twice (a doubled wire): everything is redundant.
  Eigen::MatrixX3d twice(2 * n, 3);
  twice << circle, circle;
  EXPECT_DOUBLE_EQ(wire_redundancy(twice, step, 0.05, 0.5), 1.0);
  // Half the circle doubled back on itself, 0.02 apart: about half of it... all of it is near
  // the other half's return, except within min_separation / 2 of the turns.
  Eigen::MatrixX3d hair(n, 3);
  for (int i = 0; i < n; ++i) {
    const double u =
        i < n / 2 ? static_cast<double>(i) / (n / 2) : 2.0 - static_cast<double>(i) / (n / 2);
    hair.row(i) = Vec3(3.0 * u, i < n / 2 ? 0.0 : 0.02, 0).transpose();
  }
  const double hair_step = 6.0 / n;
  const double r = wire_redundancy(hair, hair_step, 0.05, 0.5);
  EXPECT_GT(r, 0.75);
  EXPECT_LT(r, 1.0);
}

// Mean over candidates and models of a metric, for a parameter setting.
template <class Metric>
double mean_metric(const std::vector<std::filesystem::path>& files, const GenerateOptions& o,
                   Metric metric) {
  double sum = 0.0;
  int n = 0;
  for (const auto& f : files) {
    const GenRun r = generate(f, o, coarse_model(60.0));
    for (const Candidate& c : r.result.candidates) sum += metric(r, c), ++n;
  }
  return n ? sum / n : 0.0;
}

std::vector<std::filesystem::path> effect_models() {
  std::vector<std::filesystem::path> files{write_temp_model(limbed_blob(), "blob")};
  for (const char* name : {"spot_2930v.obj", "penguin_3362v.obj", "cat_7949v.obj"}) {
    const std::filesystem::path p = test::shared_model(name);
    if (!p.empty()) files.push_back(p);
  }
  return files;
}

TEST(GenerateEffects, LargerAttractionRaisesFeatureCoverage) {
  const auto files = effect_models();
  GenerateOptions lo = quick_options(), hi = quick_options();
  lo.features.attraction.a = 0.3;
  hi.features.attraction.a = 1.95;
  auto coverage = [](const GenRun&, const Candidate& c) { return c.metrics.feature_coverage; };
  const double c_lo = mean_metric(files, lo, coverage), c_hi = mean_metric(files, hi, coverage);
  EXPECT_GT(c_hi, c_lo + 0.05) << "a = 0.3: " << c_lo << ", a = 1.95: " << c_hi;
}

TEST(GenerateEffects, LargerRepulsionLowersRedundancy) {
  const auto files = effect_models();
  GenerateOptions lo = quick_options(), hi = quick_options();
  lo.search.repulsion.a_star = 0.0;
  hi.search.repulsion.a_star = 1.98;
  auto redundancy = [](const GenRun&, const Candidate& c) { return c.metrics.redundancy; };
  const double r_lo = mean_metric(files, lo, redundancy), r_hi = mean_metric(files, hi, redundancy);
  EXPECT_LT(r_hi, r_lo) << "a* = 0: " << r_lo << ", a* = 1.98: " << r_hi;
}

// Mean over the pieces between sites of (piece length) / (shortest surface-graph path between
// its ends): 1 for geodesic pieces.
double piece_detour(const GenRun& r, const Candidate& c) {
  const SurfaceGraph graph(r.model.working.mesh);
  double sum = 0.0;
  int n = 0;
  int begin = c.path.piece_ends.front();
  for (std::size_t k = 1; k < c.path.piece_ends.size(); ++k) {
    const int end = c.path.piece_ends[k];
    const std::vector<int>& v = c.path.vertices;
    double len = 0.0;
    for (int i = begin + 1; i <= end; ++i) len += graph.edge_length(v[i - 1], v[i]);
    const int from = v[begin];
    const ShortestPathTree t = warped_dijkstra(graph, std::span(&from, 1), Warp{});
    if (t.distance[v[end]] > 0.0) sum += len / t.distance[v[end]], ++n;
    begin = end;
  }
  return n ? sum / n : 1.0;
}

TEST(GenerateEffects, ZeroSteepnessGivesNearlyGeodesicPieces) {
  const auto files = effect_models();
  GenerateOptions flat = quick_options(), steep = quick_options();
  // No repulsion and no site edges, so only the attraction shapes the pieces (as in the design
  // document's figure of (a, b)).
  flat.search.repulsion.a_star = steep.search.repulsion.a_star = 0.0;
  flat.search.site_edge_length = steep.search.site_edge_length = 0.0;
  flat.features.attraction.b = 0.0;
  steep.features.attraction.b = 0.5;
  const double d_flat = mean_metric(files, flat, piece_detour);
  const double d_steep = mean_metric(files, steep, piece_detour);
  EXPECT_LT(d_flat, 1.01) << "b = 0 pieces are " << d_flat << " x the shortest path";
  EXPECT_GT(d_steep, d_flat + 0.02) << "b = 0.5 pieces are " << d_steep << " x the shortest path";
}

}  // namespace
}  // namespace ws
