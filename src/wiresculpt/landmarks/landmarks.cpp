#include "wiresculpt/landmarks/landmarks.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/union_find.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/geometry/operators.h"
#include "wiresculpt/mesh/closest_point.h"

namespace ws {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::string_view kStage = "landmarks";

// The strict order used for every "largest" in this file: larger value first, then lower index,
// so that equal values never make the result depend on iteration order.
bool above(const Eigen::VectorXd& f, int a, int b) {
  return f[a] > f[b] || (f[a] == f[b] && a < b);
}

std::string format_double(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Vertex components through faces; vertices in no face get -1.
struct Components {
  std::vector<int> of_vertex;
  int count = 0;
};

Components vertex_components(const TriMesh& mesh) {
  const int nv = mesh.num_vertices();
  UnionFind sets(nv);
  std::vector<char> in_face(nv, 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      in_face[mesh.F(f, k)] = 1;
      sets.unite(mesh.F(f, k), mesh.F(f, (k + 1) % 3));
    }
  }
  Components c;
  c.of_vertex.assign(nv, -1);
  std::vector<int> label(nv, -1);
  for (int i = 0; i < nv; ++i) {
    if (!in_face[i]) continue;
    const int r = sets.find(i);
    if (label[r] < 0) label[r] = c.count++;
    c.of_vertex[i] = label[r];
  }
  return c;
}

// The extremity field with the by-products detection needs.
struct FieldResult {
  Eigen::VectorXd f;
  Eigen::MatrixXd samples;  // #V by K: the distance from each sample (column k for round k)
  std::vector<int> start;   // per component: the vertex farthest from the seed
};

FieldResult compute_field(const HeatGeodesics& heat, const Components& comps, int samples,
                          const Progress& progress, double progress_share) {
  const TriMesh& mesh = heat.mesh();
  const int nv = mesh.num_vertices();
  const int nc = comps.count;

  // Seed: per component, the vertex nearest its area-weighted centroid (any deterministic
  // vertex would do; this one does not depend on the vertex order of the file).
  const Eigen::VectorXd area = lumped_mass_diagonal(mesh);
  std::vector<Vec3> centroid(nc, Vec3::Zero());
  std::vector<double> comp_area(nc, 0.0);
  for (int i = 0; i < nv; ++i) {
    const int c = comps.of_vertex[i];
    if (c < 0) continue;
    centroid[c] += area[i] * mesh.vertex(i);
    comp_area[c] += area[i];
  }
  std::vector<int> seed(nc, -1);
  std::vector<double> seed_d2(nc, kInf);
  for (int i = 0; i < nv; ++i) {
    const int c = comps.of_vertex[i];
    if (c < 0) continue;
    const Vec3 center = comp_area[c] > 0.0 ? Vec3(centroid[c] / comp_area[c]) : mesh.vertex(i);
    const double d2 = (mesh.vertex(i) - center).squaredNorm();
    if (d2 < seed_d2[c]) {
      seed_d2[c] = d2;
      seed[c] = i;
    }
  }

  // argmax of `g` per component (finite values only; ties by index).
  const auto argmax_per_component = [&](const Eigen::VectorXd& g) {
    std::vector<int> best(nc, -1);
    for (int i = 0; i < nv; ++i) {
      const int c = comps.of_vertex[i];
      if (c < 0 || !std::isfinite(g[i])) continue;
      if (best[c] < 0 || above(g, i, best[c])) best[c] = i;
    }
    for (int c = 0; c < nc; ++c)
      if (best[c] < 0) best[c] = seed[c];
    return best;
  };

  // One multi-source query with a source per component gives, in each component, the distance
  // from that component's own source (the heat flow does not cross between components).
  progress.check_cancel();
  FieldResult result;
  result.start = argmax_per_component(heat.distance(std::span<const int>(seed)));
  progress.report(kStage, progress_share / (samples + 1));

  result.f = Eigen::VectorXd::Zero(nv);
  result.samples.resize(nv, samples);
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(nv, kInf);
  std::vector<int> sources = result.start;
  for (int k = 0; k < samples; ++k) {
    progress.check_cancel();
    const Eigen::VectorXd d = heat.distance(std::span<const int>(sources));
    result.samples.col(k) = d;
    for (int i = 0; i < nv; ++i) {
      if (comps.of_vertex[i] < 0 || !std::isfinite(d[i])) continue;
      result.f[i] += d[i];
      nearest[i] = std::min(nearest[i], d[i]);
    }
    sources = argmax_per_component(nearest);
    progress.report(kStage, progress_share * (k + 2) / (samples + 1));
  }
  result.f /= samples;
  return result;
}

void check_field_samples(int samples) {
  if (samples < 2 || samples > 64)
    throw OptionError("landmark option field_samples must be in [2, 64], got " +
                      std::to_string(samples));
}

// Vertex adjacency in compressed rows, with edge lengths, and the boundary vertices (on an edge
// with one face), built straight from the faces: sorting the 3F directed half-edges is cheaper
// than a general edge topology, and this stage runs on every model.
struct Adjacency {
  std::vector<int> offset, neighbour;
  std::vector<double> length;
  std::vector<char> on_boundary;
};

Adjacency build_adjacency(const TriMesh& mesh) {
  const int nv = mesh.num_vertices();
  std::vector<std::uint64_t> keys;  // undirected edge (lo, hi), once per incident face
  keys.reserve(3 * static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(mesh.F(f, k));
      const auto b = static_cast<std::uint32_t>(mesh.F(f, (k + 1) % 3));
      keys.push_back((std::uint64_t{std::min(a, b)} << 32) | std::max(a, b));
    }
  }
  std::sort(keys.begin(), keys.end());
  Adjacency adj;
  adj.on_boundary.assign(nv, 0);
  std::vector<std::array<int, 2>> edges;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    const int lo = static_cast<int>(keys[i] >> 32), hi = static_cast<int>(keys[i] & 0xffffffffu);
    edges.push_back({lo, hi});
    if (j - i == 1) adj.on_boundary[lo] = adj.on_boundary[hi] = 1;
    i = j;
  }
  adj.offset.assign(nv + 1, 0);
  for (const auto& e : edges) {
    ++adj.offset[e[0] + 1];
    ++adj.offset[e[1] + 1];
  }
  for (int i = 0; i < nv; ++i) adj.offset[i + 1] += adj.offset[i];
  adj.neighbour.resize(adj.offset[nv]);
  adj.length.resize(adj.offset[nv]);
  std::vector<int> fill(adj.offset.begin(), adj.offset.end() - 1);
  for (const auto& e : edges) {
    const double l = (mesh.vertex(e[0]) - mesh.vertex(e[1])).norm();
    adj.neighbour[fill[e[0]]] = e[1];
    adj.length[fill[e[0]]++] = l;
    adj.neighbour[fill[e[1]]] = e[0];
    adj.length[fill[e[1]]++] = l;
  }
  return adj;
}

