// Views: a camera looking at the model's centre, used by the view-dependent feature lines
// (occluding and suggestive contours, apparent ridges) and by the drawings of later stages.
//
// Axes. With the y-up convention (default) the model's front is its +Z side: the `front` camera
// sits on the +Z axis looking toward -Z with +Y up the image and +X to the right. With z-up (many
// STL files) the front is the model's -Y side: the `front` camera sits on the -Y axis looking
// toward +Y with +Z up the image and +X to the right. In both cases, writing U for the up axis,
// F for the front axis (+Z, resp. -Y) and R = U x F (+X in both), the camera's direction from the
// centre for an azimuth az and an elevation el (degrees) is
//   d(az, el) = cos(el) (cos(az) F + sin(az) R) + sin(el) U,
// i.e. the azimuth turns about the up axis from the front toward the right, the elevation lifts
// the camera toward the up axis. Presets:
//   front (0, 0)   right (90, 0)   back (180, 0)   left (-90, 0)   top (0, 90)   bottom (0, -90)
// so `right` is the camera on +X looking toward -X, `top` the camera above looking down.
// The image's up vector is d's derivative with respect to el (-F for `top`, +F for `bottom`,
// never degenerate), the image's right vector is up x d.
//
// Projection. The camera looks at the centre c of the model's bounding box. Perspective: the
// vertical and horizontal field of view is `fov` radians (default 0.7, as the design document's
// final version) and the distance is r / sin(fov / 2), r the bounding-sphere radius (largest
// distance from c to a vertex), so the bounding sphere exactly fills the view. Orthographic:
// parallel rays along -d, the image spans [-r, r] around c.
// Image coordinates (`project`) are normalised: x to the right, y up, with the bounding sphere's
// outline inscribed in [-1, 1]^2 (for both projections). A drawing maps them to pixels.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

enum class UpAxis { kY, kZ };

// A viewing direction: azimuth and elevation in degrees as described above. `name` is the preset
// name or "AZ,EL", used in reports; parse_view(name) gives the direction back. `automatic` marks
// the direction "auto" (parse_view("auto")): a direction still to be chosen for the model
// (features/view_select.h); until then its angles are those of `front`.
struct ViewDirection {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  std::string name = "front";
  bool automatic = false;
};

struct CameraOptions {
  UpAxis up = UpAxis::kY;
  double fov = 0.7;           // radians, in (0, pi); ignored when orthographic
  bool orthographic = false;  // --ortho
};

struct View {
  std::string name;                // angles.name
  ViewDirection angles;            // the azimuth, elevation and name it was made from
  Vec3 target = Vec3::Zero();      // the model's centre c
  Vec3 eye = Vec3::UnitZ();        // camera position: c + distance * direction (perspective)
  Vec3 direction = Vec3::UnitZ();  // unit, from the centre toward the camera (d above)
  Vec3 up = Vec3::UnitY();         // unit, image up, orthogonal to direction
  Vec3 right = Vec3::UnitX();      // unit, image right = up x direction
  double distance = 1.0;           // |eye - target|
  double radius = 1.0;             // bounding-sphere radius r
  double fov = 0.7;                // radians
  bool orthographic = false;
};

// Parses a view: a preset name (front back left right top bottom, case-insensitive),
// "AZIMUTH,ELEVATION" in degrees (elevation within [-90, 90]), or "auto" (a direction to be
// chosen for the model, see ViewDirection). Throws OptionError naming the string otherwise.
ViewDirection parse_view(std::string_view text);

// Parses "y" or "z" (the --up option); throws OptionError otherwise.
UpAxis parse_up_axis(std::string_view text);

// The camera's unit direction from the centre (d above) for a direction and up axis.
Vec3 view_direction_vector(const ViewDirection& dir, UpAxis up);

// A camera looking at `center` whose view fits a sphere of radius `radius` about it. Throws
// OptionError for a field of view outside (0, pi) or a non-finite direction; a non-positive
// radius is replaced by 1 (a single point).
View make_view(const ViewDirection& dir, const Vec3& center, double radius,
               const CameraOptions& camera = {});

// The same, fitted to the vertices V (#V by 3) of a model: c = centre of their bounding box,
// r = largest distance from c to a vertex.
View make_view(const ViewDirection& dir, const Eigen::MatrixX3d& V,
               const CameraOptions& camera = {});

// World point -> normalised image coordinates (see above). For perspective, points at or behind
// the eye plane give non-finite or mirrored values; the whole model lies in front of the camera.
Vec2 project(const View& view, const Vec3& p);

// Depth of a world point along the viewing axis, larger = farther from the camera: its distance
// in front of the eye plane (perspective; the eye plane is orthogonal to `direction` through
// `eye`), or (target - p) . direction + radius (orthographic; in [0, 2 r] for the model).
double view_depth(const View& view, const Vec3& p);

// Unit vector from a world point toward the camera: (eye - p) / |eye - p| for perspective, the
// constant `direction` for orthographic. This is the view vector v of the contour definitions.
Vec3 to_camera(const View& view, const Vec3& p);

}  // namespace ws
