#include "wiresculpt/route/search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/core/parallel.h"

namespace ws {

void SearchOptions::validate() const {
  if (k_nearest < 1)
    throw OptionError("K", "K must be at least 1, got " + std::to_string(k_nearest));
  if (beam_width < 1)
    throw OptionError("M", "M must be at least 1, got " + std::to_string(beam_width));
  if (!(site_edge_length >= 0.0) || !std::isfinite(site_edge_length))
    throw OptionError("site-edge", "site-edge must be >= 0 (mean edge lengths), got " +
                                       format_shortest(site_edge_length));
  if (!(overlap_threshold > 0.0 && overlap_threshold <= 1.0))
    throw OptionError("the overlap threshold must be in (0, 1], got " +
                      std::to_string(overlap_threshold));
  if (tour_restarts < 0)
    throw OptionError("tour-restarts",
                      "tour-restarts must be >= 0, got " + std::to_string(tour_restarts));
  repulsion.validate();
}

namespace {

double path_length(const SurfaceGraph& g, std::span<const int> path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += g.edge_length(path[i - 1], path[i]);
  return l;
}

double warped_path_length(const SurfaceGraph& g, const Warp& warp, std::span<const int> path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    l += warp.length(path[i - 1], path[i], g.edge_length(path[i - 1], path[i]));
  return l;
}

// Shortest unwarped path between two vertices (the search stops when it reaches `to`).
std::vector<int> short_path(const SurfaceGraph& g, int from, int to) {
  std::vector<int> target_of(g.num_vertices(), -1);
  target_of[to] = 0;
  const ShortestPathTree t = warped_dijkstra(g, std::span(&from, 1), Warp{}, target_of, 1);
  return trace_path(t, to);
}

// A wire under construction.
struct Partial {
  std::vector<int> vertices;
  std::vector<int> site_order;
  std::vector<int> piece_ends;
  std::vector<int> piece_edge_begins;
  std::vector<char> visited;
  double length = 0.0, warped = 0.0;
  Eigen::VectorXd distance;
  std::vector<std::shared_ptr<const Eigen::VectorXf>> piece_distances;
  std::vector<int> sorted_vertices;  // for overlap tests
  int end() const { return vertices.back(); }
  double score() const { return length > 0.0 ? warped / length : 0.0; }
};

// An expansion of a partial wire by one piece, not yet materialised.
struct Expansion {
  int parent = -1;
  int site = -1;           // the site reached; -1 for the closing piece
  std::vector<int> piece;  // starts at the parent's end vertex
  int edge_begin = 0;      // index in `piece` where the site edge begins (the route's end)
  double length = 0.0, warped = 0.0;
  double score = 0.0;  // of the parent with this piece
  double total_length = 0.0;
};

std::vector<int> sorted_unique(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

double overlap(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.empty() || b.empty()) return 0.0;
  std::size_t i = 0, j = 0, common = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++common, ++i, ++j;
    }
  }
  return static_cast<double>(common) / static_cast<double>(std::min(a.size(), b.size()));
}

class Search {
 public:
  Search(const SearchInput& in, const SearchOptions& opt, const Progress& progress)
      : in_(in), opt_(opt), progress_(progress) {
    if (!in.mesh || !in.graph || !in.heat) throw Error("multi_path_search: incomplete input");
    if (in.sites.empty() && in.fixed_runs.empty())
      throw InputError("model", "no landmark sites to visit");
    opt.validate();
    edges_ = make_site_edges(*in.mesh, *in.graph, in.sites, in.across,
                             opt.site_edge_length * in.mean_edge_length);
    for (const std::vector<int>& run : in.fixed_runs) {
      if (run.empty()) throw Error("multi_path_search: an empty fixed run");
      edges_.push_back(SiteEdge{run[run.size() / 2], run});
    }
    num_sites_ = static_cast<int>(edges_.size());
  }

