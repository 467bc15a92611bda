#include "wiresculpt/features/view_select.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"

namespace ws {

namespace {

constexpr double kCornerElevation = 35.26;  // atan(1 / sqrt 2) = 35.264 degrees, as named

// The model seen orthographically from one direction: which picture cells it covers and the
// depth (toward the camera, larger = nearer) of the nearest surface in each.
class Picture {
 public:
  Picture(const TriMesh& mesh, const View& view, int n)
      : view_(view), n_(n), cell_(2.0 * view.radius / n), depth_(n * n, -kNone) {
    for (int f = 0; f < mesh.num_faces(); ++f)
      triangle(mesh.vertex(mesh.F(f, 0)), mesh.vertex(mesh.F(f, 1)), mesh.vertex(mesh.F(f, 2)));
  }

  // Covered cells over the cells of the bounding sphere's disc.
  double area_share() const {
    const auto covered =
        std::count_if(depth_.begin(), depth_.end(), [](double d) { return d > -kNone; });
    return static_cast<double>(covered) * cell_ * cell_ /
           (std::numbers::pi * view_.radius * view_.radius);
  }

  // Length of the boundary between covered and empty cells, in model units: the outline and
  // the holes. Counted along cell edges, so a diagonal boundary counts up to 4/pi too long; the
  // factor is about the same for every direction.
  double outline_length() const {
    int edges = 0;
    for (int y = 0; y < n_; ++y)
      for (int x = 0; x < n_; ++x) {
        const bool c = covered(x, y);
        if (x + 1 < n_ && c != covered(x + 1, y)) ++edges;
        if (y + 1 < n_ && c != covered(x, y + 1)) ++edges;
        if (c && (x == 0 || y == 0 || x + 1 == n_ || y + 1 == n_)) ++edges;
      }
    return edges * cell_;
  }

  // Length of the occluding contours inside the outline, in model units: edges between two
  // covered cells whose depths differ by more than `steep` times the cell size (one part in front
  // of another: a nose before a cheek, an eye socket's rim before its floor). Cells within
  // `margin` cells of the outline are left out: there the surface turns away from the camera and
  // every outline has such a steep band.
  double inner_contour_length(double steep, int margin) const {
    const std::vector<char> inner = inner_cells(margin);
    int edges = 0;
    const double jump = steep * cell_;
    for (int y = 0; y < n_; ++y)
      for (int x = 0; x < n_; ++x) {
        if (!inner[y * n_ + x]) continue;
        const double d = depth_[y * n_ + x];
        if (x + 1 < n_ && inner[y * n_ + x + 1] && std::abs(depth_[y * n_ + x + 1] - d) > jump)
          ++edges;
        if (y + 1 < n_ && inner[(y + 1) * n_ + x] && std::abs(depth_[(y + 1) * n_ + x] - d) > jump)
          ++edges;
      }
    return edges * cell_;
  }

  // True when no surface lies in front of p by more than `tolerance` in the 3x3 cells about its
  // cell (a point on the surface straddles cells).
  bool visible(const Vec3& p, double tolerance) const {
    const Vec2 q = image(p);
    const double depth = depth_of(p);
    const int cx = cell_index(q.x()), cy = cell_index(q.y());
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= n_ || y >= n_) continue;
        if (depth_[y * n_ + x] <= depth + tolerance) return true;
      }
    return false;
  }

  // Picture coordinates in model units about the centre: x right, y up.
  Vec2 image(const Vec3& p) const {
    const Vec3 q = p - view_.target;
    return Vec2(q.dot(view_.right), q.dot(view_.up));
  }

 private:
  static constexpr double kNone = std::numeric_limits<double>::infinity();

  double depth_of(const Vec3& p) const { return (p - view_.target).dot(view_.direction); }
  int cell_index(double u) const {
    return std::clamp(static_cast<int>(std::floor((u + view_.radius) / cell_)), 0, n_ - 1);
  }
  bool covered(int x, int y) const { return depth_[y * n_ + x] > -kNone; }

  // Covered cells farther than `margin` cells (in each direction) from an empty cell or the
  // picture's edge: the covered area eroded `margin` times.
  std::vector<char> inner_cells(int margin) const {
    std::vector<char> in(n_ * n_, 0);
    for (int y = 0; y < n_; ++y)
      for (int x = 0; x < n_; ++x) in[y * n_ + x] = covered(x, y);
    for (int pass = 0; pass < margin; ++pass) {
      std::vector<char> next = in;
      for (int y = 0; y < n_; ++y)
        for (int x = 0; x < n_; ++x) {
          if (!in[y * n_ + x]) continue;
          const bool edge = x == 0 || y == 0 || x + 1 == n_ || y + 1 == n_ || !in[y * n_ + x - 1] ||
                            !in[y * n_ + x + 1] || !in[(y - 1) * n_ + x] || !in[(y + 1) * n_ + x];
          if (edge) next[y * n_ + x] = 0;
        }
      in.swap(next);
    }
    return in;
  }

