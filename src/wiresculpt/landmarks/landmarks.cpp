#include "wiresculpt/landmarks/landmarks.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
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
#include "wiresculpt/mesh/surface_graph.h"

namespace ws {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::string_view kStage = "landmarks";
// A ball maximum of a field that does not fall away on every side (a ridge of the field) still
// counts as an extremity when the surface within the ball turns by at least this share of a full
// cap (Gaussian curvature integrated over the ball, divided by 2 pi): a thin leg's rounded end
// turns by about 1, a box corner by 1/4, a nose or a flat ear at the default neighbourhood by
// 0.1-0.4, while a torus's outer equator turns by 0.04 and a sphere by 0.015.
constexpr double kCapTurning = 0.1;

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

// Boundary vertices (on an edge with one face): their cotan Laplacian also holds the boundary's
// own curvature, which says nothing about concavity.
std::vector<char> boundary_vertices(const TriMesh& mesh) {
  const EdgeTopology topo(mesh);
  std::vector<char> on_boundary(mesh.num_vertices(), 0);
  for (int e = 0; e < topo.num_edges(); ++e)
    if (topo.is_boundary_edge(e)) on_boundary[topo.edges[e][0]] = on_boundary[topo.edges[e][1]] = 1;
  return on_boundary;
}

// The angle defect 2 pi - (sum of the corner angles) per vertex: the Gaussian curvature
// integrated over the vertex's area (Gauss-Bonnet). 0 on boundary vertices, whose defect holds
// the boundary's own turning.
Eigen::VectorXd angle_defects(const TriMesh& mesh, const std::vector<char>& on_boundary) {
  Eigen::VectorXd defect = Eigen::VectorXd::Constant(mesh.num_vertices(), 2.0 * std::numbers::pi);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = mesh.vertex(mesh.F(f, k));
      const Vec3 a = mesh.vertex(mesh.F(f, (k + 1) % 3)) - p;
      const Vec3 b = mesh.vertex(mesh.F(f, (k + 2) % 3)) - p;
      defect[mesh.F(f, k)] -= std::atan2(a.cross(b).norm(), a.dot(b));
    }
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (on_boundary[i]) defect[i] = 0.0;
  return defect;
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
  explicit BallSearch(const SurfaceGraph& graph)
      : graph_(graph), dist_(graph.num_vertices(), kInf) {}

  // Visits the ball in order of distance: `visit(u, on_rim)`, on_rim when u has a neighbour
  // outside the ball. `visit` returning false stops early (run returns false).
  template <class Visit>
  bool run(int centre, double radius, Visit&& visit) {
    for (int u : touched_) dist_[u] = kInf;
    touched_.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist_[centre] = 0.0;
    touched_.push_back(centre);
    queue.emplace(0.0, centre);
    while (!queue.empty()) {
      const auto [d, u] = queue.top();
      queue.pop();
      if (d > dist_[u]) continue;
      const auto nb = graph_.neighbors(u);
      const auto len = graph_.lengths(u);
      bool on_rim = false;
      for (std::size_t k = 0; k < nb.size(); ++k) on_rim = on_rim || d + len[k] > radius;
      if (!visit(u, on_rim)) return false;
      for (std::size_t k = 0; k < nb.size(); ++k) {
        const int w = nb[k];
        const double dw = d + len[k];
        if (dw <= radius && dw < dist_[w]) {
          if (dist_[w] == kInf) touched_.push_back(w);
          dist_[w] = dw;
          queue.emplace(dw, w);
        }
      }
    }
    return true;
  }

 private:
  const SurfaceGraph& graph_;
  std::vector<double> dist_;
  std::vector<int> touched_;
};