// (L X)_i . n_i per vertex, with L the cotan stiffness matrix of operators.h and n the
// area-weighted vertex normal: about 2 H times the vertex's area, H > 0 where convex (outward
// normals). Assembled per face rather than through the sparse matrix, for speed.
Eigen::VectorXd integrated_mean_curvature(const TriMesh& mesh) {
  const int nv = mesh.num_vertices();
  Eigen::MatrixX3d LX = Eigen::MatrixX3d::Zero(nv, 3);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const int idx[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    const Vec3 p[3] = {mesh.vertex(idx[0]), mesh.vertex(idx[1]), mesh.vertex(idx[2])};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0.0)) continue;
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k weighs the opposite edge (i, j): L_ij -= cot/2.
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double cot = (p[i] - p[k]).dot(p[j] - p[k]) / twice_area;
      const Vec3 d = 0.5 * cot * (p[i] - p[j]);
      LX.row(idx[i]) += d.transpose();
      LX.row(idx[j]) -= d.transpose();
    }
  }
  const Eigen::MatrixX3d N = vertex_normals(mesh);
  return (LX.array() * N.array()).rowwise().sum();
}

// Vertices within edge-graph distance `radius` of a centre, reusing its buffers between calls.
// Graph distance slightly overestimates geodesic distance, so the ball is slightly smaller than
// the geodesic one; that is harmless for a neighbourhood test.
class BallSearch {
 public:
  explicit BallSearch(const Adjacency& adj) : adj_(adj), dist_(adj.offset.size() - 1, kInf) {}