  Partial start_at(int s) const {
    Partial p;
    p.visited.assign(num_sites_, 0);
    p.visited[s] = 1;
    p.site_order = {s};
    p.vertices = edges_[s].a_to_b;
    p.piece_ends = {static_cast<int>(p.vertices.size()) - 1};
    p.piece_edge_begins = {0};
    const Warp warp{&in_.attraction, nullptr};
    p.length = path_length(*in_.graph, p.vertices);
    p.warped = warped_path_length(*in_.graph, warp, p.vertices);
    return p;
  }

  // Heat distance to a piece, kept per piece and folded into the wire's distance.
  void add_piece_fields(Partial& p, std::span<const int> piece) const {
    const std::vector<int> src = sorted_unique(std::vector<int>(piece.begin(), piece.end()));
    const Eigen::VectorXd d = in_.heat->distance(std::span<const int>(src));
    p.distance = p.distance.size() == 0 ? d : p.distance.cwiseMin(d);
    p.piece_distances.push_back(std::make_shared<const Eigen::VectorXf>(d.cast<float>()));
  }

  // Expansions of p to its K nearest unvisited sites (or, with close = true, back to the start).
  std::vector<Expansion> expand(const Partial& p, int parent, bool close) const {
    const Eigen::VectorXd repulsion =
        repulsion_weights(p.distance, opt_.repulsion, in_.mean_edge_length);
    const Warp warp{&in_.attraction, &repulsion};
    std::vector<int> target_of(in_.mesh->num_vertices(), -1);
    int wanted = 0;
    if (close) {
      target_of[p.vertices.front()] = 0;
      wanted = 1;
    } else {
      for (int s = 0; s < num_sites_; ++s) {
        if (p.visited[s]) continue;
        target_of[edges_[s].end_a()] = static_cast<int>(s);
        target_of[edges_[s].end_b()] = static_cast<int>(s);
        ++wanted;
      }
      wanted = std::min(wanted, opt_.k_nearest);
    }
    const int from = p.end();
    const ShortestPathTree tree =
        warped_dijkstra(*in_.graph, std::span(&from, 1), warp, target_of, wanted);
    std::vector<Expansion> out;
    for (int entry : tree.settled_targets) {
      Expansion e;
      e.parent = parent;
      e.site = close ? -1 : target_of[entry];
      e.piece = trace_path(tree, entry);
      e.edge_begin = static_cast<int>(e.piece.size()) - 1;
      if (!close) {
        const SiteEdge& se = edges_[e.site];
        std::vector<int> across = se.a_to_b;
        if (entry != se.end_a()) std::reverse(across.begin(), across.end());
        e.piece.insert(e.piece.end(), across.begin() + 1, across.end());
      }
      e.length = path_length(*in_.graph, e.piece);
      e.warped = warped_path_length(*in_.graph, warp, e.piece);
      e.total_length = p.length + e.length;
      e.score = opt_.beam_score == BeamScore::kWarpedLength
                    ? p.warped + e.warped
                    : (e.total_length > 0.0 ? (p.warped + e.warped) / e.total_length : 0.0);
      out.push_back(std::move(e));
    }
    return out;
  }

  Partial apply(const Partial& parent, const Expansion& e) const {
    Partial p = parent;
    p.piece_edge_begins.push_back(static_cast<int>(p.vertices.size()) - 1 + e.edge_begin);
    p.vertices.insert(p.vertices.end(), e.piece.begin() + 1, e.piece.end());
    p.piece_ends.push_back(static_cast<int>(p.vertices.size()) - 1);
    if (e.site >= 0) {
      p.visited[e.site] = 1;
      p.site_order.push_back(e.site);
    }
    p.length += e.length;
    p.warped += e.warped;
    p.sorted_vertices = sorted_unique(p.vertices);
    add_piece_fields(p, e.piece);
    return p;
  }

