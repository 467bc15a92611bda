#include "wiresculpt/mesh/clustering.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/union_find.h"
#include "wiresculpt/mesh/creases.h"

namespace ws {

namespace {

// Vertices on a boundary, a non-manifold edge or a crease (mesh/creases.h): they are not
// clustered. `noisy` is set as the crease test found the mesh.
std::vector<char> pinned_vertices(const TriMesh& mesh, const EdgeTopology& topo,
                                  const ClusterOptions& options, bool& noisy) {
  const Creases creases = crease_edges(mesh, topo, {options.feature_angle, options.crease_scale});
  noisy = creases.noisy;
  std::vector<char> pinned(static_cast<std::size_t>(mesh.num_vertices()), 0);
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (topo.edge_face_count[e] != 2 || creases.edge[e])
      pinned[topo.edges[e][0]] = pinned[topo.edges[e][1]] = 1;
  }
  return pinned;
}

// The vertices where `mesh` is not a consistently oriented manifold: around each vertex the
// corners' (next, previous) neighbour pairs must chain into one fan (one path or one cycle), each
// neighbour at most once as next and once as previous. That rules out edges with more than two
// faces, edges two faces run along in the same direction, and vertices where fans touch.
std::vector<int> defective_vertices(const TriMesh& mesh) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<int> offset(static_cast<std::size_t>(nv) + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++offset[mesh.F(f, k) + 1];
  for (int v = 0; v < nv; ++v) offset[v + 1] += offset[v];
  std::vector<std::array<int, 2>> corner(static_cast<std::size_t>(offset[nv]));
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      corner[fill[mesh.F(f, k)]++] = {mesh.F(f, (k + 1) % 3), mesh.F(f, (k + 2) % 3)};
  std::vector<int> bad;
  for (int v = 0; v < nv; ++v) {
    const auto first = corner.begin() + offset[v], last = corner.begin() + offset[v + 1];
    const auto d = static_cast<int>(last - first);
    if (d == 0) {
      bad.push_back(v);
      continue;
    }
    bool ok = true;
    for (auto i = first; i != last && ok; ++i)
      for (auto j = i + 1; j != last && ok; ++j) ok = (*i)[0] != (*j)[0] && (*i)[1] != (*j)[1];
    if (ok) {
      // Walk next -> previous from a corner whose next is nobody's previous (the start of an open
      // fan), else from any (a closed fan); a single fan is walked whole.
      auto start = first;
      for (auto i = first; i != last; ++i) {
        bool is_previous = false;
        for (auto j = first; j != last; ++j) is_previous |= (*j)[1] == (*i)[0];
        if (!is_previous) {
          start = i;
          break;
        }
      }
      int walked = 1;
      for (auto at = start;;) {
        auto next = last;
        for (auto j = first; j != last; ++j)
          if ((*j)[0] == (*at)[1]) next = j;
        if (next == last || next == start) break;
        at = next;
        if (++walked > d) break;
      }
      ok = walked == d;
    }
    if (!ok) bad.push_back(v);
  }
  return bad;
}

bool same_topology(const MeshTopology& a, const MeshTopology& b) {
  return a.components == b.components && a.boundary_loops == b.boundary_loops &&
         a.euler_characteristic == b.euler_characteristic;
}

// One clustering of `mesh` with the vertices in `pinned` left alone: the result, and for every
// input vertex the result's vertex it became (-1 where all its faces collapsed).
struct Clustered {
  TriMesh mesh;
  std::vector<int> vertex_of;
};

Clustered cluster_once(const TriMesh& mesh, const EdgeTopology& topo,
                       const std::vector<std::uint64_t>& key, const std::vector<char>& pinned) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  // Clusters: vertices of one cell joined by edges inside it.
  UnionFind sets(nv);
  for (int e = 0; e < topo.num_edges(); ++e) {
    const auto [a, b] = topo.edges[e];
    if (!pinned[a] && !pinned[b] && key[a] == key[b]) sets.unite(a, b);
  }
  // Cluster ids in order of their smallest vertex (the union-find's representative), so the
  // result's vertex order follows the input's.
  std::vector<int> cluster(static_cast<std::size_t>(nv), -1);
  int nc = 0;
  for (int v = 0; v < nv; ++v) {
    const int r = sets.find(v);
    cluster[v] = r == v ? nc++ : cluster[r];
  }

  // Each cluster's mean, then the member nearest to it.
  Eigen::MatrixX3d mean = Eigen::MatrixX3d::Zero(nc, 3);
  std::vector<int> count(static_cast<std::size_t>(nc), 0);
  for (int v = 0; v < nv; ++v) {
    mean.row(cluster[v]) += mesh.V.row(v);
    ++count[cluster[v]];
  }
  for (int c = 0; c < nc; ++c) mean.row(c) /= count[c];
  std::vector<int> member(static_cast<std::size_t>(nc), -1);
  std::vector<double> best(static_cast<std::size_t>(nc), 0.0);
  for (int v = 0; v < nv; ++v) {
    const int c = cluster[v];
    const double d = (mesh.V.row(v) - mean.row(c)).squaredNorm();
    if (member[c] < 0 || d < best[c]) {
      member[c] = v;
      best[c] = d;
    }
  }

