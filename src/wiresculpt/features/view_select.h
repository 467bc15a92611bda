// Choosing the view a wire is designed for (`--view auto`, docs/method.md §11): the direction,
// among those of a cube's faces, edges and corners about the up axis, from which the model reads
// best, by a score in the spirit of the viewpoint-preference literature:
//   Blanz, Tarr, Buelthoff, "What object attributes determine canonical views?", Perception
//   28(5), 1999: people prefer views that show the object's parts and extremities unoccluded,
//   from slightly above the horizon rather than from below;
//   Secord, Lu, Finkelstein, Singh, Nealen, "Perceptual models of viewpoint preference", ACM TOG
//   30(5), 2011: of the attributes they measured, projected area and silhouette length predict
//   people's choices best; a weighted sum of a few attributes, with a preference for views from
//   above, predicts them better still.
// A wire reads as its outline and the extremities it visits, and it is read like a drawing, in
// one of the model's own views (a horse in profile, a face from the front): a view between two
// of the model's axes shows both halves at different scales and doubles the wire's lines. The
// score weighs what an orthographic picture from each direction shows; every term is
// dimensionless, the first three divided by their largest value over the candidates so that the
// weights compare like with like:
//   area      projected area, over the area of the bounding sphere's disc;
//   outline   length of the silhouette's boundary (the outline and its holes, such as the gaps
//             between legs), over the circumference of a disc of the same area: 1 for a disc,
//             more for an outline with limbs;
//   contours  length of the occluding contours inside the outline (where the depth jumps between
//             neighbouring cells: a nose before a cheek, an eye socket's rim), over the same
//             circumference; a small weight, enough to tell a head's face from its back;
//   sites     the landmark sites visible from the direction (not behind the surface) and apart in
//             the picture (farther than site_separation of the picture's width from a site
//             counted before), over the number of sites;
//   above     the elevation preference: 1 at 30 degrees above the horizon, falling linearly to
//             0.75 at the horizon and to 0 straight below; 0.5 straight above;
//   aligned   how closely the direction looks along one of the model's own axes (the up axis and
//             the two principal axes of the surface in the horizontal plane): 1 along an axis, 0
//             as far from all three as a cube's corner.
//   score = w_area area + w_outline outline + w_contours contours + w_sites sites
//           + w_above above + w_aligned aligned.
// The candidates are the 26 directions d(az, el) of features/view.h: the six faces (front,
// right, back, left, top, bottom), the twelve edges (az = +-45, +-135 at el = 0; az = 0, 90,
// 180, -90 at el = +-45) and the eight corners (az = +-45, +-135 at el = +-35.26). The best
// score wins; ties go to the earlier candidate in that order. Cost: one picture of raster^2
// cells per candidate (26 scan conversions of the mesh).
//
// What it picks on the shared models, and where it fails (a crowned bust seen from the side),
// is in docs/generate.md.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "wiresculpt/features/view.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct ViewSelectOptions {
  int raster = 160;               // picture cells along each side. Range [32, 2048].
  double site_separation = 0.04;  // fraction of the picture's width. Range [0, 1].
  double w_area = 1.0;            // weights, each >= 0, not all 0
  double w_outline = 1.0;
  double w_contours = 0.1;
  double w_sites = 1.0;
  double w_above = 0.25;
  double w_aligned = 1.0;

  void validate() const;  // throws OptionError naming the option
};

// One candidate direction and its score terms (see above).
struct ViewScore {
  ViewDirection direction;
  double area = 0.0;      // projected area / (pi R^2), R the bounding-sphere radius
  double outline = 0.0;   // silhouette boundary length / (2 sqrt(pi area))
  double contours = 0.0;  // inner occluding contours' length / (2 sqrt(pi area))
  int visible_sites = 0;  // visible and apart in the picture
  double above = 0.0;     // elevation preference in [0, 1]
  double aligned = 0.0;   // alignment with the model's own axes in [0, 1]
  double score = 0.0;     // the weighted sum of the normalised terms
};

struct ViewChoice {
  ViewDirection direction;        // the chosen one; its name is accepted by parse_view
  std::vector<ViewScore> scores;  // every candidate, in candidate order
  int chosen = 0;                 // index of the chosen one in scores
};

// The 26 candidate directions, in the order above, each named as parse_view accepts it (a preset
// name, or "AZ,EL" with the numbers written so that parse_view gives the same direction back).
std::vector<ViewDirection> candidate_view_directions();

// Scores every candidate direction for `mesh` seen with up axis `up` and returns the best.
// `sites` are the landmark sites' positions (LandmarkSet::sites[i].position); they may be empty
// (the sites term is then 0 for every candidate). Throws OptionError for invalid options,
// InputError for a mesh without faces.
ViewChoice choose_view(const TriMesh& mesh, std::span<const Vec3> sites, UpAxis up,
                       const ViewSelectOptions& options = {});

}  // namespace ws