  // Keeps up to M expansions, best score first, skipping near-duplicates of those kept.
  std::vector<Partial> select(const std::vector<Partial>& parents,
                              std::vector<Expansion> all) const {
    std::stable_sort(all.begin(), all.end(), [](const Expansion& a, const Expansion& b) {
      if (a.score != b.score) return a.score < b.score;
      return a.total_length < b.total_length;
    });
    struct Kept {
      std::vector<int> order;
      std::vector<int> vertex_set;
      std::size_t index;
    };
    // The sites of parent + expansion, in visiting order.
    auto order_of = [&](const Expansion& e) {
      std::vector<int> order = parents[e.parent].site_order;
      if (e.site >= 0) order.push_back(e.site);
      return order;
    };
    std::vector<Kept> kept;
    for (std::size_t i = 0; i < all.size() && static_cast<int>(kept.size()) < opt_.beam_width;
         ++i) {
      const Expansion& e = all[i];
      const Partial& par = parents[e.parent];
      std::vector<int> order = order_of(e);
      std::vector<int> vs = par.vertices;
      vs.insert(vs.end(), e.piece.begin(), e.piece.end());
      vs = sorted_unique(std::move(vs));
      bool duplicate = false;
      for (const Kept& k : kept)
        if (k.order == order || overlap(k.vertex_set, vs) > opt_.overlap_threshold) {
          duplicate = true;
          break;
        }
      if (!duplicate) kept.push_back({std::move(order), std::move(vs), i});
    }
    // Near-copies only fill the beam when there are not enough distinct wires: a beam that
    // shrinks below M leaves the user fewer candidates than asked for. Exact copies (the same
    // sites in the same order, which includes every expansion already kept) never count twice.
    for (std::size_t i = 0; i < all.size() && static_cast<int>(kept.size()) < opt_.beam_width;
         ++i) {
      std::vector<int> order = order_of(all[i]);
      const bool taken =
          std::any_of(kept.begin(), kept.end(), [&](const Kept& k) { return k.order == order; });
      if (!taken) kept.push_back({std::move(order), {}, i});
    }
    std::vector<Partial> next(kept.size());
    parallel_for(static_cast<int>(kept.size()), opt_.threads, [&](int k) {
      const Expansion& e = all[kept[k].index];
      next[k] = apply(parents[e.parent], e);
    });
    return next;
  }

  std::vector<WirePath> run() {
    const int n_sites = num_sites_;
    std::vector<Partial> beam(n_sites);
    parallel_for(n_sites, opt_.threads, [&](int s) {
      beam[s] = start_at(s);
      beam[s].sorted_vertices = sorted_unique(beam[s].vertices);
      add_piece_fields(beam[s], beam[s].vertices);
    });
    const int steps = n_sites;  // n_sites - 1 visits, then the closing step
    for (int step = 1; step <= steps; ++step) {
      progress_.report("search", static_cast<double>(step - 1) / steps);
      progress_.check_cancel();
      const bool close = step == steps;
      std::vector<std::vector<Expansion>> per_parent(beam.size());
      parallel_for(static_cast<int>(beam.size()), opt_.threads,
                   [&](int i) { per_parent[i] = expand(beam[i], i, close); });
      std::vector<Expansion> all;
      for (auto& v : per_parent)
        for (auto& e : v) all.push_back(std::move(e));
      if (all.empty())
        throw InputError("model",
                         "the landmark sites cannot all be reached on the surface (several "
                         "components?)");
      beam = select(beam, std::move(all));
    }
    progress_.report("search", 1.0);
    std::vector<WirePath> out;
    for (Partial& p : beam) out.push_back(finish(std::move(p)));
    std::stable_sort(out.begin(), out.end(),
                     [](const WirePath& a, const WirePath& b) { return a.score() < b.score(); });
    return out;
  }

  // The baseline: one wire through the sites in tour order.
  WirePath tour(const std::vector<int>& order) const {
    Partial p = start_at(order[0]);
    p.sorted_vertices = sorted_unique(p.vertices);
    add_piece_fields(p, p.vertices);
    for (std::size_t k = 1; k <= order.size(); ++k) {
      progress_.report("tour", static_cast<double>(k - 1) / order.size());
      progress_.check_cancel();
      const bool close = k == order.size();
      // Only the next site in tour order is a target.
      Partial masked = p;
      if (!close)
        std::fill(masked.visited.begin(), masked.visited.end(), 1), masked.visited[order[k]] = 0;
      const std::vector<Expansion> e = expand(masked, 0, close);
      if (e.empty())
        throw InputError("model", "the landmark sites cannot all be reached on the surface");
      p = apply(p, e.front());
    }
    return finish(std::move(p));
  }

