#include "wiresculpt/rank/coverage.h"

#include <cmath>
#include <string>

#include "wiresculpt/core/error.h"

namespace ws {

namespace {

// The length of one line and the part of it within `radius` of the wire, by segments (a segment
// is covered when its midpoint is).
struct LineCoverage {
  double total = 0.0, covered = 0.0;
};

LineCoverage line_coverage(const TriMesh& mesh, const FeatureLine& line, const PointGrid& wire,
                           double radius) {
  LineCoverage c;
  const int n = static_cast<int>(line.points.size());
  const int segments = line.closed ? n : n - 1;
  for (int k = 0; k < segments; ++k) {
    const Vec3 a = position(mesh, line.points[k]);
    const Vec3 b = position(mesh, line.points[(k + 1) % n]);
    const double len = (b - a).norm();
    c.total += len;
    if (wire.near(0.5 * (a + b), radius)) c.covered += len;
  }
  return c;
}

void check_radius(const char* function, double radius) {
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw OptionError(std::string(function) + ": the radius must be > 0, got " +
                      std::to_string(radius));
}

}  // namespace

PointGrid::PointGrid(const Eigen::MatrixX3d& points, double cell) : points_(points), cell_(cell) {
  for (int i = 0; i < points.rows(); ++i) buckets_[key(cell_of(points.row(i)))].push_back(i);
}

namespace {

void check_views(const char* function, const FeatureLines& lines, int num_views) {
  if (num_views < 0)
    throw OptionError(std::string(function) + ": num_views must be >= 0, got " +
                      std::to_string(num_views));
  for (const FeatureLine& line : lines.lines)
    if (line.view < -1 || line.view >= num_views)
      throw OptionError(std::string(function) + ": a line belongs to view " +
                        std::to_string(line.view) + " but there are " + std::to_string(num_views) +
                        " views");
}

// One pass over the lines: the share of all of them, and of each of views 0 .. num_views - 1
// (its own lines and the view-independent ones) within `radius` of the wire.
FeatureCoverage coverage_pass(const TriMesh& mesh, const FeatureLines& lines, int num_views,
                              const Eigen::MatrixX3d& wire_samples, double radius) {
  const PointGrid grid(wire_samples, radius);
  double total = 0.0, covered = 0.0;
  std::vector<double> view_total(num_views, 0.0), view_covered(num_views, 0.0);
  for (const FeatureLine& line : lines.lines) {
    const LineCoverage c = line_coverage(mesh, line, grid, radius);
    total += c.total;
    covered += c.covered;
    for (int v = 0; v < num_views; ++v)
      if (line.view == v || line.view == -1) {
        view_total[v] += c.total;
        view_covered[v] += c.covered;
      }
  }
  FeatureCoverage out;
  out.all = total > 0.0 ? covered / total : 0.0;
  out.per_view.assign(num_views, 0.0);
  for (int v = 0; v < num_views; ++v)
    out.per_view[v] = view_total[v] > 0.0 ? view_covered[v] / view_total[v] : 0.0;
  return out;
}

}  // namespace

double feature_coverage(const TriMesh& mesh, const FeatureLines& lines,
                        const Eigen::MatrixX3d& wire_samples, double radius) {
  check_radius("feature_coverage", radius);
  return coverage_pass(mesh, lines, 0, wire_samples, radius).all;
}

std::vector<double> feature_coverage_per_view(const TriMesh& mesh, const FeatureLines& lines,
                                              int num_views, const Eigen::MatrixX3d& wire_samples,
                                              double radius) {
  check_radius("feature_coverage_per_view", radius);
  check_views("feature_coverage_per_view", lines, num_views);
  return coverage_pass(mesh, lines, num_views, wire_samples, radius).per_view;
}

FeatureCoverage feature_coverage_by_view(const TriMesh& mesh, const FeatureLines& lines,
                                         int num_views, const Eigen::MatrixX3d& wire_samples,
                                         double radius) {
  check_radius("feature_coverage_by_view", radius);
  check_views("feature_coverage_by_view", lines, num_views);
  return coverage_pass(mesh, lines, num_views, wire_samples, radius);
}

double wire_redundancy(const Eigen::MatrixX3d& samples, double step, double radius,
                       double min_separation) {
  const int m = static_cast<int>(samples.rows());
  if (m == 0) return 0.0;
  if (!(radius > 0.0 && step > 0.0))
    throw OptionError("wire_redundancy: the radius and step must be > 0");
  const PointGrid grid(samples, radius);
  int redundant = 0;
  for (int i = 0; i < m; ++i) {
    const bool hit = grid.any_within(samples.row(i).transpose(), radius, [&](int j) {
      const int d = std::abs(i - j);
      return static_cast<double>(std::min(d, m - d)) * step >= min_separation;
    });
    if (hit) ++redundant;
  }
  return static_cast<double>(redundant) / static_cast<double>(m);
}

}  // namespace ws
