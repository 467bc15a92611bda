// Geodesic distance by the heat method: Crane, Weischedel, Wardetzky, "Geodesics in Heat: A New
// Approach to Computing Distance Based on Heat Flow", ACM TOG 32(5), 2013, and "The Heat Method
// for Distance Computation", CACM 60(11), 2017.
//
// A HeatGeodesics solver factors (M + t L) and L once for a mesh (t = m * h^2, h the mean edge
// length); each query is then a heat solve, a per-face normalised gradient, a divergence and a
// Poisson solve. Sources may be vertices, points inside faces, or polylines on the surface. On
// meshes with boundary the Neumann and Dirichlet heat solutions are averaged, as the paper
// recommends. Queries are const and may run concurrently from several threads.
//
// Choices made here:
// - Heat: (M + t L) u = u0 with u0 a unit of heat per source vertex, the barycentric weights of
//   a point source, or for polylines each segment's length split between its two end points'
//   barycentric weights (the exact integral of the hat functions along a segment inside a face:
//   a line delta). Dirichlet heat: boundary vertices eliminated (u = 0 there), so heat placed
//   on boundary vertices only enters the Neumann half.
// - Normalisation per face: the gradient is rescaled by its largest component before it is
//   normalised, so heat values that have decayed to 1e-300 still give a direction; faces with
//   an exactly zero gradient get X = 0.
// - Poisson: L phi = -div X with one vertex per connected component pinned (L + L_pp e_p e_p^T,
//   which solves L phi = b exactly for a divergence b), not L + eps M.
// - Shift: per connected component, so that the smallest value over that component's sources is
//   0 (for a point in a face, each corner predicts phi at the point as phi_k minus its straight
//   distance to the point, weighted by the barycentrics). Negative values are clamped to 0.
// - Vertices in a component with no source (and vertices in no face, unless they are a source)
//   get +infinity (std::numeric_limits<double>::infinity()).
// - Accuracy measured (tests/heat_geodesics_test.cpp, m = 1, mean relative error over vertices
//   farther than 3 mean edge lengths from the sources): unit icosphere with 10242 vertices
//   0.67-0.77% against great circles; flat disk 0.5% from its centre, 0.45% from a boundary
//   vertex; tube of 1200 rings 0.34% from an end; shared models against exact geodesics
//   1.2-2.0% (spot, bunny_closed, penguin, torus_genus1).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/geometry/sparse_solver.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

// Which triangulation the operators are built on (docs/method.md §2). The intrinsic Delaunay
// triangulation (geometry/intrinsic_delaunay.h) has the same vertices, so the distances are at
// the mesh's own vertices either way; only L, the mass, the gradient and the divergence change.
enum class HeatTriangulation {
  kAuto,               // intrinsic when the mesh is badly shaped (non_delaunay_edge_share above
                       // kAutoIntrinsicShare), else the mesh's own triangles
  kExtrinsic,          // the mesh's own triangles
  kIntrinsicDelaunay,  // always the intrinsic Delaunay triangulation (after mollification)
};
// kAuto switches to the intrinsic triangulation when more than this share of the interior edges
// has a negative cotan weight. Measured: the isotropic working meshes of the shared models
// 0.05-0.23%; the models as they are 0.05% (cat) to 17% (torus); the needle test meshes 23-25%
// (docs/method.md §2).
inline constexpr double kAutoIntrinsicShare = 0.01;

struct HeatOptions {
  // m in t = m * h^2. Larger values smooth the distance (useful on noisy or badly shaped meshes)
  // at some cost in accuracy. With the robust normalisation below, the default is also the most
  // accurate choice on long thin shapes: on a tube of radius 1 and length 300 (1200 rings of 12
  // vertices), the mean relative error from one end is 0.34% at m = 1, 0.49% at 2, 0.61% at 4,
  // 0.79% at 16; so m = 1 is the value recommended (and tested) for long shapes too.
  double time_factor = 1.0;
  // Average Neumann and Dirichlet heat solutions on meshes with boundary (else Neumann only).
  bool average_boundary_conditions = true;
  SolverBackend backend = default_solver_backend();
  // kExtrinsic by default, so that a caller gets the mesh's own operators unless it asks; the
  // pipeline asks (GenerateParams::heat_options: kAuto on a remeshed working mesh,
  // kIntrinsicDelaunay with --no-remesh).
  HeatTriangulation triangulation = HeatTriangulation::kExtrinsic;
  // epsilon of the intrinsic mollification (IntrinsicOptions::mollify).
  double mollify = 1e-5;
  // A mesh with fewer vertices than this (0: never) is solved on its triangles split 1-to-4 at
  // their edges' midpoints, again until the split has at least this many vertices: the same
  // surface at a half (a quarter, ...) of the edge length, whose distances at the input's vertices
  // are read back. On a coarse mesh the heat method's error is that of its resolution, not of
  // its triangles' shape (docs/method.md §2).
  int refine_below = 0;
};

class HeatGeodesics {
 public:
  // Factors the systems; throws SolverError if the mesh is too degenerate to factor.
  explicit HeatGeodesics(const TriMesh& mesh, const HeatOptions& options = {});
  ~HeatGeodesics();
  HeatGeodesics(HeatGeodesics&&) noexcept;
  HeatGeodesics& operator=(HeatGeodesics&&) noexcept;

  // #V distances to the nearest source (0 at the sources, >= 0 everywhere, in mesh units;
  // +infinity where no source is reachable). Throws OptionError for an empty or out-of-range
  // source list.
  Eigen::VectorXd distance(std::span<const int> source_vertices) const;
  Eigen::VectorXd distance(std::span<const SurfacePoint> source_points) const;
  Eigen::VectorXd distance_to_polylines(std::span<const SurfacePolyline> polylines) const;

  // One field per source vertex (column k for sources[k]), solved as one batch: the right-hand
  // sides go through the factorization together, which is much faster than one by one.
  // Columns are computed in parallel on up to `threads` threads (0 = hardware concurrency), in
  // chunks of up to 32 columns; the result does not depend on `threads`. Progress is reported
  // per chunk (stage "geodesic fields"), and cancellation is checked between chunks.
  Eigen::MatrixXd distance_each(std::span<const int> source_vertices, int threads = 0,
                                const Progress& progress = {}) const;
  // The same with sources inside faces (one field per point).
  Eigen::MatrixXd distance_each(std::span<const SurfacePoint> source_points, int threads = 0,
                                const Progress& progress = {}) const;

  const TriMesh& mesh() const;
  double time_step() const;  // t
  double mean_edge_length() const;  // of the triangulation used (intrinsic when it is used)
  bool intrinsic() const;           // the operators are those of the intrinsic triangulation
  bool refined() const;             // solved on the mesh's 1-to-4 split (refine_below)
  bool has_boundary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ws