  // Faces between three different clusters; several input faces often map to the same three, and
  // one copy is kept.
  std::vector<std::array<int, 3>> faces;
  faces.reserve(static_cast<std::size_t>(nf) / 4);
  for (int f = 0; f < nf; ++f) {
    std::array<int, 3> t{cluster[mesh.F(f, 0)], cluster[mesh.F(f, 1)], cluster[mesh.F(f, 2)]};
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    faces.push_back(t);
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  // Clusters left without a face (all of theirs collapsed) are dropped.
  std::vector<int> index(static_cast<std::size_t>(nc), -1);
  for (const auto& t : faces)
    for (int c : t) index[c] = 0;
  int n_out = 0;
  for (int c = 0; c < nc; ++c)
    if (index[c] == 0) index[c] = n_out++;

  Clustered out;
  out.mesh.V.resize(n_out, 3);
  for (int c = 0; c < nc; ++c)
    if (index[c] >= 0) out.mesh.V.row(index[c]) = mesh.V.row(member[c]);
  out.mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) out.mesh.F(static_cast<Eigen::Index>(f), k) = index[faces[f][k]];
  out.vertex_of.resize(static_cast<std::size_t>(nv));
  for (int v = 0; v < nv; ++v) out.vertex_of[v] = index[cluster[v]];
  return out;
}

// Rounds of clustering: where a round leaves the result non-manifold, the clusters there are
// clustered again in finer cells (up to kMaxLevel halvings, then split into their input
// vertices), and the next round tries again.
constexpr int kMaxLevel = 3;
constexpr int kMaxRounds = kMaxLevel + 4;
// Rounds of neighbour averaging before the cells are chosen.
constexpr int kKeySmoothing = 2;

}  // namespace

std::optional<ClusteredMesh> cluster_vertices(const TriMesh& mesh, const ClusterOptions& options) {
  if (!(options.cell > 0.0) || !std::isfinite(options.cell))
    throw OptionError("clustering: the cell size must be positive");
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (nf == 0) return std::nullopt;
  const EdgeTopology topo(mesh);
  bool noisy = false;
  const std::vector<char> feature = pinned_vertices(mesh, topo, options, noisy);
  std::vector<char> pinned = feature;

  // The cell of every vertex, as one 64-bit key: its level (the cell halved that many times) and
  // 20 bits per axis of its cell at that level.
  const BoundingBox box = bounding_box(mesh.V);
  const double finest = options.cell / (1 << kMaxLevel);
  if (((box.extent() / finest).array() + 1.0).maxCoeff() >= static_cast<double>(1 << 20))
    return std::nullopt;
  // On a noisy mesh, cells are chosen by the positions after a few rounds of neighbour
  // averaging, so the noise does not scatter the vertices of one patch of surface over
  // neighbouring cells (which leaves many clusters non-manifold, to be clustered finer).
  Eigen::MatrixX3d placed = mesh.V;
  if (noisy) {
    Eigen::MatrixX3d sum(nv, 3);
    std::vector<int> degree(static_cast<std::size_t>(nv));
    for (int r = 0; r < kKeySmoothing; ++r) {
      sum.setZero();
      std::fill(degree.begin(), degree.end(), 0);
      for (const auto& [a, b] : topo.edges) {
        sum.row(a) += placed.row(b);
        sum.row(b) += placed.row(a);
        ++degree[a];
        ++degree[b];
      }
      for (int v = 0; v < nv; ++v)
        if (!pinned[v] && degree[v] > 0) placed.row(v) = sum.row(v) / degree[v];
    }
  }
  std::vector<int> level(static_cast<std::size_t>(nv), 0);
  std::vector<std::uint64_t> key(static_cast<std::size_t>(nv));
  auto set_key = [&](int v) {
    const double cell = options.cell / (1 << level[v]);
    const Vec3 c = ((Vec3(placed.row(v)) - box.min) / cell).array().floor();
    key[v] = static_cast<std::uint64_t>(c[0]) | static_cast<std::uint64_t>(c[1]) << 20 |
             static_cast<std::uint64_t>(c[2]) << 40 | static_cast<std::uint64_t>(level[v]) << 60;
  };
  for (int v = 0; v < nv; ++v) set_key(v);

  const MeshTopology input_topology = mesh_topology(mesh, topo);
  for (int round = 0; round < kMaxRounds; ++round) {
    Clustered c = cluster_once(mesh, topo, key, pinned);
    const std::vector<int> bad = defective_vertices(c.mesh);
    if (bad.empty()) {
      if (!same_topology(mesh_topology(c.mesh), input_topology)) return std::nullopt;
      ClusteredMesh out{std::move(c.mesh), {}, noisy};
      out.on_feature.assign(static_cast<std::size_t>(out.mesh.num_vertices()), 0);
      for (int v = 0; v < nv; ++v)
        if (feature[v] && c.vertex_of[v] >= 0) out.on_feature[c.vertex_of[v]] = 1;
      return out;
    }
    // The clusters of defective vertices are clustered again in cells half as wide, and after
    // kMaxLevel halvings kept as the input's vertices.
    std::vector<char> undo(static_cast<std::size_t>(c.mesh.num_vertices()), 0);
    for (int v : bad) undo[v] = 1;
    for (int v = 0; v < nv; ++v) {
      if (pinned[v] || (c.vertex_of[v] >= 0 && !undo[c.vertex_of[v]])) continue;
      if (c.vertex_of[v] < 0 || level[v] == kMaxLevel) {
        pinned[v] = 1;
      } else {
        ++level[v];
        set_key(v);
      }
    }
  }
  return std::nullopt;
}

}  // namespace ws