  const std::vector<SiteEdge>& edges() const { return edges_; }

 private:
  WirePath finish(Partial p) const {
    WirePath w;
    w.vertices = std::move(p.vertices);
    w.site_order = std::move(p.site_order);
    w.piece_ends = std::move(p.piece_ends);
    w.piece_edge_begins = std::move(p.piece_edge_begins);
    w.length = p.length;
    w.warped_length = p.warped;
    w.distance = std::move(p.distance);
    w.piece_distances = std::move(p.piece_distances);
    return w;
  }

  const SearchInput& in_;
  const SearchOptions& opt_;
  const Progress& progress_;
  std::vector<SiteEdge> edges_;  // the sites', then the fixed runs'
  int num_sites_ = 0;
};

// Tour length of a closed order on a symmetric distance matrix.
double tour_length(const Eigen::MatrixXd& d, const std::vector<int>& t) {
  double l = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) l += d(t[i], t[(i + 1) % t.size()]);
  return l;
}

// Improves a closed tour by 2-opt and Or-opt moves until none helps.
std::vector<int> improve_tour(const Eigen::MatrixXd& d, std::vector<int> t) {
  const int n = static_cast<int>(d.rows());
  if (n < 4) return t;
  for (bool improved = true; improved;) {
    improved = false;
    // 2-opt: reverse t[i..j].
    for (int i = 1; i < n - 1; ++i)
      for (int j = i + 1; j < n; ++j) {
        const int a = t[i - 1], b = t[i], c = t[j], e = t[(j + 1) % n];
        if (d(a, c) + d(b, e) < d(a, b) + d(c, e) - 1e-12) {
          std::reverse(t.begin() + i, t.begin() + j + 1);
          improved = true;
        }
      }
    // Or-opt: move a segment of 1-3 sites elsewhere.
    for (int len = 1; len <= 3; ++len)
      for (int i = 1; i + len <= n; ++i) {
        const double before = tour_length(d, t);
        std::vector<int> seg(t.begin() + i, t.begin() + i + len);
        std::vector<int> rest(t.begin(), t.begin() + i);
        rest.insert(rest.end(), t.begin() + i + len, t.end());
        for (std::size_t pos = 1; pos <= rest.size(); ++pos) {
          std::vector<int> cand(rest.begin(), rest.begin() + pos);
          cand.insert(cand.end(), seg.begin(), seg.end());
          cand.insert(cand.end(), rest.begin() + pos, rest.end());
          if (tour_length(d, cand) < before - 1e-12) {
            t = std::move(cand);
            improved = true;
            break;
          }
        }
      }
  }
  return t;
}

// The nearest-neighbour tour from site 0.
std::vector<int> nearest_neighbour_tour(const Eigen::MatrixXd& d) {
  const int n = static_cast<int>(d.rows());
  std::vector<int> t{0};
  std::vector<char> used(n, 0);
  used[0] = 1;
  for (int k = 1; k < n; ++k) {
    int best = -1;
    for (int j = 0; j < n; ++j)
      if (!used[j] && (best < 0 || d(t.back(), j) < d(t.back(), best))) best = j;
    used[best] = 1;
    t.push_back(best);
  }
  return t;
}

