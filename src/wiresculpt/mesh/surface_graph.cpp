#include "wiresculpt/mesh/surface_graph.h"

#include <algorithm>

namespace ws {

SurfaceGraph::SurfaceGraph(const TriMesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<std::vector<int>> adj(n);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      adj[a].push_back(b);
      adj[b].push_back(a);
    }
  offsets_.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) {
    std::sort(adj[v].begin(), adj[v].end());
    adj[v].erase(std::unique(adj[v].begin(), adj[v].end()), adj[v].end());
    offsets_[v + 1] = offsets_[v] + static_cast<int>(adj[v].size());
  }
  neighbors_.reserve(offsets_[n]);
  lengths_.reserve(offsets_[n]);
  for (int v = 0; v < n; ++v)
    for (int u : adj[v]) {
      neighbors_.push_back(u);
      lengths_.push_back((mesh.vertex(v) - mesh.vertex(u)).norm());
    }
}

double SurfaceGraph::edge_length(int a, int b) const {
  const auto nb = neighbors(a);
  const auto it = std::lower_bound(nb.begin(), nb.end(), b);
  if (it == nb.end() || *it != b) return -1.0;
  return lengths(a)[it - nb.begin()];
}

}  // namespace ws