  // Scan-converts one triangle: every cell whose centre it covers keeps the nearest depth.
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec2 p[3] = {image(a), image(b), image(c)};
    const double z[3] = {depth_of(a), depth_of(b), depth_of(c)};
    const double area =
        (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (!(std::abs(area) > 0.0)) return;
    const Vec2 lo = p[0].cwiseMin(p[1]).cwiseMin(p[2]), hi = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
    for (int y = cell_index(lo.y()); y <= cell_index(hi.y()); ++y)
      for (int x = cell_index(lo.x()); x <= cell_index(hi.x()); ++x) {
        const Vec2 s(-view_.radius + (x + 0.5) * cell_, -view_.radius + (y + 0.5) * cell_);
        double w[3];
        for (int k = 0; k < 3; ++k) {
          const Vec2 e = p[(k + 2) % 3] - p[(k + 1) % 3], d = s - p[(k + 1) % 3];
          w[k] = (e.x() * d.y() - e.y() * d.x()) / area;
        }
        if (w[0] < 0.0 || w[1] < 0.0 || w[2] < 0.0) continue;
        double& cell = depth_[y * n_ + x];
        cell = std::max(cell, w[0] * z[0] + w[1] * z[1] + w[2] * z[2]);
      }
  }

  View view_;
  int n_;
  double cell_;
  std::vector<double> depth_;
};

// The model's own axes for an upright model: the up axis and the two principal axes of its
// surface in the horizontal plane (eigenvectors of the area-weighted covariance of the faces'
// centroids projected on that plane), as columns. Horizontal, because the up axis is the user's
// and a model's height and length are often alike (a cow), which tilts the full 3D axes.
Eigen::Matrix3d model_axes(const TriMesh& mesh, UpAxis up) {
  const Vec3 u = view_direction_vector(parse_view("top"), up);
  const Vec3 a = view_direction_vector(parse_view("front"), up);
  const Vec3 b = u.cross(a);
  const Eigen::VectorXd area = face_areas(mesh);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double total = 0.0;
  std::vector<Eigen::Vector2d> centroid(mesh.num_faces());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Vec3 c =
        (mesh.vertex(mesh.F(f, 0)) + mesh.vertex(mesh.F(f, 1)) + mesh.vertex(mesh.F(f, 2))) / 3.0;
    centroid[f] = Eigen::Vector2d(c.dot(a), c.dot(b));
    mean += area[f] * centroid[f];
    total += area[f];
  }
  Eigen::Matrix3d axes;
  axes.col(0) = u;
  axes.col(1) = a;
  axes.col(2) = b;
  if (!(total > 0.0)) return axes;
  mean /= total;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector2d d = centroid[f] - mean;
    cov += area[f] * d * d.transpose();
  }
  const Eigen::Matrix2d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors();
  axes.col(1) = e(0, 0) * a + e(1, 0) * b;
  axes.col(2) = e(0, 1) * a + e(1, 1) * b;
  return axes;
}

// How closely a direction looks along one of the principal axes: 1 along an axis, 0 for a
// direction as far from all three as a cube's corner is (|d . e| = 1 / sqrt 3 for each).
double axis_alignment(const Vec3& d, const Eigen::Matrix3d& axes) {
  const double best = (axes.transpose() * d).cwiseAbs().maxCoeff();
  const double corner = 1.0 / std::sqrt(3.0);
  return std::clamp((best - corner) / (1.0 - corner), 0.0, 1.0);
}

// The elevation preference of the header: 1 at 30 degrees, linear to 0.75 at 0 and 0 at -90;
// 0.5 at 90.
double above_preference(double elevation_deg) {
  return std::clamp(1.0 - std::abs(elevation_deg - 30.0) / 120.0, 0.0, 1.0);
}

ViewDirection named(double az, double el) {
  ViewDirection d;
  d.azimuth_deg = az;
  d.elevation_deg = el;
  d.name = format_shortest(az) + "," + format_shortest(el);
  return d;
}

// The sites that are visible and apart in the picture.
int visible_apart(const Picture& picture, std::span<const Vec3> sites, double radius,
                  double separation) {
  std::vector<Vec2> counted;
  for (const Vec3& s : sites) {
    if (!picture.visible(s, 0.02 * radius)) continue;
    const Vec2 q = picture.image(s);
    const bool apart = std::all_of(counted.begin(), counted.end(),
                                   [&](const Vec2& c) { return (c - q).norm() >= separation; });
    if (apart) counted.push_back(q);
  }
  return static_cast<int>(counted.size());
}

