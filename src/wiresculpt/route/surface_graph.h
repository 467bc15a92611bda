// Shortest paths on the warped surface (docs/method.md §5-6) over the mesh's SurfaceGraph: edge ij
// has length l_ij on the surface and (w_i + w_j) / (w*_i + w*_j) * l_ij on the warped surface, with
// w the attraction and w* the repulsion weights per vertex.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "wiresculpt/mesh/surface_graph.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

// Per-vertex weights for the warped lengths. An empty repulsion vector means w* = 1 everywhere
// (attraction alone: (w_i + w_j) / 2 * l_ij); an empty attraction vector means w = 1.
struct Warp {
  const Eigen::VectorXd* attraction = nullptr;
  const Eigen::VectorXd* repulsion = nullptr;
  double length(int i, int j, double l) const {
    const double wi = attraction ? (*attraction)[i] : 1.0, wj = attraction ? (*attraction)[j] : 1.0;
    const double si = repulsion ? (*repulsion)[i] : 1.0, sj = repulsion ? (*repulsion)[j] : 1.0;
    return (wi + wj) / (si + sj) * l;
  }
};

struct ShortestPathTree {
  std::vector<double> distance;  // warped distance from the nearest source; +inf if not reached
  std::vector<int> parent;       // previous vertex on the shortest path; -1 at sources/unreached
  std::vector<int> settled_targets;  // first vertex reached of each target group, in order
};

// Dijkstra from `sources` on the warped lengths. `target_of[v]` >= 0 marks v as a target of
// group target_of[v] (several vertices may share a group: both ends of a site edge). The first
// vertex settled of each group is appended to settled_targets, and the search stops once
// `stop_after` groups are reached (0 = never stop early). Vertices in `blocked` (may be empty)
// are never entered. Deterministic: ties are broken by vertex index.
ShortestPathTree warped_dijkstra(const SurfaceGraph& graph, std::span<const int> sources,
                                 const Warp& warp, std::span<const int> target_of = {},
                                 int stop_after = 0, std::span<const char> blocked = {});

// The vertices of the shortest path from a source to `target`, source first. Empty if unreached.
std::vector<int> trace_path(const ShortestPathTree& tree, int target);

}  // namespace ws
