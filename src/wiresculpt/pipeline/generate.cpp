#include "wiresculpt/pipeline/generate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/parallel.h"
#include "wiresculpt/geometry/operators.h"
#include "wiresculpt/route/surface_graph.h"

namespace ws {

const char* search_method_name(SearchMethod m) {
  return m == SearchMethod::kTour ? "tour" : "dtsp";
}

SearchMethod parse_search_method(const std::string& s) {
  if (s == "dtsp") return SearchMethod::kDtsp;
  if (s == "tour") return SearchMethod::kTour;
  throw OptionError("method", "method must be dtsp or tour, got '" + s + "'");
}

void GenerateOptions::validate() const {
  features.validate();
  search.validate();
  rank.validate();
  fit.validate();
  if (candidates < 0)
    throw OptionError("candidates", "candidates must be >= 0 (0: as many as M), got " +
                                        std::to_string(candidates));
  if (!(duplicate_threshold > 0.0 && duplicate_threshold <= 1.0))
    throw OptionError("the duplicate threshold must be in (0, 1], got " +
                      std::to_string(duplicate_threshold));
}

namespace {

using Clock = std::chrono::steady_clock;

// Share of a's samples within `radius` of b's.
double share_near(const Eigen::MatrixX3d& a, const PointGrid& b, double radius) {
  if (a.rows() == 0) return 0.0;
  int near = 0;
  for (int i = 0; i < a.rows(); ++i)
    if (b.any_within(a.row(i).transpose(), radius, [](int) { return true; })) ++near;
  return static_cast<double>(near) / static_cast<double>(a.rows());
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

SearchStage run_search_stage(const Model& model, const HeatGeodesics& heat,
                             const SurfaceGraph& graph, const FeatureStage& fs,
                             const GenerateOptions& options, const std::vector<Landmark>& sites,
                             const std::vector<std::vector<int>>& fixed_runs,
                             const Progress& progress) {
  SearchStage out;
  out.sites = sites;
  out.num_fixed_runs = static_cast<int>(fixed_runs.size());
  SearchInput in;
  in.mesh = &model.working.mesh;
  in.graph = &graph;
  in.heat = &heat;
  for (const Landmark& l : sites) in.sites.push_back(l.vertex);
  in.fixed_runs = fixed_runs;
  in.attraction = fs.attraction;
  in.across = fs.views.front().right;
  in.mean_edge_length = model.working.mean_edge_length;
  SearchResult r =
      search_wires(in, options.search, options.method == SearchMethod::kTour, progress);
  out.wires = std::move(r.wires);
  out.edges = std::move(r.edges);
  return out;
}

std::vector<WireEnergy> rank_wires(const std::vector<WirePath>& wires,
                                   const Eigen::VectorXd& feature_field,
                                   const Eigen::VectorXd& mass, double lbar,
                                   const RankOptions& options, int threads) {
  std::vector<WireEnergy> e(wires.size());
  parallel_for(static_cast<int>(wires.size()), threads, [&](int i) {
    e[i] = wire_energy(wires[i].distance, wires[i].piece_distances, feature_field, mass, lbar,
                       options);
  });
  return e;
}

FittedWires fit_wires(const std::vector<WirePath>& wires, const FeatureStage& fs,
                      const TriMesh& mesh, const FitOptions& options, double lbar, int threads,
                      const Progress& progress) {
  FitOptions fit = options;
  fit.mean_edge_length = lbar;
  const int n = static_cast<int>(wires.size());
  FittedWires out;
  out.fits.resize(n);
  progress.report("spline", 0.0);
  parallel_for(n, threads, [&](int i) {
    const std::vector<int>& v = wires[i].vertices;
    const int m = static_cast<int>(v.size()) - (v.size() > 1 && v.front() == v.back() ? 1 : 0);
    WireFit& f = out.fits[i];
    f.path_points.resize(m, 3);
    for (int k = 0; k < m; ++k) f.path_points.row(k) = mesh.V.row(v[k]);
    f.fit = fit_closed_bspline(f.path_points, fit);
    f.samples = f.fit.spline.sample_by_arc_length(0.5 * lbar);
    f.metrics = measure_wire(wires[i], f, fs, mesh, lbar);
  });
  progress.check_cancel();
  const double radius = 2.0 * lbar;
  std::vector<PointGrid> grids;
  grids.reserve(n);
  for (const WireFit& f : out.fits) grids.emplace_back(f.samples, radius);
  out.likeness = Eigen::MatrixXd::Identity(n, n);
  parallel_for(n, threads, [&](int i) {
    for (int j = 0; j < n; ++j)
      if (j != i) out.likeness(i, j) = share_near(out.fits[i].samples, grids[j], radius);
  });
  out.likeness = out.likeness.cwiseMin(out.likeness.transpose()).eval();
  progress.report("spline", 1.0);
  return out;
}

CandidateMetrics measure_wire(const WirePath& path, const WireFit& f, const FeatureStage& fs,
                              const TriMesh& mesh, double lbar) {
  CandidateMetrics m;
  const ClosedBSpline& s = f.fit.spline;
  m.wire_length = s.length();
  m.path_length = path.length;
  std::vector<int> on_wire = path.vertices;
  std::sort(on_wire.begin(), on_wire.end());
  for (const Landmark& l : fs.landmarks.sites)
    m.sites_visited += std::binary_search(on_wire.begin(), on_wire.end(), l.vertex);
  m.sites_total = static_cast<int>(fs.landmarks.sites.size());
  const double kmax = s.max_curvature().curvature;
  m.min_bend_radius = kmax > 0.0 ? 1.0 / kmax / lbar : std::numeric_limits<double>::infinity();
  const double radius = 2.0 * lbar;
  const double step =
      m.wire_length / static_cast<double>(std::max<Eigen::Index>(1, f.samples.rows()));
  const FeatureCoverage coverage = feature_coverage_by_view(
      mesh, fs.lines, static_cast<int>(fs.views.size()), f.samples, radius);
  m.feature_coverage = coverage.all;
  m.view_coverage = coverage.per_view;
  m.redundancy = wire_redundancy(f.samples, step, radius, 10.0 * lbar);
  m.spline_max_deviation = std::max(f.fit.max_deviation, f.fit.max_curve_to_path) / lbar;
  m.spline_within_tolerance = f.fit.within_tolerance;
  return m;
}

std::vector<Candidate> select_candidates(const std::vector<WirePath>& wires,
                                         const std::vector<WireEnergy>& energies,
                                         const FittedWires& fitted,
                                         const GenerateOptions& options) {
  // Rank order: smallest E first, ties by length.
  std::vector<int> order(wires.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (energies[a].E != energies[b].E) return energies[a].E < energies[b].E;
    return wires[a].length < wires[b].length;
  });
  // Near-duplicates collapse (best E kept) and the list is cut to N.
  const int wanted = options.candidates > 0 ? options.candidates : options.search.beam_width;
  std::vector<int> kept;
  for (std::size_t r = 0; r < order.size() && static_cast<int>(kept.size()) < wanted; ++r) {
    const int i = order[r];
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](int k) {
      return fitted.likeness(i, k) > options.duplicate_threshold;
    });
    if (!duplicate) kept.push_back(i);
  }
  std::vector<Candidate> out;
  for (int i : kept) {
    const WireFit& f = fitted.fits[i];
    Candidate c;
    c.path = wires[i];
    c.energy = energies[i];
    c.fit = f.fit;
    c.path_points = f.path_points;
    c.samples = f.samples;
    c.metrics = f.metrics;
    out.push_back(std::move(c));
  }
  return out;
}