  // Visits the ball in order of distance; `visit(u)` returning false stops early (returns false).
  template <class Visit>
  bool run(int centre, double radius, Visit&& visit) {
    for (int u : touched_) dist_[u] = kInf;
    touched_.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist_[centre] = 0.0;
    touched_.push_back(centre);
    queue.emplace(0.0, centre);
    bool completed = true;
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist_[u]) continue;
      if (!visit(u)) {
        completed = false;
        break;
      }
      for (int k = adj_.offset[u]; k < adj_.offset[u + 1]; ++k) {
        const int w = adj_.neighbour[k];
        const double dw = d + adj_.length[k];
        if (dw <= radius && dw < dist_[w]) {
          if (dist_[w] == kInf) touched_.push_back(w);
          dist_[w] = dw;
          queue.emplace(dw, w);
        }
      }
    }
    return completed;
  }

 private:
  const Adjacency& adj_;
  std::vector<double> dist_;
  std::vector<int> touched_;
};

struct Candidate {
  int vertex = -1;
  double prominence = 0.0;
};

Landmark make_landmark(const TriMesh& mesh, int vertex, bool user_added, double prominence) {
  Landmark l;
  l.vertex = vertex;
  l.position = mesh.vertex(vertex);
  l.user_added = user_added;
  l.prominence = prominence;
  return l;
}

bool has_vertex(const LandmarkSet& set, int vertex) {
  return std::any_of(set.sites.begin(), set.sites.end(),
                     [&](const Landmark& l) { return l.vertex == vertex; });
}

std::string out_of_range_message(int index, std::size_t count) {
  std::string msg = "site index " + std::to_string(index) + " is out of range: ";
  if (count == 0) return msg + "there are no sites";
  if (count == 1) return msg + "there is 1 site (0)";
  return msg + "there are " + std::to_string(count) + " sites (0-" + std::to_string(count - 1) +
         ")";
}

}  // namespace

void validate(const LandmarkOptions& o) {
  const auto fail = [](const std::string& name, const std::string& range, const std::string& got) {
    throw OptionError("landmark option " + name + " must be in " + range + ", got " + got);
  };
  if (!(o.proximity > 0.0 && o.proximity <= 1.0))
    fail("proximity", "(0, 1] (relative to the bounding-box diagonal)", format_double(o.proximity));
  if (!(o.neighbourhood > 0.0 && o.neighbourhood <= 0.5))
    fail("neighbourhood", "(0, 0.5] (relative to the bounding-box diagonal)",
         format_double(o.neighbourhood));
  if (!(o.max_val >= 0.0 && o.max_val < 1.0)) fail("max_val", "[0, 1)", format_double(o.max_val));
  if (!(o.concavity_threshold >= 0.0 && std::isfinite(o.concavity_threshold)))
    fail("concavity_threshold", "[0, inf)", format_double(o.concavity_threshold));
  if (o.max_count < 1 || o.max_count > 10000)
    fail("max_count", "[1, 10000]", std::to_string(o.max_count));
  if (o.min_count < 0 || o.min_count > o.max_count)
    fail("min_count", "[0, max_count = " + std::to_string(o.max_count) + "]",
         std::to_string(o.min_count));
  if (o.field_samples < 2 || o.field_samples > 64)
    fail("field_samples", "[2, 64]", std::to_string(o.field_samples));
}

