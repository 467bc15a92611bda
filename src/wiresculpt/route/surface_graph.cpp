#include "wiresculpt/route/surface_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_set>

namespace ws {

ShortestPathTree warped_dijkstra(const SurfaceGraph& graph, std::span<const int> sources,
                                 const Warp& warp, std::span<const int> target_of, int stop_after,
                                 std::span<const char> blocked) {
  const int n = graph.num_vertices();
  ShortestPathTree tree;
  tree.distance.assign(n, std::numeric_limits<double>::infinity());
  tree.parent.assign(n, -1);
  std::vector<char> done(n, 0);
  using Item = std::pair<double, int>;  // (distance, vertex): ties by smaller vertex index
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int s : sources) {
    if (tree.distance[s] == 0.0) continue;
    tree.distance[s] = 0.0;
    queue.emplace(0.0, s);
  }
  std::unordered_set<int> group_seen;
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (done[v]) continue;
    done[v] = 1;
    if (!target_of.empty() && target_of[v] >= 0 && !group_seen.contains(target_of[v])) {
      group_seen.insert(target_of[v]);
      tree.settled_targets.push_back(v);
      if (stop_after > 0 && static_cast<int>(tree.settled_targets.size()) >= stop_after) break;
    }
    const auto nb = graph.neighbors(v);
    const auto len = graph.lengths(v);
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const int u = nb[k];
      if (done[u] || (!blocked.empty() && blocked[u])) continue;
      const double du = d + warp.length(v, u, len[k]);
      if (du < tree.distance[u]) {
        tree.distance[u] = du;
        tree.parent[u] = v;
        queue.emplace(du, u);
      }
    }
  }
  return tree;
}

std::vector<int> trace_path(const ShortestPathTree& tree, int target) {
  std::vector<int> path;
  if (!std::isfinite(tree.distance[target])) return path;
  for (int v = target; v >= 0; v = tree.parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace ws
