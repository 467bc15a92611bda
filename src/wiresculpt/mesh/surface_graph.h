// The mesh's vertices and edges as a weighted graph (edge lengths), the one graph every stage
// walks: landmark balls, site edges, warped shortest paths.
#pragma once

#include <span>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

// Undirected vertex graph in compressed (CSR) form, neighbours sorted by index.
class SurfaceGraph {
 public:
  explicit SurfaceGraph(const TriMesh& mesh);

  int num_vertices() const { return static_cast<int>(offsets_.size()) - 1; }
  std::span<const int> neighbors(int v) const {
    return {neighbors_.data() + offsets_[v], neighbors_.data() + offsets_[v + 1]};
  }
  std::span<const double> lengths(int v) const {
    return {lengths_.data() + offsets_[v], lengths_.data() + offsets_[v + 1]};
  }
  // Length of edge (a, b); -1 when a and b are not adjacent.
  double edge_length(int a, int b) const;

 private:
  std::vector<int> offsets_;
  std::vector<int> neighbors_;
  std::vector<double> lengths_;
};

}  // namespace ws
