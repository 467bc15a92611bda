// Small vector geometry every layer uses: a point's distance to a segment and a unit vector
// perpendicular to a direction.
#pragma once

#include <algorithm>

#include "wiresculpt/core/types.h"

namespace ws {

// The distance from p to the segment [a, b]; `u`, when given, receives where the closest point
// lies along it, in [0, 1] (0 for a degenerate segment).
inline double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b,
                                     double* u = nullptr) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  if (u) *u = s;
  return (p - (a + s * ab)).norm();
}

// A unit vector perpendicular to the (non-zero) direction d: d × the coordinate axis d is least
// along.
inline Vec3 any_perpendicular(const Vec3& d) {
  int k = 0;
  d.cwiseAbs().minCoeff(&k);
  return d.cross(Vec3::Unit(k)).normalized();
}

}  // namespace ws