Eigen::VectorXd extremity_field(const HeatGeodesics& heat, int samples, const Progress& progress) {
  check_field_samples(samples);
  const Components comps = vertex_components(heat.mesh());
  if (comps.count == 0) return Eigen::VectorXd::Zero(heat.mesh().num_vertices());
  return compute_field(heat, comps, samples, progress, 1.0).f;
}

LandmarkSet detect_landmarks(const TriMesh& mesh, const LandmarkOptions& options,
                             const Progress& progress, const HeatGeodesics* heat) {
  validate(options);
  if (mesh.num_faces() == 0 || mesh.num_vertices() == 0)
    throw InputError("working mesh", "has no faces: landmark sites need a surface");
  std::optional<HeatGeodesics> own_heat;
  if (heat == nullptr) {
    progress.report(kStage, 0.0);
    own_heat.emplace(mesh);
    heat = &*own_heat;
  } else if (heat->mesh().num_vertices() != mesh.num_vertices() ||
             heat->mesh().num_faces() != mesh.num_faces()) {
    throw OptionError(
        "detect_landmarks: the shared HeatGeodesics solver was built on another mesh (" +
        std::to_string(heat->mesh().num_vertices()) + " vertices, this one has " +
        std::to_string(mesh.num_vertices()) + ")");
  }

  const int nv = mesh.num_vertices();
  const double diag = bounding_box(mesh.V).diagonal();
  const double radius = options.neighbourhood * diag;
  const double proximity = options.proximity * diag;
  const Components comps = vertex_components(mesh);

  constexpr double kFieldShare = 0.7;
  const FieldResult field =
      compute_field(*heat, comps, options.field_samples, progress, kFieldShare);
  const Eigen::VectorXd& f = field.f;

  // Mean curvature for the concavity filter: L X is about 2 H n times the vertex area (L the
  // positive semi-definite cotan matrix, operators.h), so (L X)_i . n_i integrates 2 H over the
  // vertex's area. Boundary vertices are left out: there L X also holds the boundary's own
  // curvature, which says nothing about concavity.
  const Eigen::VectorXd area = lumped_mass_diagonal(mesh);
  const Adjacency adj = build_adjacency(mesh);
  const std::vector<char>& on_boundary = adj.on_boundary;
  const Eigen::VectorXd two_h_area =
      options.concavity_filter ? integrated_mean_curvature(mesh) : Eigen::VectorXd::Zero(nv);

  // The ball test of one vertex in one field: is v the largest within radius r, how far does it
  // stand above the ball's mean, and is the ball concave. Run only from 1-ring maxima (a ball
  // maximum is one), which are few.
  BallSearch ball(adj);
  struct BallTest {
    bool is_max = false;
    double prominence = 0.0;
    bool concave = false;
  };
  const auto ring_max = [&](const Eigen::VectorXd& g, int v) {
    for (int k = adj.offset[v]; k < adj.offset[v + 1]; ++k)
      if (!above(g, v, adj.neighbour[k])) return false;
    return true;
  };
  const auto ball_test = [&](const Eigen::VectorXd& g, int v) {
    BallTest t;
    double sum_ag = 0.0, sum_a = 0.0, sum_h = 0.0, sum_ha = 0.0;
    t.is_max = ball.run(v, radius, [&](int u) {
      if (u != v && above(g, u, v)) return false;
      sum_ag += area[u] * g[u];
      sum_a += area[u];
      if (!on_boundary[u]) {
        sum_h += two_h_area[u];
        sum_ha += area[u];
      }
      return true;
    });
    if (!t.is_max || !(sum_a > 0.0)) return BallTest{};
    t.prominence = (g[v] - sum_ag / sum_a) / radius;
    t.concave = options.concavity_filter && sum_ha > 0.0 &&
                0.5 * sum_h / sum_ha * radius < -options.concavity_threshold;
    return t;
  };

  // Candidates, first: maxima of f over their ball, prominent enough, not concave.
  std::vector<Candidate> candidates;
  std::vector<char> is_candidate(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (comps.of_vertex[v] < 0 || !ring_max(f, v)) continue;
    const BallTest t = ball_test(f, v);
    if (!t.is_max || t.prominence < options.max_val || t.concave) continue;
    candidates.push_back({v, t.prominence});
    is_candidate[v] = 1;
  }

  // Candidates, second: places where the ball maxima of at least two of the single-sample
  // distance fields meet. An averaged field can miss a blunt end that leans on a larger
  // protrusion (Spot's muzzle below its forehead: the average keeps rising to the forehead),
  // while the distance from a sample behind it still peaks there. One field alone also peaks on
  // its cut locus, which depends on where its sample is; two fields from different samples
  // rarely share such a spurious peak.
  const int num_samples = static_cast<int>(field.samples.cols());
  std::vector<std::uint64_t> peak_of(nv, 0);
  std::vector<double> peak_prominence(nv, 0.0);
  std::vector<int> peaks;
  for (int k = 0; k < num_samples; ++k) {
    progress.check_cancel();
    const Eigen::VectorXd g = field.samples.col(k);
    for (int v = 0; v < nv; ++v) {
      if (comps.of_vertex[v] < 0 || !std::isfinite(g[v]) || !ring_max(g, v)) continue;
      const BallTest t = ball_test(g, v);
      if (!t.is_max || t.prominence < options.max_val || t.concave) continue;
      if (peak_of[v] == 0) peaks.push_back(v);
      peak_of[v] |= std::uint64_t{1} << k;
      peak_prominence[v] = std::max(peak_prominence[v], t.prominence);
    }
  }
  std::sort(peaks.begin(), peaks.end());
  for (int v : peaks) {
    if (is_candidate[v]) continue;
    std::uint64_t votes = 0;
    ball.run(v, radius, [&](int u) {
      votes |= peak_of[u];
      return true;
    });
    if (std::popcount(votes) < 2) continue;
    candidates.push_back({v, peak_prominence[v]});
    is_candidate[v] = 1;
  }
  std::sort(candidates.begin(), candidates.end(),
            [&](const Candidate& a, const Candidate& b) { return above(f, a.vertex, b.vertex); });
  progress.report(kStage, 0.8);

  // Greedy acceptance by decreasing f. Distances to the accepted sites are brought up to date
  // lazily, one multi-source query for all sites accepted since the last one, and only when a
  // candidate is within `proximity` of one of them in space: geodesic distance is never shorter
  // than the straight line, so a candidate farther in space is farther on the surface too.
  LandmarkSet set;
  Eigen::VectorXd to_sites = Eigen::VectorXd::Constant(nv, kInf);
  std::vector<int> pending;
  const auto flush = [&]() {
    if (pending.empty()) return;
    progress.check_cancel();
    to_sites = to_sites.cwiseMin(heat->distance(std::span<const int>(pending)));
    pending.clear();
  };
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (static_cast<int>(set.sites.size()) >= options.max_count) break;
    const Candidate& cand = candidates[c];
    const bool near_pending = std::any_of(pending.begin(), pending.end(), [&](int p) {
      return (mesh.vertex(p) - mesh.vertex(cand.vertex)).norm() <= proximity;
    });
    if (near_pending) flush();
    if (!(to_sites[cand.vertex] > proximity)) continue;
    set.sites.push_back(make_landmark(mesh, cand.vertex, false, cand.prominence));
    pending.push_back(cand.vertex);
    progress.report(kStage, 0.8 + 0.15 * (c + 1) / candidates.size());
  }

  // Fill-ins for shapes without enough extremities: first the field's maximum in any component
  // without a site (largest component first), then the vertex farthest from all sites.
  if (static_cast<int>(set.sites.size()) < options.min_count) {
    std::vector<double> comp_area(comps.count, 0.0);
    std::vector<char> comp_has_site(comps.count, 0);
    for (int i = 0; i < nv; ++i)
      if (comps.of_vertex[i] >= 0) comp_area[comps.of_vertex[i]] += area[i];
    for (const Landmark& l : set.sites) comp_has_site[comps.of_vertex[l.vertex]] = 1;
    // The field's maximum, not the start: from a seed on the waist of an elongated blob the
    // farthest point can be across the waist rather than at an end.
    std::vector<int> top_of_field(comps.count, -1);
    for (int i = 0; i < nv; ++i) {
      const int c = comps.of_vertex[i];
      if (c >= 0 && (top_of_field[c] < 0 || above(f, i, top_of_field[c]))) top_of_field[c] = i;
    }
    std::vector<int> order(comps.count);
    for (int c = 0; c < comps.count; ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return comp_area[a] > comp_area[b]; });
    while (static_cast<int>(set.sites.size()) < options.min_count) {
      int pick = -1;
      for (int c : order) {
        if (!comp_has_site[c]) {
          pick = top_of_field[c];
          comp_has_site[c] = 1;
          break;
        }
      }
      if (pick < 0) {
        flush();
        for (int i = 0; i < nv; ++i) {
          if (comps.of_vertex[i] < 0 || !std::isfinite(to_sites[i])) continue;
          if (pick < 0 || above(to_sites, i, pick)) pick = i;
        }
        if (pick < 0 || !(to_sites[pick] > 0.0)) break;  // every vertex is already a site
      }
      set.sites.push_back(make_landmark(mesh, pick, false, 0.0));
      pending.push_back(pick);
    }
  }
  progress.report(kStage, 1.0);
  return set;
}