GenerateResult generate_candidates(const Model& model, const HeatGeodesics& heat,
                                   const GenerateOptions& options, const Progress& progress) {
  options.validate();
  const TriMesh& mesh = model.working.mesh;
  const double lbar = model.working.mean_edge_length;
  GenerateResult result;
  result.mean_edge_length = lbar;
  auto timed = [&](const char* stage, auto&& fn) {
    const Clock::time_point t0 = Clock::now();
    fn();
    result.timings.push_back({stage, seconds_since(t0)});
  };

  timed("features",
        [&] { result.features = compute_feature_stage(model, heat, options.features, progress); });
  const FeatureStage& fs = result.features;
  if (fs.landmarks.sites.empty())
    throw InputError(model.file.string(), "no landmark sites were found");

  SearchStage search;
  timed(options.method == SearchMethod::kTour ? "tour" : "search", [&] {
    const SurfaceGraph graph(mesh);
    search = run_search_stage(model, heat, graph, fs, options, fs.landmarks.sites, {}, progress);
  });
  result.complete_wires = static_cast<int>(search.wires.size());

  std::vector<WireEnergy> energies;
  timed("rank", [&] {
    progress.report("rank", 0.0);
    const Eigen::VectorXd ff = feature_field(fs.distance_to_features, lbar, options.rank);
    energies = rank_wires(search.wires, ff, lumped_mass_diagonal(mesh), lbar, options.rank);
    progress.report("rank", 1.0);
  });
  timed("spline", [&] {
    const FittedWires fitted =
        fit_wires(search.wires, fs, mesh, options.fit, lbar, options.search.threads, progress);
    result.candidates = select_candidates(search.wires, energies, fitted, options);
  });
  return result;
}

}  // namespace ws