// The shortest of the improved nearest-neighbour tour and `restarts` improved random tours
// (Fisher-Yates shuffles with a 64-bit Mersenne twister, so the same seed gives the same tours
// on every platform). The result starts at site 0.
std::vector<int> best_tour(const Eigen::MatrixXd& d, int restarts, std::uint64_t seed) {
  const int n = static_cast<int>(d.rows());
  std::vector<int> best = improve_tour(d, nearest_neighbour_tour(d));
  double best_len = tour_length(d, best);
  std::mt19937_64 rng(seed);
  for (int r = 0; r < restarts && n > 3; ++r) {
    std::vector<int> t(n);
    for (int i = 0; i < n; ++i) t[i] = i;
    for (int i = n - 1; i > 1; --i) {
      const int j = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(i));  // in [1, i]
      std::swap(t[i], t[j]);
    }
    t = improve_tour(d, std::move(t));
    const double len = tour_length(d, t);
    if (len < best_len - 1e-12) best = std::move(t), best_len = len;
  }
  return best;
}

}  // namespace

std::vector<SiteEdge> make_site_edges(const TriMesh& mesh, const SurfaceGraph& graph,
                                      std::span<const int> sites, const Vec3& across,
                                      double length) {
  const Eigen::MatrixX3d normals = vertex_normals(mesh);
  std::vector<SiteEdge> edges;
  for (int s : sites) {
    SiteEdge e;
    e.site = s;
    if (length <= 0.0) {
      e.a_to_b = {s};
      edges.push_back(std::move(e));
      continue;
    }
    const Vec3 n = normals.row(s).transpose();
    Vec3 t = across - across.dot(n) * n;
    if (t.norm() < 0.2) t = n.unitOrthogonal();
    t.normalize();
    // Candidate ends: vertices within a graph distance of `length` of the site.
    const ShortestPathTree near = warped_dijkstra(graph, std::span(&s, 1), Warp{});
    const Vec3 c = mesh.vertex(s);
    int best_a = s, best_b = s;
    double da = INFINITY, db = INFINITY;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if (!(near.distance[v] <= length)) continue;
      const Vec3 p = mesh.vertex(v);
      const double ea = (p - (c + 0.5 * length * t)).norm(),
                   eb = (p - (c - 0.5 * length * t)).norm();
      if (ea < da) da = ea, best_a = v;
      if (eb < db) db = eb, best_b = v;
    }
    std::vector<int> a_to_s = short_path(graph, best_a, s);
    const std::vector<int> s_to_b = short_path(graph, s, best_b);
    a_to_s.insert(a_to_s.end(), s_to_b.begin() + 1, s_to_b.end());
    e.a_to_b = std::move(a_to_s);
    edges.push_back(std::move(e));
  }
  return edges;
}

namespace {

// Warped (attraction only) distances between the sites of a search, symmetrised.
Eigen::MatrixXd site_distances(const SearchInput& input, const std::vector<SiteEdge>& edges,
                               int threads) {
  const int n = static_cast<int>(edges.size());
  Eigen::MatrixXd d(n, n);
  const Warp warp{&input.attraction, nullptr};
  parallel_for(n, threads, [&](int i) {
    const int s = edges[i].site;
    const ShortestPathTree t = warped_dijkstra(*input.graph, std::span(&s, 1), warp);
    for (int j = 0; j < n; ++j) d(i, j) = t.distance[edges[j].site];
  });
  const Eigen::MatrixXd sym = 0.5 * (d + d.transpose());
  if (!sym.allFinite())
    throw InputError("model", "the landmark sites cannot all be reached on the surface");
  return sym;
}

}  // namespace

SearchResult search_wires(const SearchInput& input, const SearchOptions& options, bool tour,
                          const Progress& progress) {
  Search search(input, options, progress);
  SearchResult r;
  if (tour) {
    const Eigen::MatrixXd d = site_distances(input, search.edges(), options.threads);
    r.wires.push_back(search.tour(best_tour(d, options.tour_restarts, options.seed)));
  } else {
    r.wires = search.run();
  }
  r.edges = search.edges();
  return r;
}

std::vector<WirePath> multi_path_search(const SearchInput& input, const SearchOptions& options,
                                        const Progress& progress) {
  return search_wires(input, options, false, progress).wires;
}

WirePath tour_search(const SearchInput& input, const SearchOptions& options,
                     const Progress& progress) {
  return search_wires(input, options, true, progress).wires.front();
}

}  // namespace ws