LandmarkSet add_site(LandmarkSet set, const TriMesh& mesh, const Vec3& point,
                     const ClosestPointQuery* query) {
  if (!point.allFinite()) throw OptionError("a landmark site to add must have finite coordinates");
  if (mesh.num_faces() == 0)
    throw InputError("working mesh", "has no faces: a site cannot be snapped to it");
  std::optional<ClosestPointQuery> own_query;
  if (query == nullptr) {
    own_query.emplace(mesh);
    query = &*own_query;
  }
  const SurfacePoint sp = query->closest(point);
  const Vec3 on_surface = position(mesh, sp);
  int best = -1;
  double best_d2 = kInf;
  for (int k = 0; k < 3; ++k) {
    const int v = mesh.F(sp.face, k);
    const double d2 = (mesh.vertex(v) - on_surface).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && v < best)) {
      best_d2 = d2;
      best = v;
    }
  }
  return add_site_at_vertex(std::move(set), mesh, best);
}

LandmarkSet add_site_at_vertex(LandmarkSet set, const TriMesh& mesh, int vertex) {
  if (vertex < 0 || vertex >= mesh.num_vertices())
    throw OptionError("vertex " + std::to_string(vertex) + " is not a vertex of the mesh (0-" +
                      std::to_string(mesh.num_vertices() - 1) + ")");
  if (!has_vertex(set, vertex)) set.sites.push_back(make_landmark(mesh, vertex, true, 0.0));
  return set;
}

LandmarkSet remove_site(LandmarkSet set, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= set.sites.size())
    throw OptionError(out_of_range_message(index, set.sites.size()));
  set.sites.erase(set.sites.begin() + index);
  return set;
}

LandmarkSet apply_edits(LandmarkSet set, const TriMesh& mesh, const LandmarkEdits& edits) {
  std::vector<int> remove = edits.remove;
  for (int index : remove)
    if (index < 0 || static_cast<std::size_t>(index) >= set.sites.size())
      throw OptionError(out_of_range_message(index, set.sites.size()));
  std::sort(remove.begin(), remove.end());
  const auto dup = std::adjacent_find(remove.begin(), remove.end());
  if (dup != remove.end())
    throw OptionError("site index " + std::to_string(*dup) + " is removed twice");
  for (auto it = remove.rbegin(); it != remove.rend(); ++it)
    set.sites.erase(set.sites.begin() + *it);
  if (!edits.add.empty()) {
    const ClosestPointQuery query(mesh);
    for (const Vec3& p : edits.add) set = add_site(std::move(set), mesh, p, &query);
  }
  return set;
}

}  // namespace ws
