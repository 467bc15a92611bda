// The multi-path search of WireRoom (Yang et al. 2021, §4.3; docs/method.md §6): a beam of M
// partial wires, each extended at every step to its K nearest unvisited landmark sites on the
// warped surface, with the repulsion from the wire built so far recomputed at every step; the M
// best by feature-coverage score are kept, near-duplicates collapsed, and every complete wire is
// closed back to its start. Also the baseline of docs/method.md §6: a 2-opt / Or-opt tour of the
// sites joined by shortest warped paths.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/mesh/tri_mesh.h"
#include "wiresculpt/route/surface_graph.h"
#include "wiresculpt/route/weights.h"

namespace ws {

// What the beam keeps the best of at each step (ties by plain length).
// - kWarpedLength (the default): Σ l', the partial wire's length on the warped surface, the
//   dynamic TSP's own objective. Every partial wire in the beam has visited as many sites, so
//   the sums compare like with like.
// - kCoverageRatio: c = Σ l' / Σ l (docs/method.md §6's coverage score). It rewards a wire for
//   running far along feature lines even when that leaves a long way back, so the wires it keeps
//   are longer and repeat themselves more: on the ten shared models the best candidate's E was
//   below the tour baseline's on 7 of 10 with it, 9 of 10 with kWarpedLength
//   (docs/BENCHMARKS.md). The coverage ratio of every wire is reported either way.
enum class BeamScore {
  kWarpedLength,
  kCoverageRatio,
};

struct SearchOptions {
  int k_nearest = 5;    // K: unvisited sites each partial wire is extended to per step, >= 1
  int beam_width = 10;  // M: partial wires kept per step, >= 1
  // Length of the site edge laid across each landmark, in mean edge lengths (0: none, the wire
  // then turns back on itself at a site). The wire enters a site edge at one end and leaves at
  // the other, so a visit to a leg's tip runs down one side and up the other.
  double site_edge_length = 6.0;
  // Two partial wires sharing more than this fraction of their vertices count as near-copies:
  // the beam takes distinct wires first and near-copies only to fill it up to M.
  double overlap_threshold = 0.8;
  int threads = 0;  // 0: all cores; results do not depend on it
  BeamScore beam_score = BeamScore::kWarpedLength;
  // The tour baseline: its 2-opt / Or-opt improvement starts from the nearest-neighbour order and
  // from `tour_restarts` random orders drawn with `seed`, keeping the shortest tour. The beam
  // search itself draws no random numbers.
  int tour_restarts = 8;
  std::uint64_t seed = 1;
  RepulsionOptions repulsion;  // a*, b*: the warping away from the wire built so far

  void validate() const;  // throws OptionError naming the option
};

// A site edge: the short path across a landmark from end_a through the site to end_b.
struct SiteEdge {
  int site = -1;            // the landmark's vertex
  std::vector<int> a_to_b;  // vertices from end_a through site to end_b
  int end_a() const { return a_to_b.front(); }
  int end_b() const { return a_to_b.back(); }
};

// Lays a site edge across each site vertex: its ends are the vertices nearest to the site moved
// by +-length/2 along `across` projected on the tangent plane (the image's horizontal, so the two
// sides of an extremity are the ones seen from the view), joined through the site by shortest
// surface paths. `length` is in the mesh's units.
std::vector<SiteEdge> make_site_edges(const TriMesh& mesh, const SurfaceGraph& graph,
                                      std::span<const int> sites, const Vec3& across,
                                      double length);

// A closed wire on the surface: a sequence of mesh vertices (consecutive ones adjacent) with
// vertices.front() == vertices.back().
struct WirePath {
  std::vector<int> vertices;
  std::vector<int> site_order;  // indices into the site list, in visiting order (start first)
  // pieces[k] = index in `vertices` where piece k ends; piece 0 is the start's site edge, then
  // one piece per visited site (the way there and its site edge), then the closing piece.
  std::vector<int> piece_ends;
  // Per piece, the index in `vertices` where its site edge begins (the way there ends): piece 0
  // begins with its edge (0); the closing piece has none (its edge begins at its end).
  std::vector<int> piece_edge_begins;
  double length = 0.0;         // on the surface
  double warped_length = 0.0;  // on the warped surface, each piece as it was when laid
  double score() const { return length > 0.0 ? warped_length / length : 0.0; }
  // Per vertex of the mesh: the heat distance to the whole wire (the minimum over its pieces),
  // and to each piece (in piece order; single precision, shared between the wires of the beam that
  // have the piece in common). The ranking builds its Gaussian fields from these.
  Eigen::VectorXd distance;
  std::vector<std::shared_ptr<const Eigen::VectorXf>> piece_distances;
};

struct SearchInput {
  const TriMesh* mesh = nullptr;
  const SurfaceGraph* graph = nullptr;
  const HeatGeodesics* heat = nullptr;  // factored on *mesh
  std::vector<int> sites;               // landmark vertices (with fixed_runs, at least 1 in all)
  // Fixed runs: vertex paths the wire must contain as they are (locked pieces of an edited wire).
  // Each is treated as one more site whose site edge is the run itself, entered at either end;
  // in site_order they come after the sites, as sites.size() + run index.
  std::vector<std::vector<int>> fixed_runs;
  Eigen::VectorXd attraction;   // w per vertex (docs/method.md §5)
  Vec3 across = Vec3::UnitX();  // direction of the site edges (the view's right vector)
  double mean_edge_length = 0.0;
};

// A search's result: the complete closed wires and the site edges they were laid with (one per
// site, then one per fixed run: a fixed run's edge is the run).
struct SearchResult {
  std::vector<WirePath> wires;
  std::vector<SiteEdge> edges;
};

// The beam search, or with `tour` the baseline below.
SearchResult search_wires(const SearchInput& input, const SearchOptions& options, bool tour,
                          const Progress& progress = {});

// The beam search. Returns the complete closed wires, best score first (at most M, fewer when
// duplicates collapsed). Deterministic for any thread count. Progress stage "search".
std::vector<WirePath> multi_path_search(const SearchInput& input, const SearchOptions& options,
                                        const Progress& progress = {});

// The baseline: sites ordered by a 2-opt / Or-opt tour on warped distances, consecutive sites
// joined by shortest warped paths with repulsion from what is built. One wire.
WirePath tour_search(const SearchInput& input, const SearchOptions& options,
                     const Progress& progress = {});

}  // namespace ws
