// Landmark sites: the shape's extremities (leg tips, ears, tail, nose), which every wire must
// visit (docs/method.md §4), and the user's edits of that set.
//
// After Au, Zheng, Chen, Xu, Tai, Fu, "Mesh Segmentation with Concavity-Aware Fields", IEEE TVCG
// 18(7), 2012 (technical report 2011), §4 "shape extremities". What we follow: a field solved
// from a seed vertex, its extremum taken as the start, fields solved again from there, local
// extrema of the field as candidates, a threshold on how far a candidate stands above its
// neighbourhood ("MaxVal"), concave candidates skipped, and a greedy acceptance that keeps only
// candidates farther than a proximity threshold from those already accepted, up to a maximum
// count. All solves are sparse (never a dense #V x #V matrix).
//
// What we change, and why: Au et al. propagate a concavity-aware harmonic field. A harmonic field
// has no interior extrema (maximum principle), so its extrema sit only at its constraints and the
// method needs extra machinery to make extremities show up. We use instead the field Au et al.
// name as their reference, the average geodesic distance (Zhang, Mischaikow, Turk, "Feature-based
// surface parameterization and texture mapping", ACM TOG 24(1), 2005), estimated from a few
// farthest-point samples: f(v) = (1/K) sum_k d(s_k, v). The tip of a protrusion is far from
// everything, so f has a local maximum there; on a sphere f is (up to discretisation) constant,
// so a sphere has no extremities. Every distance is a heat-method query (ws::HeatGeodesics): one
// prefactored solver answers all of them, and the heat step t = m h^2 smooths away the
// triangle-scale noise of scans. The seed is the vertex nearest the centroid, the start s_0 the
// vertex farthest from it, s_1..s_{K-1} farthest-point samples from s_0.
//
// A candidate is a vertex v whose f is the largest within the geodesic ball B(v, r) of radius
// r = neighbourhood * diag (a ball scaled to the model, not the 1-ring: scans have many 1-ring
// maxima; the ball is grown over mesh edges, a slight underestimate of the geodesic ball). Its
// prominence is (f(v) - mean of f over B) / r, area-weighted: 0 for a flat field, at most 1
// (f is 1-Lipschitz), about 2/3 for a cone-like tip, about 0.1 for a smooth round bump;
// candidates below max_val are dropped. A maximum must also not lie on a ridge of f, where f
// falls away across the ridge but hardly along it (a torus's outer equator, the top of a bar):
// the ripples that the finite samples leave along a ridge are ball maxima too. So either the
// whole rim of B lies max_val * r below f(v), or the surface within B is curved as a cap: its
// Gaussian curvature integrated over B (the angle defects) is at least a tenth of a full turn
// (2 pi): a thin leg's end turns by about 1, a nose or an ear at the default neighbourhood by
// 0.1-0.4, a torus's outer equator by 0.04, a sphere by 0.015. Concave: the area-weighted mean
// curvature H (from the cotan Laplacian of the positions, H > 0 where convex with outward
// normals) averaged over B satisfies H * r < -concavity_threshold; concave candidates are
// skipped.
//
// A second kind of candidate: a vertex that stands out in the same way in one single-sample
// distance d(s_k, .) while another sample's field also peaks within its ball. The average can
// miss a blunt end leaning on a larger protrusion (Spot's muzzle, below a forehead where the
// average keeps rising; a rabbit's snout below its ears), yet the distance from samples behind
// it peaks there; one field alone also peaks on its cut locus, but fields from two different
// samples rarely share such a spurious peak. Single-sample peaks within r of a ball maximum of f
// are left to the first kind's test.
//
// Candidates are accepted greedily, each when its geodesic distance (heat method, from the sites
// accepted so far) exceeds proximity * diag, the most certain first: maxima of f whose rim lies
// below them (by decreasing f), then the second kind (by decreasing number of fields that peak
// within the ball, then f), last the maxima of f that only their curved cap tells from a ridge
// (by decreasing f). In f order alone, a weak maximum on top of a head (between the ears) came
// before the snout beside it and took its place.
//
// When fewer than min_count sites pass (a sphere, a blob), fill-ins complete the set to
// min_count, so a wire still has sites to visit: the field's maximum if there is no site yet,
// then farthest-point samples from the sites so far. Their prominence is 0.
//
// Deterministic: no randomness; ties are broken by the lower vertex index.
// Units: positions in the mesh's units; every length option is relative to the bounding-box
// diagonal of the mesh.
#pragma once