// A candidate site. Candidates are accepted tier by tier, the most certain first: the maxima of
// f that fall away on every side (by decreasing f), then the blunt ends the sample fields agree
// on (by decreasing number of agreeing fields, then f), last the maxima of f that only their
// curved cap tells from a ridge (by decreasing f). A weak maximum on a head (a forehead between
// the ears) then no longer takes the place of the blunt snout beside it.
struct Candidate {
  int vertex = -1;
  double prominence = 0.0;
  int tier = 0;   // 0, 1, 2 as above
  int votes = 0;  // tier 1: the sample fields that peak within its ball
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

// The detection steps after the field (docs/method.md §4), sharing the mesh's graph, areas and
// curvature and the distances to the sites accepted so far.
class Detector {
 public:
  Detector(const TriMesh& mesh, const HeatGeodesics& heat, const Components& comps,
           const LandmarkOptions& options, const Progress& progress)
      : mesh_(mesh),
        heat_(heat),
        comps_(comps),
        options_(options),
        progress_(progress),
        graph_(mesh),
        ball_(graph_),
        area_(lumped_mass_diagonal(mesh)),
        on_boundary_(boundary_vertices(mesh)),
        defect_(angle_defects(mesh, on_boundary_)),
        radius_(options.neighbourhood * bounding_box(mesh.V).diagonal()),
        proximity_(options.proximity * bounding_box(mesh.V).diagonal()),
        to_sites_(Eigen::VectorXd::Constant(mesh.num_vertices(), kInf)) {
    // Mean curvature for the concavity filter: L X is about 2 H n times the vertex area (L the
    // positive semi-definite cotan matrix, operators.h), so (L X)_i . n_i integrates 2 H over
    // the vertex's area.
    two_h_area_ = options.concavity_filter ? integrated_mean_curvature(mesh)
                                           : Eigen::VectorXd::Zero(mesh.num_vertices());
  }

  // Candidates, first kind: maxima of f over their ball that stand out (stands_out). Every
  // ball maximum, standing out or not, is remembered: the second kind leaves those places to
  // this test.
  std::vector<Candidate> field_maxima(const Eigen::VectorXd& f) {
    std::vector<Candidate> candidates;
    for (int v = 0; v < mesh_.num_vertices(); ++v) {
      if (comps_.of_vertex[v] < 0 || !ring_max(f, v)) continue;
      const BallTest t = ball_test(f, v);
      if (!t.is_max) continue;
      field_ball_maxima_.push_back(v);
      if (stands_out(t))
        candidates.push_back({v, t.prominence, t.rim_drop >= options_.max_val ? 0 : 2});
    }
    return candidates;
  }

  // Candidates, second kind: blunt ends that lean on a larger protrusion. The averaged field can
  // miss them (Spot's muzzle below its forehead: the average keeps rising to the forehead), while
  // the distance from a sample behind such an end still peaks on it. A candidate is a vertex
  // that stands out in one single-sample field while another sample's field also stands out
  // within its ball: one field alone also peaks on its cut locus, which moves with the sample;
  // two fields from different samples rarely share such a peak. Peaks within r of a ball
  // maximum of f are left out: there the first kind's test has decided (on a torus's outer
  // equator the farthest points of two symmetric samples can meet on a ripple of f).
  void add_sample_peaks(const FieldResult& field, std::vector<Candidate>& candidates) {
    const SamplePeaks peaks = sample_peaks(field);
    std::vector<std::uint64_t> fields_at(mesh_.num_vertices(), 0);
    for (std::size_t i = 0; i < peaks.vertex.size(); ++i)
      fields_at[peaks.vertex[i]] = peaks.fields[i];
    std::vector<char> is_candidate(mesh_.num_vertices(), 0);
    for (const Candidate& c : candidates) is_candidate[c.vertex] = 1;
    for (std::size_t i = 0; i < peaks.vertex.size(); ++i) {
      const int v = peaks.vertex[i];
      if (is_candidate[v]) continue;
      std::uint64_t votes = 0;
      ball_.run(v, radius_, [&](int u, bool) {
        votes |= fields_at[u];
        return true;
      });
      if (std::popcount(votes) < 2) continue;
      candidates.push_back({v, peaks.prominence[i], 1, std::popcount(votes)});
      is_candidate[v] = 1;
    }
  }

