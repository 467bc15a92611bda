// The whole generation (docs/method.md §3-8): from a loaded model to ranked candidate wires.
// Feature stage on the working mesh, the warped surface graph, the multi-path search (or the tour
// baseline), ranking by E = E_c + λ·E_r, collapse of near-duplicates, the closed spline of each
// candidate and its metrics.
//
// Units: those of the model (the working mesh keeps the input's coordinates); l̄ is the working
// mesh's mean edge length, and the metrics that are "in units of l̄" say so.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "wiresculpt/curve/fit.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/mesh/surface_graph.h"
#include "wiresculpt/pipeline/features_stage.h"
#include "wiresculpt/pipeline/model.h"
#include "wiresculpt/rank/coverage.h"
#include "wiresculpt/rank/energy.h"
#include "wiresculpt/route/search.h"

namespace ws {

enum class SearchMethod {
  kDtsp,  // the multi-path beam search of docs/method.md §6
  kTour,  // the baseline: a 2-opt / Or-opt tour of the sites joined by warped shortest paths
};

// "dtsp" or "tour"; parse throws OptionError naming the value.
const char* search_method_name(SearchMethod m);
SearchMethod parse_search_method(const std::string& s);

struct GenerateOptions {
  FeatureStageOptions features;  // views, feature lines, landmarks, attraction (a, b)
  SearchOptions search;          // K, M, repulsion (a*, b*), site edges, threads
  RankOptions rank;              // σ, λ
  FitOptions fit;                // the spline; mean_edge_length is set from the working mesh
  SearchMethod method = SearchMethod::kDtsp;
  int candidates = 0;  // how many to keep, >= 0; 0: as many as the beam width M
  // Two complete wires closer than this (the symmetric share of each one's length lying within
  // 2 l̄ of the other) count as one; the better E is kept.
  double duplicate_threshold = 0.9;

  void validate() const;  // throws OptionError naming the option
};

// Per-candidate figures.
struct CandidateMetrics {
  double wire_length = 0.0;       // length of the spline, model units
  double path_length = 0.0;       // length of the surface path, model units
  int sites_visited = 0;          // distinct landmark sites on the wire
  int sites_total = 0;            // landmark sites in the set
  double min_bend_radius = 0.0;   // smallest radius of curvature of the spline, in units of l̄
  double feature_coverage = 0.0;  // share of feature-line length within 2 l̄ of the wire, [0, 1]
  std::vector<double> view_coverage;  // the same per view (its own lines and the ridges/valleys)
  double redundancy = 0.0;  // share of wire length within 2 l̄ of a part ≥ 10 l̄ away along it
  double spline_max_deviation = 0.0;  // spline to path, in units of l̄
  bool spline_within_tolerance = false;
};

struct Candidate {
  WirePath path;  // on the working mesh
  WireEnergy energy;
  FitResult fit;  // fit.spline is the wire
  CandidateMetrics metrics;
  Eigen::MatrixX3d path_points;  // the path's vertex positions (closing point not repeated)
  Eigen::MatrixX3d samples;      // the spline at equal arc-length steps of about l̄ / 2
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

struct GenerateResult {
  FeatureStage features;
  double mean_edge_length = 0.0;
  std::vector<Candidate> candidates;  // rank order: smallest E first
  int complete_wires = 0;             // found by the search before collapsing duplicates
  std::vector<StageTiming> timings;   // wall time of each stage, in order
};

// The stages of a generation, each a function of its inputs only (generate_candidates runs them in
// order; the live session, pipeline/session.h, caches each and re-runs only the stale ones).

// The search over the feature stage's landmark sites (or over `sites` when given: the free sites
// of a session with locked pieces) and `fixed_runs` (locked pieces, kept as they are). Progress
// stage "search" or "tour".
struct SearchStage {
  std::vector<WirePath> wires;
  std::vector<Landmark> sites;  // the sites searched, in the order of site_order's indices
  std::vector<SiteEdge> edges;  // their site edges, then one per fixed run
  int num_fixed_runs = 0;
};
SearchStage run_search_stage(const Model& model, const HeatGeodesics& heat,
                             const SurfaceGraph& graph, const FeatureStage& features,
                             const GenerateOptions& options, const std::vector<Landmark>& sites,
                             const std::vector<std::vector<int>>& fixed_runs,
                             const Progress& progress = {});

// The energy of each wire with the ranking's sigma and lambda.
std::vector<WireEnergy> rank_wires(const std::vector<WirePath>& wires,
                                   const Eigen::VectorXd& feature_field,
                                   const Eigen::VectorXd& mass, double mean_edge_length,
                                   const RankOptions& options, int threads = 0);

// The closed spline of each wire (in parallel), with the path's points, the spline's samples
// every l̄ / 2 and its metrics; and how alike every two wires are (the near-duplicate test of
// select_candidates), so that a new ranking needs none of it again. Progress stage "spline".
struct WireFit {
  FitResult fit;
  Eigen::MatrixX3d path_points;  // the path's vertex positions (closing point not repeated)
  Eigen::MatrixX3d samples;
  CandidateMetrics metrics;
};
struct FittedWires {
  std::vector<WireFit> fits;
  // likeness(i, j): the smaller of the shares of wire i's samples within 2 l̄ of wire j's and of
  // j's within 2 l̄ of i's (symmetric; 1 on the diagonal).
  Eigen::MatrixXd likeness;
};
FittedWires fit_wires(const std::vector<WirePath>& wires, const FeatureStage& features,
                      const TriMesh& mesh, const FitOptions& options, double mean_edge_length,
                      int threads, const Progress& progress = {});

// The candidates: wires in order of E (ties by length), near-duplicates collapsed (the better
// kept), cut to `options.candidates` (0: M).
std::vector<Candidate> select_candidates(const std::vector<WirePath>& wires,
                                         const std::vector<WireEnergy>& energies,
                                         const FittedWires& fitted, const GenerateOptions& options);

// The metrics of one wire (its path, site order and spline), as candidates carry them.
CandidateMetrics measure_wire(const WirePath& path, const WireFit& fit,
                              const FeatureStage& features, const TriMesh& mesh,
                              double mean_edge_length);

// Runs everything after loading. `heat` must be factored on model.working.mesh. Progress stages:
// those of compute_feature_stage, then "search" (or "tour"), "rank", "spline". Deterministic for
// any thread count. Throws InputError when the sites cannot be joined (several components).
GenerateResult generate_candidates(const Model& model, const HeatGeodesics& heat,
                                   const GenerateOptions& options, const Progress& progress = {});

// The metrics of a wire against the feature lines, feature_coverage and wire_redundancy, are in
// rank/coverage.h (included above).

}  // namespace ws
