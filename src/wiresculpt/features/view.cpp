#include "wiresculpt/features/view.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

#include "wiresculpt/core/error.h"

namespace ws {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

struct Axes {
  Vec3 up, front, right;
};

Axes axes(UpAxis up) {
  Axes a;
  if (up == UpAxis::kY) {
    a.up = Vec3::UnitY();
    a.front = Vec3::UnitZ();
  } else {
    a.up = Vec3::UnitZ();
    a.front = -Vec3::UnitY();
  }
  a.right = a.up.cross(a.front);
  return a;
}

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

ViewDirection parse_view(std::string_view text) {
  const std::string name = lower(trim(text));
  struct Preset {
    const char* name;
    double az, el;
  };
  static constexpr Preset kPresets[] = {{"front", 0, 0},  {"right", 90, 0}, {"back", 180, 0},
                                        {"left", -90, 0}, {"top", 0, 90},   {"bottom", 0, -90}};
  for (const Preset& p : kPresets)
    if (name == p.name) return {p.az, p.el, p.name};
  if (name == "auto") return {0.0, 0.0, "auto", true};
  const std::size_t comma = name.find(',');
  double az = 0.0, el = 0.0;
  if (comma != std::string::npos && parse_double(std::string_view(name).substr(0, comma), az) &&
      parse_double(std::string_view(name).substr(comma + 1), el)) {
    if (el < -90.0 || el > 90.0)
      throw OptionError("view '" + std::string(text) + "': elevation " +
                        std::string(trim(std::string_view(name).substr(comma + 1))) +
                        " is outside [-90, 90] degrees");
    return {az, el, std::string(trim(text)), false};
  }
  throw OptionError("unknown view '" + std::string(text) +
                    "' (expected front, back, left, right, top, bottom, auto or AZIMUTH,ELEVATION "
                    "in degrees, e.g. 30,15)");
}

UpAxis parse_up_axis(std::string_view text) {
  const std::string s = lower(trim(text));
  if (s == "y") return UpAxis::kY;
  if (s == "z") return UpAxis::kZ;
  throw OptionError("unknown up axis '" + std::string(text) + "' (expected y or z)");
}

Vec3 view_direction_vector(const ViewDirection& dir, UpAxis up) {
  const Axes a = axes(up);
  const double az = dir.azimuth_deg * kDeg, el = dir.elevation_deg * kDeg;
  return std::cos(el) * (std::cos(az) * a.front + std::sin(az) * a.right) + std::sin(el) * a.up;
}

View make_view(const ViewDirection& dir, const Vec3& center, double radius,
               const CameraOptions& camera) {
  if (!(camera.fov > 0.0 && camera.fov < std::numbers::pi))
    throw OptionError("field of view " + std::to_string(camera.fov) +
                      " rad is outside (0, pi) (option fov)");
  if (!std::isfinite(dir.azimuth_deg) || !std::isfinite(dir.elevation_deg) ||
      dir.elevation_deg < -90.0 || dir.elevation_deg > 90.0)
    throw OptionError("view '" + dir.name +
                      "' has a non-finite azimuth or an elevation outside "
                      "[-90, 90] degrees");
  const Axes a = axes(camera.up);
  const double az = dir.azimuth_deg * kDeg, el = dir.elevation_deg * kDeg;
  View v;
  v.name = dir.name;
  v.angles = dir;
  v.target = center;
  v.direction = view_direction_vector(dir, camera.up).normalized();
  v.up = (-std::sin(el) * (std::cos(az) * a.front + std::sin(az) * a.right) + std::cos(el) * a.up)
             .normalized();
  v.right = v.up.cross(v.direction);
  v.radius = radius > 0.0 && std::isfinite(radius) ? radius : 1.0;
  v.fov = camera.fov;
  v.orthographic = camera.orthographic;
  v.distance = v.radius / std::sin(0.5 * camera.fov);
  v.eye = center + v.distance * v.direction;
  return v;
}

View make_view(const ViewDirection& dir, const Eigen::MatrixX3d& V, const CameraOptions& camera) {
  const Vec3 c = bounding_box(V).center();
  double r = 0.0;
  for (int i = 0; i < V.rows(); ++i) r = std::max(r, (V.row(i).transpose() - c).norm());
  return make_view(dir, c, r, camera);
}

Vec2 project(const View& view, const Vec3& p) {
  if (view.orthographic) {
    const Vec3 q = p - view.target;
    return Vec2(q.dot(view.right), q.dot(view.up)) / view.radius;
  }
  const Vec3 q = p - view.eye;
  const double depth = -q.dot(view.direction);
  return Vec2(q.dot(view.right), q.dot(view.up)) / (depth * std::tan(0.5 * view.fov));
}

double view_depth(const View& view, const Vec3& p) {
  if (view.orthographic) return (view.target - p).dot(view.direction) + view.radius;
  return (view.eye - p).dot(view.direction);
}

Vec3 to_camera(const View& view, const Vec3& p) {
  if (view.orthographic) return view.direction;
  const Vec3 d = view.eye - p;
  const double n = d.norm();
  return n > 0.0 ? Vec3(d / n) : view.direction;
}

}  // namespace ws
