// Feature lines on a triangle mesh, each family a set of polylines on the surface with a strength
// per point. All lines are zero sets of per-vertex scalar fields, linearly interpolated in each
// face, kept where the family's sign and strength tests pass, chained across faces into long
// polylines, and trimmed of short fragments.
//
// Families (the CLI names of --features in brackets):
// - Occluding contours [contours]: n . v = 0, v = to_camera(view, p) at each vertex. Strength 1.
//   Hidden and visible parts are both kept (the surface lines, not a visibility-culled drawing).
// - Suggestive contours [suggestive]: DeCarlo, Finkelstein, Rusinkiewicz, Santella, "Suggestive
//   Contours for Conveying Shape", SIGGRAPH 2003. Zeros of the radial curvature
//   kr = II(w, w) / |w|^2 = k1 cos^2(phi) + k2 sin^2(phi), w the projection of v on the tangent
//   plane and phi its angle to dir1, on the front-facing side (n . v > 0), where the derivative
//   along w is positive. With the derivative tensor C, at a zero of kr,
//     D_w kr = C(w, w, w) / |w|^2 - 2 (n . v) tau_r^2,   tau_r = II(w, w_perp) / |w|^2,
//   (the second term is the turning of w with the normal; perspective adds a term proportional to
//   kr, zero there). Strength = s^2 D_w kr / |w|, the derivative along the unit direction of w
//   made dimensionless by the feature size s; kept where strength >= suggestive_threshold and
//   n . v >= suggestive_min_ndotv (points close to a contour belong to the contour).
// - Ridges [ridges] and valleys [valleys]: the extremalities of Ohtake, Belyaev, Seidel,
//   "Ridge-Valley Lines on Meshes via Implicit Surface Fitting", SIGGRAPH 2004, with the
//   Rusinkiewicz derivative tensor. Ridges: zeros of e1 = D_dir1 k1 (coefficient a) where k1 is
//   positive and dominant (k1 > |k2|) and k1 is a maximum along dir1 (e1 decreases across the
//   line along dir1); strength = k1 s. Valleys: zeros of e2 = D_dir2 k2 (coefficient d) where k2
//   is negative and dominant (-k2 > |k1|) and a minimum along dir2; strength = -k2 s. The sign of
//   the principal directions is aligned within each face before interpolating.
// - Apparent ridges [apparent]: Judd, Durand, Adelson, "Apparent Ridges for Line Drawing",
//   SIGGRAPH 2007. The view-dependent shape operator Q = S P^-1, P the projection of the tangent
//   plane onto the image plane (a foreshortening by n . v along w; the projection is taken as
//   orthographic along each point's own v), its maximum view-dependent curvature q1 (largest
//   singular value) and image direction t1; lines are the zeros of D_t1 q1 where q1 is a maximum
//   along t1, on the front-facing side (n . v >= 0.05: near contours P^-1 is unbounded).
//   Strength = q1 s.
// A segment (the piece of a line inside one face) is kept when the mean of the strengths at its
// two ends reaches the family's threshold. Each view's lines are computed separately and united
// (appended); ridges and valleys, being view-independent, are computed once.
//
// Polylines. Every point lies on a mesh edge: a SurfacePoint in one of the edge's faces with the
// barycentric coordinate of the opposite corner 0. Point i's face is the face that contains the
// segment from point i to point i + 1 (the last point uses the face of the last segment), so
// consecutive points always lie on a common face. A closed line ends with a copy of its first
// point (same position; its face is that of the last segment).
//
// Thresholds are dimensionless through the feature size s = mean edge length (curvature.h).
// Lengths (min_length) are in units of the mean edge length l-bar.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wiresculpt/features/curvature.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

enum class FeatureFamily { kContours, kSuggestive, kRidges, kValleys, kApparent };

// "contours", "suggestive", "ridges", "valleys", "apparent".
std::string_view feature_family_name(FeatureFamily family);
bool is_view_dependent(FeatureFamily family);

// Parses a --features list: comma-separated family names (spaces around names ignored, duplicates
// collapsed, order kept). Throws OptionError naming an unknown family or for an empty list.
std::vector<FeatureFamily> parse_feature_families(std::string_view list);

struct FeatureOptions {
  // docs/method.md §3: occluding + suggestive contours (from the front) by default.
  std::vector<FeatureFamily> families = {FeatureFamily::kContours, FeatureFamily::kSuggestive};
  // Ridges/valleys: |k| s. 0.1 keeps curvature radii below 10 l-bar (a sharp CAD edge estimates
  // at |k| s ~ 0.5-1, a smooth limb of radius r at s / r).
  double ridge_threshold = 0.1;
  // Suggestive contours: s^2 D_w kr / |w|. Calibrated on the scanned Stanford bunny at the
  // working resolution (diag / l-bar ~ 170, default smoothing): its suggestive-contour strengths
  // have a median of ~0.025; 0.01 removes the scan-noise wiggles and keeps the drawing's lines.
  // Smooth analytic shapes at that resolution give weaker lines (a torus of tube radius 20 l-bar
  // ~ 0.003): lower it for them.
  double suggestive_threshold = 0.01;
  // Suggestive contours: points with n . v below this (nearly grazing) are left to the contours.
  double suggestive_min_ndotv = 0.05;
  // Apparent ridges: q1 s.
  double apparent_threshold = 0.1;
  // Polylines shorter than min_length * l-bar are dropped. 5 l-bar (~3% of the diagonal on the
  // default working mesh) removes the one- and two-face flecks the zero sets of noisy derivative
  // fields leave, while any line a wire could follow visibly is several times longer.
  double min_length = 5.0;
};

// Throws OptionError (naming the option) for a negative or non-finite threshold or length, or an
// empty family list.
void validate(const FeatureOptions& options);

struct FeatureLine {
  FeatureFamily family = FeatureFamily::kContours;
  SurfacePolyline points;
  std::vector<double> strengths;  // one per point, dimensionless (see above)
  int view = -1;                  // index into the views for view-dependent families, else -1
  bool closed = false;            // last point repeats the first
};

struct FeatureLines {
  std::vector<FeatureLine> lines;
  int count(FeatureFamily family) const;
  // Total 3D length of the lines of a family on `mesh`.
  double length(const TriMesh& mesh, FeatureFamily family) const;
};

// 3D length of a surface polyline.
double polyline_length(const TriMesh& mesh, const SurfacePolyline& line);

// All requested families for all views. Validates the options. `curvature` must be
// compute_curvature(mesh). With no view and a view-dependent family requested, that family is
// skipped (there is nothing to look from).
FeatureLines compute_feature_lines(const TriMesh& mesh, const Curvature& curvature,
                                   std::span<const View> views, const FeatureOptions& options = {});

// Single families (options.families is ignored; thresholds and min_length apply). `view_index`
// is stored in the lines.
FeatureLines occluding_contours(const TriMesh& mesh, const Curvature& curvature, const View& view,
                                const FeatureOptions& options = {}, int view_index = 0);
FeatureLines suggestive_contours(const TriMesh& mesh, const Curvature& curvature, const View& view,
                                 const FeatureOptions& options = {}, int view_index = 0);
FeatureLines apparent_ridges(const TriMesh& mesh, const Curvature& curvature, const View& view,
                             const FeatureOptions& options = {}, int view_index = 0);
// family must be kRidges or kValleys.
FeatureLines ridge_lines(const TriMesh& mesh, const Curvature& curvature, FeatureFamily family,
                         const FeatureOptions& options = {});

}  // namespace ws
