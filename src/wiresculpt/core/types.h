// The small value types every layer shares: points and vectors in 2D and 3D (Eigen, double).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ws {

using Vec2 = Eigen::Vector2d;  // a point or vector in a picture's plane (view or page coordinates)
using Vec3 = Eigen::Vector3d;  // a point or vector in 3D, in the units of the data it belongs to

}  // namespace ws
