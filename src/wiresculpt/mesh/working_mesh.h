// The working mesh: the repaired input isotropically remeshed (CGAL) to a target edge length
// h = diag / resolution, so the method's parameters (relative to the mean edge length) give the
// same wires whatever the input's tessellation, and the cost is bounded.
#pragma once

#include "wiresculpt/core/progress.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

// How the target edge length h is chosen (docs/method.md §1).
enum class ResolutionMode {
  kFixed,  // h = diag / resolution, whatever the input
  // h follows the input's own detail: its short edges and how sharply its surface bends across
  // them, never finer than diag / resolution and never coarser than diag / kAutoCoarsestResolution,
  // so a small clean model is not upsampled and a dense one is treated as in kFixed.
  kAuto,
};

// The coarsest working mesh `ResolutionMode::kAuto` chooses: h <= diag / this.
inline constexpr double kAutoCoarsestResolution = 60.0;

struct WorkingMeshOptions {
  // rho: target edge length = bounding-box diagonal / resolution. The default puts ordinary
  // models (about as wide as tall) at roughly 10k-40k vertices. With ResolutionMode::kAuto it is
  // the finest the working mesh gets.
  double resolution = 150.0;
  ResolutionMode mode = ResolutionMode::kFixed;
  bool remesh = true;  // false keeps the repaired mesh as it is
  int iterations = 3;  // isotropic remeshing passes
  // A dense input (over 8 times the expected working vertex count) is thinned before remeshing:
  // by vertex clustering in cells of 0.6 h, or by edge collapses to edges of at least h / 2
  // where clustering would change its topology (docs/method.md §1).
  bool presimplify = true;
  // Creases: edges whose faces' normals differ by more than this many degrees are kept as
  // constraints (split and collapsed along themselves, never flipped, their vertices not
  // relaxed), so sharp edges such as a cube's stay sharp. 180 keeps no creases.
  double feature_angle = 60.0;
};

struct WorkingMesh {
  TriMesh mesh;
  double target_edge_length = 0.0;  // h; 0 when not remeshed
  double mean_edge_length = 0.0;    // l-bar of `mesh`
  bool remeshed = false;
  // The input looked noisy (mesh/creases.h): its creases were judged at the working scale.
  bool noisy = false;
};

// The target edge length h that `options` give for `repaired` (its mode and resolution).
double working_edge_length(const TriMesh& repaired, const WorkingMeshOptions& options);

// Builds the working mesh from a repaired mesh. Boundaries are preserved (their vertices stay on
// the original boundary curves). Throws OptionError for a resolution outside [10, 2000].
WorkingMesh make_working_mesh(const TriMesh& repaired, const WorkingMeshOptions& options = {},
                              const Progress& progress = {});

}  // namespace ws