ViewScore measure(const TriMesh& mesh, std::span<const Vec3> sites, const ViewDirection& dir,
                  UpAxis up, const Eigen::Matrix3d& axes, const ViewSelectOptions& options) {
  CameraOptions camera;
  camera.up = up;
  camera.orthographic = true;
  const View view = make_view(dir, mesh.V, camera);
  const Picture picture(mesh, view, options.raster);
  ViewScore s;
  s.direction = dir;
  s.area = picture.area_share();
  const double area_units = s.area * std::numbers::pi * view.radius * view.radius;
  s.outline = area_units > 0.0
                  ? picture.outline_length() / (2.0 * std::sqrt(std::numbers::pi * area_units))
                  : 0.0;
  s.contours = area_units > 0.0 ? picture.inner_contour_length(4.0, 3) /
                                      (2.0 * std::sqrt(std::numbers::pi * area_units))
                                : 0.0;
  s.visible_sites =
      visible_apart(picture, sites, view.radius, options.site_separation * 2.0 * view.radius);
  s.above = above_preference(dir.elevation_deg);
  s.aligned = axis_alignment(view.direction, axes);
  return s;
}

// score = sum of w * term / (largest term over the candidates).
void weigh(std::vector<ViewScore>& scores, const ViewSelectOptions& o, std::size_t num_sites) {
  double max_area = 0.0, max_outline = 0.0, max_contours = 0.0;
  for (const ViewScore& s : scores) {
    max_area = std::max(max_area, s.area);
    max_outline = std::max(max_outline, s.outline);
    max_contours = std::max(max_contours, s.contours);
  }
  const auto share = [](double v, double max) { return max > 0.0 ? v / max : 0.0; };
  for (ViewScore& s : scores) {
    const double sites =
        num_sites > 0 ? static_cast<double>(s.visible_sites) / static_cast<double>(num_sites) : 0.0;
    s.score = o.w_area * share(s.area, max_area) + o.w_outline * share(s.outline, max_outline) +
              o.w_contours * share(s.contours, max_contours) + o.w_sites * sites +
              o.w_above * s.above + o.w_aligned * s.aligned;
  }
}

}  // namespace

void ViewSelectOptions::validate() const {
  if (raster < 32 || raster > 2048)
    throw OptionError("view-raster",
                      "view-raster must be in [32, 2048], got " + std::to_string(raster));
  if (!(site_separation >= 0.0 && site_separation <= 1.0))
    throw OptionError("view-site-separation", "view-site-separation must be in [0, 1], got " +
                                                  format_shortest(site_separation));
  for (const auto& [key, w] :
       {std::pair{"view-w-area", w_area}, std::pair{"view-w-outline", w_outline},
        std::pair{"view-w-sites", w_sites}, std::pair{"view-w-above", w_above}})
    if (!(w >= 0.0 && std::isfinite(w)))
      throw OptionError(
          key, std::string(key) + " must be a finite number >= 0, got " + format_shortest(w));
  if (w_area + w_outline + w_contours + w_sites + w_above + w_aligned <= 0.0)
    throw OptionError("view-w-area", "the view score weights must not all be 0");
}

std::vector<ViewDirection> candidate_view_directions() {
  std::vector<ViewDirection> out;
  for (const char* preset : {"front", "right", "back", "left", "top", "bottom"})
    out.push_back(parse_view(preset));
  for (double az : {45.0, 135.0, -135.0, -45.0}) out.push_back(named(az, 0.0));
  for (double el : {45.0, -45.0})
    for (double az : {0.0, 90.0, 180.0, -90.0}) out.push_back(named(az, el));
  for (double el : {kCornerElevation, -kCornerElevation})
    for (double az : {45.0, 135.0, -135.0, -45.0}) out.push_back(named(az, el));
  return out;
}

ViewChoice choose_view(const TriMesh& mesh, std::span<const Vec3> sites, UpAxis up,
                       const ViewSelectOptions& options) {
  options.validate();
  if (mesh.num_faces() == 0)
    throw InputError("working mesh", "has no faces: there is nothing to look at");
  ViewChoice choice;
  const Eigen::Matrix3d axes = model_axes(mesh, up);
  for (const ViewDirection& d : candidate_view_directions())
    choice.scores.push_back(measure(mesh, sites, d, up, axes, options));
  weigh(choice.scores, options, sites.size());
  for (std::size_t i = 1; i < choice.scores.size(); ++i)
    if (choice.scores[i].score > choice.scores[choice.chosen].score)
      choice.chosen = static_cast<int>(i);
  choice.direction = choice.scores[choice.chosen].direction;
  return choice;
}

}  // namespace ws