#include <span>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

class HeatGeodesics;
class ClosestPointQuery;

struct LandmarkOptions {
  // Minimum geodesic distance between two accepted sites, relative to the bounding-box diagonal.
  // Range (0, 1]. Smaller values keep nearby extremities apart (two ears, two horns).
  double proximity = 0.09;
  // Radius of the geodesic ball of the local-extremum test, relative to the bounding-box
  // diagonal. Range (0, 0.5]. A vertex must have the largest field value within this radius.
  double neighbourhood = 0.05;
  // "MaxVal": the least prominence (f(v) - ball mean) / r a candidate needs, and the least drop
  // (f(v) - highest f on the ball's rim) / r of one that does not cap the surface (see above).
  // Range [0, 1). 0 accepts every ball maximum; a cone-like tip scores about 2/3, a smooth round
  // bump about 0.1, a flat region about 0.
  double max_val = 0.05;
  // Skip candidates whose neighbourhood is concave (mean curvature below the threshold).
  bool concavity_filter = true;
  // A candidate is concave when (ball-averaged mean curvature) * r < -concavity_threshold.
  // Range [0, inf). 0 skips any net-concave neighbourhood; larger values tolerate more.
  double concavity_threshold = 0.0;
  // At most this many sites are detected. Range [1, 10000].
  int max_count = 24;
  // When fewer sites pass the tests, farthest-point samples fill up to this many.
  // Range [0, max_count]. 0 leaves a shape without extremities (a sphere) without sites.
  int min_count = 2;
  // K, the farthest-point samples the average-geodesic-distance field is estimated from
  // (each one heat-method query). Range [2, 64]. 16 rather than fewer: with 8 or 12 the
  // field votes missed the Stanford bunny's nose.
  int field_samples = 16;
};

struct Landmark {
  int vertex = -1;               // index into the working mesh's vertices
  Vec3 position = Vec3::Zero();  // that vertex's position, in the mesh's units
  bool user_added = false;       // added by the user (add_site) rather than detected
  double prominence = 0.0;       // the candidate's prominence; 0 for fill-ins and user sites
};

struct LandmarkSet {
  std::vector<Landmark> sites;  // detected sites by decreasing field value, then user sites
};

// The extremity field f (#V): the mean of the heat-method distances from `samples`
// farthest-point samples chosen as described above (per connected component when the mesh has
// several). Exposed for visual debugging and tests. Throws OptionError for samples outside
// [2, 64].
Eigen::VectorXd extremity_field(const HeatGeodesics& heat, int samples,
                                const Progress& progress = {});

// Detects the landmark sites of `working_mesh`. `heat`, when given, must have been built on this
// mesh; it is reused so the pipeline factors once (otherwise a solver with default options is
// built here). Throws OptionError for an option out of range (naming it), InputError for a mesh
// without faces, Cancelled when progress.cancel is set.
LandmarkSet detect_landmarks(const TriMesh& working_mesh, const LandmarkOptions& options = {},
                             const Progress& progress = {}, const HeatGeodesics* heat = nullptr);

// Throws OptionError naming the first option out of range.
void validate(const LandmarkOptions& options);

// User edits. Each returns the edited set; the input set is taken by value.
//
// Adds a site at `point` snapped to the surface: the closest surface point, then the nearest of
// that face's three vertices (ties by index). A point already a site's vertex leaves the set
// unchanged. Pass `query` to reuse a closest-point tree across several additions.
LandmarkSet add_site(LandmarkSet set, const TriMesh& mesh, const Vec3& point,
                     const ClosestPointQuery* query = nullptr);
// Adds vertex `vertex` as a site. Throws OptionError when it is not a vertex of `mesh`.
LandmarkSet add_site_at_vertex(LandmarkSet set, const TriMesh& mesh, int vertex);
// Removes site `index` (0-based, in set order). Throws OptionError when out of range.
LandmarkSet remove_site(LandmarkSet set, int index);

// A batch of edits as the command line gives them (--remove-site I, --add-site X,Y,Z).
struct LandmarkEdits {
  std::vector<int> remove;  // indices into the set as detected; applied first
  std::vector<Vec3> add;    // points snapped to the surface; appended after the removals
};
// Applies `edits`: all removal indices refer to `set` as given (validated together; a repeated
// index is refused), then the additions. Throws OptionError naming the offending index.
LandmarkSet apply_edits(LandmarkSet set, const TriMesh& mesh, const LandmarkEdits& edits);

}  // namespace ws
