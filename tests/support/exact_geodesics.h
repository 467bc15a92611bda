// Exact polyhedral geodesic distances, the reference the heat-method tests compare against.
// Computed with CGAL's Surface_mesh_shortest_path (Xin and Wang, "Improving Chen and Han's
// algorithm on the discrete geodesic problem", ACM TOG 28(4), 2009); CGAL stays in the .cpp.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws::test {

// #V exact shortest-path lengths over the surface from `source_vertex` to every vertex, in mesh
// units (+infinity for vertices not connected to the source). The mesh must be an oriented
// 2-manifold (with or without boundary); throws std::runtime_error otherwise. Cost grows
// roughly quadratically with #V: keep to meshes of up to a few 10k vertices.
Eigen::VectorXd exact_geodesic_distances(const TriMesh& mesh, int source_vertex);

// Mean of |d - ref| / ref over the vertices where ref > min_ref (vertices right next to the
// source are left out: there the relative error of any first-order method is ill-conditioned).
// NaN when no vertex qualifies, so that a bound checked on it fails.
inline double mean_relative_error(const Eigen::VectorXd& d, const Eigen::VectorXd& ref,
                                  double min_ref) {
  double sum = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (!(ref[i] > min_ref) || !std::isfinite(ref[i])) continue;
    sum += std::abs(d[i] - ref[i]) / ref[i];
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace ws::test