  // Greedy acceptance tier by tier (see Candidate), each candidate when it is farther than
  // `proximity` from the sites accepted before it, up to max_count.
  LandmarkSet accept(std::vector<Candidate> candidates, const Eigen::VectorXd& f) {
    std::sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
      if (a.tier != b.tier) return a.tier < b.tier;
      if (a.votes != b.votes) return a.votes > b.votes;
      return above(f, a.vertex, b.vertex);
    });
    LandmarkSet set;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (static_cast<int>(set.sites.size()) >= options_.max_count) break;
      const Candidate& cand = candidates[c];
      if (!(distance_to_sites(cand.vertex) > proximity_)) continue;
      set.sites.push_back(make_landmark(mesh_, cand.vertex, false, cand.prominence));
      pending_.push_back(cand.vertex);
      progress_.report(kStage, 0.8 + 0.15 * (c + 1) / candidates.size());
    }
    return set;
  }

  // Fill-ins for shapes without enough extremities: first the field's maximum in any component
  // without a site (largest component first), then the vertex farthest from all sites.
  void fill_in(const Eigen::VectorXd& f, LandmarkSet& set) {
    if (static_cast<int>(set.sites.size()) >= options_.min_count) return;
    std::vector<char> comp_has_site(comps_.count, 0);
    for (const Landmark& l : set.sites) comp_has_site[comps_.of_vertex[l.vertex]] = 1;
    const std::vector<int> tops = field_top_by_component_area(f);
    std::size_t next_top = 0;
    while (static_cast<int>(set.sites.size()) < options_.min_count) {
      int pick = -1;
      for (; next_top < tops.size() && pick < 0; ++next_top) {
        const int c = comps_.of_vertex[tops[next_top]];
        if (!comp_has_site[c]) pick = tops[next_top];
        comp_has_site[c] = 1;
      }
      if (pick < 0) pick = farthest_from_sites();
      if (pick < 0) break;  // every vertex is already a site
      set.sites.push_back(make_landmark(mesh_, pick, false, 0.0));
      pending_.push_back(pick);
    }
  }

 private:
  // The vertices that stand out in at least one single-sample field (sorted), the fields they
  // stand out in (bit k for sample k) and their largest prominence.
  struct SamplePeaks {
    std::vector<int> vertex;
    std::vector<std::uint64_t> fields;
    std::vector<double> prominence;
  };

  SamplePeaks sample_peaks(const FieldResult& field) {
    const int nv = mesh_.num_vertices();
    std::vector<char> near_field_max(nv, 0);
    for (int m : field_ball_maxima_)
      ball_.run(m, radius_, [&](int u, bool) {
        near_field_max[u] = 1;
        return true;
      });
    std::vector<std::uint64_t> fields(nv, 0);
    std::vector<double> prominence(nv, 0.0);
    for (int k = 0; k < static_cast<int>(field.samples.cols()); ++k) {
      progress_.check_cancel();
      const Eigen::VectorXd g = field.samples.col(k);
      for (int v = 0; v < nv; ++v) {
        if (comps_.of_vertex[v] < 0 || near_field_max[v] || !std::isfinite(g[v]) || !ring_max(g, v))
          continue;
        const BallTest t = ball_test(g, v);
        if (!stands_out(t)) continue;
        fields[v] |= std::uint64_t{1} << k;
        prominence[v] = std::max(prominence[v], t.prominence);
      }
    }
    SamplePeaks peaks;
    for (int v = 0; v < nv; ++v)
      if (fields[v] != 0) {
        peaks.vertex.push_back(v);
        peaks.fields.push_back(fields[v]);
        peaks.prominence.push_back(prominence[v]);
      }
    return peaks;
  }

  struct BallTest {
    bool is_max = false;
    double prominence = 0.0;  // (g(v) - ball mean) / r
    double rim_drop = 0.0;    // (g(v) - highest g on the ball's rim) / r
    double turning = 0.0;     // Gaussian curvature integrated over the ball / 2 pi
    bool concave = false;
  };

  // A ball maximum is a 1-ring maximum: this cheap test comes first.
  bool ring_max(const Eigen::VectorXd& g, int v) const {
    for (int u : graph_.neighbors(v))
      if (!above(g, v, u)) return false;
    return true;
  }

  // The ball test of one vertex in one field: is v the largest within radius r, how far does it
  // stand above the ball's mean and above the highest point of the ball's rim, and is the ball
  // concave.
  BallTest ball_test(const Eigen::VectorXd& g, int v) {
    BallTest t;
    double sum_ag = 0.0, sum_a = 0.0, sum_h = 0.0, sum_ha = 0.0, rim_max = -kInf, sum_k = 0.0;
    t.is_max = ball_.run(v, radius_, [&](int u, bool on_rim) {
      if (u != v && above(g, u, v)) return false;
      sum_ag += area_[u] * g[u];
      sum_a += area_[u];
      if (on_rim) rim_max = std::max(rim_max, g[u]);
      sum_k += defect_[u];
      if (!on_boundary_[u]) {
        sum_h += two_h_area_[u];
        sum_ha += area_[u];
      }
      return true;
    });
    if (!t.is_max || !(sum_a > 0.0)) return BallTest{};
    t.prominence = (g[v] - sum_ag / sum_a) / radius_;
    // A ball with no rim holds the whole component: its maximum stands above everything.
    t.rim_drop = rim_max == -kInf ? t.prominence : (g[v] - rim_max) / radius_;
    t.turning = sum_k / (2.0 * std::numbers::pi);
    t.concave = options_.concavity_filter && sum_ha > 0.0 &&
                0.5 * sum_h / sum_ha * radius_ < -options_.concavity_threshold;
    return t;
  }

  // A ball maximum that stands out: above the ball's mean by max_val * r ("MaxVal"), not
  // concave, and not on a ridge of the field: either the ball's whole rim lies max_val * r below
  // it, or the surface in the ball is curved as a cap (kCapTurning). On a ridge (a torus's outer
  // equator, a bar's top) the field falls away across the ridge but hardly along it, so the
  // mean test alone passes the ripples that the field's finite samples leave along it.
  bool stands_out(const BallTest& t) const {
    if (!t.is_max || t.prominence < options_.max_val || t.concave) return false;
    return t.rim_drop >= options_.max_val || t.turning >= kCapTurning;
  }

  // Geodesic distance from v to the nearest accepted site. The distances are brought up to
  // date lazily, one multi-source query for all sites accepted since the last one, and only when
  // v is within `proximity` of one of them in space: geodesic distance is never shorter than
  // the straight line, so a candidate farther in space is farther on the surface too.
  double distance_to_sites(int v) {
    const bool near_pending = std::any_of(pending_.begin(), pending_.end(), [&](int p) {
      return (mesh_.vertex(p) - mesh_.vertex(v)).norm() <= proximity_;
    });
    if (near_pending) flush();
    return to_sites_[v];
  }

  void flush() {
    if (pending_.empty()) return;
    progress_.check_cancel();
    to_sites_ = to_sites_.cwiseMin(heat_.distance(std::span<const int>(pending_)));
    pending_.clear();
  }

  // The field's maximum of each component, largest component (by area) first. The field's
  // maximum, not the start: from a seed on the waist of an elongated blob the farthest point can
  // be across the waist rather than at an end.
  std::vector<int> field_top_by_component_area(const Eigen::VectorXd& f) const {
    std::vector<double> comp_area(comps_.count, 0.0);
    std::vector<int> top(comps_.count, -1);
    for (int i = 0; i < mesh_.num_vertices(); ++i) {
      const int c = comps_.of_vertex[i];
      if (c < 0) continue;
      comp_area[c] += area_[i];
      if (top[c] < 0 || above(f, i, top[c])) top[c] = i;
    }
    std::vector<int> order(comps_.count);
    for (int c = 0; c < comps_.count; ++c) order[c] = c;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return comp_area[a] > comp_area[b]; });
    std::vector<int> tops;
    for (int c : order) tops.push_back(top[c]);
    return tops;
  }

  // The vertex farthest from every site so far; -1 when every vertex is a site.
  int farthest_from_sites() {
    flush();
    int pick = -1;
    for (int i = 0; i < mesh_.num_vertices(); ++i) {
      if (comps_.of_vertex[i] < 0 || !std::isfinite(to_sites_[i])) continue;
      if (pick < 0 || above(to_sites_, i, pick)) pick = i;
    }
    return pick >= 0 && to_sites_[pick] > 0.0 ? pick : -1;
  }

  const TriMesh& mesh_;
  const HeatGeodesics& heat_;
  const Components& comps_;
  const LandmarkOptions& options_;
  const Progress& progress_;
  const SurfaceGraph graph_;
  BallSearch ball_;
  const Eigen::VectorXd area_;
  const std::vector<char> on_boundary_;
  const Eigen::VectorXd defect_;
  std::vector<int> field_ball_maxima_;  // every ball maximum of f, standing out or not
  Eigen::VectorXd two_h_area_;
  const double radius_, proximity_;
  Eigen::VectorXd to_sites_;  // geodesic distance to the sites accepted before `pending_`
  std::vector<int> pending_;  // sites accepted since the last distance query
};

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

  const Components comps = vertex_components(mesh);
  constexpr double kFieldShare = 0.7;
  const FieldResult field =
      compute_field(*heat, comps, options.field_samples, progress, kFieldShare);
  Detector detector(mesh, *heat, comps, options, progress);
  std::vector<Candidate> candidates = detector.field_maxima(field.f);
  detector.add_sample_peaks(field, candidates);
  progress.report(kStage, 0.8);
  LandmarkSet set = detector.accept(std::move(candidates), field.f);
  detector.fill_in(field.f, set);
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
