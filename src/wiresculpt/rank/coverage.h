// How much of the feature lines a wire covers, per view and in all, and how much of the wire runs
// beside itself: the plain, distance-free metrics reported with every candidate next to its
// energies (rank/energy.h). A feature line's piece counts as covered when its midpoint lies
// within `radius` of a sample of the wire (3D distance, model units); samples are points along
// the wire's curve (the pipeline samples the spline every l-bar / 2 and uses radius 2 l-bar).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "wiresculpt/features/feature_lines.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

// Points (the rows of a #P by 3 matrix, kept by reference) bucketed in a uniform grid of cubes of
// side `cell`, for radius queries with radius <= cell.
class PointGrid {
 public:
  PointGrid(const Eigen::MatrixX3d& points, double cell);

  // Calls fn(j) for every point j within `radius` (<= cell) of p until fn returns true; returns
  // whether it did.
  template <class Fn>
  bool any_within(const Vec3& p, double radius, Fn&& fn) const {
    const Eigen::Vector3i c = cell_of(p);
    const double r2 = radius * radius;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = buckets_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == buckets_.end()) continue;
          for (int j : it->second)
            if ((points_.row(j).transpose() - p).squaredNorm() <= r2 && fn(j)) return true;
        }
    return false;
  }
  // True when some point lies within `radius` (<= cell) of p.
  bool near(const Vec3& p, double radius) const {
    return any_within(p, radius, [](int) { return true; });
  }

 private:
  Eigen::Vector3i cell_of(const Vec3& p) const {
    return (p / cell_).array().floor().cast<int>().matrix();
  }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x()) * 73856093) ^
           (static_cast<std::int64_t>(c.y()) * 19349663) ^
           (static_cast<std::int64_t>(c.z()) * 83492791);
  }

  const Eigen::MatrixX3d& points_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> buckets_;
};

// Share of the feature lines' length (all lines, all views) within `radius` of the wire's samples
// (#S by 3), in [0, 1]; 0 when there are no lines. Throws OptionError for radius <= 0.
double feature_coverage(const TriMesh& mesh, const FeatureLines& lines,
                        const Eigen::MatrixX3d& wire_samples, double radius);

// The same per view: element v is the share of the length of view v's lines (FeatureLine::view
// == v) and of the view-independent lines (view == -1: ridges and valleys, which belong to every
// view) within `radius` of the wire; 0 for a view without lines. #num_views values. For a
// sculpture meant to read from two sides (--view front --view right), it tells how well the wire
// follows each side's drawing. Throws OptionError for radius <= 0, num_views < 0 or a line of a
// view >= num_views.
std::vector<double> feature_coverage_per_view(const TriMesh& mesh, const FeatureLines& lines,
                                              int num_views, const Eigen::MatrixX3d& wire_samples,
                                              double radius);

// Both at once, in one pass over the lines and one grid of the wire: `all` as feature_coverage,
// `per_view` as feature_coverage_per_view, with the same checks (what a candidate's metrics
// report).
struct FeatureCoverage {
  double all = 0.0;
  std::vector<double> per_view;
};
FeatureCoverage feature_coverage_by_view(const TriMesh& mesh, const FeatureLines& lines,
                                         int num_views, const Eigen::MatrixX3d& wire_samples,
                                         double radius);

// Share of the closed polyline's length (samples at equal arc-length steps `step`) within
// `radius` of a sample at least `min_separation` away along the loop: the wire running beside
// itself. Throws OptionError for radius or step <= 0.
double wire_redundancy(const Eigen::MatrixX3d& samples, double step, double radius,
                       double min_separation);

}  // namespace ws
