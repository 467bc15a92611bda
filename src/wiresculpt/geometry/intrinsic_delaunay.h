// Intrinsic Delaunay triangulation of a triangle mesh (docs/method.md §2): the same vertices and
// the same surface, triangulated again by flipping edges on their lengths alone, until every
// interior edge is Delaunay (its two opposite angles sum to at most pi). Edge flips on lengths
// follow Fisher, Springborn, Bobenko, Schroeder, "An algorithm for the construction of intrinsic
// Delaunay triangulations with applications to digital geometry processing" (2007), and the
// length-based view of Sharp, Soliman, Crane, "Navigating intrinsic triangulations" (2019).
// Before flipping, the lengths may be mollified as in Sharp and Crane, "A Laplacian for
// nonmanifold triangle meshes" (2020): one constant delta added to every edge length, the
// smallest that makes every triangle inequality hold with a margin of epsilon times the mean
// edge length, so that degenerate (zero-area) input faces become flippable triangles.
//
// The cotan Laplacian of the intrinsic Delaunay triangulation has non-negative edge weights
// (a maximum principle), whatever the input's needles and slivers; the heat method built on it
// (HeatGeodesics with HeatTriangulation::kIntrinsicDelaunay) gives distances at the input's own
// vertices, since flips never move or add a vertex.
//
// Edges that cannot be flipped: boundary edges, non-manifold edges (used by more than two
// faces), edges whose two faces are inconsistently oriented, and an edge whose two sides are the
// same face. They stay as they are (still "Delaunay" is only asked of the flippable ones).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct IntrinsicOptions {
  // epsilon of the mollification, relative to the mean input edge length; 0 turns it off.
  double mollify = 1e-5;
  // Safety bound on the flips, as a multiple of the number of edges (the algorithm terminates
  // well before it in exact arithmetic; the bound only guards against round-off cycling).
  int max_flips_per_edge = 50;
};

struct IntrinsicTriangulation {
  int num_vertices = 0;     // the input's (vertices are neither moved nor added)
  Eigen::MatrixX3i F;       // #F by 3, the input's vertex indices after the flips (#F unchanged)
  Eigen::MatrixX3d length;  // length(f, k): intrinsic length of the edge from corner k to k+1
  Eigen::MatrixX3i twin;    // 3 f + k of the other side of edge (f, k), or -1 (not flippable)
  std::vector<char> boundary_vertex;  // on an edge used by exactly one face (as in the input)
  double mollify_delta = 0.0;         // the delta added to every input edge length
  double mean_edge_length = 0.0;      // over the intrinsic edges
  long flips = 0;
  bool converged = true;  // false when max_flips_per_edge stopped the flips
};

// Throws InputError for an out-of-range index or non-finite coordinates.
IntrinsicTriangulation intrinsic_delaunay(const TriMesh& mesh, const IntrinsicOptions& options = {});

// Share of the input's interior manifold edges that are not Delaunay (cot a + cot b < 0, a
// negative cotan weight): 0 for a well-shaped mesh, large for needles and fans. This is the
// quality measure HeatTriangulation::kAuto uses (docs/method.md §2).
double non_delaunay_edge_share(const TriMesh& mesh);

// Smallest value over the flippable edges of cot a + cot b (the cotan weight times two) of an
// intrinsic triangulation: >= 0 (up to round-off) once it is Delaunay.
double min_cotan_weight(const IntrinsicTriangulation& tri);

}  // namespace ws
